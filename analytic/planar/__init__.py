"""Any planar parallel machine with a rigid 3-DOF platform on three legs, or a 2-DOF point
platform on two (the five-bar, the biglide): description, inverse kinematics and the generic
closed-form stiffness model (:mod:`analytic.planar.model`)."""
from .description import (LEG_TYPES, Bar, Crank, DescriptionError, Drive, Leg, PlanarMachine,
                          second_moment_integral)
from .kinematics import PlanarConfiguration, solve_legs, unreachable_reasons
from .model import PlanarAnalysis, analyze_machine, force_matrix
from .paper import machine_from_robot

__all__ = ["LEG_TYPES", "Bar", "Crank", "DescriptionError", "Drive", "Leg", "PlanarAnalysis", "PlanarConfiguration",
           "PlanarMachine", "analyze_machine", "force_matrix", "machine_from_robot", "second_moment_integral",
           "solve_legs", "unreachable_reasons"]
