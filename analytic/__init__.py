"""Closed-form model of the 2PRR-PPR machine: inverse kinematics, statics, Castigliano compliance.

Rezaei & Akbarzadeh, Advanced Robotics 27:2 (2013) 133-145, with the corrections listed in
docs/verification.md.  SI units throughout (m, N, rad).
"""
from .compliance import COMPONENTS, StiffnessAnalysis, analyze, bar_compliance
from .errors import PoseError, SingularPoseError, UnreachablePoseError
from .geometry import LinearLaw, RobotParameters, platform_points
from .kinematics import BRANCHES, Configuration, all_solutions, inverse_kinematics
from .statics import force_matrix, joint_forces

__all__ = [
    "BRANCHES", "COMPONENTS", "Configuration", "LinearLaw", "PoseError", "RobotParameters",
    "SingularPoseError", "StiffnessAnalysis", "UnreachablePoseError", "all_solutions", "analyze",
    "bar_compliance", "force_matrix", "inverse_kinematics", "joint_forces", "platform_points",
]
