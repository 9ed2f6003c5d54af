"""The space solver against Frame3DD itself (H. P. Gavin's code, through its Python bindings:
``pip install wisdem-pyframe3dd``; skipped where it is absent) on random space frames, shear
deformation on and off, geometric stiffness off, static and modal.

What is compared, and how the conventions were mapped:

- Local axes.  Frame3DD fixes an element's axes by its roll angle p (coordtrans.c, global Z
  vertical): with p = 0 the local y axis is horizontal, Z x x, and local z = x x y -- our
  ``vecxz = (0, 0, 1)``; a vertical member (|Cz| = 1) gets y = global Y, z = (-Cz, 0, 0) -- our
  ``vecxz = (-Cz, 0, 0)``.  The frames use p = 0 (Frame3DD keeps p in single precision).
- Shear.  Frame3DD's shear-deformable element (elastic_K, shear = 1) is the exact prismatic
  Timoshenko element with Phi_y = 12 E Iz / (G Asy L^2), Phi_z = 12 E Iy / (G Asz L^2): ours
  with ``Asy``, ``Asz`` given; shear = 0 is ours without shear areas.
- End forces.  Frame3DD's element end forces (Nx, Vy, Vz, Txx, Myy, Mzz at node 1, then node 2)
  are the forces the nodes exert on the element in local axes: our ``end_forces`` as they are,
  no sign flipped.  Its reactions are the forces the supports exert on the structure: our
  ``reactions``.
- Mass.  Frame3DD's consistent mass (consistent_M) always carries the rotary inertia rho Iy,
  rho Iz (ours: ``rotary_inertia=True``) and a torsional inertia rho J L (ours rho (Iy + Iz) L):
  the modal frames take J = Iy + Iz, so both mean the same.  Its mass has no shear terms, as ours.
- Precision.  Frame3DD stores the section properties in single precision and multiplies them in
  single precision (E*Iz, ...); every property here has an 8-bit mantissa, so those products
  are exact and the comparison sees Frame3DD's solver, not its storage.  No node radii (rigid
  end zones, Frame3DD's r) and no zoom/condensation options are used.

Measured (12 frames x shear on/off static, 10 x 2 modal): displacements 4.5e-12, support
reactions 4.7e-12, end forces 5.8e-12 of their largest value (shear off; 2.8e-12, 1.4e-12,
2.3e-12 with shear); the first 6 frequencies to 4.4e-12 (shear off) and 8.0e-12 (shear on)
relative.  Asserted: 1e-10 for all.  With properties of full 53-bit mantissas the gaps are
1e-9 to 4e-8 instead: Frame3DD's single-precision storage and products, its own precision.
"""
from __future__ import annotations

import numpy as np
import pytest

pyframe3dd = pytest.importorskip("pyframe3dd")

from space_random_frames import random_frame, scaled_gap, space_model  # noqa: E402


def frame3dd_vecxz(X, i, j):
    """Frame3DD's local x-z plane at roll 0: global Z, or (-Cz, 0, 0) on a vertical member."""
    d = X[j] - X[i]
    return (-np.sign(d[2]), 0.0, 0.0) if d[0] == 0 and d[1] == 0 else (0.0, 0.0, 1.0)


def ours(X, ends, props, F, shear: bool):
    return space_model(X, ends, props, F, [frame3dd_vecxz(X, i, j) for i, j in ends], shear)


def frame3dd(X, ends, props, F, shear: bool, n_modes: int = 0):
    """Frame3DD's displacements (n, 6), support reactions (6,), end forces (m, 12), frequencies."""
    from pyframe3dd import ElementData, Frame, NodeData, Options, ReactionData, StaticLoadCase

    n, m = len(X), len(ends)
    one = np.ones(1)
    col = {k: np.array([p[k] for p in props]) for k in props[0]}
    frame = Frame(NodeData(np.arange(1, n + 1), X[:, 0].copy(), X[:, 1].copy(), X[:, 2].copy(), np.zeros(n)),
                  ReactionData(np.array([1]), one, one, one, one, one, one, rigid=1),
                  ElementData(np.arange(1, m + 1), np.array([i for i, _ in ends]) + 1,
                              np.array([j for _, j in ends]) + 1, col["A"], col["Asy"], col["Asz"], col["J"],
                              col["Iy"], col["Iz"], col["E"], col["G"], np.zeros(m), col["rho"]),
                  Options(int(shear), 0, 10.0))
    case = StaticLoadCase(0.0, 0.0, 0.0)
    case.changePointLoads(np.arange(1, n + 1), *[F[:, k].copy() for k in range(6)])
    frame.addLoadCase(case)
    if n_modes:
        frame.enableDynamics(n_modes, 1, 0, 1e-12, 0.0)
    d, f, r, _, _, modes = frame.run()
    u = np.c_[d.dx[0], d.dy[0], d.dz[0], d.dxrot[0], d.dyrot[0], d.dzrot[0]]
    q = np.c_[f.Nx[0], f.Vy[0], f.Vz[0], f.Txx[0], f.Myy[0], f.Mzz[0]].reshape(m, 12)
    R = np.r_[r.Fx[0], r.Fy[0], r.Fz[0], r.Mxx[0], r.Myy[0], r.Mzz[0]]
    return u, R, q, np.asarray(modes.freq)


@pytest.mark.parametrize("shear", [False, True], ids=["euler-bernoulli", "timoshenko"])
@pytest.mark.parametrize("seed", range(12))
def test_random_space_frame_statics_match_frame3dd(seed, shear):
    X, ends, props, F = random_frame(np.random.default_rng(seed))
    sol = ours(X, ends, props, F, shear).solve()
    u, R, q, _ = frame3dd(X, ends, props, F, shear)
    assert scaled_gap(sol.u[0], u) < 1e-10
    assert scaled_gap(sol.reactions(0)[0], R) < 1e-10
    assert scaled_gap(sol.end_forces[0], q) < 1e-10


def test_shear_changes_the_frame3dd_answer_as_much_as_ours():
    """The shear flag is live in both codes: the same frame's displacements move by ~1e-3 from
    shear, and by the same amount in both (so the Timoshenko comparison above is not Euler-
    Bernoulli twice)."""
    X, ends, props, F = random_frame(np.random.default_rng(3))
    ours_shift = scaled_gap(ours(X, ends, props, F, True).solve().u[0], ours(X, ends, props, F, False).solve().u[0])
    theirs_shift = scaled_gap(frame3dd(X, ends, props, F, True)[0], frame3dd(X, ends, props, F, False)[0])
    assert ours_shift > 1e-4
    assert abs(ours_shift / theirs_shift - 1) < 1e-6


@pytest.mark.parametrize("shear", [False, True], ids=["euler-bernoulli", "timoshenko"])
@pytest.mark.parametrize("seed", range(10))
def test_random_space_frame_frequencies_match_frame3dd(seed, shear):
    """The first 6 frequencies, consistent mass with rotary inertia (Frame3DD's subspace-Jacobi
    solver at tolerance 1e-12)."""
    X, ends, props, F = random_frame(np.random.default_rng(500 + seed), modal=True)
    ours_f = ours(X, ends, props, F, shear).modal(6, rotary_inertia=True).frequencies
    theirs = frame3dd(X, ends, props, F, shear, n_modes=6)[3]
    assert np.abs(ours_f / theirs - 1).max() < 1e-10
