"""The studies: one pose, trajectories, workspace maps, stiffness indices and the regular workspace, assumptions, convergence, dynamics, design."""
