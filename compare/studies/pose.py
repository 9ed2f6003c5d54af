"""Run the models of a case at its pose."""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from analytic.compliance import StiffnessAnalysis
from analytic.kinematics import Configuration

from compare.casefiles.case import Case
from compare.casefiles.errors import CaseError
from compare.models.machine import machine_of
from compare.models.paper_fem import FemAnalysis


@dataclass(frozen=True)
class CaseResult:
    """What a case produced.

    Attributes
    ----------
    case : Case
    solutions : list of Configuration
        The four inverse-kinematics solutions at the pose, Table 2's order.
    analytic : StiffnessAnalysis
        The Castigliano model on the case's branch.
    fem : FemAnalysis
        The finite-element model of the same machine at the same pose: its numbers from the
        batched solver, its model and element fields (``frames``, ``solutions``) from the
        single-model solver.
    """

    case: Case
    solutions: list[Configuration]
    analytic: StiffnessAnalysis
    fem: FemAnalysis


def check_finite(analyses: dict) -> None:
    """Refuse results that overflowed double precision (a wrench of 1e200 N squares to an
    infinite strain energy): :class:`CaseError` naming the quantity, instead of inf or NaN in a
    report.  ``analyses`` maps a model name to an analysis (StiffnessAnalysis or FemAnalysis)."""
    fields = {"displacement": "deflection", "joint_forces": "joint force", "energies": "strain energy",
              "compliance": "compliance", "stiffness": "stiffness"}
    for model, analysis in analyses.items():
        if analysis is None:
            continue
        for name, what in fields.items():
            values = getattr(analysis, name)
            if values is None:  # not computed (a lean FE analysis: compare.models.paper_fem.analyze_fem_batch)
                continue
            values = np.asarray(values)
            if values.size and not np.all(np.isfinite(values)):
                raise CaseError(f"the {model} {what} overflows double precision (beyond 1.8e308) for this "
                                "wrench and machine: the models are linear, so scale the wrench down (or the "
                                "compliances up) and the results by the same factor")


def run_case(case: Case, views: bool = True) -> CaseResult:
    """Solve the inverse kinematics, the analytic model and the FE model of ``case``.

    ``views``: also solve the single-model FE path for its element fields (the VTK files and the
    figure need them; the report's numbers do not).

    Raises
    ------
    analytic.PoseError
        The pose is out of reach (naming the chain) or singular (giving cond(A)).
    fem.MechanismError
        The FE model is a mechanism (naming the free nodes and DOFs).
    """
    machine = machine_of(case)
    solutions = machine.solutions(case.pose)  # the paper's machine: raises for a pose out of reach
    analytic = machine.analyze(case.pose)
    # the numbers and the verdict (mechanism, ill-conditioned) from the batched solver, as for a
    # trajectory; the element fields for the VTK file and the figure from the single-model
    # solver, trusting that verdict
    fem = machine.fem_batch(analytic.config)
    if views:
        single = machine.fem_single(analytic.config, check=False)
        fem = dataclasses.replace(fem, frames=single.frames, solutions=single.solutions)
    check_finite({"analytic": analytic, "FE": fem})
    return CaseResult(case=case, solutions=solutions, analytic=analytic, fem=fem)
