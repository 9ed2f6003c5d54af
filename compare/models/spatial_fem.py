"""The finite-element model of a described spatial machine (analytic.spatial) solved, one pose
at a time or batched on :mod:`fem.space.batch`; the frame is :mod:`compare.models.spatial_frame`'s,
with the analytic model's assumptions, so both agree to rounding.

Load cases: unit fx, fy, fz, mx, my, mz at P (the columns of the 6x6 compliance, one
factorization), then the wrench.  Conventions: wrench (fx, fy, fz, mx, my, mz) at P in ground
axes; deflection (dx, dy, dz, rx, ry, rz) of P, small rotations about the ground axes.

The batched path (:func:`analyze_spatial_fem_batch`, :class:`SpatialFemTemplate`) plans the
frame of the first pose once (:func:`fem.space.batch.plan_batch`) and solves every pose from its
retained nodes' coordinates: C from the six unit cases, K at P the factorization's trailing block
(P's DOFs eliminated last; no inverse); the wrench is the seventh load case where it is the
same at every pose, else the superposition of the six unit cases (the batch takes one load set
for all poses); the segments' end forces are computed for the wrench alone.  The batch keeps the template's joint
axes: its universal joints' second axes stay those of the first pose -- the same results, since
a universal joint off its singularity transmits no moment whatever direction it locks (only
that the leg's spin is held).  The batch builds its frame with ``two_force_bars`` (see
:mod:`compare.models.spatial_frame`): three DOFs fewer per leg, the same numbers to rounding; the
single-model path keeps the spherical joints' free bar ends (its frames go to the VTK files).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from analytic.spatial import SpatialConfiguration, SpatialMachine
from analytic.spatial.kinematics import spatial_pose_text
from analytic.spatial.model import components as part_components
from fem.errors import ModelError

from compare.casefiles.case import FemOptions
from compare.models.paper_fem import FemAnalysis
from compare.models.spatial_frame import SpatialFrame, build_spatial_frame

LOAD_CASES = ("unit_fx", "unit_fy", "unit_fz", "unit_mx", "unit_my", "unit_mz", "wrench")
"""The load cases of every solution, in order (a writer picks the wrench by LOAD_CASES.index)."""
N_UNIT = 6
"""Unit wrench load cases (fx .. mz at P); the wrench is case N_UNIT."""

__all__ = ["LOAD_CASES", "SpatialFemAnalysis", "SpatialFemTemplate", "SpatialFrame", "analyze_spatial_fem",
           "analyze_spatial_fem_batch", "build_spatial_frame", "iter_spatial_solutions"]


@dataclass(frozen=True)
class SpatialFemAnalysis(FemAnalysis):
    """FE results at n poses of a spatial machine: the fields of
    :class:`~compare.models.paper_fem.FemAnalysis` in six dimensions --

    displacement (n, 6)       (dx, dy, dz, rx, ry, rz) of P under the wrench, m and rad;
    compliance (n, 6, 6)      column j: P's deflection under the unit wrench j (fx .. mz);
    stiffness (n, 6, 6)       its inverse;
    joint_forces (n, 6)       F_k: the spherical joint's force on leg k projected on the leg
                              (from its universal joint to its platform point), tension positive
                              -- the analytic model's convention;
    nut_forces (n, 6)         each drive's force (N) or torque (N m, RUS), the analytic model's
                              c_drive F_k: UPS the leg's force (the drive beam behind the
                              universal joint is compressed by the leg's tension: -N), PUS the
                              rail spring's and RUS the rotational spring's (stretched or
                              wound positive); NaN for a leg without a drive;
    energies (n, k)           per part of ``components`` (bar_k, crank_k, drive_k), J --

    and ``reactions`` (n, 6, 6): the wrench (fx, fy, fz, mx, my, mz; N, N m, ground axes, the
    moment about the leg's ground node) the ground exerts on each leg under the wrench.
    """

    reactions: NDArray[np.float64] | None = None

    def take(self, keep: NDArray[np.bool_]) -> "SpatialFemAnalysis":
        from dataclasses import fields

        base = FemAnalysis.take(self, keep)
        index = np.flatnonzero(keep)
        return SpatialFemAnalysis(**{f.name: getattr(base, f.name) for f in fields(FemAnalysis)},
                                  reactions=None if self.reactions is None else self.reactions[index])


def wrench_at_p(wrench, n: int) -> NDArray[np.float64]:
    """(n, 6) wrenches (fx, fy, fz, mx, my, mz) at P from one (6,) or one per pose."""
    W = np.asarray(wrench, dtype=float)
    if W.shape[-1:] != (N_UNIT,):
        raise ValueError(f"a wrench of a spatial machine has 6 components (fx, fy, fz, mx, my, mz), got shape "
                         f"{W.shape}")
    return np.broadcast_to(W, (n, N_UNIT))


def _loads(frame: SpatialFrame, W: NDArray) -> NDArray[np.float64]:
    """(n_dof, 7): the unit wrenches at P, then ``W``."""
    F = np.zeros((frame.model.n_dof, N_UNIT + 1))
    P = 6 * frame.nodes["P"]
    F[P:P + 6, :N_UNIT] = np.eye(N_UNIT)
    F[P:P + 6, N_UNIT] = W
    return F


def _leg_directions(config: SpatialConfiguration) -> NDArray[np.float64]:
    """(n, 6, 3) unit vectors from each leg's universal joint to its platform point."""
    v = config.leg_vectors().astype(float)
    return v / np.linalg.norm(v, axis=2, keepdims=True)


def _check_detail(detail) -> None:
    """A detail of a spatial machine is a SpatialDetail (compare.casefiles.spatial_detail)."""
    if detail is not None and not hasattr(detail, "spherical"):
        raise ModelError(f"detail: {', '.join(detail.relaxed)} are a planar machine's; a spatial machine's detail "
                         "gives joints (bushings) and offsets")


def _per_pose(detail) -> bool:
    """True where the detail's frame is exact at its own pose only: an offset bends the bars (the
    batch would keep the template's prismatic direction and bar axes; see spatial_frame)."""
    return detail is not None and (detail.offset is not None or detail.universal_offset is not None)


def iter_spatial_solutions(machine: SpatialMachine, config: SpatialConfiguration, wrench, options: FemOptions,
                           check: bool = True):
    """Yield each pose's :class:`fem.space.solution.SpaceSolution` (its ``model`` the frame), for
    the seven load cases (unit fx .. mz at P, then the wrench); one model in memory at a time."""
    W = wrench_at_p(wrench, len(config.poses))
    for index in range(len(config.poses)):
        frame = build_spatial_frame(machine, config, options, index)
        yield frame.model.solve(_loads(frame, W[index]), check=check)


def _empty(machine: SpatialMachine) -> SpatialFemAnalysis:
    names = tuple(name for name, _ in part_components(machine))
    six, legs = np.zeros((0, N_UNIT)), np.zeros((0, machine.n_legs))
    return SpatialFemAnalysis(six, np.zeros((0, 6, 6)), np.zeros((0, 6, 6)), legs, legs, np.zeros((0, len(names))),
                              names, stiffness_ratio=np.zeros(0), status=np.zeros(0, dtype=int),
                              reactions=np.zeros((0, machine.n_legs, 6)))


def _inverse(C: NDArray) -> NDArray[np.float64]:
    """C^-1 where C is finite (NaN elsewhere: a pose the batch could not solve)."""
    ok = np.all(np.isfinite(C), axis=(1, 2))
    if np.all(ok):
        return np.linalg.inv(C)
    K = np.full_like(C, np.nan)
    K[ok] = np.linalg.inv(C[ok])
    return K


def analyze_spatial_fem(machine: SpatialMachine, config: SpatialConfiguration, wrench, options: FemOptions,
                        check: bool = True, detail=None) -> SpatialFemAnalysis:
    """The FE model of ``machine`` built and solved at every pose of ``config``, one model at a
    time (the frames and solutions are kept, for VTK files and figures)."""
    _check_detail(detail)
    n = len(config.poses)
    if n == 0:
        return _empty(machine)
    W, w = wrench_at_p(wrench, n), _leg_directions(config)
    out = {key: [] for key in ("d", "C", "F", "fN", "U", "R", "ratio")}
    frames, solutions = [], []
    for index in range(n):
        frame = build_spatial_frame(machine, config, options, index, detail=detail)
        sol = frame.model.solve(_loads(frame, W[index]), check=check)
        uP = sol.u[:, frame.nodes["P"]]
        out["C"].append(uP[:N_UNIT].T)
        out["d"].append(uP[N_UNIT])
        out["F"].append([sol.constraint_force(f"leg {k + 1} spherical joint", N_UNIT)[:3] @ w[index, k]
                         for k in range(machine.n_legs)])
        nut = np.full(machine.n_legs, np.nan)
        for k, leg in enumerate(machine.legs):
            if leg.drive is not None and f"drive_{k + 1}" in frame.groups:   # a UPS drive beam
                nut[k] = -sol.section_end_forces[N_UNIT, frame.groups[f"drive_{k + 1}"][0], 1, 0]  # -N: see nut_forces
            elif leg.drive is not None:
                nut[k] = sol.spring_forces[N_UNIT, frame.spring_groups[f"drive_{k + 1}"][0]]
        out["fN"].append(nut)
        out["U"].append([sol.beam_energy[N_UNIT, frame.groups[c]].sum() if c in frame.groups
                         else sol.link_energy[N_UNIT, frame.spring_groups[c]].sum() for c in frame.components])
        reactions = sol.reactions(N_UNIT)
        out["R"].append([reactions[frame.nodes[f"leg{k}.ground"]] for k in range(machine.n_legs)])
        out["ratio"].append(sol.condition)
        frames.append(frame)
        solutions.append(sol)
    C = np.array(out["C"])
    return SpatialFemAnalysis(displacement=np.array(out["d"]), compliance=C, stiffness=_inverse(C),
                              joint_forces=np.array(out["F"]), nut_forces=np.array(out["fN"]),
                              energies=np.array(out["U"]), components=frames[0].components, frames=frames,
                              solutions=solutions, stiffness_ratio=np.array(out["ratio"]),
                              status=np.zeros(n, dtype=int), reactions=np.array(out["R"]))


@dataclass(frozen=True)
class _BatchHandles:
    """Where the batch finds each result: segment indices of the parts, per leg the segment
    carrying its force (its end at the platform's side) and the drive's segment or link."""

    part_segments: dict[str, list[int]]
    carriers: NDArray[np.int_]              # (legs,) the carrier segment of each leg
    carrier_columns: NDArray[np.int_]       # (legs, 6) its end's six columns of a segment's 12 end forces
    carrier_nodes: NDArray[np.int_]         # (legs,) retained positions of that end
    grounds: NDArray[np.int_]               # (legs,) retained positions of the legs' ground nodes
    drive_segments: dict[int, int]          # UPS leg -> its drive's segment
    springs: dict[int, int]                 # PUS, RUS leg -> its drive's link


def _batch_handles(frame: SpatialFrame, plan) -> _BatchHandles:
    of_beam = {beam: c for c, seg in enumerate(plan.segments) for beam in seg.beams}
    parts = {name: sorted({of_beam[beam] for beam in beams}) for name, beams in frame.groups.items()}
    carriers, ends = [], []
    for group, node in frame.carriers:
        for c in parts[group]:
            seg = plan.segments[c]
            if node in (seg.nodes[0], seg.nodes[-1]):
                carriers.append(c)
                ends.append(int(node == seg.nodes[-1]))
                break
    legs = range(len(frame.carriers))
    drives = {k: parts[f"drive_{k + 1}"][0] for k in legs if f"drive_{k + 1}" in parts}
    springs = {k: frame.spring_groups[f"drive_{k + 1}"][0] for k in legs if f"drive_{k + 1}" in frame.spring_groups}
    pos = plan.node_position
    nodes = [plan.segments[c].nodes[-1 if last else 0] for c, last in zip(carriers, ends)]
    return _BatchHandles(parts, np.array(carriers, dtype=int), 6 * np.array(ends, dtype=int)[:, None] + np.arange(6),
                         pos[nodes], pos[[frame.nodes[f"leg{k}.ground"] for k in legs]], drives, springs)


def _raise_at_pose(sol, poses: NDArray) -> None:
    from fem.batch import MECHANISM, OK
    from fem.errors import IllConditionedError, MechanismError

    i = int(np.flatnonzero(sol.status != OK)[0])
    text = f"the FE model of the machine at {spatial_pose_text(poses[i])} is {sol.messages[i]}"
    if sol.status[i] == MECHANISM:
        raise MechanismError(text, [], np.inf)
    raise IllConditionedError(text, float(sol.stiffness_ratio[i]))


def _energies(frame: SpatialFrame, plan, handles: _BatchHandles, U: NDArray, Q: NDArray) -> NDArray[np.float64]:
    """(n, k) strain energy of each compliant part, J: half the work of a segment's end forces
    ``Q`` (n, n_seg, 12) on its ends' displacements ``U`` (n, n_r, 6), or of a spring's force."""
    pos, out = plan.node_position, []
    for name in frame.components:
        total = np.zeros(len(U))
        for c in handles.part_segments.get(name, ()):
            seg = plan.segments[c]
            ends = np.concatenate([U[:, pos[seg.nodes[0]]], U[:, pos[seg.nodes[-1]]]], axis=1)
            total += 0.5 * np.sum(Q[:, c] * ends, axis=1)
        for s in frame.spring_groups.get(name, ()):
            i, j, K6 = frame.model.links[s]
            du = U[:, pos[j]] - U[:, pos[i]]
            total += 0.5 * np.einsum("na,ab,nb->n", du, K6, du)
        out.append(total)
    return np.stack(out, axis=1)


def _batch_block(frame: SpatialFrame, plan, handles: _BatchHandles, sol, W: NDArray, X: NDArray,
                 w: NDArray) -> dict[str, NDArray]:
    """The results of one chunk: C from the six unit cases at P, K the condensed stiffness at P
    (the factorization's trailing block: no inverse); the wrench case solved as the seventh load
    case (``sol.u`` (n, 7, n_r, 6)) or by superposition of the six unit cases (a wrench per pose,
    ``sol.u`` (n, 6, n_r, 6)); its segments' end forces from its displacements alone
    (fem.space.batch.segment_end_forces)."""
    from fem.space.batch import segment_end_forces

    pos = plan.node_position
    p = pos[frame.nodes["P"]]
    U = sol.u[:, N_UNIT] if sol.u.shape[1] > N_UNIT else np.einsum("nj,njra->nra", W, sol.u)   # (n, n_r, 6)
    Q = segment_end_forces(plan, X, U)                                      # (n, n_seg, 12)
    n, n_legs = len(W), len(handles.carriers)
    f = Q[:, handles.carriers[:, None], handles.carrier_columns]             # (n, legs, 6) at the carriers' ends
    F = np.sum(f[..., :3] * w, axis=2)
    lever = X[:, handles.carrier_nodes] - X[:, handles.grounds]
    R = -np.concatenate([f[..., :3], f[..., 3:] + np.cross(lever, f[..., :3])], axis=2)
    nut = np.full((n, n_legs), np.nan)
    if handles.drive_segments:
        legs, segments = list(handles.drive_segments), [plan.segments[c] for c in handles.drive_segments.values()]
        x = X[:, pos[[seg.nodes[-1] for seg in segments]]] - X[:, pos[[seg.nodes[0] for seg in segments]]]
        q = Q[:, list(handles.drive_segments.values()), 6:9]
        nut[:, legs] = -np.sum(q * x, axis=2) / np.linalg.norm(x, axis=2)      # see nut_forces
    links = frame.model.links
    for k, s in handles.springs.items():
        i, j, _ = links[s]
        kind, stiffness, d = frame.model.link_kinds[s]
        part = slice(0, 3) if kind == "spring" else slice(3, 6)
        nut[:, k] = stiffness * ((U[:, pos[j], part] - U[:, pos[i], part]) @ np.asarray(d))
    return {"C": np.swapaxes(sol.u[:, :N_UNIT, p], 1, 2), "K": sol.condensed, "d": U[:, p], "F": F, "fN": nut, "U": _energies(frame, plan, handles, U, Q),
            "R": R, "ratio": sol.stiffness_ratio, "status": sol.status}


@dataclass(frozen=True)
class SpatialFemTemplate:
    """The FE frame of a spatial machine planned once for the batched solver
    (:mod:`fem.space.batch`): build it once, then :meth:`analyze` any poses of that machine and
    those options -- the plan and its generated code (tenths of a second) are not made again.

    Attributes
    ----------
    frame : SpatialFrame          the template frame, built at one pose; its universal joints'
                                  second axes serve every pose (see the module)
    plan : SpaceBatchPlan         its segments, constraints, generated assembly and LDL^T, P's
                                  six DOFs last: their trailing block is K at P
    handles : _BatchHandles       where each result is found in the plan
    loads : (6, n_r, 6) ndarray   the unit wrenches fx .. mz at P, on the retained nodes
    """

    frame: SpatialFrame
    plan: object
    handles: _BatchHandles
    loads: NDArray[np.float64]

    @classmethod
    def build(cls, machine: SpatialMachine, config: SpatialConfiguration, options: FemOptions,
              pose: int = 0, detail=None) -> "SpatialFemTemplate":
        """The template of ``machine`` with ``options`` (and the joints' bushings of ``detail``)
        at pose ``pose`` of ``config``."""
        from fem.space.batch import plan_batch

        if _per_pose(detail):
            raise ModelError("detail.offsets: a frame with offset joints is exact at its own pose only; solve it "
                             "with analyze_spatial_fem (pose by pose)")
        frame = build_spatial_frame(machine, config, options, pose, two_force_bars=True, detail=detail)
        P = frame.nodes["P"]
        plan = plan_batch(frame.model, loaded_nodes=[P], condense=[P])
        loads = np.zeros((N_UNIT, len(plan.retained), 6))
        loads[:, plan.node_position[P]] = np.eye(N_UNIT)
        return cls(frame, plan, _batch_handles(frame, plan), loads)

    def coordinates(self, config: SpatialConfiguration) -> NDArray[np.float64]:
        """(n, n_r, 3) coordinates of the plan's retained nodes at every pose of ``config``."""
        return self.frame.coordinates(config, self.plan.retained)

    def analyze(self, config: SpatialConfiguration, wrench, chunk: int | None = None, progress=None,
                on_failure: str = "raise") -> SpatialFemAnalysis:
        """The results of :func:`analyze_spatial_fem` at every pose of ``config`` (of the
        template's machine), chunk by chunk (memory bounded by ``chunk``, by default
        :func:`fem.space.batch.default_chunk`'s, in equal chunks); see
        :func:`analyze_spatial_fem_batch` for ``on_failure``."""
        from fem.batch import OK
        from fem.space.batch import default_chunk, solve_batch

        frame, plan, n = self.frame, self.plan, len(config.poses)
        W = wrench_at_p(wrench, n)
        loads = self.loads
        if n and np.all(W == W[0]):   # one wrench for all: its own load case after the six unit ones
            loads = np.concatenate([self.loads, self.loads[:1] * 0.0])
            loads[N_UNIT, plan.node_position[frame.nodes["P"]]] = W[0]
        step = default_chunk(plan) if chunk is None else chunk
        if chunk is None and n:   # equal chunks: 10000 poses as 2 x 5000, not 5718 + 4282
            step = -(-n // -(-n // step))
        parts: dict[str, NDArray] = {}
        messages: dict[int, str] = {}
        for start in range(0, n, step):
            stop = min(start + step, n)
            sub = config.take(slice(start, stop))
            X = self.coordinates(sub)
            sol = solve_batch(plan, X, loads, on_failure="mask", chunk=step, forces=False)
            if on_failure == "raise" and np.any(sol.status != OK):
                _raise_at_pose(sol, sub.poses)
            block = _batch_block(frame, plan, self.handles, sol, W[start:stop], X, _leg_directions(sub))
            messages.update({start + i: text for i, text in sol.messages.items()})
            for key, value in block.items():
                if key not in parts:
                    parts[key] = np.empty((n,) + value.shape[1:], dtype=value.dtype)
                parts[key][start:stop] = value
            if progress is not None:
                progress(stop - start)
        return SpatialFemAnalysis(displacement=parts["d"], compliance=parts["C"], stiffness=parts["K"],
                                  joint_forces=parts["F"], nut_forces=parts["fN"], energies=parts["U"],
                                  components=frame.components, stiffness_ratio=parts["ratio"],
                                  status=parts["status"].astype(int), messages=messages, reactions=parts["R"])


def analyze_spatial_fem_batch(machine: SpatialMachine, config: SpatialConfiguration, wrench, options: FemOptions,
                              chunk: int | None = None, progress=None, on_failure: str = "raise",
                              detail=None) -> SpatialFemAnalysis:
    """The results of :func:`analyze_spatial_fem` from the batched solver (:mod:`fem.space.batch`):
    the frame of the first pose planned once (:class:`SpatialFemTemplate`), the retained nodes'
    coordinates at every pose.  ``on_failure``: "raise" (a MechanismError or IllConditionedError
    naming the first pose the solver refuses) or "mask" (NaN there, the verdict in ``status``
    and ``messages``).  Many calls on one machine: build the template once and call its
    :meth:`~SpatialFemTemplate.analyze`."""
    _check_detail(detail)
    if len(config.poses) == 0:
        return _empty(machine)
    if _per_pose(detail):   # correct first: the offset frame pose by pose (see _per_pose)
        result = analyze_spatial_fem(machine, config, wrench, options, check=True, detail=detail)
        if progress is not None:
            progress(len(config.poses))
        return result
    return SpatialFemTemplate.build(machine, config, options, detail=detail).analyze(config, wrench, chunk, progress,
                                                                                     on_failure)
