"""``--loaded`` over a trajectory or a map: the pose report's loaded-mode stiffness
(:mod:`compare.studies.loaded`) at every valid pose of a sweep, both models, with the verdict
per pose and the count of poses where the linear answer is off.

- analytic: K(F) of :mod:`analytic.planar.loaded` / :mod:`analytic.spatial.loaded` at all the
  valid poses at once (vectorized), under the linear statics' leg forces of the case's wrench
  (times ``factor``);
- FE: the machine's frame under the wrench solved to second order, its tangent condensed at P
  (:mod:`compare.models.loaded_fem`).  There is no batched second-order path in fem: the FE
  tangent is one frame per pose (a pose the second-order solve refuses -- at or beyond the
  frame's buckling load -- is left out, its reason kept, never written as a number).
- FE deflection: also the frame's co-rotational (geometrically exact) solve at every pose,
  planar or spatial, which the verdict uses; a spatial pose whose frame that solve does not
  model (status "unsupported") keeps the second-order deflection for the verdict.

The relative changes are the pose report's (the largest |lambda| of (K_L - K_0) x = lambda K_0 x),
computed for all poses at once (:func:`compare.studies.loaded.relative_changes`).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from compare.studies.loaded import (TOLERANCE, deflection_changes, fem_function, loaded_model, machine_size,
                                    relative_changes)


@dataclass(frozen=True)
class SweepLoaded:
    """The loaded state at the n valid poses of a sweep (in the sweep's order of valid poses).

    Attributes
    ----------
    factor : float                  the load: ``factor`` times the case's wrench
    linear, loaded : dict           model -> (n, n_dof, n_dof) K_0 and K_L (NaN: FE refused)
    change : dict                   model -> (n,) relative change of K_L from K_0
    forces : dict                   model -> (n, n_legs) leg forces at the loaded state, N
    deflection : dict               ``linear``, ``second_order`` (n, n_dof) the FE's at P; with
                                    the FE also ``nonlinear`` (co-rotational, NaN where it did
                                    not reach the load or does not model the frame)
    deflection_change : (n,)        the FE's second-order deflection from its linear one
    fem_vs_analytic : (n,)          relative difference of the FE's K_L from the analytic's
    notes : dict                    valid-pose position -> why the FE gave no loaded state
    nonlinear_change : (n,) or None the FE's nonlinear deflection from its linear one (NaN where
                                    the solve did not reach the load or was "unsupported"; None:
                                    not computed -- no FE)
    nonlinear_status : list or None fem's status of each pose's nonlinear solve
    nonlinear_notes : dict          valid-pose position -> why the nonlinear solve stopped short
    """

    factor: float
    linear: dict
    loaded: dict
    change: dict
    forces: dict
    deflection: dict
    deflection_change: NDArray[np.float64]
    fem_vs_analytic: NDArray[np.float64]
    notes: dict
    nonlinear_change: NDArray[np.float64] | None = None
    nonlinear_status: list | None = None
    nonlinear_notes: dict = dataclasses.field(default_factory=dict)

    @property
    def verdict_deflection_change(self) -> NDArray[np.float64]:
        """(n,) the FE deflection change the verdict uses: the nonlinear (co-rotational) one where
        it was computed (infinite where that solve stopped short of the load: off), else the
        second-order one (also per pose where the solve does not model a spatial frame:
        "unsupported")."""
        if self.nonlinear_change is None:
            return self.deflection_change
        status = np.array(self.nonlinear_status, dtype=object)
        stopped = np.array([s not in ("converged", "refused", "unsupported") for s in status], dtype=bool)
        change = np.where(stopped, np.inf, self.nonlinear_change)
        return np.where(status == "unsupported", self.deflection_change, change)

    def ok(self, tolerance: float = TOLERANCE) -> NDArray[np.float64]:
        """(n,) 1.0 where the linear answer holds (every change within ``tolerance``), 0.0 where a
        change passes it, NaN where the FE gave no loaded state and the analytic change holds."""
        worst = np.fmax(np.fmax(self.change["analytic"], self.change["fem"]), self.verdict_deflection_change)
        out = np.where(worst > tolerance, 0.0, 1.0)
        return np.where(np.isnan(self.change["fem"]) & (out == 1.0), np.nan, out)


def generic(sweep):
    """(machine description, its analysis at the sweep's valid poses, loaded-model module): the
    described machine and the sweep's own analysis, or for the 2PRR-PPR its generic description
    on the paper solution's branch (:func:`compare.models.loaded_fem.generic_description` at the
    first valid pose)."""
    from compare.models.loaded_fem import generic_description

    case = sweep.case
    poses = sweep.poses[sweep.valid]
    machine, analysis = generic_description(dataclasses.replace(case, pose=poses[0]), sweep.analytic)
    if analysis is not sweep.analytic:  # the 2PRR-PPR: its description analyzed at the first pose only
        from analytic.planar import analyze_machine

        analysis = analyze_machine(machine, poses, case.wrench, analysis.config.branch, case.max_condition)
    return machine, analysis, loaded_model(machine)


def sweep_loaded(sweep, factor: float = 1.0, with_fem: bool = True, described=None, advance=None) -> SweepLoaded:
    """:class:`SweepLoaded` of ``sweep`` under ``factor`` times the case's wrench (``described``:
    :func:`generic` of the sweep, to share it between load factors; ``advance()``: called after
    each pose's FE solve, a progress bar's)."""
    machine, an, model = described or generic(sweep)
    n, nd = int(sweep.valid.sum()), machine.n_dof
    forces = factor * np.asarray(an.joint_forces, dtype=float)
    linear = {"analytic": np.asarray(sweep.analytic.stiffness, dtype=float)}
    loaded = {"analytic": model.loaded_stiffness(an.config, forces)}
    fe_forces = np.full((n, machine.n_legs), np.nan)
    d_lin = np.full((n, nd), np.nan)
    d_second = np.full((n, nd), np.nan)
    notes: dict[int, str] = {}
    nonlinear: dict = {}
    if with_fem and sweep.fem is not None:
        linear["fem"] = np.asarray(sweep.fem.stiffness, dtype=float)
        d_lin = factor * np.asarray(sweep.fem.displacement, dtype=float)
        loaded["fem"], fe_forces, d_second, notes = fem_loaded(machine, an.config, factor * np.asarray(
            sweep.case.wrench, dtype=float), sweep.case.fem, advance)
        nonlinear = fem_nonlinear(machine, an.config, factor * np.asarray(sweep.case.wrench, dtype=float),
                                  sweep.case.fem, d_lin)
    else:
        linear["fem"] = loaded["fem"] = np.full((n, nd, nd), np.nan)
    change = {name: relative_changes(loaded[name], linear[name]) for name in ("analytic", "fem")}
    deflection = {"linear": d_lin, "second_order": d_second}
    if nonlinear:
        deflection["nonlinear"] = nonlinear.pop("nonlinear_deflection")
    return SweepLoaded(factor=float(factor), linear=linear, loaded=loaded, change=change,
                       forces={"analytic": forces, "fem": fe_forces},
                       deflection=deflection,
                       deflection_change=deflection_changes(d_second, d_lin, machine_size(machine)),
                       fem_vs_analytic=relative_changes(loaded["fem"], loaded["analytic"]), notes=notes,
                       **nonlinear)


def fem_nonlinear(machine, config, wrench: NDArray, options, linear: NDArray) -> dict:
    """The :class:`SweepLoaded` fields of the FE's co-rotational solve of a machine's frame
    (planar or spatial) at every pose of ``config`` (:func:`compare.models.loaded_fem.nonlinear_fem_deflection`:
    one frame per pose, fem has no batched nonlinear solve), against the linear deflection
    ``linear`` (n, n_dof), and the deflection itself (n, n_dof) as ``nonlinear_deflection``."""
    from compare.models.loaded_fem import nonlinear_fem_deflection

    nl = nonlinear_fem_deflection(machine, config, wrench, options)
    notes = {i: f"FE nonlinear (co-rotational): {status}: {message}"
                + ("; the deflection's verdict is the second-order solve's" if status == "unsupported" else "")
             for i, (status, message) in enumerate(zip(nl["status"], nl["message"])) if status != "converged"}
    return {"nonlinear_change": deflection_changes(nl["displacement"], linear, machine_size(machine)),
            "nonlinear_status": nl["status"], "nonlinear_notes": notes,
            "nonlinear_deflection": nl["displacement"]}


def fem_loaded(machine, config, wrench: NDArray, options, advance=None) -> tuple:
    """The FE's loaded state at every pose of ``config``, one frame per pose (fem has no batched
    second-order solve): (K (n, d, d), leg forces (n, legs), P's second-order deflection (n, d),
    {pose position: why the solve refused}); NaN where refused."""
    from fem.errors import SolveError

    fem_of = fem_function(machine)
    n, nd = len(config.poses), machine.n_dof
    K = np.full((n, nd, nd), np.nan)
    forces = np.full((n, machine.n_legs), np.nan)
    d = np.full((n, nd), np.nan)
    notes: dict[int, str] = {}
    for i in range(n):  # the FE's second-order solve: one frame per pose
        try:
            fe = fem_of(machine, config.take(slice(i, i + 1)), wrench, options, second_order=True)
        except SolveError as exc:
            notes[i] = f"FE: {exc}"
        else:
            K[i], forces[i], d[i] = fe["stiffness"][0], fe["joint_forces"][0], fe["displacement"][0]
        if advance is not None:
            advance()
    return K, forces, d, notes
