"""Spatial parallel machines of full mobility -- a rigid 6-DOF platform on six UPS, PUS or RUS
legs: description, inverse kinematics and the generic closed-form stiffness model
(:mod:`analytic.spatial.model`)."""
from .description import (DEFLECTION_NAMES, LEG_TYPES, POSE_NAMES, WRENCH_NAMES, SpaceBar, SpatialLeg,
                          SpatialMachine, Universal)
from .kinematics import SpatialConfiguration, rotation_matrices, serial_margin, solve_spatial_legs, spatial_reasons
from .model import SpatialAnalysis, analyze_spatial_machine, force_matrix, platform_size

__all__ = ["DEFLECTION_NAMES", "LEG_TYPES", "POSE_NAMES", "WRENCH_NAMES", "SpaceBar", "SpatialAnalysis",
           "SpatialConfiguration", "SpatialLeg", "analyze_spatial_machine", "force_matrix", "platform_size",
           "SpatialMachine", "Universal", "rotation_matrices", "serial_margin", "solve_spatial_legs", "spatial_reasons"]
