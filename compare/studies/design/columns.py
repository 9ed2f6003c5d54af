"""The columns of a design study's results, in file order (what a parameter may not be named, what no
objective may name)."""
from __future__ import annotations


def index_columns(models) -> list[str]:
    """``<stat>_<index>_<model>`` for every global index, then ``fraction_within_spec_<model>``."""
    from compare.studies.indices import GLOBAL, STATS

    return [f"{stat}_{name}_{model}" for model in models for name in GLOBAL for stat in STATS] + \
        [f"fraction_within_spec_{model}" for model in models]


NOT_OBJECTIVES = {"design": "the design's number in the sample", "status": "text (ok, no valid pose: ..., invalid: "
                  "..., failed: ...)"}
"""Result columns that no objective may name, and why."""


def result_columns() -> list[str]:
    """Every column a study can compute besides its parameters (any models, masses, regular
    workspace): the names a parameter may not take."""
    return columns([], ("analytic", "fem"), True, True)


def columns(names: list[str], models, regular: bool, masses: bool) -> list[str]:
    """The results' columns, in file order."""
    out = ["design", *names, "status", "poses", "valid_poses"]
    if masses:
        out += ["bar_mass_kg", "moving_mass_kg"]
    if len(models) == 2:
        out += ["fem_vs_analytic_max"]
    out += index_columns(models)
    if regular:
        for model in models:
            out += [f"circle_radius_m_{model}", f"square_side_m_{model}"]
    return out
