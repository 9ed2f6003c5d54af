"""The moving mass of a design: the sum of rho A L over its bars and cranks, where the case's
``masses`` block gives densities, plus its lumped masses (platform, spindle, one carriage per
actuated slider).  Bars of a fixed length weigh the same at every pose; an RPR leg's bar is as
long as the leg, so its mass is per pose (the study reports the largest over the valid poses)."""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

_XI, _W = np.polynomial.legendre.leggauss(8)
_XI, _W = 0.5 * (_XI + 1.0), 0.5 * _W


def mean_area(law) -> float:
    """int_0^1 A(xi) dxi of an area law, m^2 (8-point Gauss-Legendre: exact for a linear law)."""
    return float(np.dot(_W, law(_XI)))


def moving_mass(machine, config) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(bars and cranks (n,), all moving parts (n,)) in kg at the poses of ``config`` (one
    inverse-kinematics configuration of the case's machine, a
    :class:`compare.models.machine.Machine`); NaN arrays where the case gives no masses."""
    n = len(config.poses)
    masses = machine.case.masses
    if masses is None:
        return np.full(n, np.nan), np.full(n, np.nan)
    lumped = masses.rigid_mass   # the platform and the spindle
    bars = machine.bar_mass(config, masses.bar_density, masses.crank_density)
    if masses.carriage is not None:
        lumped += machine.slider_count * masses.carriage
    return bars, bars + lumped


def weight_displacement(frame, gravity) -> NDArray[np.float64]:
    """The displacement of P (its six or three DOFs) under the self-weight of every mass on
    ``frame`` (a load case added to its model, solved; m and rad)."""
    model = frame.model
    load_case = model.add_gravity(gravity, case=0)
    return model.solve(np.zeros((model.n_dof, 1))).displacement(frame.nodes["P"], load_case)
