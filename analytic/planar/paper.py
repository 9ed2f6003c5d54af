"""The 2PRR-PPR machine of Rezaei & Akbarzadeh (2013) as a :class:`PlanarMachine`.

Chains 1 and 2 are PRR legs (vertical rails at y = +/-a, the nut offsets d1, d2 as rigid offsets,
the double bars), chain 3 a PPR leg (the carriage on a horizontal rail, q3 = a - d3 - y_C, a
passive vertical slide, the revolute at C).  The generic model of this description reproduces
:func:`analytic.analyze` (tests/test_planar_machines.py).
"""
from __future__ import annotations

from ..geometry import LinearLaw, RobotParameters
from .description import Bar, Drive, Leg, PlanarMachine


def machine_from_robot(params: RobotParameters) -> PlanarMachine:
    """The paper's machine under ``params`` (linear area and inertia laws only)."""
    if not isinstance(params.area, LinearLaw) or not (params.bar_inertia is None
                                                      or isinstance(params.bar_inertia, LinearLaw)):
        raise ValueError("the generic model takes linear area and inertia laws (LinearLaw)")
    if params.bar_model == "mean":
        mean = 0.5 * (params.area.start + params.area.end)
        bar = Bar(params.E, LinearLaw(mean, mean), None, 1)
    else:
        bar = Bar(params.E, params.area, params.bar_inertia, params.bar_count)
    k_m = params.motor_stiffness
    a = params.a
    legs = (
        Leg("PRR", "A", base=(a, 0.0), rail=(0.0, 1.0), offset=(-params.d1, 0.0), bar_length=params.b1,
            drive=Drive("linear", float(k_m[0])), bar=bar, name="chain 1"),
        Leg("PRR", "B", base=(-a, 0.0), rail=(0.0, 1.0), offset=(params.d2, 0.0), bar_length=params.b2,
            drive=Drive("linear", float(k_m[1])), bar=bar, name="chain 2"),
        Leg("PPR", "C", base=(a - params.d3, 0.0), rail=(-1.0, 0.0), slide=(0.0, 1.0),
            drive=Drive("linear", float(k_m[2])), name="chain 3"),
    )
    platform = {"P": (0.0, 0.0), "A": (params.h1, 0.0), "B": (-params.h2, 0.0), "C": (0.0, params.h3)}
    return PlanarMachine(legs, platform, {}, "2PRR-PPR (Rezaei & Akbarzadeh 2013)").check()
