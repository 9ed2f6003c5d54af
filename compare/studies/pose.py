"""Run the models of a case at its pose."""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from analytic.compliance import StiffnessAnalysis, analyze
from analytic.kinematics import Configuration, all_solutions

from compare.casefiles.case import Case
from compare.casefiles.errors import CaseError
from compare.models.paper_fem import FemAnalysis, analyze_fem, analyze_fem_batch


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
            values = np.asarray(getattr(analysis, name))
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
    if case.machine is not None:
        return _run_machine(case, views)
    solutions = all_solutions(case.params, case.pose)
    analytic = analyze(case.params, case.pose, case.wrench, case.branch, case.max_condition)
    # the numbers and the verdict (mechanism, ill-conditioned) from the batched solver, as for a
    # trajectory; the element fields for the VTK file and the figure from the single-model
    # solver, trusting that verdict
    fem = analyze_fem_batch(case.params, analytic.config, case.wrench, case.fem)
    if views:
        single = analyze_fem(case.params, analytic.config, case.wrench, case.fem, check=False)
        fem = dataclasses.replace(fem, frames=single.frames, solutions=single.solutions)
    check_finite({"analytic": analytic, "FE": fem})
    return CaseResult(case=case, solutions=solutions, analytic=analytic, fem=fem)


def machine_solutions(machine, pose) -> list:
    """Every branch's inverse-kinematics solution at ``pose`` that reaches it, branch order."""
    from analytic.planar import solve_legs

    out = []
    for branch in machine.branches:
        config = solve_legs(machine, pose, branch, strict=False)
        if config.reachable[0]:
            out.append(config)
    return out


def _run_machine(case: Case, views: bool) -> CaseResult:
    """:func:`run_case` for a described machine (analytic.planar, compare.models.described_fem)."""
    from analytic.planar import analyze_machine

    from compare.models.described_fem import analyze_machine_fem, analyze_machine_fem_batch

    analytic = analyze_machine(case.machine, case.pose, case.wrench, case.branch, case.max_condition)
    fem = analyze_machine_fem_batch(case.machine, analytic.config, case.wrench, case.fem)
    if views:
        single = analyze_machine_fem(case.machine, analytic.config, case.wrench, case.fem, check=False)
        fem = dataclasses.replace(fem, frames=single.frames, solutions=single.solutions)
    check_finite({"analytic": analytic, "FE": fem})
    return CaseResult(case=case, solutions=machine_solutions(case.machine, case.pose), analytic=analytic, fem=fem)
