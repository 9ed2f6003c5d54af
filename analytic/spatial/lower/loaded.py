"""The loaded-mode stiffness of the machines of lower mobility whose legs meet the platform in
spherical joints or pure forces -- the 3-PRS and the Tricept -- under the forces the case's
wrench puts in their legs (the lower-mobility twin of :mod:`analytic.spatial.loaded`; read it
first).

The legs' forces come from statics alone: every leg carries only the wrenches its passive
joints cannot move (:func:`leg_wrench_amplitudes`: [W_a, W_c] x = -W, the platform's balance),
so they are those of the linear model whatever the compliances.

**3-PRS.**  Leg k pulls its platform point A_k through a spherical joint with the force
g_k = x_a,k u_k + x_c,k a_k (u_k along the bar from S_k to A_k, a_k its revolute axis).  Its
potential, minimized over its internal coordinates, is a function of A_k alone with the 3 x 3
Hessian H_k (:func:`prs_leg_hessians`), and the machine's tangent is that of
:mod:`analytic.spatial.loaded`,

    K(F) = sum_k J_k^T H_k J_k + sum_k [(g_k . r_k) I - (g_k r_k^T + r_k g_k^T) / 2]   (rotation block),

J_k = [I, -[r_k]x], r_k = A_k - P: the platform's lever arms turning under the legs' forces.
H_k is the leg's stiffness at A_k with its coordinates -- the slider's travel s on the drive's
spring, the revolute's turn phi about a_k, the bar's tip (d, omega) -- condensed to d: the
bar's tip stiffness K_t = C_t^-1 (the closed-form tip compliance of the linear model,
:func:`analytic.spatial.links.link_compliance`, clamped in the revolute's body) on its
deformation (d, omega) - Gamma (s e_k, phi a_k), plus the bar's geometric stiffness under its
axial force N = -g_k . u_k on its nodes' motions (the consistent K_G of a beam element from
its axial force, Przemieniecki 1968 ch. 15: :func:`fem.space.geometric.beam_geometric_local`,
shear-deformable with the FE's phi where the bar has shear areas), the bar in ``elements``
equal segments (:func:`segments`; their inner nodes condensed with the rest -- the FE's mesh
of it).  So the leg's geometric terms are its bar's turning about the revolute under N (the
string stiffness N / L in the bar's plane, exact) and the bar's own P-delta in the revolute's
(clamped) direction, to first order in N exact for a prismatic Euler-Bernoulli bar (the cubic
is its linear deflected shape); the drive's spring and the joints carry none.  At N = 0, H_k is
the linear leg's stiffness at A_k.

**Tricept.**  The UPS legs as in :mod:`analytic.spatial.loaded` (H = u u^T / d + F / q (I -
u u^T)); the passive central leg carries no axial force (its prismatic is free), so its tube
has no geometric stiffness and the leg keeps its linear stiffness; its transverse force g_c at
the tube's attachment C turns with the platform: the lever-arm term of g_c about P.

Assumptions as the linear model's, plus: small displacements about the unloaded geometry, the
tangent linear in the leg forces but for the bar's condensation; a moment the legs transmit
(the Tricept's tube couple) gives no geometric term, nor does a shear force (only axial forces
enter a beam's K_G) -- the FE model's (:mod:`compare.models.loaded_fem`) assumptions.  A Delta
(parallelograms) is not modelled here.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from fem.space.geometric import beam_geometric_local
from fem.space.sections import SpaceSection, flexibility

from ...geometry import LinearLaw
from ..description import SpaceBar
from ..links import link_compliance, member_axes, shear_modulus
from ..loaded import _skew, leg_hessians
from ..model import force_directions
from ..screws import twist_transform
from .prs import PRSConfiguration, prs_wrenches
from .tricept import TriceptConfiguration, central_chain, tricept_wrenches


def leg_wrench_amplitudes(Wa: NDArray, Wc: NDArray, wrench: NDArray) -> NDArray[np.float64]:
    """(n, 6) x of [W_a, W_c] x = -W: the amplitudes of the legs' unit wrenches (W_a (n, 6, 3)
    the drives', W_c (n, 6, 3) the constraints', at P) that balance the wrench ``wrench`` (6,) or
    (n, 6) applied at P -- the wrenches the legs exert on the platform."""
    W = np.broadcast_to(np.asarray(wrench, dtype=float), (len(Wa), 6))
    return np.linalg.solve(np.concatenate([Wa, Wc], axis=2), -W[:, :, None])[:, :, 0]


def _lever(g: NDArray, r: NDArray) -> NDArray:
    """(n, 3, 3) (g . r) I - (g r^T + r g^T) / 2: the Hessian of -g . (theta x (theta x r)) / 2."""
    gr = np.sum(g * r, axis=1)
    sym = g[:, :, None] * r[:, None, :]
    return gr[:, None, None] * np.eye(3) - 0.5 * (sym + np.swapaxes(sym, 1, 2))


def bar_geometric(start: NDArray, end: NDArray, vecxz, N: NDArray, phi_y: float = 0.0,
                  phi_z: float = 0.0) -> NDArray:
    """(n, 12, 12) the consistent geometric stiffness of one beam element from ``start`` to
    ``end`` (n, 3) under the axial force ``N`` (n,) N (tension positive), ground axes, DOFs
    (d_start, omega_start, d_end, omega_end); ``phi_y``, ``phi_z`` its shear parameters
    (:mod:`fem.space.geometric`; 0: Euler-Bernoulli)."""
    L = np.linalg.norm(end - start, axis=1)
    R = member_axes(start, end, vecxz)  # columns: local x, y, z in ground axes
    T = np.zeros((len(L), 12, 12))
    for b in range(4):
        T[:, 3 * b:3 * b + 3, 3 * b:3 * b + 3] = np.swapaxes(R, 1, 2)
    return np.swapaxes(T, 1, 2) @ beam_geometric_local(L, N, phi_y, phi_z) @ T


def segments(bar: SpaceBar, elements: int) -> list[tuple[SpaceBar, float, float]]:
    """The ``elements`` equal segments of ``bar``: (the segment as a SpaceBar of the bar's laws
    between xi0 and xi1, its shear parameters (phi_y, phi_z) per unit length^-2 -- the FE's
    12 s / bz0 and 12 s / by0 of :func:`fem.space.geometric.geometric_matrix`, times L^2 to
    give phi)."""
    laws = (bar.area, *bar.inertias())
    G = shear_modulus(bar)
    out = []
    for j in range(elements):
        xi0, xi1 = j / elements, (j + 1) / elements
        A, Iy, Iz, J = (LinearLaw(float(law(xi0)), float(law(xi1))) for law in laws)
        part = replace(bar, area=A, Iy=Iy, Iz=Iz, J=J)
        ratios = (0.0, 0.0)
        if bar.shear_areas is not None:
            c = bar.count
            section = SpaceSection(E=bar.E, G=G, A=(c * bar.area.start, c * bar.area.end),
                                   Iy=(c * laws[1].start, c * laws[1].end), Iz=(c * laws[2].start, c * laws[2].end),
                                   J=(c * laws[3].start, c * laws[3].end), Asy=c * bar.shear_areas[0],
                                   Asz=c * bar.shear_areas[1])
            f = flexibility(section, np.array([xi0]), np.array([xi1]), np.ones(1))[:, 0]  # unit length
            ratios = (12.0 * f[8] / f[2], 12.0 * f[9] / f[5])  # phi times L^2 of a unit-length element
        out.append((part, *ratios))
    return out


def prs_leg_hessians(config: PRSConfiguration, forces: NDArray, elements: int = 1) -> NDArray[np.float64]:
    """(n, 3, 3, 3) H_k of every leg at its platform point, ground axes, N/m, under the forces
    ``forces`` (n, 3, 3) the legs exert on the platform at A_k (module docstring); the bar in
    ``elements`` equal beam-column segments (their inner nodes condensed).  Raises ValueError
    for a leg whose bar is rigid (its stiffness along the revolute axis is infinite)."""
    n = len(config.poses)
    H = np.empty((n, 3, 3, 3))
    for k, leg in enumerate(config.machine.legs):
        if leg.bar is None:
            raise ValueError(f"legs[{k}]: a rigid bar holds its platform point rigidly along the revolute axis: the "
                             "loaded model needs the bar's section")
        S, A = (config.points[f"leg{k}.{p}"].astype(float) for p in ("slider", "platform"))
        e, a = np.asarray(leg.rail, dtype=float), np.asarray(leg.axis, dtype=float)
        u = (A - S) / np.linalg.norm(A - S, axis=1, keepdims=True)
        first = 1 if leg.drive is not None else 0  # (s,) phi, then 6 per node
        coords = first + 1 + 6 * elements
        nodes = [np.zeros((n, 6, coords))]  # node 0: the revolute body at S, (s e, phi a)
        if leg.drive is not None:
            nodes[0][:, :3, 0] = e
        nodes[0][:, 3:, first] = a
        for j in range(elements):
            node = np.zeros((n, 6, coords))
            node[:, :, first + 1 + 6 * j:first + 7 + 6 * j] = np.eye(6)
            nodes.append(node)
        K = np.zeros((n, coords, coords))
        if leg.drive is not None:
            K[:, 0, 0] = leg.drive.stiffness
        N = -np.sum(forces[:, k] * u, axis=1)
        L = np.linalg.norm(A - S, axis=1)
        for j, (part, phi_y, phi_z) in enumerate(segments(leg.bar, elements)):
            X0, X1 = S + (j / elements) * (A - S), S + ((j + 1) / elements) * (A - S)
            Kt = np.linalg.inv(link_compliance(part, X0, X1, a, X1))
            D = nodes[j + 1] - twist_transform(X1 - X0) @ nodes[j]
            U = np.concatenate([nodes[j], nodes[j + 1]], axis=1)
            seg = (L / elements) ** 2
            K += np.swapaxes(D, 1, 2) @ Kt @ D
            K += np.swapaxes(U, 1, 2) @ bar_geometric(X0, X1, a, N, phi_y / seg, phi_z / seg) @ U
        K = 0.5 * (K + np.swapaxes(K, 1, 2))
        keep = np.arange(coords - 6, coords - 3)  # the tip's translations
        rest = np.setdiff1d(np.arange(coords), keep)
        Kkr = K[:, keep][:, :, rest]
        H[:, k] = K[:, keep][:, :, keep] - Kkr @ np.linalg.solve(K[:, rest][:, :, rest], np.swapaxes(Kkr, 1, 2))
    return 0.5 * (H + np.swapaxes(H, 2, 3))


def _point_legs(H: NDArray, forces: NDArray, points: NDArray, P: NDArray) -> NDArray:
    """(n, 6, 6) sum_k J_k^T H_k J_k + the lever-arm terms of legs meeting the platform at
    ``points`` (n, k, 3) with ``forces`` (n, k, 3) and Hessians ``H`` (n, k, 3, 3)."""
    n = len(P)
    K = np.zeros((n, 6, 6))
    for k in range(points.shape[1]):
        r = points[:, k] - P
        J = np.concatenate([np.broadcast_to(np.eye(3), (n, 3, 3)), -_skew(r)], axis=2)
        K += np.swapaxes(J, 1, 2) @ H[:, k] @ J
        K[:, 3:, 3:] += _lever(forces[:, k], r)
    return K


def prs_loaded_stiffness(config: PRSConfiguration, wrench: NDArray, elements: int = 1) -> dict[str, NDArray]:
    """The 3-PRS's loaded state under ``wrench`` (6,) or (n, 6) at P: "stiffness" (n, 6, 6) K(F)
    (N/m, N/rad, N m/rad; dx .. rz), "forces" (n, 3, 3) the legs' forces on the platform at
    A_k (N), "axial" (n, 3) the bars' axial forces (N, tension positive)."""
    Wa, Wc = prs_wrenches(config)
    x = leg_wrench_amplitudes(Wa, Wc, wrench)
    P = config.points["P"].astype(float)
    A = np.stack([config.points[f"leg{k}.platform"].astype(float) for k in range(3)], axis=1)
    S = np.stack([config.points[f"leg{k}.slider"].astype(float) for k in range(3)], axis=1)
    u = (A - S) / np.linalg.norm(A - S, axis=2, keepdims=True)
    axes = np.stack([np.asarray(leg.axis, dtype=float) for leg in config.machine.legs])
    g = x[:, :3, None] * u + x[:, 3:, None] * axes[None]
    H = prs_leg_hessians(config, g, elements)
    return {"stiffness": _point_legs(H, g, A, P), "forces": g, "axial": -np.sum(g * u, axis=2)}


def tricept_loaded_stiffness(config: TriceptConfiguration, wrench: NDArray, K_central: NDArray) -> dict[str, NDArray]:
    """The Tricept's loaded state under ``wrench`` at P: "stiffness" (n, 6, 6) K(F), "forces"
    (n, 4, 3) the legs' forces on the platform (the UPS legs' at their platform points, the
    central leg's at C), "axial" (n, 4) the UPS legs' forces F_k along their lines (tension
    positive) and the tube's (0: its prismatic is free).  ``K_central`` (n, 6, 6) the central
    leg's linear stiffness at P (:func:`analytic.spatial.chains.leg_stiffness` of
    :func:`~analytic.spatial.lower.tricept.central_chain`)."""
    legs = config.legs
    Wa, Wc = tricept_wrenches(config)
    x = leg_wrench_amplitudes(Wa, Wc, wrench)
    P = legs.points["P"].astype(float)
    A = np.stack([legs.points[leg.platform_point].astype(float) for leg in config.machine.legs], axis=1)
    U = np.stack([legs.points[f"leg{k}.joint"].astype(float) for k in range(3)], axis=1)
    line = (A - U) / np.linalg.norm(A - U, axis=2, keepdims=True)  # W_a's direction: the leg pulls along -line
    g = x[:, :3, None] * line
    u = force_directions(legs).astype(float)  # from A_k towards the joint: F_k u_k = g_k
    F = np.sum(g * u, axis=2)
    H = leg_hessians(legs, F)
    K = _point_legs(H, g, A, P) + K_central
    central = np.einsum("nij,nj->ni", Wc, x[:, 3:])[:, :3]  # forces through O, so through C
    C = np.asarray(central_chain(config).end, dtype=float)
    K[:, 3:, 3:] += _lever(central, C - P)
    return {"stiffness": K, "forces": np.concatenate([g, central[:, None]], axis=1),
            "axial": np.concatenate([F, np.zeros((len(P), 1))], axis=1)}
