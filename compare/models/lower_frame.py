"""The finite-element model of a lower-mobility machine (3-PRS, Delta P-Pa / R-Pa, Tricept;
:mod:`analytic.spatial.lower`), built from the same dataclasses as its analytic leg chains
(:mod:`compare.models.lower_frame_build`) and solved one pose at a time.

Load cases: unit fx, fy, fz, mx, my, mz at P (the columns of the 6x6 compliance, one
factorization), then the wrench.  Conventions those of :mod:`analytic.spatial`: wrench
(fx, fy, fz, mx, my, mz) at P, ground axes; deflection (dx, dy, dz, rx, ry, rz) of P, small
rotations about the ground axes.  With the analytic model's assumptions (rigid cross-bars,
ideal joints, rigid guides) the compliance equals
:func:`analytic.spatial.lower.reduce_machine`'s to rounding in all 36 entries, the constrained
directions included, and is 0 (to rounding) along the wrenches rigid parts carry.

The poses are solved in a loop (each pose its own model: the joint axes of a Tricept's central
universal joint turn with the pose, which the batch's template axes would not follow); a pose
the inverse kinematics refused is NaN, ``ok`` False.  A frame that is a mechanism (a Delta with
single bars) raises :class:`fem.errors.MechanismError` naming the pose and the free DOFs.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from analytic.spatial.kinematics import spatial_pose_text
from analytic.spatial.lower import DeltaMachine, PRSMachine, TriceptMachine
from fem.errors import IllConditionedError, MechanismError

from compare.models.lower_frame_build import LowerFrame, delta_frame, lower_section, prs_frame, tricept_frame

N_UNIT = 6
_REUSE_SECTIONS = True
"""The poses of one call share their members' sections (benchmarks/lower_fem.py sets it False to
time the path that made them per pose; the results are the same, bit for bit)."""
__all__ = ["LowerFemAnalysis", "LowerFrame", "analyze_lower_fem", "build_lower_frame", "lower_section"]


@dataclass(frozen=True)
class LowerFemAnalysis:
    """FE results at n poses.

    Attributes
    ----------
    compliance : (n, 6, 6)      column j: P's deflection (dx .. rz) under the unit wrench j
                                (fx .. mz), m/N, rad/N, m/(N m), rad/(N m); NaN where not ok
    displacement : (n, 6)       P's deflection under the wrench, m and rad; NaN where not ok
    ok : (n,) bool              the pose was solved (False: refused by the inverse kinematics)
    reactions : (n, k, 6)       under the wrench, the wrench (fx, fy, fz, mx, my, mz; N, N m,
                                ground axes, the moment about the ground node) the ground exerts
                                on each leg at its ground node -- the leg's force, its drive's
                                included; k = 3 legs (a Tricept: 4, the central leg last)
    ground_points : (n, k, 3)   those ground nodes, m
    stiffness_ratio : (n,)      the solver's stiffness ratio (conditioning); NaN where not ok
    loops : (n,) int            loop-closure MPCs of each frame (rigid parts in closed loops)
    frames, solutions : tuple   with ``keep``: each solved pose's LowerFrame and SpaceSolution
                                (load cases: unit fx .. mz at P, then the wrench), for VTK files
    """

    compliance: NDArray[np.float64]
    displacement: NDArray[np.float64]
    ok: NDArray[np.bool_]
    reactions: NDArray[np.float64]
    ground_points: NDArray[np.float64]
    stiffness_ratio: NDArray[np.float64]
    loops: NDArray[np.int_]
    frames: tuple = ()
    solutions: tuple = ()


def _reached(machine, config) -> NDArray[np.bool_]:
    return np.asarray(config.legs.reachable if isinstance(machine, TriceptMachine) else config.reachable, dtype=bool)


def build_lower_frame(machine, config, index: int = 0, elements: int = 1, cross_bars: str = "rigid",
                      cross_section=None, single_bars: bool = False, bushings: dict | None = None,
                      platform=None, sections: dict | None = None) -> LowerFrame:
    """The frame of ``machine`` (PRSMachine, DeltaMachine or TriceptMachine) at pose ``index``
    of ``config`` (its configuration), ``elements`` beam elements per member.  Delta only:
    ``cross_bars`` "rigid" or "beam" (members of ``cross_section``, a SpaceBar), ``single_bars``
    (one rod per leg).  ``bushings``: {"revolute" | "universal" | "spherical": (6, 6)} in series
    with every joint of that kind (:mod:`analytic.spatial.lower.detail`); ``platform`` (a
    SpaceBar; 3-PRS, Delta): each leg's platform point on a spoke of that section from P instead
    of rigidly.  ``sections``: a dict the frames of one machine share, its members' sections made
    once (a section does not depend on the pose).  Raises ValueError where the pose was refused."""
    if not _reached(machine, config)[index]:
        raise ValueError(f"pose #{index} was refused by the inverse kinematics: {config.reasons()[index]}")
    if not isinstance(machine, DeltaMachine) and (cross_bars != "rigid" or cross_section is not None or single_bars):
        raise ValueError(f"cross_bars, cross_section and single_bars are a Delta's parallelograms' options, not a "
                         f"{type(machine).__name__}'s")
    joints = ("revolute", "spherical") if isinstance(machine, PRSMachine) else ("universal", "spherical")
    if set(bushings or {}) - set(joints):
        raise ValueError(f"bushings: a {type(machine).__name__}'s passive joints that take one are {', '.join(joints)}, "
                         f"got {', '.join(sorted(bushings))}")
    if platform is not None and isinstance(machine, TriceptMachine):
        raise ValueError("platform: a Tricept's platform is the full-mobility builder's (rigid)")
    if isinstance(machine, PRSMachine):
        return prs_frame(machine, config, index, elements, bushings, platform, sections)
    if isinstance(machine, DeltaMachine):
        return delta_frame(machine, config, index, elements, cross_bars, cross_section, single_bars, bushings,
                           platform, sections)
    if isinstance(machine, TriceptMachine):
        return tricept_frame(machine, config, index, elements, bushings, sections)
    raise TypeError(f"a lower-mobility machine is a PRSMachine, DeltaMachine or TriceptMachine, got "
                    f"{type(machine).__name__}")


def _solve(frame: LowerFrame, wrench: NDArray, pose: NDArray):
    F = np.zeros((frame.model.n_dof, N_UNIT + 1))
    p = 6 * frame.platform
    F[p:p + 6, :N_UNIT] = np.eye(N_UNIT)
    F[p:p + 6, N_UNIT] = wrench
    try:
        return frame.model.solve(F)
    except MechanismError as err:
        raise MechanismError(f"the FE model of the machine at {spatial_pose_text(pose)} is a mechanism: {err}",
                             err.free, err.condition) from None
    except IllConditionedError as err:
        raise IllConditionedError(f"the FE model of the machine at {spatial_pose_text(pose)}: {err}",
                                  err.stiffness_ratio, err.dof) from None


def _grounds(frame: LowerFrame) -> list[int]:
    keys = [f"leg{k}.ground" for k in range(3)] + ["central.ground"]
    return [frame.nodes[key] for key in keys if key in frame.nodes]


def _reactions(frame: LowerFrame, sol, grounds: list[int]) -> NDArray[np.float64]:
    """(k, 6) the supports' forces on the ground nodes under the wrench: the solver's where no
    loop was closed, else as the original joints carry them (a rigid loop's force reaches the
    ground through its closure); NaN where they are statically indeterminate."""
    if frame.loops == 0:
        return sol.reactions(N_UNIT)[grounds]
    forces = frame.closure.forces(frame.model, sol.G, sol.multipliers[N_UNIT:N_UNIT + 1])
    if forces is None:
        return np.full((len(grounds), 6), np.nan)
    return forces[0].reshape(-1, 6)[grounds]


def analyze_lower_fem(machine, config, wrench, elements: int = 1, cross_bars: str = "rigid", cross_section=None,
                      single_bars: bool = False, keep: bool = False, bushings: dict | None = None,
                      platform=None) -> LowerFemAnalysis:
    """The FE model of ``machine`` built and solved at every pose of ``config`` (module
    docstring); ``wrench`` (6,) or (n, 6) at P, N and N m; the options of
    :func:`build_lower_frame`; ``keep``: keep the frames and solutions."""
    n = len(config.poses)
    W = np.asarray(wrench, dtype=float)
    if W.shape[-1:] != (N_UNIT,):
        raise ValueError(f"a wrench has 6 components (fx, fy, fz, mx, my, mz), got shape {W.shape}")
    W = np.broadcast_to(W, (n, N_UNIT))
    ok = _reached(machine, config)
    C, d = np.full((n, 6, 6), np.nan), np.full((n, 6), np.nan)
    ratio, loops = np.full(n, np.nan), np.zeros(n, dtype=int)
    legs = 4 if isinstance(machine, TriceptMachine) else 3
    R, X = np.full((n, legs, 6), np.nan), np.full((n, legs, 3), np.nan)
    frames, solutions = [], []
    sections: dict | None = {} if _REUSE_SECTIONS else None  # every pose's frame shares its members' sections
    for i in np.flatnonzero(ok):
        frame = build_lower_frame(machine, config, int(i), elements, cross_bars, cross_section, single_bars, bushings,
                                  platform, sections)
        sol = _solve(frame, W[i], config.poses[i])
        u, grounds = sol.u[:, frame.platform], _grounds(frame)
        C[i], d[i], ratio[i], loops[i] = u[:N_UNIT].T, u[N_UNIT], sol.condition, frame.loops
        R[i], X[i] = _reactions(frame, sol, grounds), frame.coordinates[grounds]
        if keep:
            frames.append(frame)
            solutions.append(sol)
    return LowerFemAnalysis(C, d, ok, R, X, ratio, loops, tuple(frames), tuple(solutions))
