"""Linearized buckling of Euler columns in the plane and in space, and the geometric stiffness
kernels it rests on.

Sources: the Euler loads pi^2 EI / (K L)^2 with K = 1 (pinned-pinned), 2 (fixed-free), 0.5
(fixed-fixed) and, fixed-pinned, (kL)^2 EI / L^2 with kL the first root of tan(kL) = kL
(4.493409457909064..., 20.1907 EI / L^2 = 2.0457 pi^2 EI / L^2) -- Timoshenko & Gere, *Theory of
Elastic Stability*, 2nd ed. (1961), ch. 2.  The kernel: Przemieniecki, *Theory of Matrix
Structural Analysis* (1968), ch. 15 (Euler-Bernoulli and shear-deformable),
checked here against N int N'^T N' ds of the shape functions, integrated numerically.  Mesh
convergence: the consistent (cubic) K_G converges as h^4 on a prismatic column (measured: the
error falls by 16.0 per halving of h, pinned-pinned from 2 to 16 elements).
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from fem import FrameModel, ModelError, Section, SpaceFrameModel, SpaceSection, MechanismError
from fem.geometric import beam_geometric_local, bending_geometric, chord_geometric
from fem.space.geometric import beam_geometric_local as space_geometric_local

E, G, L = 2.0e11, 8.0e10, 2.0
I = 1.0e-6
KL_FIXED_PINNED = brentq(lambda x: np.tan(x) - x, 4.0, 4.6)     # 4.493409457909064
EULER = {"pinned-pinned": np.pi**2, "fixed-free": np.pi**2 / 4, "fixed-pinned": KL_FIXED_PINNED**2,
         "fixed-fixed": 4 * np.pi**2}
"""P_cr L^2 / (E I) of each column."""


def plane_column(bc: str, n: int, I_=I) -> FrameModel:
    m = FrameModel()
    a, b = m.add_node(0.0, 0.0), m.add_node(0.0, L)
    m.add_member(a, b, Section(E=E, A=1e-3, I=I_), n_elements=n)
    base = ["uy", "uz"] if bc == "pinned-pinned" else None
    m.fix(a, base)
    top = {"pinned-pinned": ["uy"], "fixed-free": None, "fixed-pinned": ["uy"], "fixed-fixed": ["uy", "rx"]}[bc]
    if top:
        m.fix(b, top)
    m.add_load(b, fz=-1.0)
    return m


@pytest.mark.parametrize("bc", list(EULER))
def test_plane_euler_columns_converge_as_h4_to_the_euler_load(bc):
    errors = []
    for n in (4, 8, 16):
        factor = plane_column(bc, n).buckling(1).load_factors[0]
        errors.append(factor / (EULER[bc] * E * I / L**2) - 1.0)
    assert all(e > 0 for e in errors)      # the consistent K_G is an upper bound (Rayleigh-Ritz)
    assert errors[2] < 2e-4
    assert errors[0] / errors[1] > 12.0 and errors[1] / errors[2] > 12.0   # h^4: 16 per halving


def space_column(bc: str, n: int, Iy: float, Iz: float) -> SpaceFrameModel:
    m = SpaceFrameModel()
    a, b = m.add_node(0.0, 0.0, 0.0), m.add_node(0.0, 0.0, L)
    m.add_member(a, b, SpaceSection(E=E, G=G, A=1e-3, Iy=Iy, Iz=Iz, J=2e-6), n_elements=n, vecxz=(1.0, 0.0, 0.0))
    m.fix(a, ["ux", "uy", "uz", "rz"] if bc == "pinned-pinned" else None)
    top = {"pinned-pinned": ["ux", "uy"], "fixed-free": None, "fixed-pinned": ["ux", "uy"],
           "fixed-fixed": ["ux", "uy", "rx", "ry"]}[bc]
    if top:
        m.fix(b, top)
    m.add_load(b, fz=-1.0)
    return m


@pytest.mark.parametrize("bc", list(EULER))
def test_space_euler_columns_buckle_in_both_planes(bc):
    """Iz = 1.5 Iy: the lowest two modes are the Euler loads of the two bending planes, each in its
    own plane (local z = global x: bending about local y moves x)."""
    Iy, Iz = 1e-6, 1.5e-6
    result = space_column(bc, 16, Iy, Iz).buckling(2)
    ref = EULER[bc] * E * np.array([Iy, Iz]) / L**2
    assert np.allclose(result.load_factors, ref, rtol=5e-5)
    shapes = result.normalized()
    assert np.abs(shapes[0, :, 1]).max() < 1e-9 and np.abs(shapes[0, :, 0]).max() == pytest.approx(1.0)
    assert np.abs(shapes[1, :, 0]).max() < 1e-9 and np.abs(shapes[1, :, 1]).max() == pytest.approx(1.0)
    errors = [space_column(bc, n, Iy, Iz).buckling(1).load_factors[0] / ref[0] - 1 for n in (4, 8)]
    assert errors[0] / errors[1] > 12.0


def test_bending_kernel_is_przemienieckis_literal_matrix():
    """Przemieniecki ch. 15: N / L [[6/5, L/10, -6/5, L/10], [., 2L^2/15, -L/10, -L^2/30], ...]."""
    N, Le = -3.0, 0.7
    literal = N / Le * np.array([[6 / 5, Le / 10, -6 / 5, Le / 10], [Le / 10, 2 * Le**2 / 15, -Le / 10, -Le**2 / 30],
                                 [-6 / 5, -Le / 10, 6 / 5, -Le / 10], [Le / 10, -Le**2 / 30, -Le / 10, 2 * Le**2 / 15]])
    assert np.allclose(bending_geometric(np.array([Le]), np.array([N]))[0], literal, rtol=1e-15, atol=0)


@pytest.mark.parametrize("phi", [0.0, 0.05, 0.7])
def test_bending_kernel_is_the_consistent_matrix_of_the_shear_deformable_shapes(phi):
    """N int_0^L N'^T N' ds of the interdependent shapes of a Timoshenko beam (Przemieniecki
    1968 ch. 15; Reddy 1997), integrated by 8-point Gauss-Legendre (exact: degree 4)."""
    N, Le = 2.5, 1.3
    x, w = np.polynomial.legendre.leggauss(8)
    t, w = (x + 1) / 2, w / 2
    dN = np.stack([(-6 * t + 6 * t**2 - phi) / Le, 1 - 4 * t + 3 * t**2 + phi * (1 - 2 * t) / 2,
                   (6 * t - 6 * t**2 + phi) / Le, -2 * t + 3 * t**2 - phi * (1 - 2 * t) / 2]) / (1 + phi)
    consistent = N * Le * np.einsum("aq,bq,q->ab", dN, dN, w)
    assert np.allclose(bending_geometric(np.array([Le]), np.array([N]), np.array([phi]))[0], consistent,
                       rtol=1e-13, atol=0)


def test_kernels_are_symmetric_and_free_of_rigid_translation():
    """K_G r = 0 for a rigid translation r; K_G is symmetric, plane and space."""
    rng = np.random.default_rng(1)
    Lr, N = rng.uniform(0.5, 2, 5), rng.normal(size=5)
    plane = beam_geometric_local(Lr, N, rng.uniform(0, 1, 5))
    space = space_geometric_local(Lr, N, rng.uniform(0, 1, 5), rng.uniform(0, 1, 5))
    for K, r in ((plane, np.array([0, 1, 0, 0, 1, 0.0])), (space, np.r_[0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0.0])):
        assert np.allclose(K, np.swapaxes(K, 1, 2), rtol=0, atol=1e-15)
        assert np.abs(K @ r).max() < 1e-14
    chord = chord_geometric(np.array([4.0]), np.array([[3.0, 4.0, 0.0]]))[0]
    assert np.allclose(chord[:3, :3], 4.0 / 5.0 * (np.eye(3) - np.outer([0.6, 0.8, 0], [0.6, 0.8, 0])))


def test_timoshenko_column_converges_as_h2_to_engessers_load():
    """Pinned-pinned with a shear area: P_E / (1 + P_E / (G A_s)) (Engesser 1891; Timoshenko &
    Gere 1961 ch. 2, the effect of the shearing force) -- the load the consistent K_G of the shear-deformable shapes converges to
    (measured: the error falls by 4 per halving of h; Haringx's formula is 1 % below)."""
    As = 2e-4
    PE = np.pi**2 * E * I / 1.0**2
    engesser = PE / (1 + PE / (G * As))
    errors = []
    for n in (8, 16):
        m = FrameModel()
        a, b = m.add_node(0.0, 0.0), m.add_node(0.0, 1.0)
        m.add_member(a, b, Section(E=E, A=1e-3, I=I, As=As, G=G), n_elements=n)
        m.fix(a, ["uy", "uz"])
        m.fix(b, ["uy"])
        m.add_load(b, fz=-1.0)
        errors.append(m.buckling(1).load_factors[0] / engesser - 1)
    assert 0 < errors[1] < 5e-4 and 3.5 < errors[0] / errors[1] < 4.5


def test_a_spring_chord_and_a_bar_released_at_both_ends_buckle_at_k_L_over_P():
    """A vertical bar (or a spring along it) of length L under P, its top held sideways by a
    ground spring k: it buckles when k = P / L (the chord's N / L (I - e e^T); hand calculation)."""
    k, P = 5.0e4, 1.0e3
    for kind in ("bar", "spring"):
        m = FrameModel()
        a, b = m.add_node(0.0, 0.0), m.add_node(0.0, L)
        m.fix(a)
        if kind == "bar":
            beam = m.add_beam(a, b, Section(E=E, A=1e-3, I=I))
            m.release(beam, "i")
            m.release(beam, "j")
        else:
            m.add_spring(a, b, 1e9, direction=(0.0, 1.0))
            m.fix(b, ["rx"])
        m.add_ground_spring(b, k, direction=(1.0, 0.0))
        m.add_load(b, fz=-P)
        assert m.buckling(1).load_factors[0] == pytest.approx(k * L / P, rel=1e-9)


def test_plane_frames_built_in_space_buckle_at_the_plane_factors():
    """The plane solver's random frames in the plane x = 0 (tests/test_space_plane_in_space.py's
    construction): the same load factors to 1e-10 (measured: at most 6e-12 over seeds 0-5)."""
    from test_space_plane_in_space import in_space, random_plane_frame

    checked = 0
    for seed in range(4):
        plane = random_plane_frame(np.random.default_rng(seed))
        try:
            p = plane.buckling(3)
        except ModelError:
            continue
        s = in_space(plane).buckling(3)
        assert np.allclose(s.load_factors, p.load_factors, rtol=1e-10, atol=0)
        checked += 1
    assert checked >= 3


def test_a_load_case_in_tension_is_refused_by_name():
    m = plane_column("fixed-free", 2)
    m.add_load(1, fz=2.0)   # the top now pulled: tension in the column
    with pytest.raises(ModelError, match="load case 0 puts no member in compression"):
        m.buckling()
    with pytest.raises(ModelError, match="load case 3 does not exist"):
        m.buckling(load_case=3)
    s = space_column("fixed-free", 2, 1e-6, 2e-6)
    s.add_load(1, fz=2.0)
    with pytest.raises(ModelError, match="load case 0 puts no member in compression"):
        s.buckling()


def test_a_mechanism_is_refused_as_the_solve_refuses_it():
    m = FrameModel()
    a, b = m.add_node(0.0, 0.0), m.add_node(0.0, L)
    m.add_beam(a, b, Section(E=E, A=1e-3, I=I))
    m.fix(a, ["uy", "uz"])
    m.add_load(b, fz=-1.0)
    with pytest.raises(MechanismError, match="mechanism"):
        m.buckling()


def test_buckling_modes_write_a_vtk_series(tmp_path):
    from fem.vtk import read_field_data

    result = space_column("fixed-free", 4, 1e-6, 3e-6).buckling(2)
    written = result.write_vtk(tmp_path)
    assert [p.name for p in written] == ["buckling_mode_01.vtu", "buckling_mode_02.vtu", "buckling.pvd"]
    assert read_field_data(written[1])["load_factor"] == pytest.approx(result.load_factors[1])
    plane = plane_column("fixed-free", 4).buckling(1).write_vtk(tmp_path / "plane", stem="column")
    assert plane[-1].name == "column.pvd"


def bar_pair(k: float = 5.0e4, P: float = 1.0e3, T: float = 2.0e3) -> FrameModel:
    """Two bars (both ends released) standing on pins, their tops held sideways by ground
    springs k: the first pushed by P (buckles at lambda = k L / P), the second pulled by T (it
    would buckle under the reversed load, lambda = -k L / T)."""
    m = FrameModel()
    for x, fz in ((0.0, -P), (1.0, T)):
        a, b = m.add_node(x, 0.0), m.add_node(x, L)
        beam = m.add_beam(a, b, Section(E=E, A=1e-3, I=I))
        m.release(beam, "i")
        m.release(beam, "j")
        m.fix(a)
        m.add_ground_spring(b, k, direction=(1.0, 0.0))
        m.add_load(b, fz=fz)
    return m


def test_positive_factors_come_first_then_the_reversed_load_with_a_note():
    result = bar_pair().buckling(3)
    assert result.load_factors[:2] == pytest.approx([5.0e4 * L / 1.0e3, -5.0e4 * L / 2.0e3], rel=1e-9)
    assert len(result.load_factors) == 2
    assert "1 positive load factor(s) of the 3 asked" in result.note and "loads reversed" in result.note


def test_the_sparse_eigen_solver_gives_the_dense_factors(monkeypatch):
    """Beyond fem.modal.DENSE_LIMIT reduced DOFs the factors come from scipy's eigsh with K as
    the inner product: the same as the dense solve (here the limit lowered to force it)."""
    import fem.modal

    dense = plane_column("fixed-pinned", 8).buckling(3).load_factors
    pair = bar_pair().buckling(2).load_factors
    monkeypatch.setattr(fem.modal, "DENSE_LIMIT", 2)
    assert plane_column("fixed-pinned", 8).buckling(3).load_factors == pytest.approx(dense, rel=1e-10)
    assert bar_pair().buckling(1).load_factors == pytest.approx(pair[:1], rel=1e-10)


def test_a_space_bar_released_at_both_ends_buckles_at_its_chord_load():
    """A vertical space beam released in both bending planes at both ends (and its twist at one),
    its top held sideways by ground springs kx and ky: lambda = k L / P in each direction."""
    kx, ky, P = 3.0e4, 5.0e4, 1.0e3
    m = SpaceFrameModel()
    a, b = m.add_node(0.0, 0.0, 0.0), m.add_node(0.0, 0.0, L)
    beam = m.add_beam(a, b, SpaceSection(E=E, G=G, A=1e-3, Iy=1e-6, Iz=2e-6, J=1e-6), vecxz=(1.0, 0.0, 0.0))
    m.release(beam, "i", ("rx", "ry", "rz"))
    m.release(beam, "j", ("ry", "rz"))
    m.fix(a)
    m.fix(b, ["rx", "ry", "rz"])
    m.add_spring(b, None, kx, direction=(1.0, 0.0, 0.0))
    m.add_spring(b, None, ky, direction=(0.0, 1.0, 0.0))
    m.add_load(b, fz=-P)
    assert m.buckling(2).load_factors == pytest.approx([kx * L / P, ky * L / P], rel=1e-9)
