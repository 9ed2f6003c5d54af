"""Run the models of a case at its pose."""
from __future__ import annotations

from dataclasses import dataclass, field

from analytic.compliance import StiffnessAnalysis, analyze
from analytic.kinematics import Configuration, all_solutions

from .cases import Case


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
    models : dict
        Other models by name (e.g. "fem"), each with the same report keys.
    """

    case: Case
    solutions: list[Configuration]
    analytic: StiffnessAnalysis
    models: dict = field(default_factory=dict)


def run_case(case: Case) -> CaseResult:
    """Solve the inverse kinematics and the analytic model of ``case``.

    Raises
    ------
    analytic.PoseError
        The pose is out of reach (naming the chain) or singular (giving cond(A)).
    """
    solutions = all_solutions(case.params, case.pose)
    analytic = analyze(case.params, case.pose, case.wrench, case.branch, case.max_condition)
    return CaseResult(case=case, solutions=solutions, analytic=analytic)
