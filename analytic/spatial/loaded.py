"""The loaded-mode stiffness of a spatial machine of full mobility: its tangent stiffness under
the legs' forces (the spatial twin of :mod:`analytic.planar.loaded`; read that first).

Each leg k is a two-force member that pulls its platform point A_k = P + exp([theta]) r_k with
the force F_k u_k (:mod:`analytic.spatial.model`); its potential U_k(A_k), minimized over the
leg's passive coordinates, has the Hessian H_k (3 x 3, ground axes) and the gradient -F_k u_k.
In the coordinates X = (p, theta) of the deflection (theta the small rotation vector about the
ground axes, the exponential map about the loaded pose), J_k = [I, -[r_k]x] and the second
derivative of A_k gives the lever-arm term, so that

    K(F) = sum_k J_k^T H_k J_k + sum_k F_k [(u_k . r_k) I - (u_k r_k^T + r_k u_k^T) / 2]  (rotation block)

(the Hessian of theta x (theta x r) / 2; Chen & Kao 2000's conservative congruence
transformation, K_C = J^T K_q J + (dJ^T/dX) F, in these coordinates; symmetric).  A moment
fixed in ground axes is not conservative under finite rotations: the tangent dW/dX of the
wrench that holds the platform has in addition a skew part, half the skew matrix of the
applied moment about P (Zefran & Kumar, "A geometrical approach to the study of the Cartesian
stiffness matrix", J. Mech. Design 124, 2002); it is left out here, as in the FE's
small-displacement K + K_G.  The leg Hessians:

- UPS: the leg along its own line from its universal joint (length q, compliance d):
  H = u u^T / d + F / q (I - u u^T).
- PUS: the rod (compliance s_b, length l) from the universal joint on the slider, which rides its
  rail e held by the drive (s_d): :func:`analytic.loaded.slider_hessian`.
- RUS: the rod from the crank's end E; the crank (length r, axis a, along t, clamped in its
  drive) holds E with the tip compliances s_axial along t, s_z + r^2 s_drive along a x t (its
  turning) and s_y along a, and its rigid turning about a under its tension N_c = -F u . t adds
  N_c / r (a x t)(a x t)^T: :func:`analytic.loaded.crank_leg_hessian`.  The crank's own P-delta
  (its axial force changing its bending compliance) is not in this model.

Assumptions as the linear model's, plus small displacements about the unloaded geometry.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..loaded import bar_hessian, crank_leg_hessian, slider_hessian
from .kinematics import SpatialConfiguration
from .model import force_directions, part_compliances


def _skew(r: NDArray) -> NDArray:
    """(n, 3, 3) [r]x: [r]x v = r x v."""
    S = np.zeros(r.shape[:-1] + (3, 3))
    S[..., 0, 1], S[..., 0, 2], S[..., 1, 2] = -r[..., 2], r[..., 1], -r[..., 0]
    return S - np.swapaxes(S, -1, -2)


def leg_hessians(config: SpatialConfiguration, forces: NDArray) -> NDArray:
    """(n, 6, 3, 3) the Hessian H_k of each leg's potential at its platform point, ground axes,
    under the leg forces ``forces`` (n, 6), N (tension positive), N/m."""
    machine, pts = config.machine, config.points
    u = force_directions(config).astype(float)
    F = np.asarray(forces, dtype=float)
    s = part_compliances(machine)
    H = np.empty((len(config.poses), machine.n_legs, 3, 3))
    for k, leg in enumerate(machine.legs):
        uk, Fk = u[:, k], F[:, k]
        s_drive = s[f"drive_{k + 1}"][0] if leg.drive is not None else 0.0
        per_metre = s[f"bar_{k + 1}"][0] if leg.bar is not None else 0.0
        if leg.type == "UPS":
            q = np.linalg.norm(pts[leg.platform_point].astype(float) - pts[f"leg{k}.joint"].astype(float), axis=1)
            H[:, k] = bar_hessian(uk, per_metre * q + s_drive, Fk / q)
            continue
        l, s_bar = float(leg.rod_length), per_metre * float(leg.rod_length)
        if leg.type == "PUS":
            H[:, k] = slider_hessian(uk, np.asarray(leg.rail, dtype=float), s_bar, s_drive, Fk / l)
            continue
        r, a = float(leg.crank_length), np.asarray(leg.axis, dtype=float)
        t = (pts[f"leg{k}.joint"] - pts[f"leg{k}.base"]).astype(float) / r
        turn_dir = np.cross(a, t)
        crank = s.get(f"crank_{k + 1}")
        turn = (0.0 if crank is None else crank[1]) + r * r * s_drive
        g_crank = -Fk * np.sum(uk * t, axis=1) / r
        others = () if crank is None else ((np.broadcast_to(a, t.shape), crank[2]),)
        H[:, k] = crank_leg_hessian(uk, s_bar, Fk / l, t, turn_dir, turn, g_crank,
                                    None if crank is None else crank[0], others)
    return H


def loaded_stiffness(config: SpatialConfiguration, forces: NDArray) -> NDArray[np.float64]:
    """(n, 6, 6) the loaded-mode (tangent) stiffness K(F) of the module docstring at every pose
    of ``config`` under the leg forces ``forces`` (n, 6), N (tension positive; the linear
    statics' F = A^-1 W for the stiffness under a wrench W).  Rows and columns (dx, dy, dz, rx,
    ry, rz) of P: N/m, N/rad, N m/rad.  At F = 0 it is the linear model's A diag(1/d) A^T."""
    machine = config.machine
    H = leg_hessians(config, forces)
    P = config.points["P"].astype(float)
    u = force_directions(config).astype(float)
    F = np.asarray(forces, dtype=float)
    n = len(P)
    K = np.zeros((n, 6, 6))
    eye = np.eye(3)
    for k, leg in enumerate(machine.legs):
        r = config.points[leg.platform_point].astype(float) - P
        J = np.concatenate([np.broadcast_to(eye, (n, 3, 3)), -_skew(r)], axis=2)
        K += np.swapaxes(J, 1, 2) @ H[:, k] @ J
        ur = np.sum(u[:, k] * r, axis=1)
        sym = u[:, k, :, None] * r[:, None, :]
        K[:, 3:, 3:] += F[:, k, None, None] * (ur[:, None, None] * eye - 0.5 * (sym + np.swapaxes(sym, 1, 2)))
    return K


def loaded_analysis(analysis) -> NDArray[np.float64]:
    """(n, 6, 6) the loaded stiffness under the wrench of a linear
    :class:`analytic.spatial.model.SpatialAnalysis` (its leg forces)."""
    return loaded_stiffness(analysis.config, analysis.joint_forces)


def bar_buckling_loads(config: SpatialConfiguration) -> NDArray[np.float64]:
    """(n, 6) the Euler load (N) of each leg's bar or rod at every pose (pinned at both ends: the
    smaller of its two bending planes, each law with its taper; a UPS bar as long as the leg at
    the pose; :func:`analytic.euler.euler_load`); NaN for a leg without one."""
    from ..euler import euler_load, linear_law

    machine = config.machine
    out = np.full((len(config.poses), machine.n_legs), np.nan)
    for k, leg in enumerate(machine.legs):
        bar = leg.bar
        if bar is None:
            continue
        Iy, Iz, _ = bar.inertias()
        unit = min(euler_load(bar.E, linear_law(law.start, law.end), 1.0, bar.count) for law in (Iy, Iz))
        if leg.type == "UPS":
            L = np.linalg.norm((config.points[leg.platform_point] - config.points[f"leg{k}.joint"]).astype(float), axis=1)
        else:
            L = np.full(len(config.poses), float(leg.rod_length))
        out[:, k] = unit / L**2
    return out


def buckling_factors(loads: NDArray, forces: NDArray) -> NDArray[np.float64]:
    """(n, 6) P_cr / -F_k of each compressed bar (:func:`analytic.planar.loaded.buckling_factors`)."""
    from ..planar.loaded import buckling_factors as planar

    return planar(loads, forces)
