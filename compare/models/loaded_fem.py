"""The FE tangent stiffness at P of a described planar machine at its loaded state.

The machine's frame (:func:`compare.models.described_fem.build_machine_frame`) under the case's
wrench at P alone, solved to second order (``FrameModel.solve(geometric=True)``: (K + K_G(N)) u
= f with N the converged axial forces, :mod:`fem.second_order`) -- or, ``second_order=False``,
the linear solve's axial forces N(W) in K + K_G(N), the first-order tangent in the load that
the analytic loaded model (:mod:`analytic.planar.loaded`) computes -- condensed at P.

The rigid links' geometric stiffness -- the platform's links carry the legs' forces and turn
with the platform, the lever-arm term of the rigid platform and of a rigid crank -- is fem's
own (:func:`fem.geometric.rigid_link_geometric`, in ``model.buckling`` and the second-order
solve by default): it is not added again here.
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
    ``case`` of ``sol``, plane or space: fem's :func:`fem.geometric.rigid_link_geometric` (on each
    master's rotations, -f . r in the plane, (f r^T + r f^T) / 2 - (f . r) I in space, r = x_s -
    x_m), which fem's buckling and second-order solve already include."""
    from fem.geometric import rigid_link_geometric as links

    return links(model, sol, case)


def tangent_solution(model, loads: NDArray, second_order: bool = True):
    """A solution of ``model`` (plane or space) under ``loads`` (n_dof,) whose ``reduced`` is the
    tangent T^T (K + K_G) T at the loaded state, K_G fem's with the rigid links' term (the module
    docstring): the second-order solve's own (``second_order``), else the linear solve's forces
    in :func:`fem.buckling.geometric_stiffness`."""
    from fem.buckling import geometric_stiffness

    F = np.asarray(loads, dtype=float).reshape(-1, 1)
    if second_order:
        return model.solve(F, geometric=True)
    dim = model.dimension()
    sol = model.solve(F)
    K_G, _ = geometric_stiffness(model, sol, 0, dim)
    equations, owners = dim.equations(model, sol)
    T, _, masters = reduction(model.n_dof, equations, owners, dim.names)
    if not np.array_equal(masters, sol.masters):
        raise RuntimeError("the reduction's independent DOFs differ from the solve's")
    return replace(sol, reduced=(sp.csc_matrix(sol.reduced) + T.T @ K_G @ T).tocsc())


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
SPATIAL_NONLINEAR_STEPS = 4
"""Load increments of a spatial machine's frame: each Newton solve costs some 0.15 s there (the
constraint reduction rebuilt at every iterate), so fewer increments (the equilibrium reached is
the same; a limit point is still bracketed by halving)."""


def nonlinear_fem_deflection(machine: PlanarMachine, config: PlanarConfiguration, wrench, options: FemOptions,
                             steps: int | None = None, max_halvings: int = 12) -> dict:
    """The FE's geometrically exact deflection at P of a planar machine under ``wrench``
    (``machine.n_dof`` components at P): the machine's frame solved by fem's co-rotational
    Newton (``FrameModel.solve_nonlinear``, :mod:`fem.nonlinear`), one frame per pose -- fem has
    no batched nonlinear solve.  A spatial machine's frame (:func:`compare.models.spatial_frame.build_spatial_frame`)
    goes to ``SpaceFrameModel.solve_nonlinear`` (:mod:`fem.space.nonlinear`); where it has a joint
    that solve does not model (a ModelError naming it) the pose's status is "unsupported".
    ``steps``, ``max_halvings``: fem's (a limit point is bracketed to 2^-max_halvings / steps of
    the load; ``steps`` None: :data:`NONLINEAR_STEPS`, spatial :data:`SPATIAL_NONLINEAR_STEPS`).

    Returns
    -------
    dict: ``displacement`` (n, n_dof) P's deflection (m, rad; NaN where the solve did not reach
    the full load); ``status`` list of n str, fem's "converged", "limit point" or "not
    converged" (or "refused": the model, e.g. a mechanism; "unsupported": a spatial frame's joint
    the space solve does not model); ``message`` list of n str, what
    happened in words; ``load_factor`` (n,) the load factor reached (NaN: refused).
    """
    from fem.errors import ModelError, SolveError

    n, nd = len(config.poses), machine.n_dof
    if steps is None:
        steps = SPATIAL_NONLINEAR_STEPS if nd == 6 else NONLINEAR_STEPS
    W = np.broadcast_to(np.asarray(wrench, dtype=float), (n, 6)) if nd == 6 else wrench_at_p(machine, wrench, n)
    out = {"displacement": np.full((n, nd), np.nan), "status": [], "message": [],
           "load_factor": np.full(n, np.nan)}
    for index in range(n):  # one co-rotational solve per pose: not batched
        frame = _frame(machine, config, options, index)
        P = frame.nodes["P"]
        frame.model.add_load(int(P), *W[index], case=0)
        try:
            sol = frame.model.solve_nonlinear(0, steps=steps, max_halvings=max_halvings, on_failure="return")
        except SolveError as exc:
            out["status"].append("refused")
            out["message"].append(str(exc))
            continue
        except ModelError as exc:
            if nd != 6:
                raise
            out["status"].append("unsupported")
            out["message"].append(str(exc))
            continue
        out["status"].append(sol.status)
        out["message"].append(sol.message)
        out["load_factor"][index] = sol.load_factor
        if sol.converged:
            out["displacement"][index] = sol.u[P, :nd]
    return out


def _frame(machine, config, options: FemOptions, index: int):
    """The FE frame of pose ``index``: planar (:func:`build_machine_frame`) or spatial."""
    if machine.n_dof == 6:
        from compare.models.spatial_frame import build_spatial_frame

        return build_spatial_frame(machine, config, options, index)
    return build_machine_frame(machine, config, options, index)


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
    at ``node`` alone: ``model.buckling``'s, every member's K_G and the rigid links' from their
    forces (fem's: the platform's lever arms turning under the legs' forces); None where the
    wrench compresses nothing that can buckle.  Adds the load case to ``model``."""
    from fem.errors import ModelError

    model.add_load(int(node), *np.asarray(wrench, dtype=float), case=0)
    try:
        factors = model.buckling(1, 0).load_factors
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
