"""The section constants of the shapes a designer types (fem.shapes) against hand closed forms,
Timoshenko & Goodier's torsion table, Cowper's (1966) shear coefficients, and -- where it
installs -- sectionproperties' finite-element section analysis (a test-only dependency).

Local axes: b along y, h along z; Iy = int z^2 dA (b h^3 / 12 for the rectangle).
"""
from __future__ import annotations

import dataclasses
import math

import mpmath as mp
import pytest

from fem import FrameModel, ModelError
from fem.shapes import (circle, i_section, plane_section, rectangle, rectangle_torsion_constant, rectangular_tube,
                        section_properties, shape_from_mapping, tube)

PI = math.pi


# --- hand closed forms --------------------------------------------------------------------------

def test_circle_by_hand():
    """d = 0.05: A = pi d^2 / 4 = 1.963495e-3 m^2, I = pi d^4 / 64 = 3.067962e-7 m^4,
    J = 2 I (polar moment; exact for a circle), c = d / 2."""
    p = circle(0.05)
    assert p.A == pytest.approx(1.9634954084936207e-3, rel=1e-14, abs=0)
    assert (p.Iy, p.Iz) == pytest.approx((3.0679615757712823e-7,) * 2, rel=1e-14, abs=0)
    assert p.J == pytest.approx(6.1359231515425646e-7, rel=1e-14, abs=0)
    assert (p.cy, p.cz) == (0.025, 0.025)


def test_tube_by_hand_and_torsion_constant():
    """d = 0.05, t = 0.004, d_i = 0.042: A = pi (d^2 - d_i^2) / 4 = pi 0.000736 / 4,
    I = pi (d^4 - d_i^4) / 64 = pi 3.138304e-6 / 64, J = pi (D^4 - d^4) / 32 = 2 I."""
    p = tube(0.05, 0.004)
    assert p.A == pytest.approx(PI * (0.05**2 - 0.042**2) / 4, rel=1e-13, abs=0)
    assert p.A == pytest.approx(PI * 0.000736 / 4, rel=1e-13, abs=0)
    assert p.Iy == p.Iz == pytest.approx(PI * 3.138304e-6 / 64, rel=1e-13, abs=0)
    assert p.J == pytest.approx(PI * (0.05**4 - 0.042**4) / 32, rel=1e-13, abs=0)
    assert (p.cy, p.cz) == (0.025, 0.025)


def test_thin_tube_torsion_tends_to_bredt():
    """A thin tube of mean radius r: J -> 2 pi r^3 t (Bredt: 4 A_m^2 t / (2 pi r)), with the
    relative error (t / 2r)^2 of the exact pi (D^4 - d^4) / 32 = 2 pi r^3 t (1 + (t / 2r)^2)."""
    d, t = 0.1, 1e-4
    r = (d - t) / 2
    assert tube(d, t).J == pytest.approx(2 * PI * r**3 * t * (1 + (t / (2 * r)) ** 2), rel=1e-12, abs=0)


def test_rectangle_by_hand_with_b_along_y_and_h_along_z():
    """b = 0.02 (y), h = 0.05 (z): A = 1e-3 m^2, Iy = b h^3 / 12 = 2.083333e-7 m^4,
    Iz = h b^3 / 12 = 3.333333e-8 m^4, cy = 0.01, cz = 0.025."""
    p = rectangle(0.02, 0.05)
    assert p.A == pytest.approx(1e-3, rel=1e-14, abs=0)
    assert p.Iy == pytest.approx(0.02 * 0.05**3 / 12, rel=1e-14, abs=0)
    assert p.Iz == pytest.approx(0.05 * 0.02**3 / 12, rel=1e-14, abs=0)
    assert p.Iy > p.Iz
    assert (p.cy, p.cz) == (0.01, 0.025)


def test_rectangular_tube_by_hand_as_four_rectangles():
    """b = 0.1, h = 0.15, t = 0.005, built from two flanges b x t at z = +-(h - t) / 2 and two
    webs t x (h - 2t) at y = +-(b - t) / 2 (parallel-axis theorem); Bredt's thin-walled
    J = 4 A_m^2 t / s with A_m = 0.095 * 0.145, s = 2 (0.095 + 0.145)."""
    b, h, t = 0.1, 0.15, 0.005
    hw = h - 2 * t
    A = 2 * b * t + 2 * t * hw
    Iy = 2 * (b * t**3 / 12 + b * t * ((h - t) / 2) ** 2) + 2 * t * hw**3 / 12
    Iz = 2 * t * b**3 / 12 + 2 * (hw * t**3 / 12 + hw * t * ((b - t) / 2) ** 2)
    p = rectangular_tube(b, h, t)
    assert (p.A, p.Iy, p.Iz) == pytest.approx((A, Iy, Iz), rel=1e-13, abs=0)
    assert p.J == pytest.approx(4 * (0.095 * 0.145) ** 2 * t / (2 * (0.095 + 0.145)), rel=1e-13, abs=0)
    assert (p.cy, p.cz) == (0.05, 0.075)
    assert p.torsion == "thin-walled closed (Bredt)"


def test_i_section_by_hand_as_three_rectangles():
    """b = 0.1, h = 0.2, tf = 0.01, tw = 0.006: flanges b x tf at z = +-(h - tf) / 2, web
    tw x (h - 2 tf); A = 2e-3 + 1.08e-3 = 3.08e-3 m^2, Iy = 2 (b tf^3 / 12 + b tf 0.095^2)
    + tw 0.18^3 / 12 = 2.098267e-5 m^4, Iz = 2 tf b^3 / 12 + 0.18 tw^3 / 12 = 1.669907e-6 m^4.
    J (AISC Design Guide 9, eq. 3.4, r = 0): 2 J1 + J2 + 2 alpha D^4 with
    J1 = b tf^3 (1/3 - 0.21 (tf/b)(1 - tf^4 / (12 b^4))), J2 = 0.18 tw^3 / 3,
    alpha = 0.15 * 0.006 / 0.01, D = (tf^2 + tw^2 / 4) / tf = 0.0109 m."""
    b, h, tf, tw = 0.1, 0.2, 0.01, 0.006
    p = i_section(b, h, tf, tw)
    assert p.A == pytest.approx(3.08e-3, rel=1e-13, abs=0)
    assert p.Iy == pytest.approx(2 * (b * tf**3 / 12 + b * tf * 0.095**2) + tw * 0.18**3 / 12, rel=1e-13, abs=0)
    assert p.Iz == pytest.approx(2 * tf * b**3 / 12 + 0.18 * tw**3 / 12, rel=1e-13, abs=0)
    J1 = b * tf**3 * (1 / 3 - 0.21 * 0.1 * (1 - 1e-4 / 12))
    assert p.J == pytest.approx(2 * J1 + 0.18 * tw**3 / 3 + 2 * 0.09 * 0.0109**4, rel=1e-12, abs=0)
    assert (p.Asy, p.Asz) == pytest.approx((5 / 3 * b * tf, 0.19 * tw), rel=1e-13, abs=0)
    assert (p.cy, p.cz) == (0.05, 0.1)


# --- torsion of the rectangle: Timoshenko & Goodier ---------------------------------------------

@pytest.mark.parametrize("ratio, k1", [(1.0, 0.141), (1.5, 0.196), (2.0, 0.229), (2.5, 0.249), (3.0, 0.263),
                                       (4.0, 0.281), (5.0, 0.291), (10.0, 0.312)])
def test_rectangle_torsion_matches_timoshenko_goodier_table(ratio, k1):
    """J = k1 a c^3 (a >= c): Timoshenko & Goodier, Theory of Elasticity (3rd ed.), sec. 109,
    table of k1 to three decimals; either side may be the long one."""
    c = 0.01
    assert rectangle_torsion_constant(ratio * c, c) / (ratio * c * c**3) == pytest.approx(k1, abs=5e-4)
    assert rectangle(c, ratio * c).J == rectangle(ratio * c, c).J


def test_rectangle_torsion_square_and_strip_limits():
    """Square: k1 = 0.1406 (T&G, eq. 172: 0.1406 a^4); a >> c: k1 -> 1/3 - 0.21 c / a (T&G eq. 170:
    (1/3)(1 - 0.630 c / a) to the exponentially small terms)."""
    assert rectangle_torsion_constant(1.0, 1.0) == pytest.approx(0.1406, abs=5e-5)
    for ratio in (10.0, 100.0, 1e6):
        k1 = rectangle_torsion_constant(ratio, 1.0) / ratio
        assert k1 == pytest.approx((1 - 192 / PI**5 * (31 / 32) * 1.0369277551433699 / ratio) / 3, rel=1e-14, abs=0)
    assert rectangle_torsion_constant(1e6, 1.0) / 1e6 == pytest.approx(1 / 3, rel=1e-6, abs=0)


@pytest.mark.parametrize("ratio", [1.0, 1.3, 2.0, 4.7, 10.0, 50.0])
def test_rectangle_torsion_series_to_machine_precision(ratio):
    """The series of T&G eq. 170 summed directly (tanh terms, mpmath at 40 digits, to n = 4001):
    the closed form's rearrangement agrees to rounding."""
    with mp.workdps(40):
        a, c = mp.mpf(ratio), mp.mpf(1)
        s = mp.fsum(mp.tanh(n * mp.pi * a / (2 * c)) / mp.mpf(n) ** 5 for n in range(1, 4002, 2))
        s += mp.zeta(5) * (1 - mp.mpf(2) ** -5) - mp.fsum(mp.mpf(n) ** -5 for n in range(1, 4002, 2))  # the tail (tanh = 1)
        J = a * c**3 / 3 * (1 - 192 / mp.pi**5 * (c / a) * s)
    assert rectangle_torsion_constant(ratio, 1.0) == pytest.approx(float(J), rel=4e-16, abs=0)


# --- Cowper's shear coefficients ----------------------------------------------------------------

@pytest.mark.parametrize("nu", [0.0, 0.3, 0.5])
def test_cowper_solid_shear_coefficients(nu):
    """Cowper (1966), Table 1: circle 6 (1 + nu) / (7 + 6 nu), rectangle 10 (1 + nu) / (12 + 11 nu),
    the same in both directions (at nu = 0: 6/7 and 5/6)."""
    c, r = circle(0.03, nu=nu), rectangle(0.02, 0.05, nu=nu)
    assert (c.Asy / c.A, c.Asz / c.A) == pytest.approx((6 * (1 + nu) / (7 + 6 * nu),) * 2, rel=1e-14, abs=0)
    assert (r.Asy / r.A, r.Asz / r.A) == pytest.approx((10 * (1 + nu) / (12 + 11 * nu),) * 2, rel=1e-14, abs=0)


@pytest.mark.parametrize("nu", [0.0, 0.3])
def test_cowper_thin_walled_limits(nu):
    """Cowper (1966), Table 1, the thin-walled entries the general formulas tend to: a thin
    round tube 2 (1 + nu) / (4 + 3 nu); a thin square box 20 (1 + nu) / (48 + 39 nu)."""
    p = tube(0.1, 1e-6, nu=nu)
    assert p.Asz / p.A == pytest.approx(2 * (1 + nu) / (4 + 3 * nu), rel=1e-6, abs=0)
    q = rectangular_tube(0.1, 0.1, 0.001, nu=nu)
    assert (q.Asy / q.A, q.Asz / q.A) == pytest.approx((20 * (1 + nu) / (48 + 39 * nu),) * 2, rel=1e-12, abs=0)


def test_box_shear_areas_swap_with_b_and_h():
    """A box turned a quarter turn (b and h swapped) swaps Iy and Iz, Asy and Asz, cy and cz."""
    p, q = rectangular_tube(0.1, 0.15, 0.005), rectangular_tube(0.15, 0.1, 0.005)
    assert (p.Iy, p.Asy, p.cy) == pytest.approx((q.Iz, q.Asz, q.cz), rel=1e-14, abs=0)
    assert p.Asz > p.Asy  # the webs (along h, the longer side) carry shear along z


# --- the API: names, mapping, the plane section -------------------------------------------------

def test_section_properties_and_case_mapping_agree_with_the_shape_functions():
    """section_properties(shape, **dims) and the case-file form {shape: ..., dims} give the
    functions' constants; H is the I."""
    assert section_properties("tube", d=0.05, t=0.004) == tube(0.05, 0.004)
    assert shape_from_mapping({"shape": "rectangular_tube", "b": 0.1, "h": 0.15, "t": 0.005}) == \
        rectangular_tube(0.1, 0.15, 0.005)
    assert section_properties("H", b=0.1, h=0.2, tf=0.01, tw=0.006) == i_section(0.1, 0.2, 0.01, 0.006)
    p = section_properties("circle", d=0.03, nu=0.0)
    assert p.nu == 0.0 and p.dims == (("d", 0.03),)
    assert set(p.space_kwargs()) == {"A", "Iy", "Iz", "J", "Asy", "Asz", "cy", "cz"}
    assert p.Ip == pytest.approx(p.J, rel=1e-15, abs=0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.A = 1.0


def test_plane_section_bends_about_the_chosen_local_axis():
    """plane_section: axis y (default) -> I = Iy = b h^3 / 12, c = h / 2; axis z -> Iz, c = b / 2;
    a cantilever of it deflects P L^3 / (3 E I) (Euler-Bernoulli: no shear area)."""
    E, b, h = 210e9, 0.01, 0.03
    s = plane_section(E, "rectangle", b=b, h=h, rho=7850.0, name="bar")
    assert (s.E, s.A, s.I, s.c, s.rho, s.name) == (E, b * h, pytest.approx(b * h**3 / 12, rel=1e-14, abs=0), h / 2, 7850.0, "bar")
    sz = plane_section(E, "rectangle", axis="z", b=b, h=h)
    assert (sz.I, sz.c) == (pytest.approx(h * b**3 / 12, rel=1e-14, abs=0), b / 2)
    m = FrameModel()
    root, tip = m.add_node(0.0, 0.0), m.add_node(1.0, 0.0)
    m.add_beam(root, tip, s)
    m.fix(root)
    m.add_load(tip, fz=100.0)
    assert m.solve().displacement(tip)[1] == pytest.approx(100.0 / (3 * E * b * h**3 / 12), rel=1e-12, abs=0)


# --- bad input ----------------------------------------------------------------------------------

@pytest.mark.parametrize("call, message", [
    (lambda: circle(0.0), "circle: d must be > 0, got 0.0"),
    (lambda: circle(-0.02), "circle: d must be > 0, got -0.02"),
    (lambda: circle(float("nan")), "circle: d must be finite, got nan"),
    (lambda: circle(float("inf")), "circle: d must be finite, got inf"),
    (lambda: circle("0.02"), "circle: d must be a number, got '0.02'"),
    (lambda: circle(True), "circle: d must be a number, got True"),
    (lambda: tube(0.05, 0.025), "tube.t: the wall t = 0.025 m must be < d / 2 = 0.025 m"),
    (lambda: tube(0.05, -0.001), "tube: t must be > 0, got -0.001"),
    (lambda: rectangle(0.02, float("nan")), "rectangle: h must be finite, got nan"),
    (lambda: rectangular_tube(0.1, 0.05, 0.03), "rectangular_tube.t: the wall t = 0.03 m must be < min(b, h) / 2 = 0.025 m"),
    (lambda: i_section(0.1, 0.2, 0.1, 0.006), "I.tf: the flanges tf = 0.1 m must be < h / 2 = 0.1 m"),
    (lambda: i_section(0.1, 0.2, 0.01, 0.1), "I.tw: the web tw = 0.1 m must be < the flange width b = 0.1 m"),
    (lambda: i_section(0.1, 0.2, 0.01, 0.0), "I: tw must be > 0, got 0.0"),
    (lambda: circle(0.02, nu=0.6), "nu (Poisson's ratio) must lie in (-1, 0.5], got 0.6"),
    (lambda: circle(0.02, nu=float("nan")), "nu must be finite, got nan"),
    (lambda: section_properties("hexagon", d=0.02), "hexagon.shape: must be one of circle, tube, rectangle"),
    (lambda: section_properties("tube", d=0.05), "tube.t: shape tube needs d, t (m); t is missing"),
    (lambda: section_properties("circle", d=0.05, t=0.001), "circle.t: not a dimension of shape circle (it takes d)"),
    (lambda: shape_from_mapping({"d": 0.05}, "legs[0].section"), "legs[0].section.shape: must be one of"),
    (lambda: shape_from_mapping({"shape": "tube", "d": 0.05, "t": 0.03}, "legs[0].section"),
     "legs[0].section.t: the wall t = 0.03 m must be < d / 2 = 0.025 m"),
    (lambda: shape_from_mapping({"shape": "tube", "d": "5 cm", "t": 0.003}, "legs[0].section"),
     "legs[0].section.d (m) must be a number, got '5 cm'"),
    (lambda: shape_from_mapping({"shape": "I", "b": 0.1, "h": -0.2, "tf": 0.01, "tw": 0.006}, "s"),
     "s.h (m) must be > 0, got -0.2"),
    (lambda: shape_from_mapping([0.05], "s"), "s: a section shape must be a mapping"),
    (lambda: plane_section(210e9, "rectangle", axis="x", b=0.01, h=0.02), "axis must be 'y' or 'z'"),
    (lambda: plane_section(-1.0, "circle", d=0.01), "Section.E must be > 0, got -1.0"),
])
def test_bad_dimensions_are_refused_by_name_and_value(call, message):
    """Every dimension positive and finite, walls and flanges that fit, a known shape with its own
    dimensions: a ModelError naming the argument (or case key path) and the value."""
    with pytest.raises(ModelError) as info:
        call()
    assert message in str(info.value)
    assert "\n" not in str(info.value)


# --- sectionproperties (FE section analysis), where it installs ---------------------------------

def _fe(geometry, mesh_area):
    """sectionproperties' A, Iy (its Ixx: x is our y), Iz (its Iyy), J, Asy, Asz at nu = 0."""
    from sectionproperties.analysis.section import Section

    section = Section(geometry.create_mesh(mesh_sizes=mesh_area))
    section.calculate_geometric_properties()
    section.calculate_warping_properties()
    ixx, iyy, _ = section.get_ic()
    asx, asy = section.get_as()
    return {"A": section.get_area(), "Iy": ixx, "Iz": iyy, "J": section.get_j(), "Asy": asx, "Asz": asy}


@pytest.fixture(scope="module")
def library():
    return pytest.importorskip("sectionproperties.pre.library")


def _relative(p, fe, names):
    return {k: getattr(p, k) / fe[k] - 1.0 for k in names}


@pytest.mark.parametrize("shape, dims", [("circle", {"d": 0.05}), ("tube", {"d": 0.05, "t": 0.004})])
def test_round_sections_match_sectionproperties(library, shape, dims):
    """sectionproperties meshes a regular 32-gon: its A and I are the polygon's exactly,
    A = (n/2) R^2 sin(2 pi / n), I = (n/24) R^4 sin(2 pi / n) (2 + cos(2 pi / n)) per radius
    (measured: 6e-12); the ratios J / Ip and As / A carry no first-order polygon error
    (measured at 2 % of A per triangle: J / Ip exact, As / A +9e-5 circle, +8e-5 tube; Cowper at
    nu = 0 is the same coefficient as sectionproperties' at nu = 0)."""
    n = 32
    p = section_properties(shape, nu=0.0, **dims)
    geometry = (library.circular_section(d=dims["d"], n=n) if shape == "circle"
                else library.circular_hollow_section(d=dims["d"], t=dims["t"], n=n))
    fe = _fe(geometry, 0.02 * p.A)
    polygon_A = n / (2 * PI) * math.sin(2 * PI / n)
    polygon_I = n / (6 * PI) * math.sin(2 * PI / n) * (2 + math.cos(2 * PI / n))
    assert fe["A"] == pytest.approx(polygon_A * p.A, rel=1e-9, abs=0)
    assert (fe["Iy"], fe["Iz"]) == pytest.approx((polygon_I * p.Iy, polygon_I * p.Iz), rel=1e-9, abs=0)
    assert fe["J"] / (fe["Iy"] + fe["Iz"]) == pytest.approx(p.J / p.Ip, rel=1e-3, abs=0)
    assert (fe["Asy"] / fe["A"], fe["Asz"] / fe["A"]) == pytest.approx((p.Asy / p.A, p.Asz / p.A), rel=1e-3, abs=0)


def test_rectangle_matches_sectionproperties(library):
    """A, Iy, Iz exact (straight edges: measured 3e-15); the series J and Cowper's 5/6 against
    the FE warping solution at 1 % of A per triangle: measured J -3.9e-4, Asy -2.1e-4,
    Asz -6e-6 (FE converging from above: 0.3 % of A gives -3.9e-5, -1.7e-5)."""
    p = section_properties("rectangle", nu=0.0, b=0.02, h=0.05)
    fe = _fe(library.rectangular_section(d=0.05, b=0.02), 0.01 * p.A)
    assert _relative(p, fe, ("A", "Iy", "Iz")) == pytest.approx(dict.fromkeys(("A", "Iy", "Iz"), 0.0), abs=1e-12)
    assert _relative(p, fe, ("J", "Asy", "Asz")) == pytest.approx(dict.fromkeys(("J", "Asy", "Asz"), 0.0), abs=1e-3)


@pytest.mark.parametrize("t", [0.005, 0.002])
def test_rectangular_tube_is_the_thin_walled_limit_of_sectionproperties(library, t):
    """Box 0.1 x 0.15: A, Iy, Iz exact; Bredt's J and Cowper's thin-walled shear areas fall below
    the FE solution (mesh 2t x 2t) by an amount proportional to t / b -- the thin-walled limit:
    measured at t = 0.005 (t/b = 0.05): J -2.3 %, Asy -3.2 %, Asz -1.6 %; at t = 0.002: -0.87 %,
    -1.1 %, -0.59 % (and at t = 0.001, finer: -0.41 %, -0.52 %, -0.27 %).  Bound: 0.8 t / b."""
    b, h = 0.1, 0.15
    p = section_properties("rectangular_tube", nu=0.0, b=b, h=h, t=t)
    fe = _fe(library.rectangular_hollow_section(d=h, b=b, t=t, r_out=0.0, n_r=1), (2 * t) ** 2)
    assert _relative(p, fe, ("A", "Iy", "Iz")) == pytest.approx(dict.fromkeys(("A", "Iy", "Iz"), 0.0), abs=1e-12)
    for name, difference in _relative(p, fe, ("J", "Asy", "Asz")).items():
        assert -0.8 * t / b < difference < 0.0, name


def test_i_section_matches_sectionproperties(library):
    """I 0.1 x 0.2, tf = 0.01, tw = 0.006: A, Iy, Iz exact (measured 2e-15); the DG 9 J against
    the FE warping solution (mesh tw x tw; it converges slowly at the sharp re-entrant corners:
    measured +0.56 % at tw/2, -0.26 % at tw, +0.80 % at tw/4): within 2 %; the conventional
    shear areas: measured Asy (5/3 b tf) -1.8 %, Asz ((h - tf) tw) +1.3 %: within 3 %."""
    p = section_properties("I", nu=0.0, b=0.1, h=0.2, tf=0.01, tw=0.006)
    fe = _fe(library.i_section(d=0.2, b=0.1, t_f=0.01, t_w=0.006, r=0.0, n_r=1), 0.006**2)
    assert _relative(p, fe, ("A", "Iy", "Iz")) == pytest.approx(dict.fromkeys(("A", "Iy", "Iz"), 0.0), abs=1e-12)
    assert _relative(p, fe, ("J",))["J"] == pytest.approx(0.0, abs=0.02)
    assert _relative(p, fe, ("Asy", "Asz")) == pytest.approx({"Asy": 0.0, "Asz": 0.0}, abs=0.03)
