"""Benchmarks (``python -m benchmarks``): batched FE and analytic models against OpenSeesPy."""
