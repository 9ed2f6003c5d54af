"""Many poses of one case (a trajectory or a workspace grid): both models at every valid pose,
and every invalid pose reported with its reason, not dropped."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from analytic.compliance import StiffnessAnalysis
from fem.batch import OK

from compare.models.machine import machine_of
from compare.casefiles.case import Case
from compare.outputs.progress import Progress
from compare.models.paper_fem import FemAnalysis
from compare.studies.pose import check_finite


@dataclass(frozen=True)
class SweepResult:
    """Both models over the poses of a case's study.

    Attributes
    ----------
    case : Case
    poses : (n, 3) ndarray
    valid : (n,) bool ndarray        reachable and cond(A) <= case.max_condition
    reasons : list of str or None    why a pose is invalid ("" where valid); None from a lean sweep
    condition : (n,) ndarray         cond(A); NaN where out of reach
    analytic : StiffnessAnalysis     at the valid poses, in order
    fem : FemAnalysis or None        at the valid poses, in order
    """

    case: Case
    poses: NDArray[np.float64]
    valid: NDArray[np.bool_]
    reasons: list[str]
    condition: NDArray[np.float64]
    analytic: StiffnessAnalysis
    fem: FemAnalysis | None

    def full(self, values: NDArray) -> NDArray[np.float64]:
        """Spread per-valid-pose ``values`` (n_valid, ...) to all poses, NaN where invalid."""
        values = np.asarray(values, dtype=float)
        out = np.full((len(self.poses),) + values.shape[1:], np.nan)
        out[self.valid] = values
        return out


def run_sweep(case: Case, with_fem: bool = True, progress: bool | None = None, lean: bool = False) -> SweepResult:
    """Inverse kinematics, conditioning, analytic and FE models at every pose of ``case.study``.

    Every pose gets one verdict, decided here and used by every output: out of reach (which
    chain, by how much), singular (cond(A) above the case's limit), an FE model that is a
    mechanism or ill-conditioned (:mod:`fem.stability`), or valid.

    ``lean``: what a design study's row reads and nothing else -- the verdicts without their
    text (``reasons`` None) and, where the machine's batched FE offers it
    (``Machine.lean_fem_batch``), its lean results (no energies, no nut forces).
    """
    poses = case.study.poses
    machine = machine_of(case)
    if lean and hasattr(machine, "fused_conditions"):  # one inverse kinematics: the verdicts and the model
        (config, condition, analyze_at), reasons = machine.fused_conditions(poses), None
    else:
        config, condition, reasons = machine.conditions(poses, reasons=not lean)
        analyze_at = lambda index: machine.analyze(poses[index])  # noqa: E731
    reachable = config.reachable
    valid = reachable & (condition <= case.max_condition)
    for i in [] if lean else np.flatnonzero(reachable & ~valid).tolist():  # the singular poses (few): their text
        reasons[i] = (f"singular: cond(A) = {condition[i]:.3e} > {case.max_condition:.1e}"
                      if np.isfinite(condition[i]) else "singular: A is exactly singular (cond(A) infinite)")
    analytic = analyze_at(np.flatnonzero(valid))
    fem = None
    if with_fem:
        lean_fe = {"lean": True} if lean and getattr(machine, "lean_fem_batch", False) else {}
        with Progress(int(valid.sum()), "FE model (batched)", enabled=progress) as bar:
            fem = machine.fem_batch(analytic.config, progress=bar.advance, on_failure="mask", **lean_fe)
        fe_ok = fem.status == OK
        if not fe_ok.all():
            index = np.flatnonzero(valid)
            for k in [] if lean else np.flatnonzero(~fe_ok):
                reasons[index[k]] = f"FE model {fem.messages.get(int(k), 'failed')}"
            valid[index[~fe_ok]] = False
            fem = fem.take(fe_ok)
            analytic = analyze_at(np.flatnonzero(valid))
    check_finite({"analytic": analytic, "FE": fem})
    return SweepResult(case, poses, valid, reasons, condition, analytic, fem)
