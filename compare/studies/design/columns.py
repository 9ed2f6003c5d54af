"""The columns of a design study's results, in file order (what a parameter may not be named, what no
objective may name)."""
from __future__ import annotations


def index_columns(models, spatial: bool = False) -> list[str]:
    """``<stat>_<index>_<model>`` for every global index of a planar machine (or, ``spatial``, of a
    spatial one: :data:`compare.studies.indices.SPATIAL_GLOBAL`), then ``fraction_within_spec_<model>``."""
    from compare.studies.indices import GLOBAL, SPATIAL_GLOBAL, STATS

    names = SPATIAL_GLOBAL if spatial else GLOBAL
    return [f"{stat}_{name}_{model}" for model in models for name in names for stat in STATS] + \
        [f"fraction_within_spec_{model}" for model in models]


NOT_OBJECTIVES = {"design": "the design's number in the sample", "status": "text (ok, no valid pose: ..., invalid: "
                  "..., failed: ...)"}
"""Result columns that no objective may name, and why."""


def result_columns() -> list[str]:
    """Every column a study can compute besides its parameters (any models, masses, regular
    workspace, a planar or a spatial machine): the names a parameter may not take."""
    from compare.studies.design.lower import every_column

    planar = columns([], ("analytic", "fem"), True, True)
    out = planar + [c for c in columns([], ("analytic", "fem"), False, True, True) if c not in planar]
    return out + [c for c in every_column() if c not in out]


def columns(names: list[str], models, regular: bool, masses: bool, spatial: bool = False,
            lower: str | None = None) -> list[str]:
    """The results' columns, in file order (``spatial``: the base case's machine is spatial, its
    global indices are those of :mod:`analytic.spatial.indices`; ``lower``: it is of lower
    mobility, of that kind, its indices those of :mod:`compare.studies.design.lower`)."""
    out = ["design", *names, "status", "poses", "valid_poses"]
    if lower is not None:
        from compare.studies.design.lower import lower_columns

        return out + lower_columns(lower, models)
    if masses:
        out += ["bar_mass_kg", "moving_mass_kg"]
    if len(models) == 2:
        out += ["fem_vs_analytic_max"]
    out += index_columns(models, spatial)
    if regular:
        for model in models:
            out += [f"circle_radius_m_{model}", f"square_side_m_{model}"]
    if "analytic" in models:  # the buckling margin (compare.studies.loaded_buckling.design_values)
        from compare.studies.loaded_buckling import DESIGN_COLUMNS

        out += list(DESIGN_COLUMNS)
    return out
