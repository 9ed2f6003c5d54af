"""What a machine is to the studies: one interface over the paper's 2PRR-PPR and every described machine, with its kinematics, conditions, analytic and FE models and masses."""
