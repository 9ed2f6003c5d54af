"""The space solver against PyNite (PyNiteFEA, J. W. Craig's 3D frame code: ``pip install
PyNiteFEA``; skipped where it is absent) on the random space frames of the Frame3DD check
(:mod:`space_random_frames`), static and modal.

What is compared, and how the conventions were mapped:

- Local axes.  PyNite fixes them itself, with global Y up (Member3D.T): a member along Y gets
  local y = -X (or +X pointing down) and z = global Z; a horizontal member (Yi = Yj) gets
  y = global Y; any other member gets a horizontal local z (its projection on the X-Z plane
  crossed with x) and y = z x x.  Each of our beams takes PyNite's local z axis (row 3 of its
  T()) as ``vecxz``; the test asserts our rotation matrices then equal PyNite's to 1e-14, so
  the two codes' local axes -- and the meaning of Iy, Iz -- are the same.
- Shear.  PyNite's Member3D is Euler-Bernoulli (it takes no shear areas): the comparison is
  ours without ``Asy``, ``Asz``; shear deformation is checked against Frame3DD and CalculiX.
- End forces.  PyNite's Member3D.f() (local end forces, Fx, Fy, Fz, Mx, My, Mz at i then j)
  are the forces the nodes exert on the member: our ``end_forces``, no sign flipped.  Its
  support reactions (Node3D.RxnFX ... RxnMZ) are the forces on the structure: our ``reactions``.
- Mass.  PyNite's consistent member mass (Member3D._m_unc, from a self-weight load case named
  as the mass combination, gravity 1) has no rotary inertia (ours: ``rotary_inertia=False``)
  and the torsional inertia rho J L (ours rho (Iy + Iz) L): the modal frames take J = Iy + Iz.
  Its nodes carry no rotational mass here (no nodal loads in the mass case).

Measured (12 static, 10 modal frames): displacements, reactions and end forces to 3e-12 of
their largest value (measured 1.5e-12, 3.0e-12, 2.1e-12), the first 6 frequencies to 1.3e-11
relative.  Asserted: 1e-10.
"""
from __future__ import annotations

import numpy as np
import pytest

Pynite = pytest.importorskip("Pynite")

from space_random_frames import random_frame, scaled_gap, space_model  # noqa: E402

COMBO = "Combo 1"


def pynite_model(X, ends, props):
    """PyNite's model of a random frame: node 0 clamped, one member (material, section) per beam."""
    fe = Pynite.FEModel3D()
    for k, p in enumerate(X):
        fe.add_node(f"N{k}", *(float(c) for c in p))
    fe.def_support("N0", True, True, True, True, True, True)
    for e, ((i, j), p) in enumerate(zip(ends, props)):
        fe.add_material(f"m{e}", p["E"], p["G"], p["E"] / (2 * p["G"]) - 1, p["rho"])
        fe.add_section(f"s{e}", p["A"], p["Iy"], p["Iz"], p["J"])
        fe.add_member(f"M{e}", f"N{i}", f"N{j}", f"m{e}", f"s{e}")
    return fe


def members(fe, n):
    """The analysis members (one per physical member: no node lies on another member here)."""
    out = []
    for e in range(n):
        subs = list(fe.members[f"M{e}"].sub_members.values())
        assert len(subs) == 1
        out.append(subs[0])
    return out


def pynite_axes(fe, n):
    """(n, 3, 3) PyNite's local axes (rows x, y, z) per member."""
    return np.array([np.asarray(m.T())[:3, :3] for m in members(fe, n)])


def pynite_statics(X, ends, props, F):
    """PyNite's displacements (n, 6), support reactions (6,), end forces (m, 12), axes (m, 3, 3)."""
    fe = pynite_model(X, ends, props)
    for k, f in enumerate(F):
        for d, v in zip(("FX", "FY", "FZ", "MX", "MY", "MZ"), f):
            fe.add_node_load(f"N{k}", d, float(v))
    fe.analyze_linear(check_stability=False)
    u = np.array([[getattr(fe.nodes[f"N{k}"], d)[COMBO] for d in ("DX", "DY", "DZ", "RX", "RY", "RZ")]
                  for k in range(len(X))])
    R = np.array([getattr(fe.nodes["N0"], "Rxn" + d)[COMBO] for d in ("FX", "FY", "FZ", "MX", "MY", "MZ")])
    q = np.array([np.asarray(m.f(COMBO)).ravel() for m in members(fe, len(ends))])
    return u, R, q, pynite_axes(fe, len(ends))


@pytest.mark.parametrize("seed", range(12))
def test_random_space_frame_statics_match_pynite(seed):
    X, ends, props, F = random_frame(np.random.default_rng(seed))
    u, R, q, axes = pynite_statics(X, ends, props, F)
    sol = space_model(X, ends, props, F, axes[:, 2], shear=False).solve()
    assert np.abs(sol.beams.R[:, :3, :3] - axes).max() < 1e-14
    assert scaled_gap(sol.u[0], u) < 1e-10
    assert scaled_gap(sol.reactions(0)[0], R) < 1e-10
    assert scaled_gap(sol.end_forces[0], q) < 1e-10


@pytest.mark.parametrize("seed", range(10))
def test_random_space_frame_frequencies_match_pynite(seed):
    """The first 6 frequencies, consistent mass without rotary inertia (PyNite's analyze_modal,
    the mass from a self-weight case at gravity 1)."""
    X, ends, props, F = random_frame(np.random.default_rng(500 + seed), modal=True)
    fe = pynite_model(X, ends, props)
    fe.add_member_self_weight("FY", 1.0, "Mass")
    fe.add_load_combo("Mass", {"Mass": 1.0})
    fe.analyze_modal(6, mass_combo_name="Mass", mass_direction="Y", gravity=1.0, check_stability=False)
    ours = space_model(X, ends, props, F, pynite_axes(fe, len(ends))[:, 2], shear=False).modal(6).frequencies
    assert np.abs(ours / np.asarray(fe.frequencies) - 1).max() < 1e-10
