"""Run a case through the analytic and finite-element models of a machine -- the 2PRR-PPR of
Rezaei & Akbarzadeh (2013) or any described planar machine -- and report the differences.

The subpackages, by role (imports go one way, down this list; checked by ``lint-imports``):

- :mod:`compare.cli`: the command line (``python -m compare CASE``);
- :mod:`compare.studies`: one pose, trajectories, workspace maps, indices, assumptions,
  convergence, dynamics, design studies;
- :mod:`compare.outputs`: tables, JSON, figures, VTK field data, the ``--out`` transaction;
- :mod:`compare.models`: one machine interface over both kinds of machine, their FE models;
- :mod:`compare.casefiles`: YAML case files, their schema and limits, the bundled cases.

The names below are the package's public API, imported on first use (so ``python -m compare``
starts without numpy until it needs it):

>>> from compare import FemOptions, load_case
>>> FemOptions().elements_per_bar
8
"""
from __future__ import annotations

import importlib

_PUBLIC = {
    "Case": "compare.casefiles.case",
    "FemOptions": "compare.casefiles.case",
    "load_case": "compare.casefiles.case",
    "parse_case": "compare.casefiles.case",
    "CaseError": "compare.casefiles.errors",
    "Machine": "compare.models.machine",
    "machine_of": "compare.models.machine",
    "FemBatchTemplate": "compare.models.paper_fem",
    "analyze_fem": "compare.models.paper_fem",
    "analyze_fem_batch": "compare.models.paper_fem",
    "compliance_fem_batch": "compare.models.paper_fem",
    "analyze_machine_fem": "compare.models.described_fem",
    "analyze_machine_fem_batch": "compare.models.described_fem",
    "run_case": "compare.studies.pose",
    "run_sweep": "compare.studies.sweep",
}
__all__ = sorted(_PUBLIC)


def __getattr__(name: str):
    """The public names, imported from their modules on first use (PEP 562)."""
    if name in _PUBLIC:
        value = getattr(importlib.import_module(_PUBLIC[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'compare' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_PUBLIC))
