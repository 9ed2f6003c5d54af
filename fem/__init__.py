"""A 2D Euler-Bernoulli frame finite-element solver (plane y-z, 3 DOF per node)."""
