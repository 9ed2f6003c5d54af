"""The generic closed-form model of a spatial machine (analytic.spatial) against known results:
the cubic hexapod's closed form, Gosselin's K = J^T diag(k) J, the stiffness of the actuated
joints from the numerically differentiated inverse kinematics, symmetry, and the refusals."""
from __future__ import annotations

import numpy as np
import pytest

from analytic.errors import SingularPoseError, UnreachablePoseError
from analytic.geometry import LinearLaw
from analytic.parts import Drive
from analytic.spatial import (SpaceBar, SpatialLeg, SpatialMachine, Universal, analyze_spatial_machine,
                              rotation_matrices, solve_spatial_legs)
from analytic.spatial.description import default_crank_zero, default_universal_axis


def cube_frame() -> np.ndarray:
    """Rows x, y, z of a frame whose z axis is the cube's diagonal (1, 1, 1) / sqrt(3)."""
    z = np.ones(3) / np.sqrt(3.0)
    x = np.cross([0.0, 0.0, 1.0], z)
    x /= np.linalg.norm(x)
    return np.array([x, np.cross(z, x), z])


def cubic_hexapod(edge: float, k: float, extend: float = 0.5) -> SpatialMachine:
    """Six UPS legs along the six edges of a cube (edge ``edge``) that touch neither end of one
    diagonal, that diagonal the z axis, the platform's P at the cube's centre; each leg from its
    edge's lower vertex pushed out by ``extend`` edges to its upper vertex."""
    R = cube_frame()
    legs, platform = [], {"P": (0.0, 0.0, 0.0)}
    for a in ((1, 1, -1), (1, -1, 1), (-1, 1, 1)):
        for i in range(3):
            if a[i] == 1:
                b = list(a)
                b[i] = -1
                top, low = R @ (np.array(a) * edge / 2), R @ (np.array(b) * edge / 2)
                base = low - extend * (top - low)
                name = f"A{len(legs)}"
                platform[name] = tuple(top)
                legs.append(SpatialLeg("UPS", name, tuple(base), Universal(default_universal_axis("UPS", base)),
                                       drive=Drive("linear", k)))
    return SpatialMachine(tuple(legs), platform).check()


def test_cubic_hexapod_at_the_cube_centre_has_the_closed_form_stiffness():
    """K = k diag(2, 2, 2, L^2/2, L^2/2, 2 L^2) at the cube's centre in the frame whose z axis is
    the diagonal (the cubic configuration; Geng & Haynes 1994, Jafari & McInroy 2003; issue 23)."""
    for edge, k in ((1.0, 1e7), (0.37, 2.5e8), (2.2, 3e5)):
        machine = cubic_hexapod(edge, k)
        K = analyze_spatial_machine(machine, np.zeros(6), np.zeros(6)).stiffness[0]
        expected = k * np.diag([2.0, 2.0, 2.0, edge**2 / 2, edge**2 / 2, 2 * edge**2])
        assert np.abs(K - expected).max() <= 1e-12 * np.abs(expected).max()


def random_ups(rng, bars: bool = True) -> SpatialMachine:
    """A 6-UPS of random geometry: base points near a circle of radius ~0.6 m, platform points near
    one of ~0.25 m, 0.5 m above; random drives and (tapered) bars."""
    legs, platform, ground = [], {"P": (0.0, 0.0, 0.0)}, {}
    for k in range(6):
        angle = np.pi / 3 * k + rng.uniform(-0.3, 0.3)
        base = (0.6 * np.cos(angle) + rng.uniform(-0.05, 0.05), 0.6 * np.sin(angle), rng.uniform(-0.05, 0.05))
        top_angle = angle + (0.5 if k % 2 else -0.5) + rng.uniform(-0.1, 0.1)
        platform[f"A{k}"] = (0.25 * np.cos(top_angle), 0.25 * np.sin(top_angle), rng.uniform(-0.03, 0.03))
        bar = SpaceBar(E=rng.uniform(70e9, 210e9), area=LinearLaw(rng.uniform(2e-4, 6e-4), rng.uniform(1e-4, 3e-4)),
                       count=int(rng.integers(1, 3))) if bars else None
        legs.append(SpatialLeg("UPS", f"A{k}", base, Universal(default_universal_axis("UPS", base)),
                               drive=Drive("linear", rng.uniform(1e6, 1e8)), bar=bar))
    return SpatialMachine(tuple(legs), platform, ground).check()


def random_poses(rng, n: int, z: float = 0.5) -> np.ndarray:
    return np.column_stack([rng.uniform(-0.05, 0.05, (n, 2)), z + rng.uniform(-0.05, 0.05, n),
                            rng.uniform(-0.15, 0.15, (n, 3))])


def test_rigid_legs_on_drives_give_gosselins_stiffness():
    """K = J^T diag(k_i) J (Gosselin 1990, 'Stiffness mapping for parallel manipulators'), J the
    inverse Jacobian with rows [u_i, (R p_i) x u_i] computed here from the geometry, k_i the
    drive and the tapered bar in series, 1/k_i = 1/k + L_i ln(A1/A0) / (count E (A1 - A0))."""
    rng = np.random.default_rng(23)
    for _ in range(4):
        machine = random_ups(rng)
        poses = random_poses(rng, 5)
        K = analyze_spatial_machine(machine, poses, np.zeros(6)).stiffness
        for pose, K_pose in zip(poses, K):
            R = rotation_matrices(pose[None, 3:])[0]
            J, k = [], []
            for leg in machine.legs:
                p = R @ np.array(machine.platform[leg.platform_point])
                v = pose[:3] + p - np.array(leg.base)
                length = np.linalg.norm(v)
                u = v / length
                J.append(np.concatenate([u, np.cross(p, u)]))
                a0, a1 = leg.bar.area.start, leg.bar.area.end
                bar = length * np.log(a1 / a0) / (leg.bar.count * leg.bar.E * (a1 - a0))
                k.append(1.0 / (leg.drive.compliance + bar))
            J = np.array(J)
            expected = J.T @ np.diag(k) @ J
            assert np.abs(K_pose - expected).max() <= 1e-11 * np.abs(expected).max()


def euler_xyz(R: np.ndarray) -> np.ndarray:
    """Fixed-axis X-Y-Z angles of R = Rz Ry Rx (|ry| < pi/2)."""
    return np.array([np.arctan2(R[2, 1], R[2, 2]), -np.arcsin(R[2, 0]), np.arctan2(R[1, 0], R[0, 0])])


def joint_jacobian(machine, pose, branch, h=1e-6) -> np.ndarray:
    """dq/dX by central differences of the inverse kinematics, X = (small translation of P, small
    rotation about the ground axes) -- the actuated joints' motion under a platform twist."""
    R = rotation_matrices(pose[None, 3:])[0]
    cols = []
    for j in range(6):
        out = []
        for sign in (1.0, -1.0):
            p = pose.copy()
            if j < 3:
                p[j] += sign * h
            else:
                w = np.zeros(3)
                w[j - 3] = sign * h
                W = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
                Rd = (np.eye(3) + W + W @ W / 2 + W @ W @ W / 6) @ R
                p[3:] = euler_xyz(Rd)
            out.append(solve_spatial_legs(machine, p, branch).q[0])
        cols.append((out[0] - out[1]) / (2 * h))
    return np.array(cols).T


def random_pus_rus(rng, kind: str) -> SpatialMachine:
    """Six PUS (vertical rails on a circle, rods of ~0.5 m) or RUS (horizontal tangential crank
    axes, cranks of ~0.2 m, rods of ~0.5 m) legs with drives only (rigid rods and cranks)."""
    legs, platform = [], {"P": (0.0, 0.0, 0.0)}
    for k in range(6):
        angle = np.pi / 3 * k + rng.uniform(-0.2, 0.2)
        radial = np.array([np.cos(angle), np.sin(angle), 0.0])
        top = angle + (0.4 if k % 2 else -0.4)
        platform[f"A{k}"] = (0.2 * np.cos(top), 0.2 * np.sin(top), 0.0)
        if kind == "PUS":
            rail = np.array([0.0, 0.0, 1.0]) + rng.uniform(-0.2, 0.2, 3) * [1, 1, 0]
            rail /= np.linalg.norm(rail)
            base = tuple(0.5 * radial)
            legs.append(SpatialLeg("PUS", f"A{k}", base, Universal(default_universal_axis("PUS", base)),
                                   rail=tuple(rail), rod_length=0.5 + rng.uniform(-0.05, 0.05),
                                   drive=Drive("linear", rng.uniform(1e6, 1e8))))
        else:
            axis = np.cross([0.0, 0.0, 1.0], radial)
            base = tuple(0.4 * radial)
            legs.append(SpatialLeg("RUS", f"A{k}", base, Universal(tuple(axis)), axis=tuple(axis),
                                   crank_zero=default_crank_zero(axis), crank_length=0.2 + rng.uniform(-0.02, 0.02),
                                   rod_length=0.45 + rng.uniform(-0.03, 0.03),
                                   drive=Drive("rotary", rng.uniform(1e4, 1e6))))
    return SpatialMachine(tuple(legs), platform).check()


@pytest.mark.parametrize("kind", ["PUS", "RUS"])
def test_drives_alone_give_the_stiffness_of_the_differentiated_inverse_kinematics(kind):
    """With rigid rods and cranks the strain energy is sum k_i dq_i^2 / 2, dq = J_q dX: K =
    J_q^T diag(k) J_q, J_q from central differences of the inverse kinematics (an independent
    path: no force matrix, no transmission ratio)."""
    rng = np.random.default_rng(7 if kind == "PUS" else 8)
    machine = random_pus_rus(rng, kind)
    branch = "+-+-+-" if kind == "PUS" else "-+-+-+"
    z = 0.45 if kind == "PUS" else 0.35
    for pose in random_poses(rng, 3, z):
        K = analyze_spatial_machine(machine, pose, np.zeros(6), branch).stiffness[0]
        Jq = joint_jacobian(machine, pose, branch)
        k = np.array([leg.drive.stiffness for leg in machine.legs])
        expected = Jq.T @ np.diag(k) @ Jq
        assert np.abs(K - expected).max() <= 2e-7 * np.abs(expected).max()


def test_a_symmetric_hexapod_has_the_stiffness_its_symmetry_implies():
    """A machine invariant under a 120 deg turn about z, at a pose on the axis with no rotation,
    has K = T K T^T with T = diag(Rz, Rz) (the stiffness of the turned machine is the turned
    stiffness), and a K whose xx and yy entries are equal."""
    rng = np.random.default_rng(5)
    one = random_ups(rng)
    legs, platform = [], {"P": (0.0, 0.0, 0.0)}
    c, s = np.cos(2 * np.pi / 3), np.sin(2 * np.pi / 3)
    Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    for turn in range(3):
        T = np.linalg.matrix_power(Rz, turn)
        for leg in one.legs[:2]:
            name = f"{leg.platform_point}.{turn}"
            platform[name] = tuple(T @ np.array(one.platform[leg.platform_point]))
            base = T @ np.array(leg.base)
            legs.append(SpatialLeg("UPS", name, tuple(base), Universal(default_universal_axis("UPS", base)),
                                   drive=leg.drive, bar=leg.bar))
    machine = SpatialMachine(tuple(legs), platform).check()
    K = analyze_spatial_machine(machine, [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], np.zeros(6)).stiffness[0]
    T6 = np.kron(np.eye(2), Rz)
    assert np.abs(T6 @ K @ T6.T - K).max() <= 1e-12 * np.abs(K).max()
    assert K[0, 0] == pytest.approx(K[1, 1], rel=1e-12)


def test_compliance_times_stiffness_is_the_identity_and_the_displacement_is_c_w():
    rng = np.random.default_rng(11)
    machine = random_ups(rng)
    W = rng.normal(size=6) * [100, 100, 100, 10, 10, 10]
    r = analyze_spatial_machine(machine, random_poses(rng, 4), W)
    for C, K, d in zip(r.compliance, r.stiffness, r.displacement):
        assert np.abs(C @ K - np.eye(6)).max() < 1e-10
        assert np.allclose(d, C @ W, rtol=1e-13, atol=0)
    # the energy stored in the parts is the work of the wrench, W . d / 2 (Clapeyron)
    assert np.allclose(r.energies.sum(axis=1), 0.5 * r.displacement @ W, rtol=1e-12)


def test_poses_out_of_reach_and_serial_singularities_are_named():
    rng = np.random.default_rng(3)
    pus = random_pus_rus(rng, "PUS")
    with pytest.raises(UnreachablePoseError, match=r"leg \d \(PUS\) is out of reach by"):
        solve_spatial_legs(pus, [0.0, 0.0, 0.3, 0.0, 0.0, 0.0], "+" * 6).q  # rods too short to reach 2 m across
        solve_spatial_legs(pus, [2.0, 0.0, 0.3, 0.0, 0.0, 0.0], "+" * 6)
    rus = random_pus_rus(rng, "RUS")
    with pytest.raises(UnreachablePoseError, match=r"leg \d \(RUS\) is out of reach"):
        solve_spatial_legs(rus, [0.0, 0.0, 2.0, 0.0, 0.0, 0.0], "+" * 6)
    config = solve_spatial_legs(rus, [[0.0, 0.0, 2.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.35, 0, 0, 0]], "+" * 6,
                                strict=False)
    assert config.reachable.tolist() == [False, True] and np.isnan(config.q[0]).all()


def test_a_universal_joint_along_its_leg_is_a_serial_singularity():
    """A UPS leg along its universal joint's first axis spins freely: refused, not computed."""
    leg_axis = np.array([0.0, 0.0, 1.0])
    base = (0.3, 0.0, 0.0)
    machine = random_ups(np.random.default_rng(2))
    legs = list(machine.legs)
    legs[0] = SpatialLeg("UPS", legs[0].platform_point, base, Universal(tuple(leg_axis)), drive=legs[0].drive)
    machine = SpatialMachine(tuple(legs), machine.platform).check()
    A0 = np.array(machine.platform[legs[0].platform_point])
    pose = np.array([base[0] - A0[0], base[1] - A0[1], 0.5, 0.0, 0.0, 0.0])  # leg 1 vertical, along the axis
    with pytest.raises(UnreachablePoseError, match=r"singular pose .*leg 1 \(UPS\).*first axis lies along the leg"):
        analyze_spatial_machine(machine, pose, np.zeros(6))


def test_a_parallel_singularity_is_refused_by_the_condition_of_a():
    """All six legs through one point (the platform points all at P): A has rank 3."""
    rng = np.random.default_rng(4)
    machine = random_ups(rng)
    legs = [SpatialLeg("UPS", "P", leg.base, leg.universal, drive=leg.drive) for leg in machine.legs]
    singular = SpatialMachine(tuple(legs), machine.platform).check()
    with pytest.raises(SingularPoseError, match="parallel singularity"):
        analyze_spatial_machine(singular, [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], np.zeros(6))


def test_long_double_near_a_singularity_gives_the_compliance_of_a_30_digit_reference():
    """Two legs almost on one line (bases 1e-6 m apart, one platform point): cond(A) ~ 1e6, and
    the poses are evaluated again in long double.  C against C = B^T diag(1/k) B computed with
    30-digit mpmath from the same geometry: to 1e-12 of its largest entry (double alone loses
    about log10 cond(A) digits)."""
    mpmath = pytest.importorskip("mpmath")
    from analytic.precision import EXTENDED

    if not EXTENDED:
        pytest.skip("numpy.longdouble is double here")
    rng = np.random.default_rng(4)
    machine = random_ups(rng, bars=False)
    legs = list(machine.legs)
    legs[1] = SpatialLeg("UPS", legs[0].platform_point, tuple(np.array(legs[0].base) + [0.0, 0.0, 1e-6]),
                         legs[0].universal, drive=legs[1].drive)
    machine = SpatialMachine(tuple(legs), machine.platform).check()
    pose = [0.01, -0.02, 0.5, 0.05, -0.03, 0.02]
    r = analyze_spatial_machine(machine, pose, np.zeros(6), max_condition=1e9)
    assert r.condition[0] > 1e5
    mpmath.mp.dps = 30
    mp = mpmath.mpf
    B = mp_force_matrix(mpmath, machine, pose) ** -1
    D = mpmath.diag([mp(1) / mp(leg.drive.stiffness) for leg in machine.legs])
    C_ref = np.array((B.T * D * B).tolist(), dtype=float)
    C = r.compliance[0].astype(float)
    assert np.abs(C - C_ref).max() <= 1e-12 * np.abs(C_ref).max()


def mp_force_matrix(mpmath, machine, pose):
    """A of W = A F (columns -[u_k; r_k x u_k]) in mpmath at the working precision, from the
    double-precision geometry and pose -- an independent 30-digit reference."""
    mp = mpmath.mpf
    R = _mp_rotation(mpmath, [mp(float(v)) for v in pose[3:]])
    P = mpmath.matrix([mp(float(v)) for v in pose[:3]])
    A = mpmath.matrix(6, 6)
    for k, leg in enumerate(machine.legs):
        p = R * mpmath.matrix([mp(v) for v in machine.platform[leg.platform_point]])
        u = mpmath.matrix([mp(v) for v in leg.base]) - (P + p)
        u = u / mpmath.norm(u)
        m = [p[1] * u[2] - p[2] * u[1], p[2] * u[0] - p[0] * u[2], p[0] * u[1] - p[1] * u[0]]
        for i in range(3):
            A[i, k], A[3 + i, k] = -u[i], -m[i]
    return A


def _mp_rotation(mpmath, angles):
    rx, ry, rz = angles
    Rx = mpmath.matrix([[1, 0, 0], [0, mpmath.cos(rx), -mpmath.sin(rx)], [0, mpmath.sin(rx), mpmath.cos(rx)]])
    Ry = mpmath.matrix([[mpmath.cos(ry), 0, mpmath.sin(ry)], [0, 1, 0], [-mpmath.sin(ry), 0, mpmath.cos(ry)]])
    Rz = mpmath.matrix([[mpmath.cos(rz), -mpmath.sin(rz), 0], [mpmath.sin(rz), mpmath.cos(rz), 0], [0, 0, 1]])
    return Rz * Ry * Rx
