"""The FE tangent stiffness at P of a described planar machine at its loaded state.

The machine's frame (:func:`compare.models.described_fem.build_machine_frame`) under the case's
wrench at P alone, solved to second order (``FrameModel.solve(geometric=True)``: (K + K_G(N)) u
= f with N the converged axial forces, :mod:`fem.second_order`) -- or, ``second_order=False``,
the linear solve's axial forces N(W) in K + K_G(N), the first-order tangent in the load that
the analytic loaded model (:mod:`analytic.planar.loaded`) computes -- condensed at P.

The fem solver gives rigid links no geometric stiffness (:mod:`fem.geometric`), but the
platform's links carry the legs' forces and turn with the platform: the second-order term of a
link from master m to slave s, u_s = u_m + (R(theta_m) - I)(x_s - x_m), under the force f the
link exerts on s, is -f . (x_s - x_m) on theta_m theta_m (d^2 (R r) / dtheta^2 = -r).  It is
added here from the FE's own link forces (its multipliers), on every rigid link of the frame,
before the condensation: without it the FE's tangent would miss the lever-arm term of the
rigid platform (and of a rigid crank).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from analytic.planar import PlanarConfiguration, PlanarMachine
from fem.constraints import reduction
from fem.dofs import DOFS_PER_NODE
from fem.lazy import sp

from compare.casefiles.case import FemOptions
from compare.models.described_fem import build_machine_frame, translational_stiffness, wrench_at_p


def rigid_link_geometric(model, sol, case: int = 0) -> sp.csr_matrix:
    """(n_dof, n_dof) the rigid links' geometric stiffness under the link forces f of load case
    ``case`` of ``sol`` (the module docstring), plane or space: on each master's rotations,
    -f . r in the plane, (f r^T + r f^T) / 2 - (f . r) I in space (r = x_s - x_m; the Hessian of
    f . (theta x (theta x r)) / 2)."""
    nodes = np.asarray(model.nodes, dtype=float)
    d = nodes.shape[1]
    per_node = 3 if d == 2 else 6
    rows, cols, values = [], [], []
    for c in model.constraints:
        if c.kind != "rigid_link":
            continue
        master, slave = c.nodes[0], c.nodes[-1]
        f = sol.constraint_force(c.name, case)[:d]
        r = nodes[slave] - nodes[master]
        if d == 2:
            block, dofs = np.array([[-float(f @ r)]]), [per_node * master + 2]
        else:
            block = 0.5 * (np.outer(f, r) + np.outer(r, f)) - float(f @ r) * np.eye(3)
            dofs = list(per_node * master + np.arange(3, 6))
        for a, i in enumerate(dofs):
            for b, j in enumerate(dofs):
                rows.append(i)
                cols.append(j)
                values.append(block[a, b])
    n = model.n_dof
    return sp.csr_matrix((values, (rows, cols)), shape=(n, n))


def tangent_solution(model, loads: NDArray, second_order: bool = True):
    """A solution of ``model`` (plane or space) under ``loads`` (n_dof,) whose ``reduced`` is the
    tangent T^T (K + K_G(N) + K_links) T at the loaded state (the module docstring)."""
    dim = model.dimension()
    F = np.asarray(loads, dtype=float).reshape(-1, 1)
    if second_order:
        sol = model.solve(F, geometric=True)
        extra = rigid_link_geometric(model, sol)
    else:
        sol = model.solve(F)
        K_G, _ = dim.geometric_matrix(model, sol.beams, *dim.axial_forces(sol, 0))
        extra = K_G + rigid_link_geometric(model, sol)
    equations, owners = dim.equations(model, sol)
    T, _, masters = reduction(model.n_dof, equations, owners, dim.names)
    if not np.array_equal(masters, sol.masters):
        raise RuntimeError("the reduction's independent DOFs differ from the solve's")
    return replace(sol, reduced=(sp.csc_matrix(sol.reduced) + T.T @ extra @ T).tocsc())


def condensed_at(sol, node: int, per_node: int) -> NDArray[np.float64]:
    """(per_node, per_node) the reduced stiffness of ``sol`` condensed at ``node`` (every other
    DOF free: K_nn - K_nr K_rr^-1 K_rn, as :meth:`fem.solve.Solution.condensed_stiffness`, for
    the plane and the space solution alike); the node's DOFs must be independent."""
    from fem.lazy import spla

    dofs = per_node * int(node) + np.arange(per_node)
    where = np.searchsorted(sol.masters, dofs)
    if np.any(where >= len(sol.masters)) or np.any(sol.masters[np.minimum(where, len(sol.masters) - 1)] != dofs):
        raise RuntimeError(f"node {node}: its DOFs are not all independent")
    Kr = sp.csc_matrix(sol.reduced)
    rest = np.setdiff1d(np.arange(Kr.shape[0]), where)
    K_nn = Kr[where][:, where].toarray()
    if rest.size:
        K_rn = Kr[rest][:, where].toarray()
        K_nn = K_nn - K_rn.T @ spla.splu(sp.csc_matrix(Kr[rest][:, rest])).solve(K_rn)
    return 0.5 * (K_nn + K_nn.T)


def loaded_fem_stiffness(machine: PlanarMachine, config: PlanarConfiguration, wrench, options: FemOptions,
                         second_order: bool = True) -> dict[str, NDArray]:
    """The FE's loaded state at every pose of ``config`` under ``wrench`` (``machine.n_dof``
    components at P).

    Returns
    -------
    dict of arrays: ``stiffness`` (n, n_dof, n_dof) the tangent at P (N/m, N/rad, N m/rad);
    ``joint_forces`` (n, n_legs) each leg's force at that state (N, tension positive: the bar's
    axial force at the platform, or the drive spring's); ``displacement`` (n, n_dof) P's.
    """
    n, nd = len(config.poses), machine.n_dof
    W = wrench_at_p(machine, wrench, n)
    K = np.empty((n, nd, nd))
    forces = np.empty((n, machine.n_legs))
    d = np.empty((n, nd))
    for index in range(n):
        frame = build_machine_frame(machine, config, options, index)
        P = frame.nodes["P"]
        loads = np.zeros(frame.model.n_dof)
        loads[DOFS_PER_NODE * P: DOFS_PER_NODE * P + 3] = W[index]
        sol = tangent_solution(frame.model, loads, second_order)
        K[index] = translational_stiffness(condensed_at(sol, P, DOFS_PER_NODE)[None], nd)[0]
        d[index] = sol.u[0, P, :nd]
        forces[index] = _forces(machine, frame, sol)
    return {"stiffness": K, "joint_forces": forces, "displacement": d}


NONLINEAR_STEPS = 10
"""Load increments of the FE's nonlinear solve of a machine's frame (fem's default)."""


def nonlinear_fem_deflection(machine: PlanarMachine, config: PlanarConfiguration, wrench, options: FemOptions,
                             steps: int = NONLINEAR_STEPS, max_halvings: int = 12) -> dict:
    """The FE's geometrically exact deflection at P of a planar machine under ``wrench``
    (``machine.n_dof`` components at P): the machine's frame solved by fem's co-rotational
    Newton (``FrameModel.solve_nonlinear``, :mod:`fem.nonlinear`), one frame per pose -- fem has
    no batched nonlinear solve.  A spatial machine is refused (its frame's universal joints and sliders
    on turning legs are joints the space co-rotational solve does not model).  ``steps``, ``max_halvings``: fem's (a limit point is bracketed to
    2^-max_halvings / steps of the load).

    Returns
    -------
    dict: ``displacement`` (n, n_dof) P's deflection (m, rad; NaN where the solve did not reach
    the full load); ``status`` list of n str, fem's "converged", "limit point" or "not
    converged" (or "refused": the model, e.g. a mechanism); ``message`` list of n str, what
    happened in words; ``load_factor`` (n,) the load factor reached (NaN: refused).
    """
    from fem.errors import SolveError

    if machine.n_dof == 6:
        raise ValueError("nonlinear_fem_deflection: a spatial machine's frame has joints (universal, sliders on "
                         "turning legs) that fem's space co-rotational solve does not model")
    n, nd = len(config.poses), machine.n_dof
    W = wrench_at_p(machine, wrench, n)
    out = {"displacement": np.full((n, nd), np.nan), "status": [], "message": [],
           "load_factor": np.full(n, np.nan)}
    for index in range(n):  # one co-rotational solve per pose: not batched
        frame = build_machine_frame(machine, config, options, index)
        P = frame.nodes["P"]
        frame.model.add_load(int(P), *W[index], case=0)
        try:
            sol = frame.model.solve_nonlinear(0, steps=steps, max_halvings=max_halvings, on_failure="return")
        except SolveError as exc:
            out["status"].append("refused")
            out["message"].append(str(exc))
            continue
        out["status"].append(sol.status)
        out["message"].append(sol.message)
        out["load_factor"][index] = sol.load_factor
        if sol.converged:
            out["displacement"][index] = sol.u[P, :nd]
    return out


def _forces(machine: PlanarMachine, frame, sol) -> NDArray:
    """(n_legs,) the legs' forces of load case 0 (as :func:`compare.models.described_fem._leg_forces`)."""
    N = sol.section_forces(stations=2)[0][0] if frame.bar_elements else None
    out = np.empty(machine.n_legs)
    for k, leg in enumerate(machine.legs):
        if leg.type in ("PRR", "RRR"):
            out[k] = float(N[frame.bar_elements[k][-1], 1])
        else:
            spring = sol.spring_forces[0, frame.spring_groups[f"drive_{k + 1}"][0]]
            out[k] = float(spring) if leg.type == "RPR" else -float(spring)
    return out


def loaded_spatial_fem_stiffness(machine, config, wrench, options: FemOptions,
                                 second_order: bool = True) -> dict[str, NDArray]:
    """As :func:`loaded_fem_stiffness` for a spatial machine (its frame
    :func:`compare.models.spatial_frame.build_spatial_frame`): ``stiffness`` (n, 6, 6) the
    tangent at P in (dx, dy, dz, rx, ry, rz), ``joint_forces`` (n, 6) each leg's force along its
    line at its spherical joint (N, tension positive), ``displacement`` (n, 6)."""
    from compare.models.spatial_frame import build_spatial_frame

    n = len(config.poses)
    W = np.broadcast_to(np.asarray(wrench, dtype=float), (n, 6))
    v = config.leg_vectors().astype(float)
    w = v / np.linalg.norm(v, axis=2, keepdims=True)
    out = {"stiffness": np.empty((n, 6, 6)), "joint_forces": np.empty((n, machine.n_legs)),
           "displacement": np.empty((n, 6))}
    for index in range(n):
        frame = build_spatial_frame(machine, config, options, index)
        P = frame.nodes["P"]
        loads = np.zeros(frame.model.n_dof)
        loads[6 * P: 6 * P + 6] = W[index]
        sol = tangent_solution(frame.model, loads, second_order)
        out["stiffness"][index] = condensed_at(sol, P, 6)
        out["displacement"][index] = sol.u[0, P]
        out["joint_forces"][index] = [sol.constraint_force(f"leg {k + 1} spherical joint")[:3] @ w[index, k]
                                      for k in range(machine.n_legs)]
    return out


def frame_buckling_factor(model, node: int, wrench: NDArray) -> float | None:
    """The lowest linearized buckling load factor of ``model`` (plane or space) under ``wrench``
    at ``node`` alone: K phi = -lambda (K_G(N) + K_links) phi, every member's K_G (as
    ``model.buckling``) plus the rigid links' geometric stiffness from their forces
    (:func:`rigid_link_geometric`: the platform's lever arms turning under the legs' forces,
    which ``model.buckling`` leaves out); None where the wrench compresses nothing that can
    buckle.  Adds the load case to ``model``."""
    from fem.buckling import buckling
    from fem.errors import ModelError

    model.add_load(int(node), *np.asarray(wrench, dtype=float), case=0)
    try:
        factors = buckling(model, 1, 0, model.dimension(),
                           extra_geometric=lambda linear: rigid_link_geometric(model, linear, 0)).load_factors
    except ModelError:
        return None
    factor = float(factors[0])
    return factor if factor > 0 else None


def machine_buckling_factor(machine, config, wrench, options: FemOptions) -> float | None:
    """:func:`frame_buckling_factor` of the machine's frame (planar or spatial) at the first pose
    of ``config`` under ``wrench`` at P (``machine.n_dof`` components)."""
    if machine.n_dof == 6:
        from compare.models.spatial_frame import build_spatial_frame

        frame = build_spatial_frame(machine, config, options, 0)
        W = np.asarray(wrench, dtype=float)
    else:
        frame = build_machine_frame(machine, config, options, 0)
        W = wrench_at_p(machine, wrench, 1)[0]
    return frame_buckling_factor(frame.model, frame.nodes["P"], W)


def generic_description(case, analysis):
    """(the machine's description, its analysis at the case's pose): the described planar or
    spatial machine and ``analysis`` itself, or for the 2PRR-PPR (``robot:``) its generic
    description (:func:`analytic.planar.paper.machine_from_robot`) analyzed on the branch whose
    sliders sit where the paper's solution (``analysis.config``) has them."""
    if case.machine is not None:
        return case.machine, analysis
    from analytic.planar import analyze_machine, solve_legs
    from analytic.planar.paper import machine_from_robot

    machine = machine_from_robot(case.params)
    q = np.asarray(analysis.config.q, dtype=float)[0][:2]
    branch = min(machine.branches, key=lambda b: float(np.nanmax(np.abs(
        solve_legs(machine, case.pose, b, strict=False).q[0, :2] - q))))
    return machine, analyze_machine(machine, case.pose, case.wrench, branch)
