"""Mass and natural frequencies of frames, against closed forms (Euler-Bernoulli beams:
cantilever beta_n L = 1.8751, 4.6941, 7.8548; simply supported n pi; a two-mass spring chain),
Kirchhoff's wedge (its Bessel-function solution and the coefficient 5.315 of Timoshenko, Young
& Weaver, Vibration Problems in Engineering, 1974),
the static solver (Rayleigh quotient), and OpenSeesPy ``eigen`` on random frames."""
from __future__ import annotations

import math

import numpy as np
import pytest

from benchmarks.opensees_model import quiet_exit
from fem import FrameModel, ModelError, Section

E, A, I, L, RHO = 2e11, 1e-3, 1e-6, 2.0, 7850.0
BETA_CANTILEVER = np.array([1.8751040687, 4.6940911330, 7.8547574382])


def beam_frequency(beta_L, length=L):
    return beta_L**2 / (2 * math.pi * length**2) * math.sqrt(E * I / (RHO * A))


def cantilever(n, mass="consistent", modes=3):
    m = FrameModel()
    a, b = m.add_node(0, 0), m.add_node(L, 0)
    m.add_member(a, b, Section(E=E, A=A, I=I, rho=RHO), n)
    m.fix(a)
    return m.modal(modes, mass=mass)


def bending(md, count=3):
    """The bending modes (effective mass along z, or none along y: the axial modes move in y)."""
    keep = [k for k in range(len(md.frequencies)) if md.effective_mass[k, 0] < 1e-9 * md.total_mass[0]]
    return md.frequencies[keep][:count]


def test_cantilever_frequencies_converge_from_above_at_order_four():
    errors = []
    for n in (4, 8, 16):
        f = bending(cantilever(n, modes=5))
        errors.append((f - beam_frequency(BETA_CANTILEVER)) / beam_frequency(BETA_CANTILEVER))
    errors = np.array(errors)
    assert np.all(errors > 0)                                    # consistent mass: from above
    assert np.all(errors[-1] < 5e-5)
    order = np.log2(errors[1] / errors[2])
    assert np.all((order > 3.6) & (order < 4.4)), order          # h^4 for cubic elements


def test_lumped_mass_converges_from_below():
    f = bending(cantilever(32, mass="lumped", modes=5))
    err = (f - beam_frequency(BETA_CANTILEVER)) / beam_frequency(BETA_CANTILEVER)
    assert np.all(err < 0) and np.all(np.abs(err) < 3e-3)


def test_simply_supported_beam():
    m = FrameModel()
    a, b = m.add_node(0, 0), m.add_node(L, 0)
    m.add_member(a, b, Section(E=E, A=A, I=I, rho=RHO), 32)
    m.fix(a, ("uy", "uz"))
    m.fix(b, ("uz",))
    f = bending(m.modal(5))
    ref = beam_frequency(np.pi * np.arange(1, 4))
    assert f == pytest.approx(ref, rel=1e-5)


def test_two_mass_spring_chain():
    """ground -k1- m1 -k2- m2 along y: omega^2 the eigenvalues of [[k1+k2, -k2], [-k2, k2]] / m."""
    k1, k2, m1, m2 = 3e5, 1e5, 2.0, 5.0
    m = FrameModel()
    n1, n2 = m.add_node(0.0, 0.0), m.add_node(1.0, 0.0)
    for n in (n1, n2):
        m.fix(n, ("uz", "rx"))
    m.add_ground_spring(n1, k1, (1, 0))
    m.add_spring(n1, n2, k2, (1, 0))
    m.add_mass(n1, m1)
    m.add_mass(n2, m2)
    md = m.modal(2)
    Kc = np.array([[k1 + k2, -k2], [-k2, k2]])
    Mc = np.diag([m1, m2])
    w2 = np.sort(np.linalg.eigvals(np.linalg.solve(Mc, Kc)).real)
    assert md.omega**2 == pytest.approx(w2, rel=1e-12)
    assert md.effective_mass[:, 0].sum() == pytest.approx(m1 + m2, rel=1e-12)


def test_wedge_cantilever_against_kirchhoffs_bessel_solution():
    """Kirchhoff's wedge: constant width, depth tapering linearly to the free end, A ~ xi,
    I ~ xi^3 (xi from the tip over L).  (xi^3 w'')'' = k^4 xi w has the solutions
    w = xi^-1/2 Z_1(2 k sqrt(xi)) (checked below), J_1 and I_1 regular at the tip; the clamp at
    xi = 1 gives J_1(z) I_2(z) + I_1(z) J_2(z) = 0, z = 2 k, omega = k^2 sqrt(E I0 / (rho A0 L^4)):
    k^2 = 5.315 for the first mode, the coefficient Timoshenko, Young & Weaver print (Vibration
    Problems in Engineering, 4th ed., 1974, Sec. 5.13).  The FE wedge stops at 1e-2 and 1e-3 of
    the root depth; its frequency approaches the sharp wedge's linearly in that ratio."""
    from scipy.optimize import brentq
    from scipy.special import iv, jv

    det = lambda z: jv(1, z) * iv(2, z) + iv(1, z) * jv(2, z)
    z = 0.5
    while det(z) * det(z + 0.01) > 0:
        z += 0.01
    k2 = (brentq(det, z, z + 0.01, xtol=1e-14) / 2) ** 2
    assert k2 == pytest.approx(5.315, abs=5e-4)
    scale = math.sqrt(E * I / (RHO * A * L**4)) / (2 * math.pi)
    errors = []
    for eps in (1e-2, 1e-3):
        m = FrameModel()
        a, b = m.add_node(0, 0), m.add_node(L, 0)
        law = lambda xi, eps=eps: I * ((1 - xi) + eps * xi) ** 3
        m.add_member(a, b, Section(E=E, A=(A, eps * A), I=law, rho=RHO), 40)
        m.fix(a)
        errors.append(abs(bending(m.modal(3), 1)[0] / (k2 * scale) - 1))
    assert errors[1] < 3e-3
    assert 5 < errors[0] / errors[1] < 20


def test_wedge_bessel_functions_solve_the_wedge_equation():
    mp = pytest.importorskip("mpmath")
    k = mp.mpf("1.7")
    for Z in (mp.besselj, mp.besseli):
        w = lambda x, Z=Z: x ** mp.mpf(-0.5) * Z(1, 2 * k * mp.sqrt(x))
        g = lambda x, w=w: x**3 * mp.diff(w, x, 2)
        for x0 in (mp.mpf("0.4"), mp.mpf("0.7")):
            assert float(mp.diff(g, x0, 2) / (x0 * w(x0))) == pytest.approx(float(k**4), rel=1e-10)


def test_rayleigh_quotient_with_the_static_solver():
    """A frame loaded by the inertia of its mode, M phi, deflects by phi / omega^2 (static solve)."""
    from fem.modal import mass_matrix

    m = FrameModel()
    a, b, c = m.add_node(0, 0), m.add_node(0, 1.5), m.add_node(2.0, 1.5)
    s = Section(E=E, A=A, I=I, rho=RHO)
    m.add_member(a, b, s, 4)
    m.add_member(b, c, s, 4)
    m.fix(a)
    m.add_mass(c, 20.0, 0.5)
    md = m.modal(3)
    M = mass_matrix(m)
    for k in range(3):
        phi = md.shapes[k].ravel()
        u = m.solve((M @ phi)[:, None]).u[0].ravel()
        assert u == pytest.approx(phi / md.omega[k] ** 2, rel=1e-8, abs=1e-12 * np.abs(phi).max() / md.omega[k] ** 2)


def test_masses_on_rigid_link_slaves_are_kept():
    """A massless cantilever carrying a rigid body (m, J about its own centre) at d beyond the tip
    along the beam, on a rigid link: the tip's stiffness EI/L^3 [[12, -6L], [-6L, 4L^2]] and the
    body's mass [[m, m d], [m d, J + m d^2]] (v_body = v + d theta) in closed form; the axial mode
    EA / (m L).  A body at zero offset on a link is the same as at the tip."""
    mass, J, d = 15.0, 0.2, 0.3
    m = FrameModel()
    a, b = m.add_node(0, 0), m.add_node(L, 0)
    m.add_beam(a, b, Section(E=E, A=A, I=I))
    m.fix(a)
    body = m.add_node(L + d, 0.0)
    m.rigid_link(b, body)
    m.add_mass(body, mass, J)
    f = np.sort(m.modal(3).omega)
    K = E * I / L**3 * np.array([[12, -6 * L], [-6 * L, 4 * L**2]])
    Mb = np.array([[mass, mass * d], [mass * d, J + mass * d**2]])
    bend = np.sort(np.linalg.eigvals(np.linalg.solve(Mb, K)).real)
    expected = np.sort(np.concatenate([np.sqrt(bend), [math.sqrt(E * A / (mass * L))]]))
    assert f == pytest.approx(expected, rel=1e-10)
    m2 = FrameModel()
    a, b = m2.add_node(0, 0), m2.add_node(L, 0)
    m2.add_beam(a, b, Section(E=E, A=A, I=I))
    m2.fix(a)
    m2.add_mass(b, mass, J)
    m3 = FrameModel()
    a, b = m3.add_node(0, 0), m3.add_node(L, 0)
    m3.add_beam(a, b, Section(E=E, A=A, I=I))
    m3.fix(a)
    on_link = m3.add_node(L, 0)
    m3.rigid_link(b, on_link)
    m3.add_mass(on_link, mass, J)
    assert m3.modal(3).frequencies == pytest.approx(m2.modal(3).frequencies, rel=1e-12)


def test_modal_refusals_and_vtk_series(tmp_path):
    m = FrameModel()
    a, b = m.add_node(0, 0), m.add_node(L, 0)
    m.add_member(a, b, Section(E=E, A=A, I=I), 2)
    m.fix(a)
    with pytest.raises(ModelError, match="the model has no mass"):
        m.modal(2)
    m.add_mass(b, 3.0)
    with pytest.raises(ModelError, match="3 modes asked, but only 2 DOFs carry mass"):
        m.modal(3)
    md = m.modal(2)  # the rotations are massless: condensed
    k_tip = 3 * E * I / L**3
    assert md.omega[0] ** 2 == pytest.approx(k_tip / 3.0, rel=1e-12)
    files = md.write_vtk(tmp_path, "tip")
    assert (tmp_path / "tip.pvd").exists() and (tmp_path / "tip_mode_01.vtu").exists()
    assert "frequency_Hz" in (tmp_path / "tip_mode_01.vtu").read_text()
    assert len(files) == 3


def test_random_frames_against_opensees_eigen():
    """Random two-bay portal frames with masses: the lowest frequencies of OpenSeesPy (elastic
    beam-columns, lumped nodal masses at the nodes, no element mass) against ours with the same
    point masses and massless beams."""
    ops = pytest.importorskip("openseespy.opensees")
    quiet_exit()  # OpenSees' exit line (benchmarks.opensees_model)
    rng = np.random.default_rng(4)
    for trial in range(5):
        H, W = rng.uniform(1.0, 3.0), rng.uniform(1.5, 4.0)
        coords = [(0, 0), (W, 0), (2 * W, 0), (0, H), (W, H * rng.uniform(0.8, 1.2)), (2 * W, H)]
        members = [(0, 3), (1, 4), (2, 5), (3, 4), (4, 5)]
        sections = [(rng.uniform(1e-3, 5e-3), rng.uniform(1e-6, 2e-5)) for _ in members]
        masses = {3: rng.uniform(50, 200), 4: rng.uniform(50, 200), 5: rng.uniform(50, 200)}
        m = FrameModel()
        for y, z in coords:
            m.add_node(y, z)
        for (i, j), (a_, i_) in zip(members, sections):
            m.add_beam(i, j, Section(E=E, A=a_, I=i_))
        for n in (0, 1, 2):
            m.fix(n)
        for n, mass in masses.items():
            m.add_mass(n, mass)
        ours = m.modal(3).frequencies
        ops.wipe()
        ops.model("basic", "-ndm", 2, "-ndf", 3)
        for k, (y, z) in enumerate(coords):
            ops.node(k + 1, float(y), float(z))
        for n in (0, 1, 2):
            ops.fix(n + 1, 1, 1, 1)
        for n, mass in masses.items():
            ops.mass(n + 1, mass, mass, 0.0)
        ops.geomTransf("Linear", 1)
        for e, ((i, j), (a_, i_)) in enumerate(zip(members, sections)):
            ops.element("elasticBeamColumn", e + 1, i + 1, j + 1, a_, E, i_, 1)
        lam = np.array(ops.eigen("-fullGenLapack", 3))
        theirs = np.sqrt(lam) / (2 * math.pi)
        ops.wipe()
        assert ours == pytest.approx(theirs, rel=1e-8), trial


def test_frames_with_element_mass_links_and_springs_against_opensees_eigen():
    """Consistent element mass (OpenSees elasticBeamColumn -mass -cMass), a rigid arm (rigidLink
    beam) and a ground spring (zeroLength): the masses on master nodes (OpenSees drops masses on
    rigid-link slaves, its issue #1443)."""
    ops = pytest.importorskip("openseespy.opensees")
    quiet_exit()  # OpenSees' exit line (benchmarks.opensees_model)
    rng = np.random.default_rng(12)
    for trial in range(3):
        H, W = rng.uniform(1.0, 2.5), rng.uniform(1.5, 3.0)
        a_, i_, rho = rng.uniform(1e-3, 4e-3), rng.uniform(2e-6, 2e-5), 7850.0
        k = rng.uniform(1e6, 1e7)
        m = FrameModel()
        n0, n1, n2, n3 = m.add_node(0, 0), m.add_node(W, 0), m.add_node(0, H), m.add_node(W, H)
        arm = m.add_node(W + 0.4, H + 0.2)
        s = Section(E=E, A=a_, I=i_, rho=rho)
        for i, j in ((n0, n2), (n1, n3), (n2, n3)):
            m.add_beam(i, j, s)
        m.fix(n0)
        m.fix(n1)
        m.rigid_link(n3, arm)
        m.add_ground_spring(n2, k, (1.0, 0.0))
        m.add_mass(n3, 80.0, 2.0)
        ours = m.modal(4).frequencies
        ops.wipe()
        ops.model("basic", "-ndm", 2, "-ndf", 3)
        for tag, (y, z) in enumerate(((0, 0), (W, 0), (0, H), (W, H), (W + 0.4, H + 0.2), (-1.0, H)), start=1):
            ops.node(tag, float(y), float(z))
        ops.fix(1, 1, 1, 1)
        ops.fix(2, 1, 1, 1)
        ops.fix(6, 1, 1, 1)
        ops.geomTransf("Linear", 1)
        for e, (i, j) in enumerate(((1, 3), (2, 4), (3, 4)), start=1):
            ops.element("elasticBeamColumn", e, i, j, a_, E, i_, 1, "-mass", rho * a_, "-cMass")
        ops.rigidLink("beam", 4, 5)
        ops.uniaxialMaterial("Elastic", 1, k)
        ops.element("zeroLength", 10, 6, 3, "-mat", 1, "-dir", 1)
        ops.mass(4, 80.0, 80.0, 2.0)
        ops.constraints("Transformation")
        lam = np.array(ops.eigen("-fullGenLapack", 4))
        theirs = np.sqrt(lam) / (2 * math.pi)
        ops.wipe()
        assert ours == pytest.approx(theirs, rel=1e-7), trial
