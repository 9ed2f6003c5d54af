"""Run a 2PRR-PPR case through the analytic and finite-element models and report the differences."""
