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


def moving_mass(case, config) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(bars and cranks (n,), all moving parts (n,)) in kg at the poses of ``config`` (one
    inverse-kinematics configuration of the case's machine); NaN arrays where the case gives no
    masses."""
    n = len(config.poses)
    masses = case.masses
    if masses is None:
        return np.full(n, np.nan), np.full(n, np.nan)
    bars = np.zeros(n)
    lumped = 0.0
    if masses.platform is not None:
        lumped += masses.platform[0]
    if masses.spindle is not None:
        lumped += masses.spindle[0]
    if case.machine is None:
        p = case.params
        if masses.bar_density is not None:
            bars += masses.bar_density * p.bar_count * mean_area(p.area) * (p.b1 + p.b2)
        sliders = 3  # the nuts N1, N2 and the carriage N3
    else:
        sliders = 0
        for k, leg in enumerate(case.machine.legs):
            if leg.type in ("PRR", "PPR"):
                sliders += 1
            if leg.bar is not None and masses.bar_density is not None:
                if leg.type == "RPR":
                    d = config.points[leg.platform_point] - config.points[f"leg{k}.base"]
                    length = np.hypot(d[:, 0], d[:, 1])
                else:
                    length = leg.bar_length
                bars += masses.bar_density * leg.bar.count * mean_area(leg.bar.area) * length
            if leg.crank is not None and masses.crank_density is not None:
                bars += masses.crank_density * mean_area(leg.crank.area) * leg.crank_length
    if masses.carriage is not None:
        lumped += sliders * masses.carriage
    return bars, bars + lumped
