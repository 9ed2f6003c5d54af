"""The loaded-mode (tangent) stiffness of planar machines (issue 25, "The machines"):
:mod:`analytic.planar.loaded` against

- the derivative of the platform's equilibrium under the fixed wrench, by central differences
  (the virtual-work derivative: each leg's potential written here from its springs, its passive
  slider minimized by Newton, the prestress set so the legs carry the linear model's forces);
- the FE's tangent at P (:mod:`compare.models.loaded_fem`: K + K_G(N) of the machine's frame
  condensed at P, the rigid links' term from the FE's link forces), to 1e-9 where the two make
  the same assumptions: two-force legs (RPR, PRR, PPR) whose own bending nothing loads;
- at zero load, the linear model's K = A diag(1/d) A^T (:mod:`analytic.planar.model`).
"""
from __future__ import annotations

import numpy as np
import pytest

from analytic.planar import analyze_machine
from analytic.planar.loaded import loaded_stiffness
from compare.casefiles.case import FemOptions
from compare.models.loaded_fem import loaded_fem_stiffness
from fem import FrameModel, Section
from planar_machines import random_machine, random_poses
from slider_legs import prestress, slider_position

TWO_FORCE = [("RPR",) * 3, ("PRR",) * 3, ("PPR", "PRR", "RPR"), ("RPR", "PPR", "PRR")]


def relative(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a) - b)) / np.max(np.abs(b)))


def _wrench_for(an, rng, scale: float) -> np.ndarray:
    return np.array([rng.uniform(-1, 1) * scale, rng.uniform(-1, 1) * scale, rng.uniform(-1, 1) * scale * 0.05])


# ------------------------------------------------------------------ the virtual-work derivative
def _rotation(phi: float) -> np.ndarray:
    c, s = np.cos(phi), np.sin(phi)
    return np.array([[c, -s], [s, c]])


def _leg_gradients(machine, config, F0):
    """Per leg a function A -> dU/dA (the force the platform point exerts on the leg), its
    prestress set so that at the reference pose the leg carries F0[k] (tension positive)."""
    out = []
    for k, leg in enumerate(machine.legs):
        A0 = config.points[leg.platform_point][0].astype(float)
        s_bar = 0.0 if leg.bar is None else leg.bar.axial_compliance(leg.bar_length)
        s_drive = 1.0 / leg.drive.stiffness
        if leg.type == "RPR":
            B = config.points[f"leg{k}.base"][0].astype(float)
            d = s_bar + s_drive
            L0 = np.hypot(*(A0 - B)) - F0[k] * d
            out.append(lambda A, B=B, d=d, L0=L0: (np.hypot(*(A - B)) - L0) / d * (A - B) / np.hypot(*(A - B)))
        elif leg.type == "PPR":
            n = np.array(leg.normal)
            d = s_drive * float(n @ leg.rail) ** 2
            out.append(lambda A, n=n, d=d, A0=A0, F=F0[k]: ((n @ (A - A0)) / d - F) * n)
        else:  # PRR: the slider at J0 + s rail, minimized over s
            J0 = config.points[f"leg{k}.joint"][0].astype(float)
            rail = np.array(leg.rail)
            L0, s_rest = prestress(A0, J0, rail, leg.bar_length, F0[k], s_bar, s_drive)
            out.append(lambda A, J0=J0, rail=rail, L0=L0, s_rest=s_rest, sb=s_bar, sd=s_drive: _prr_gradient(
                A, J0, rail, L0, s_rest, sb, sd))
    return out


def _prr_gradient(A, J0, rail, L0, s_rest, s_bar, s_drive):
    v = A - J0 - slider_position(A, J0, rail, L0, s_rest, s_bar, s_drive) * rail
    L = np.hypot(*v)
    return (L - L0) / s_bar * v / L


def _wrench_at(machine, gradients, X):
    """The wrench at P that holds the platform at pose X: sum_k J_k^T dU_k/dA_k."""
    W = np.zeros(3)
    R, dR = _rotation(X[2]), _rotation(X[2] + np.pi / 2)
    for leg, grad in zip(machine.legs, gradients):
        r = np.array(machine.platform[leg.platform_point], dtype=float)
        g = grad(X[:2] + R @ r)
        W += np.array([g[0], g[1], g @ (dR @ r)])
    return W


@pytest.mark.parametrize("types", TWO_FORCE)
def test_loaded_stiffness_is_the_derivative_of_the_equilibrium_under_the_fixed_wrench(types):
    """Source: the virtual-work derivative K = dW/dX of the platform's equilibrium (Chen & Kao
    2000: the conservative congruence transformation is this derivative), by central differences
    of the legs' potentials written independently here; the linear K misses it by far more."""
    rng = np.random.default_rng(25)
    machine, branch = random_machine(types, rng)
    pose = random_poses(machine, branch, 1, rng)[0]
    W = np.array([4000.0, -2500.0, 150.0])
    an = analyze_machine(machine, pose, W, branch)
    grads = _leg_gradients(machine, an.config, an.joint_forces[0])
    assert np.allclose(_wrench_at(machine, grads, pose), W, rtol=0, atol=1e-9 * np.abs(W).max())
    h = np.array([1e-6, 1e-6, 1e-5])
    K_fd = np.column_stack([(_wrench_at(machine, grads, pose + h[j] * np.eye(3)[j])
                             - _wrench_at(machine, grads, pose - h[j] * np.eye(3)[j])) / (2 * h[j]) for j in range(3)])
    K = loaded_stiffness(an.config, an.joint_forces)[0]
    assert relative(K, K_fd) < 1e-7
    assert relative(an.stiffness[0], K_fd) > 1e-5  # the geometric term is resolved by this check


def test_loaded_stiffness_at_zero_load_is_the_linear_stiffness():
    """Source: the linear model K = A diag(1/d) A^T (analytic.planar.model, its own code); rigid
    bars and cranks included (the limits of the condensation)."""
    rng = np.random.default_rng(3)
    for types, rigid in [(t, False) for t in TWO_FORCE + [("RRR",) * 3]] + [(("RRR", "PRR", "PPR"), True)]:
        machine, branch = random_machine(types, rng, rigid_links=rigid)
        an = analyze_machine(machine, random_poses(machine, branch, 3, rng), [1.0, 2.0, 0.1], branch)
        assert relative(loaded_stiffness(an.config, np.zeros_like(an.joint_forces)), an.stiffness) < 1e-12


@pytest.mark.parametrize("types", TWO_FORCE + [("RRR",) * 3, ("RRR", "PPR", "RPR")])
def test_fe_tangent_at_the_loaded_state_equals_the_analytic_loaded_stiffness(types):
    """Two independent codes (the frame's consistent K_G of pinned bars and string stiffness of
    springs, with the rigid links' term; the leg Hessians of analytic.planar.loaded) with the same
    assumptions: 1e-9 relative, first-order tangent K + K_G(N(W)) for random machines, poses,
    loads and meshes; RRR legs with rigid cranks (a bending crank's own P-delta is in the FE
    only).  The second-order state, each with its own leg forces, to 1e-4: there the links also
    carry the K_G u forces across the legs (measured 1e-7 for two-force legs, 2e-5 with RRR)."""
    rng = np.random.default_rng(sum(map(ord, "".join(types))))
    machine, branch = random_machine(types, rng, cranks=False)
    poses = random_poses(machine, branch, 2, rng)
    W = _wrench_for(None, rng, 3000.0)
    an = analyze_machine(machine, poses, W, branch)
    options = FemOptions(elements_per_bar=int(rng.integers(1, 5)))
    fe = loaded_fem_stiffness(machine, an.config, W, options, second_order=False)
    K = loaded_stiffness(an.config, an.joint_forces)
    assert relative(fe["stiffness"], K) < 1e-9
    assert relative(K, an.stiffness) > 1e-6
    second = loaded_fem_stiffness(machine, an.config, W, options, second_order=True)
    assert relative(second["stiffness"], loaded_stiffness(an.config, second["joint_forces"])) < 1e-4


def test_fe_tangent_of_a_point_platform_equals_the_analytic_loaded_stiffness():
    """A biglide (two PRR legs meeting at P: no rigid link, no lever arm), as above to 1e-9."""
    from analytic.geometry import LinearLaw
    from analytic.planar import Bar, Drive, Leg, PlanarMachine

    bar = Bar(2.1e11, LinearLaw(2e-4, 3e-4), LinearLaw(2e-9, 3e-9), 1)
    legs = (Leg("PRR", "P", base=(-0.4, 0.0), rail=(0.0, 1.0), bar_length=0.5, drive=Drive("linear", 3e6), bar=bar),
            Leg("PRR", "P", base=(0.4, 0.0), rail=(0.0, 1.0), bar_length=0.55, drive=Drive("linear", 2e6), bar=bar))
    machine = PlanarMachine(legs, {"P": (0.0, 0.0)}).check()
    W = np.array([1500.0, -4000.0])
    an = analyze_machine(machine, [[0.05, 0.3], [-0.1, 0.25]], W, "-+")
    fe = loaded_fem_stiffness(machine, an.config, W, FemOptions(elements_per_bar=3), second_order=False)
    K = loaded_stiffness(an.config, an.joint_forces)
    assert relative(fe["stiffness"], K) < 1e-9
    assert relative(K, an.stiffness) > 1e-6


@pytest.mark.parametrize("n_elements", [1, 2, 5])
def test_fe_geometric_stiffness_of_a_pinned_straight_bar_is_the_string_stiffness(n_elements):
    """Source: the string stiffness N / L (I - e e^T) of a pin-ended bar (Przemieniecki 1968,
    ch. 15): the consistent beam K_G of a straight bar pinned at both ends, its inner rotations
    condensed, gives exactly EA / L e e^T + N / L (I - e e^T) at its end (a transverse spring k_t
    holds the rigid turning at zero load)."""
    E, A, I, L, N, k_t = 2.0e11, 3e-4, 4e-9, 0.7, 2.0e4, 1.0e3
    e = np.array([np.cos(0.6), np.sin(0.6)])
    t = np.array([-e[1], e[0]])
    m = FrameModel()
    a, b = m.add_node(0.0, 0.0), m.add_node(*(L * e))
    m.fix(a, ("uy", "uz"))
    m.add_member(a, b, Section(E=E, A=A, I=I), n_elements)
    m.add_ground_spring(b, k_t, tuple(t))
    loads = np.zeros(m.n_dof)
    loads[3 * b: 3 * b + 2] = N * e
    sol = m.solve(loads, geometric=True)
    K = sol.condensed_stiffness(b)
    K_t = K[:2, :2] - K[:2, 2:] @ K[2:, :2] / K[2, 2]
    expected = E * A / L * np.outer(e, e) + (N / L + k_t) * np.outer(t, t)
    assert np.allclose(K_t, expected, rtol=0, atol=1e-12 * E * A / L)
