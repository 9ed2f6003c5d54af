"""One machine interface (compare.models.machine.Machine): the paper's 2PRR-PPR (cases/case1.yaml,
``robot:``, the paper-specific models) and the same machine described (cases/machines/2prr-ppr.yaml,
``machine:``, the generic models) answer every question the studies ask with the same numbers --
two independent implementations behind one protocol -- and the studies never ask which one a
case holds."""
from __future__ import annotations

import ast
import dataclasses

import numpy as np
import pytest

from compare import Machine, load_case, machine_of
from compare.casefiles.masses import Masses
from conftest import ROOT

POSES = np.array([[0.15, 0.30, np.radians(20.0)], [0.0, 0.2, 0.0], [-0.1, 0.25, np.radians(-10.0)]])


@pytest.fixture(scope="module")
def pair():
    paper = load_case(ROOT / "cases" / "case1.yaml")
    described = load_case(ROOT / "cases" / "machines" / "2prr-ppr.yaml")
    assert paper.machine is None and described.machine is not None
    return machine_of(paper), machine_of(described)


def close(a, b, rel=1e-12):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and np.max(np.abs(a - b)) <= rel * np.max(np.abs(b))


def test_both_machines_implement_the_protocol(pair):
    members = [name for name, value in vars(Machine).items() if not name.startswith("_") and name != "case"
               and (callable(value) or isinstance(value, property))]
    assert len(members) >= 25
    for machine in pair:
        assert isinstance(machine, Machine)
        missing = [name for name in members if not hasattr(machine, name)]
        assert not missing, (type(machine).__name__, missing)


def test_the_same_machine_gives_the_same_answers_through_either_implementation(pair):
    """Kinematics, conditioning, force matrix, both models' compliance at three poses: the
    paper-specific code (analytic, compare.models.paper_fem) and the generic one (analytic.planar,
    compare.models.described_fem) to 1e-12 (Table 1's machine both ways; cf. case1's report)."""
    paper, described = pair
    assert paper.n_dof == described.n_dof == 3
    assert paper.length_scale == pytest.approx(described.length_scale, rel=1e-15)
    assert paper.slider_count == described.slider_count == 3
    (cp, kp, _), (cd, kd, _) = paper.conditions(POSES), described.conditions(POSES)
    assert close(kp, kd)
    ap, ad = paper.analyze(POSES), described.analyze(POSES)
    assert close(ap.compliance, ad.compliance)
    assert close(paper.force_matrix(ap.config), described.force_matrix(ad.config))
    fp, fd = paper.fem_batch(ap.config), described.fem_batch(ad.config)
    assert close(fp.compliance, fd.compliance)
    assert close(fp.compliance, ap.compliance, rel=1e-9)  # each FE model verifies its analytic one
    assert [s.q.shape for s in paper.solutions(POSES[:1])] == [(1, 3)] * 4
    assert len(described.solutions(POSES[:1])) == 4


def test_masses_through_the_interface(pair):
    """rho A L of the double bars (b1 + b2 of Table 1) plus one carriage mass per slider: the
    same for both implementations, and the hand sum for the paper's machine."""
    paper, described = pair
    ap = paper.analyze(POSES)
    p = paper.case.params
    bars = paper.bar_mass(ap.config, 7850.0, None)
    assert bars == pytest.approx(np.full(3, 7850.0 * p.bar_count * (p.area.start + p.area.end) / 2 * (p.b1 + p.b2)))
    from compare.models.mass import moving_mass

    case = dataclasses.replace(paper.case, masses=Masses(platform=(4.0, 0.1), carriage=1.5, bar_density=7850.0))
    total = moving_mass(machine_of(case), ap.config)[1]
    assert total == pytest.approx(bars + 4.0 + 3 * 1.5, rel=1e-14)
    ad = described.analyze(POSES)
    assert described.bar_mass(ad.config, 7850.0, None) == pytest.approx(bars, rel=1e-12)


def _attributes_read(path) -> set[str]:
    """Every ``<expr>.machine`` / ``<expr>.params`` read in a module, as 'machine' / 'params'."""
    tree = ast.parse(path.read_text(), filename=str(path))
    return {node.attr for node in ast.walk(tree) if isinstance(node, ast.Attribute)
            and node.attr in ("machine", "params") and not (isinstance(node.value, ast.Name) and node.value.id == "self")}


def test_the_studies_never_ask_which_machine_it_is():
    """No module under compare/studies reads a case's ``machine`` (the description, None for the
    paper's machine) or ``params`` (the paper's Table 1): they go through machine_of(case)."""
    studies = sorted((ROOT / "compare" / "studies").rglob("*.py"))
    assert len(studies) >= 20
    offenders = {str(p.relative_to(ROOT)): sorted(a) for p in studies if (a := _attributes_read(p))}
    assert not offenders, offenders
