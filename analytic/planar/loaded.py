"""The loaded-mode stiffness of a planar machine: its tangent stiffness under the legs' forces.

Under a wrench W the legs carry forces F (W = A F, :mod:`analytic.planar.model`), and the
stiffness the platform shows about that loaded state is not K = A diag(1/d) A^T alone: the legs'
directions and lever arms turn as the platform moves, and the forces they carry turn with them.
This is the conservative congruence transformation of Chen & Kao (2000), K_C = J^T K_q J +
(dJ^T/dX) F, written here as the Hessian of the potential energy of the legs about the loaded
state (geometry not updated, forces F given: the first-order tangent in the load).

Each leg k acts on its platform point A_k = P + R(phi) r_k; its potential U_k(A_k), minimized
over the leg's own passive coordinates, has the Hessian H_k (2 x 2, ground axes) at A_k and the
gradient dU_k/dA_k = -F_k u_k (u_k: the unit vector along which the leg pulls the platform when
F_k > 0).  With J_k = dA_k/dX = [I, (-r_z, r_y)^T] and d^2 A_k / dphi^2 = -r_k:

    K(F) = sum_k J_k^T H_k J_k + e_phi e_phi^T sum_k F_k u_k . r_k                          (1)

the second term the moment-arm term (the lever arm r_k turning under its force; absent for a
point platform, whose legs all act at P).  The leg Hessians:

- RPR (a two-force leg from its ground revolute B, length L = |A - B|, compliance d):
  H = u u^T / d + F / L (I - u u^T): the string stiffness of a bar under tension F (Argyris &
  Kelsey; Przemieniecki 1968, ch. 15: the geometric stiffness of a pin-ended bar).
- PRR: the bar (length l, axial compliance s_b) from the slider's revolute J to A, the slider
  moving along the rail d with the drive's compliance s_d.  The bar's Hessian on the relative
  motion dA - dJ is u u^T / s_b + g t t^T (t = u turned by 90 deg, g = F / l); the slider's
  coordinate condensed out (a = u . d, b = t . d, D = s_b + a^2 s_d + g b^2 s_b s_d):
  H = [(1 + g b^2 s_d) u u^T + g (s_b + a^2 s_d) t t^T - g a b s_d (u t^T + t u^T)] / D,
  which is u u^T / d at F = 0 (d = s_b + a^2 s_d, the linear model's leg compliance); finite for
  a rigid bar (s_b = 0) or a rigid drive (s_d = 0).
- PPR: the force acts along the fixed normal n: H = n n^T / d (no geometric term in the leg).
- RRR: the bar as the PRR's, its proximal end the elbow E, which the crank holds with the tip
  compliance C = s_ax t_c t_c^T + (s_bend + l_1^2 s_drive) n_c n_c^T (t_c along the crank, n_c
  across it) and the crank's rigid turning about its drive under its tension N_c = -F u . t_c
  adds N_c / l_1 n_c n_c^T; E condensed out.  The crank's own P-delta (the axial force changing
  its bending compliance) is *not* in this model (the FE, whose crank is beams, has it).

Assumptions as the linear model's (rigid platform and offsets, ideal joints, bars pinned at both
ends), plus: small displacements about the unloaded geometry (the forces are those of the
linear statics unless given), conservative loads at P (a moment in the plane is conservative).

Source: C. Chen & I. Kao, "Geometrical approach to the conservative congruence transformation
(CCT)", Proc. IEEE ICRA 2000; S.-F. Chen & I. Kao, "Conservative congruence transformation for
joint and Cartesian stiffness matrices of robotic hands and fingers", Int. J. Robotics Research
19(9), 2000.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..loaded import bar_hessian, crank_leg_hessian, outer, slider_hessian
from .kinematics import PlanarConfiguration
from .model import force_directions


def _perp(v: NDArray) -> NDArray:
    return np.stack([-v[..., 1], v[..., 0]], axis=-1)


def _compliance(part) -> float:
    return 0.0 if part is None else float(part.compliance)


def leg_hessians(config: PlanarConfiguration, forces: NDArray) -> NDArray:
    """(n, n_legs, 2, 2) the Hessian H_k of each leg's potential at its platform point, ground
    axes, under the leg forces ``forces`` (n, n_legs), N (tension positive), N/m."""
    machine, pts = config.machine, config.points
    u = force_directions(config).astype(float)
    F = np.asarray(forces, dtype=float)
    n = len(config.poses)
    H = np.empty((n, machine.n_legs, 2, 2))
    for k, leg in enumerate(machine.legs):
        uk, Fk = u[:, k], F[:, k]
        A = pts[leg.platform_point].astype(float)
        s_bar = 0.0 if leg.bar is None else leg.bar.axial_compliance(leg.bar_length)
        s_drive = _compliance(leg.drive)
        if leg.type == "RPR":
            d = s_bar + s_drive
            L = np.hypot(*(A - pts[f"leg{k}.base"].astype(float)).T)
            H[:, k] = bar_hessian(uk, d, Fk / L)
        elif leg.type == "PPR":
            c = float(np.dot(leg.normal, leg.rail))
            H[:, k] = outer(uk, uk) / (s_drive * c * c)
        elif leg.type == "PRR":
            H[:, k] = slider_hessian(uk, np.asarray(leg.rail, dtype=float), s_bar, s_drive, Fk / leg.bar_length)
        else:  # RRR
            H[:, k] = _rrr_hessian(config, k, uk, Fk, s_bar, s_drive)
    return H


def _rrr_hessian(config: PlanarConfiguration, k: int, u: NDArray, F: NDArray, s_bar: float, s_drive: float) -> NDArray:
    """(n, 2, 2) the RRR leg's Hessian at its platform point (the module docstring)."""
    leg, pts = config.machine.legs[k], config.points
    l1 = float(leg.crank_length)
    tc = (pts[f"leg{k}.joint"] - pts[f"leg{k}.base"]).astype(float) / l1
    nc = _perp(tc)
    g_crank = -F * np.sum(u * tc, axis=1) / l1
    turn = (0.0 if leg.crank is None else leg.crank.bending_compliance(l1)) + l1 * l1 * s_drive
    s_axial = None if leg.crank is None else leg.crank.axial_compliance(l1)
    return crank_leg_hessian(u, s_bar, F / leg.bar_length, tc, nc, turn, g_crank, s_axial)


def loaded_stiffness(config: PlanarConfiguration, forces: NDArray) -> NDArray[np.float64]:
    """(n, n_dof, n_dof) the loaded-mode (tangent) stiffness K(F) of equation (1) of the module
    docstring at every pose of ``config``, under the leg forces ``forces`` (n, n_legs), N
    (tension positive; the linear statics' F = A^-1 W for the stiffness under a wrench W).
    Rows and columns (y, z, phi) of P, N/m, N/rad, N m/rad; (y, z) for a point platform.
    At F = 0 it is the linear model's K = A diag(1/d) A^T."""
    machine = config.machine
    H = leg_hessians(config, forces)
    P = config.points["P"].astype(float)
    n, nd = len(P), machine.n_dof
    K = np.zeros((n, nd, nd))
    u = force_directions(config).astype(float)
    F = np.asarray(forces, dtype=float)
    for k, leg in enumerate(machine.legs):
        if nd == 2:
            K += H[:, k]
            continue
        r = config.points[leg.platform_point].astype(float) - P
        J = np.zeros((n, 2, 3))
        J[:, 0, 0] = J[:, 1, 1] = 1.0
        J[:, :, 2] = _perp(r)
        K += np.swapaxes(J, 1, 2) @ H[:, k] @ J
        K[:, 2, 2] += F[:, k] * np.sum(u[:, k] * r, axis=1)
    return K


def loaded_analysis(analysis) -> NDArray[np.float64]:
    """(n, n_dof, n_dof) the loaded stiffness under the wrench of a linear
    :class:`analytic.planar.PlanarAnalysis` (its leg forces)."""
    return loaded_stiffness(analysis.config, analysis.joint_forces)


def bar_buckling_loads(machine) -> NDArray[np.float64]:
    """(n_legs,) the Euler load (N) of each leg's bar (PRR, RRR: pinned at both ends, in the
    machine's plane, its inertia law with its taper; :func:`analytic.euler.euler_load`); NaN for a
    leg without a bar of fixed length (RPR, PPR)."""
    from ..euler import euler_load, linear_law, square_law

    out = np.full(machine.n_legs, np.nan)
    for k, leg in enumerate(machine.legs):
        bar = leg.bar
        if bar is None or leg.type not in ("PRR", "RRR"):
            continue
        law = (square_law(bar.area.start, bar.area.end) if bar.inertia is None
               else linear_law(bar.inertia.start, bar.inertia.end))
        out[k] = euler_load(bar.E, law, leg.bar_length, bar.count)
    return out


def buckling_factors(loads: NDArray, forces: NDArray) -> NDArray[np.float64]:
    """(n, n_legs) the load factor at which each compressed bar buckles, P_cr / -F_k; NaN for a bar
    in tension (or none: ``loads`` NaN).  ``loads`` (n_legs,) or (n, n_legs), N."""
    F = np.asarray(forces, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(F < 0, np.asarray(loads) / -F, np.nan)
