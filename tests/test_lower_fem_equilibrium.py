"""The legs' forces of the lower-mobility FE models (compare.models.lower_frame): the ground's
reaction on each leg against the statics of the platform on its six leg wrenches (hand
statics: every leg transmits its actuation and constraint wrenches only), rigid parts and
closed loops included."""
from __future__ import annotations

import numpy as np
import pytest

from analytic.spatial.lower import delta_wrenches, prs_wrenches, solve_delta, solve_prs, solve_tricept, tricept_wrenches
from compare.models.lower_frame import analyze_lower_fem

from test_lower_fem_delta import random_linear_delta, random_rotary_delta
from test_lower_fem_prs import random_prs
from test_lower_fem_tricept import random_tricept

MACHINES = {
    "3-PRS": (lambda rng, rigid: solve_prs(random_prs(rng, bars=not rigid), [[-0.3, 0.03, -0.02]], "---"), prs_wrenches),
    "P-Pa": (lambda rng, rigid: solve_delta(random_linear_delta(rng, bars=not rigid), [[0.01, -0.02, -0.2]], "+++"),
             delta_wrenches),
    "R-Pa": (lambda rng, rigid: solve_delta(random_rotary_delta(rng, bars=not rigid), [[0.02, 0.03, -0.55]], "+++"),
             delta_wrenches),
    "Tricept": (lambda rng, rigid: solve_tricept(random_tricept(rng, bars=not rigid, tube=not rigid),
                                                 [[0.02, -0.03, -0.8]]), tricept_wrenches),
}


def hand_reactions(W: np.ndarray, wrench: np.ndarray, P: np.ndarray, grounds: np.ndarray) -> np.ndarray:
    """(legs, 6): the leg wrenches W (6, 6) at P (3 actuation, 3 constraint; a Tricept's last three
    its central leg's) carry lam = W^-1 (-w), so leg k pushes the platform with (f_k, m_k at P)
    = its columns times lam; the ground holds the leg with the same wrench moved to its ground
    node G_k: (f_k, m_k + (P - G_k) x f_k)."""
    lam = np.linalg.solve(W, -wrench)
    n = len(grounds)
    owner = [0, 1, 2, 0, 1, 2] if n == 3 else [0, 1, 2, 3, 3, 3]
    out = np.zeros((n, 6))
    for column, k in enumerate(owner):
        out[k] += W[:, column] * lam[column]
    out[:, 3:] += np.cross(P - grounds, out[:, :3])
    return out


@pytest.mark.parametrize("rigid", [False, True], ids=["compliant", "rigid parts"])
@pytest.mark.parametrize("kind", MACHINES)
def test_the_grounds_reactions_on_the_legs_are_the_statics_of_the_leg_wrenches(kind, rigid):
    """Each leg's reaction at its ground node against hand_reactions (to 1e-9 of the wrench; the
    moments over the machine's size) -- which also makes them balance the wrench."""
    rng = np.random.default_rng(31)
    make, wrenches = MACHINES[kind]
    config = make(rng, rigid)
    machine = config.machine
    wrench = np.array([300.0, -200.0, 500.0, 20.0, -30.0, 10.0])
    fe = analyze_lower_fem(machine, config, wrench, keep=True)
    P = (config.legs if kind == "Tricept" else config).points["P"][0]
    W = np.concatenate(wrenches(config), axis=2)[0]
    expected = hand_reactions(W, wrench, P, fe.ground_points[0])
    scale = np.array([1.0] * 3 + [1.0 / machine.size] * 3)
    gap = np.abs((fe.reactions[0] - expected) * scale).max() / np.abs(wrench[:3]).max()
    assert gap < 1e-9, gap
    assert len(fe.frames) == len(fe.solutions) == 1 and fe.solutions[0].n_cases == 7
