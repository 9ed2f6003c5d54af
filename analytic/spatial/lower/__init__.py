"""Spatial machines of lower mobility -- a rigid platform with three DOF on legs that also
constrain it (3-PRS heads, linear and rotary Deltas, the Tricept): their inverse kinematics (the
parasitic motions solved), their legs as serial chains of the virtual-joint model
(:mod:`analytic.spatial.chains`), the 6x6 stiffness at P with rigid parts allowed
(:mod:`.reduction`), and its blocks in the actuated and the constrained directions."""
from .delta import DeltaConfiguration, DeltaLeg, DeltaMachine, delta_chains, delta_wrenches, solve_delta
from .prs import PRSConfiguration, PRSLeg, PRSMachine, prs_chains, prs_wrenches, solve_prs
from .reduction import MechanismError, ReducedStiffness, direction_blocks, free_names, reduce_machine
from .tricept import TriceptConfiguration, TriceptMachine, solve_tricept, tricept_chains, tricept_wrenches

__all__ = ["DeltaConfiguration", "DeltaLeg", "DeltaMachine", "MechanismError", "PRSConfiguration", "PRSLeg",
           "PRSMachine", "ReducedStiffness", "TriceptConfiguration", "TriceptMachine", "delta_chains",
           "delta_wrenches", "direction_blocks", "free_names", "prs_chains", "prs_wrenches", "reduce_machine",
           "solve_delta", "solve_prs", "solve_tricept", "tricept_chains", "tricept_wrenches"]
