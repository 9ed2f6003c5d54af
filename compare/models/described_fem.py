"""The finite-element model of any described planar machine (analytic.planar), on :mod:`fem`.

Generated from the same description as the generic analytic model, with the same assumptions:

- the platform: its tool point P and every attachment point, joined by rigid links;
- RPR leg: the actuator as a spring along the leg, from its ground revolute (a fixed node) to
  the platform point -- a spring between distinct nodes acts along their line, which is the leg
  (in a batch the line follows the pose);
- PRR leg: the slider on its rail (a roller along the rail, rotation held), the drive as a
  spring to the ground along the rail, the rigid offset as a rigid link, the bar as exact tapered
  beams between two revolutes;
- RRR leg: the crank's joint pinned to the ground with the rotary drive as a rotational spring,
  the crank as beams clamped in that joint (or a rigid link when it does not bend), the bar
  between revolutes at the elbow and at the platform;
- PPR leg: a slide body at the platform point (a revolute, its rotation held), held by a spring
  to the ground along the normal n of the passive direction with k / (n . d1)^2 (the drive k
  along the rail d1 seen along n).

Loads are the three unit cases and the wrench at P (as for the 2PRR-PPR).  The results keep
the keys of :class:`compare.models.paper_fem.FemAnalysis`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from analytic.geometry import LinearLaw
from analytic.planar import PlanarConfiguration, PlanarMachine
from analytic.planar.model import components as part_components
from fem import FrameModel, Section
from fem.sections import SquaredLinear

from compare.casefiles.case import FemOptions
from compare.models.paper_fem import (FemAnalysis, _empty, _loads, _part_energies, batch_loads,
                                      chains_by_group)


def bar_section(bar, name: str | None = None) -> Section:
    """The bars of a leg as one beam section (the count of parallel bars multiplies A and I);
    ``name`` is its case key path (named by the solver's errors)."""
    A = (bar.count * bar.area.start, bar.count * bar.area.end)
    if bar.inertia is not None:
        I = (bar.count * bar.inertia.start, bar.count * bar.inertia.end)
    else:  # square bars, I = A^2 / 12 per bar: the square of a linear law, in closed form
        I = SquaredLinear(bar.count * bar.area.start**2 / 12.0, bar.count * bar.area.end**2 / 12.0)
    return Section(E=bar.E, A=A, I=I, name=name)


def _law(law: LinearLaw) -> tuple[float, float]:
    return (law.start, law.end)


@dataclass
class MachineFrame:
    """The frame model of a machine at one pose: the model, named nodes, the beams and springs of
    every compliant part, and how to place each node at any pose (``recipes``: a point of the
    configuration by name plus a constant, or a fraction between two points)."""

    model: FrameModel
    nodes: dict[str, int]
    groups: dict[str, list[int]] = field(default_factory=dict)
    spring_groups: dict[str, list[int]] = field(default_factory=dict)
    recipes: list[tuple[str, str, float]] = field(default_factory=list)
    bar_elements: dict[int, NDArray[np.int_]] = field(default_factory=dict)
    components: tuple[str, ...] = ()

    def coordinates(self, config: PlanarConfiguration, nodes=None) -> NDArray[np.float64]:
        """(n_poses, k, 2) coordinates of the nodes (all, or ``nodes``) at every pose of ``config``."""
        recipes = self.recipes if nodes is None else [self.recipes[int(k)] for k in nodes]
        out = np.empty((len(config.poses), len(recipes), 2))
        for k, (a, b, t) in enumerate(recipes):
            x = config.points[a]
            out[:, k] = x if t == 0.0 else x + t * (config.points[b] - x)
        return out


class _Frame:
    def __init__(self, pts: dict[str, NDArray], options: FemOptions):
        self.pts, self.options, self.detail, self.point_platform = pts, options, None, False
        self.m = FrameModel(taper=options.taper)
        self.frame = MachineFrame(self.m, {})

    def node(self, point: str, name: str) -> int:
        self.frame.recipes.append((point, point, 0.0))
        return self.m.add_node(*self.pts[point], name=name)

    def member(self, i: int, j: int, section: Section, n: int, name: str, group: str) -> list[int]:
        first = len(self.m.beams)
        self.m.add_member(i, j, section, n, name=name)
        a, b = self.frame.recipes[i][0], self.frame.recipes[j][0]
        for k in range(1, n):
            self.frame.recipes.append((a, b, k / n))
        self.frame.groups.setdefault(group, []).extend(range(first, len(self.m.beams)))
        return list(range(first, len(self.m.beams)))

    def spring(self, group: str, index: int) -> None:
        self.frame.spring_groups.setdefault(group, []).append(index)


def machine_components(machine: PlanarMachine, detail=None) -> tuple[str, ...]:
    """The compliant parts of the frame of ``machine`` under ``detail``, report order: the
    generic model's parts, then offset_k, platform, joints where the detail relaxes them."""
    names = [name for name, _ in part_components(machine)]
    if detail is not None:
        if detail.offsets is not None:
            names += [f"offset_{k + 1}" for k, leg in enumerate(machine.legs)
                      if leg.type == "PRR" and np.hypot(*leg.offset) > 0]
        if detail.platform is not None:
            names.append("platform")
        if detail.joints not in (None, "clamped") and any(leg.bar is not None for leg in machine.legs):
            names.append("joints")
    return tuple(names)


def _on_segment(p: NDArray, a: NDArray, b: NDArray) -> bool:
    """True where p lies strictly between a and b on their segment (to 1e-12 of its length)."""
    ab, ap = b - a, p - a
    length = float(np.hypot(*ab))
    if not length > 0:
        return False
    t = float(ap @ ab) / length**2
    return 0.0 < t < 1.0 and abs(ab[0] * ap[1] - ab[1] * ap[0]) <= 1e-12 * length**2


def _platform_beams(b: "_Frame", names: list[str], section) -> None:
    """A flexible platform: beams along the polygon of its attachment points (angle order about
    their centroid); P on an edge splits it, else spokes join P to every attachment point."""
    nodes, pts = b.frame.nodes, b.pts
    xy = np.array([pts[n] for n in names])
    if len(names) >= 3:
        centre = xy.mean(axis=0)
        names = [names[i] for i in np.argsort(np.arctan2(*(xy - centre).T[::-1]))]
        edges = [(names[i], names[(i + 1) % len(names)]) for i in range(len(names))]
    else:
        edges = [(names[0], names[1])] if len(names) == 2 else []
    P, split = pts["P"], False
    out = []
    for i, j in edges:
        if not split and _on_segment(P, pts[i], pts[j]):
            out += [(i, "P"), ("P", j)]
            split = True
        else:
            out.append((i, j))
    if not split:
        out += [("P", n) for n in names if np.hypot(*(pts[n] - P)) > 0]
    for i, j in out:
        b.member(nodes[i], nodes[j], section, b.options.elements_per_member, f"platform {i}-{j}", "platform")


def build_machine_frame(machine: PlanarMachine, config: PlanarConfiguration, options: FemOptions,
                        index: int = 0, detail=None) -> MachineFrame:
    """The frame model of pose ``index`` of ``config`` (see the module docstring).

    ``detail`` (an :class:`analytic.structure.Detail`, FE only) relaxes the assumptions the
    generic analytic model makes: ``platform`` (the platform as beams of that section, see
    :func:`_platform_beams`), ``offsets`` (each PRR leg's rigid offset as a beam), ``joints``
    (every bar-end revolute with that rotational stiffness, N m/rad, or "clamped": the bars
    bend).  Its guide_rods and columns belong to the 2PRR-PPR and are refused by the case."""
    pts = {name: xy[index] for name, xy in config.points.items()}
    b = _Frame(pts, options)
    b.detail, b.point_platform = detail, machine.n_dof == 2
    m, nodes = b.m, b.frame.nodes
    nodes["P"] = b.node("P", "platform P")
    attached = []
    for k, leg in enumerate(machine.legs):
        name = leg.platform_point
        if name not in nodes:
            nodes[name] = b.node(name, f"platform {name}")
            attached.append(name)
            if detail is None or detail.platform is None:
                m.rigid_link(nodes["P"], nodes[name], name=f"platform P-{name}")
    if detail is not None and detail.platform is not None:
        s = detail.platform
        _platform_beams(b, attached, Section(E=s.E, A=s.A, I=s.I))
    for k, leg in enumerate(machine.legs):
        label, A = f"leg {k + 1}", nodes[leg.platform_point]
        base, joint = f"leg{k}.base", f"leg{k}.joint"
        if leg.type == "RPR":
            B = b.node(base, f"{label} ground revolute")
            m.fix(B, name=f"{label} ground")
            b.spring(f"drive_{k + 1}", m.add_spring(B, A, leg.drive.stiffness, np.subtract(pts[leg.platform_point], pts[base]),
                                                   name=f"{label} actuator"))
        elif leg.type == "PRR":
            slider = b.node(f"leg{k}.slider", f"{label} slider")
            nodes[f"leg{k}.slider"] = slider
            if leg.drive is not None:
                m.roller(slider, leg.rail, name=f"{label} slider on its rail")
                m.fix(slider, ("rx",), name=f"{label} slider rotation")
                b.spring(f"drive_{k + 1}", m.add_ground_spring(slider, leg.drive.stiffness, leg.rail,
                                                              name=f"{label} drive"))
            else:
                m.fix(slider, name=f"{label} slider (rigid drive)")
            R = b.node(joint, f"{label} revolute at the slider")
            if detail is not None and detail.offsets is not None and np.hypot(*leg.offset) > 0:
                s = detail.offsets
                b.member(slider, R, Section(E=s.E, A=s.A, I=s.I), options.elements_per_member, f"{label} offset",
                         f"offset_{k + 1}")
            else:
                m.rigid_link(slider, R, name=f"{label} offset")
            _bar(b, k, leg, R, A, joint, leg.platform_point)
        elif leg.type == "RRR":
            B = b.node(base, f"{label} actuated revolute")
            m.fix(B, ("uy", "uz"), name=f"{label} ground revolute")
            if leg.drive is not None:
                b.spring(f"drive_{k + 1}", m.add_ground_spring(B, leg.drive.stiffness, None, name=f"{label} drive"))
            else:
                m.fix(B, ("rx",), name=f"{label} rigid drive")
            E = b.node(joint, f"{label} elbow (crank end)")
            if leg.crank is not None:
                crank = Section(E=leg.crank.E, A=_law(leg.crank.area), I=_law(leg.crank.inertia),
                                name=f"machine.legs[{k}].crank")
                b.member(B, E, crank, options.elements_per_member, f"{label} crank", f"crank_{k + 1}")
            else:
                m.rigid_link(B, E, name=f"{label} crank (rigid)")
            _bar(b, k, leg, E, A, joint, leg.platform_point)
        else:  # PPR
            slide = b.node(leg.platform_point, f"{label} slide body")
            nodes[f"leg{k}.slider"] = slide
            m.revolute(A, slide, name=f"{label} revolute at the platform")
            m.fix(slide, ("rx",), name=f"{label} slide rotation")
            n_dot_d = float(np.dot(leg.normal, leg.rail))
            b.spring(f"drive_{k + 1}", m.add_ground_spring(slide, leg.drive.stiffness / n_dot_d**2, leg.normal,
                                                          name=f"{label} drive (seen along the normal)"))
    b.frame.components = machine_components(machine, detail)
    return b.frame


def _bar(b: _Frame, k: int, leg, proximal: int, platform: int, proximal_point: str, platform_point: str) -> None:
    """The bar of leg k between revolutes at ``proximal`` and ``platform``."""
    label = f"leg {k + 1}"
    start = b.node(proximal_point, f"{label} bar start")
    # a point platform: the first leg's bar ends in P itself (P turns with it), the second joins
    # it there by a revolute -- the pin between the two bars; no rotation of P is left free
    shared = b.point_platform and k == 0
    end = platform if shared else b.node(platform_point, f"{label} bar end")
    if leg.bar is None:
        from fem import ModelError

        raise ModelError(f"{label}: the FE model needs the bar's section (legs[{k}].bar): a rigid bar pinned at both "
                         "ends is not a frame element")
    elements = b.member(start, end, bar_section(leg.bar, f"machine.legs[{k}].bar"), b.options.elements_per_bar, f"{label} bar", f"bar_{k + 1}")
    b.frame.bar_elements[k] = np.array(elements, dtype=int)
    b.frame.nodes[f"leg{k}.bar_end"] = end
    joints = None if b.detail is None else b.detail.joints
    for master, slave, where in ((proximal, start, "bar start"), (platform, end, "platform"))[:1 if shared else 2]:
        if joints == "clamped":
            b.m.rigid_link(master, slave, name=f"{label} joint at the {where} (clamped)")
            continue
        b.m.revolute(master, slave, name=f"{label} revolute at the {where}")
        if joints is not None:
            b.spring("joints", b.m.add_spring(master, slave, float(joints), None,
                                              name=f"{label} joint stiffness at the {where}"))


def analyze_machine_fem(machine: PlanarMachine, config: PlanarConfiguration, wrench, options: FemOptions,
                        check: bool = True, detail=None) -> FemAnalysis:
    """The FE model of ``machine`` built and solved at every pose of ``config`` (single-model
    path: the frames and solutions are kept, for VTK files and figures)."""
    n = len(config.poses)
    W, nd = wrench_at_p(machine, wrench, n), machine.n_dof
    out = {key: [] for key in ("d", "C", "K", "F", "fN", "U", "ratio")}
    frames, solutions = [], []
    for index in range(n):
        frame = build_machine_frame(machine, config, options, index, detail)
        sol = frame.model.solve(_loads(frame, W[index]), check=check)
        P = frame.nodes["P"]
        out["C"].append(sol.u[:nd, P, :nd].T)
        out["K"].append(translational_stiffness(sol.condensed_stiffness(P)[None], nd)[0])
        out["ratio"].append(sol.condition)
        out["d"].append(sol.u[3, P, :nd])
        forces, actuators = _leg_forces(machine, frame, sol, config.take(slice(index, index + 1)))
        out["F"].append(forces)
        out["fN"].append(actuators)
        out["U"].append(_part_energies(frame, sol, frame.components))
        frames.append(frame)
        solutions.append(sol)
    if n == 0:
        return _empty(machine_components(machine, detail), machine.n_dof, machine.n_legs)
    return FemAnalysis(displacement=np.array(out["d"]), compliance=np.array(out["C"]), stiffness=np.array(out["K"]),
                       joint_forces=np.array(out["F"]), nut_forces=np.array(out["fN"]), energies=np.array(out["U"]),
                       components=frames[0].components, frames=frames, solutions=solutions,
                       stiffness_ratio=np.array(out["ratio"]), status=np.zeros(n, dtype=int))


def _leg_forces(machine: PlanarMachine, frame: MachineFrame, sol, config: PlanarConfiguration):
    """F_k (tension positive: the leg pulls the platform along u_k) and the actuator forces
    c_drive F_k under the wrench (load case 3): the bar's axial force at the platform, or the
    drive spring's force (RPR: stretched is tension; PPR: the spring pushes back along n)."""
    from analytic.planar.model import force_directions, part_terms

    terms = {name: pairs for name, _, pairs in part_terms(config, force_directions(config))}
    N = sol.section_forces(stations=2)[0][3] if frame.bar_elements else None
    forces, actuators = [], []
    for k, leg in enumerate(machine.legs):
        if leg.type in ("PRR", "RRR"):
            F = float(N[frame.bar_elements[k][-1], 1])
        else:
            spring = sol.spring_forces[3, frame.spring_groups[f"drive_{k + 1}"][0]]
            F = float(spring) if leg.type == "RPR" else -float(spring)
        forces.append(F)
        drive = terms.get(f"drive_{k + 1}")
        actuators.append(float(drive[0][1][0]) * F if drive else np.nan)
    return forces, actuators


def analyze_machine_fem_batch(machine: PlanarMachine, config: PlanarConfiguration, wrench, options: FemOptions,
                              chunk: int | None = None, progress=None, on_failure: str = "raise",
                              detail=None, lean: bool = False) -> FemAnalysis:
    """The results of :func:`analyze_machine_fem` from the batched solver (:mod:`fem.batch`): one
    template frame, the retained nodes' coordinates at every pose, array operations over poses.
    ``on_failure`` and ``lean`` as in :func:`compare.models.paper_fem.analyze_fem_batch`."""
    from analytic.planar.model import force_directions, part_terms
    from fem.batch import OK, chunk_bounds, default_chunk, plan_batch, solve_batch
    from fem.batch_results import solve_unit_cases

    from compare.models.paper_fem import WRENCH_CASE, _raise_at_pose

    n = len(config.poses)
    W, nd = wrench_at_p(machine, wrench, n), machine.n_dof
    names = machine_components(machine, detail)
    if n == 0:
        return _empty(names, machine.n_dof, machine.n_legs)
    frame = build_machine_frame(machine, config, options, 0, detail)
    P = frame.nodes["P"]
    plan = plan_batch(frame.model, loaded_nodes=[P])
    nodes = plan.retained if plan.all_straight else np.arange(frame.model.n_nodes)
    chain_of = chains_by_group(plan, frame.groups)
    bar_chain = {}
    for k in frame.bar_elements:
        (c,) = chain_of[f"bar_{k + 1}"]
        bar_chain[k] = (c, plan.chains[c].nodes[-1] == frame.nodes[f"leg{k}.bar_end"])
    step = default_chunk(plan) if chunk is None else chunk
    p = plan.node_position[P]
    parts: dict[str, NDArray] = {}
    messages: dict[int, str] = {}
    for start, stop in chunk_bounds(n, step):
        sub = config.take(slice(start, stop))
        coords = frame.coordinates(sub, nodes)
        if lean and not plan.prescribed:  # the unit cases only; the wrench's by linearity (see leg_forces;
            # not where a constraint prescribes a value: the response is then affine, not linear)
            sol, C3, results = solve_unit_cases(plan, coords, P, step)
            F = leg_forces(machine, frame, bar_chain, results, W[start:stop])
            d = np.einsum("nij,nj->ni", C3, W[start:stop])[:, :nd]
        else:
            loads = batch_loads(p, len(plan.retained), W[start:stop])
            sol = solve_batch(plan, coords, loads if plan.all_straight else _full_loads(plan, loads),
                              chunk=step, on_failure="mask", condense=[P])
            F = leg_forces(machine, frame, bar_chain, sol, None)
            C3, d = np.swapaxes(sol.displacement(P)[:, :3], 1, 2), sol.displacement(P)[:, WRENCH_CASE, :nd]
        if on_failure == "raise" and np.any(sol.status != OK):
            _raise_at_pose(sol, sub.poses)
        terms = {} if lean else {name: pairs for name, _, pairs in part_terms(sub, force_directions(sub))}
        actuator = np.full_like(F, np.nan)
        for k in range(machine.n_legs):
            if f"drive_{k + 1}" in terms:
                actuator[:, k] = terms[f"drive_{k + 1}"][0][1] * F[:, k]
        block = {"C": C3[:, :nd, :nd], "d": d, "F": F,
                 "K": translational_stiffness(sol.condensed, nd), "ratio": sol.stiffness_ratio, "status": sol.status}
        if not lean:
            block["fN"] = actuator
            block["U"] = np.stack([sol.chain_energy[:, WRENCH_CASE, chain_of[comp]].sum(axis=1) if comp in frame.groups
                                   else sol.spring_energy[:, WRENCH_CASE, frame.spring_groups[comp]].sum(axis=1)
                                   for comp in names], axis=1)
        messages.update({start + i: text for i, text in sol.messages.items()})
        for key, value in block.items():
            if key not in parts:
                parts[key] = np.empty((n,) + value.shape[1:])
            parts[key][start:stop] = value
        if progress is not None:
            progress(stop - start)
    return FemAnalysis(displacement=parts["d"], compliance=parts["C"], stiffness=parts["K"], joint_forces=parts["F"],
                       nut_forces=parts.get("fN"), energies=parts.get("U"), components=names, stiffness_ratio=parts["ratio"],
                       status=parts["status"].astype(int), messages=messages)


def leg_forces(machine: PlanarMachine, frame, bar_chain: dict, results, W: NDArray | None) -> NDArray[np.float64]:
    """(n, n_legs) the force of each leg: a PRR/RRR leg's bar's axial force at its platform end, an
    RPR's drive spring force (a PRP's with the opposite sign); ``results`` a
    :class:`fem.batch.BatchSolution` with the wrench's element results (``W`` None: its
    :data:`compare.models.paper_fem.WRENCH_CASE`) or the :class:`fem.batch_results.ElementResults`
    of the three unit cases, then combined with the wrench rows ``W`` (n, 3) by linearity."""
    from compare.models.paper_fem import WRENCH_CASE

    columns = []
    for k, leg in enumerate(machine.legs):
        if leg.type in ("PRR", "RRR"):
            c, last = bar_chain[k]
            force = results.chain_axial_force(c, -1 if last else 0)
        else:
            spring = frame.spring_groups[f"drive_{k + 1}"][0]
            force = results.spring_forces[:, :, spring] if W is None else results.spring_force(spring)
            force = force if leg.type == "RPR" else -force
        columns.append(force[:, WRENCH_CASE] if W is None else np.einsum("nj,nj->n", force, W))
    return np.stack(columns, axis=1)


def wrench_at_p(machine: PlanarMachine, wrench, n: int) -> NDArray[np.float64]:
    """(n, 3) loads (f_y, f_z, m_x) at P of a wrench of ``machine.n_dof`` components (a point
    platform's (f_y, f_z) with m_x = 0: nothing applies a moment to the pin)."""
    W = np.asarray(wrench, dtype=float)
    if machine.n_dof == 2 and W.shape[-1:] == (2,):
        W = np.concatenate([W, np.zeros(W.shape[:-1] + (1,))], axis=-1)
    return np.broadcast_to(W, (n, 3))


def translational_stiffness(K: NDArray, n_dof: int) -> NDArray[np.float64]:
    """The stiffness (n, n_dof, n_dof) of the platform's DOF from the FE stiffness at P (n, 3, 3):
    itself for a rigid platform; for a point platform the y-z block with P's rotation free (the
    Schur complement K_tt - K_tr K_rr^-1 K_rt; P turns with the first leg's bar, which no force
    at P bends)."""
    K = np.asarray(K, dtype=float)
    if n_dof == 3:
        return K
    return K[:, :2, :2] - K[:, :2, 2:] @ K[:, 2:, :2] / K[:, 2:, 2:]


def _full_loads(plan, loads: NDArray) -> NDArray:
    """Loads on the retained nodes spread to every node of the template (zeros elsewhere)."""
    out = np.zeros(loads.shape[:-2] + (plan.template.n_nodes, 3))
    out[..., plan.retained, :] = loads
    return out
