"""The unit of a design parameter, read off the key paths it sets (docs/case-files.md: SI
inside, degrees only in keys ending ``_deg``), and of a result column.  A figure labels each
axis with it; the Parquet file of a study carries them in its metadata."""
from __future__ import annotations

_BY_KEY = {
    "E": "Pa", "area": "m^2", "inertia": "m^4", "k_tor": "N m/rad", "k_rot": "N m/rad", "k": "N/m",
    "fy": "N", "fz": "N", "force": "N", "mx": "N m", "moment": "N m",
    "phi": "rad", "max_rotation": "rad", "J": "kg m^2", "carriages": "kg", "carriage": "kg",
    "bar_density": "kg/m^3", "crank_density": "kg/m^3", "gravity": "m/s^2",
    "gear_ratio": "-", "count": "-", "max_condition": "-", "near_singular_condition": "-",
    "a": "m", "h1": "m", "h2": "m", "h3": "m", "d1": "m", "d2": "m", "d3": "m", "length": "m", "b1": "m",
    "b2": "m", "lead": "m", "y": "m", "z": "m", "radius": "m", "centre": "m", "max_deflection": "m",
    "length_scale": "m", "column_base_z": "m", "origin": "m", "base": "m", "offset": "m", "at": "m",
    "points": "-",
    # a spatial machine (docs/spatial-machines.md): pose and wrench, links, drives, joints
    "x": "m", "rx": "rad", "ry": "rad", "rz": "rad", "fx": "N", "my": "N m", "mz": "N m",
    "G": "Pa", "Iy": "m^4", "Iz": "m^4", "com": "m", "rod_length": "m",
    "axis": "-", "normal": "-", "zero": "-", "direction": "-",
    # a machine of lower mobility (docs/lower-mobility.md): rails, parallelograms, the Tricept's tube
    "cross_bar": "m", "rail_origin": "m", "rail": "-", "tube_end": "m",
}
_SECTION = {"d": "m", "t": "m", "b": "m", "h": "m", "tf": "m", "tw": "m"}
"""The dimensions of a shape (``section: {shape: tube, d, t}``; fem.shapes.DIMENSIONS), m."""
_LINKS = ("bar", "bars", "crank")
"""Blocks whose ``J`` is a section's torsion constant (m^4); elsewhere (masses) ``J`` is an inertia."""
_SKIP = ("start", "end", "stop")


def unit_of(parts: list) -> str | None:
    """The unit of the number at a parsed key path (compare.studies.design.keypaths.parse), None where
    the path is not one this table knows.

    >>> unit_of(["robot", "bars", "area", "start"]), unit_of(["machine", "legs", 0, "bar", "E"])
    ('m^2', 'Pa')
    >>> unit_of(["masses", "platform", "m"]), unit_of(["workspace", "phi_deg"]), unit_of(["robot", "a"])
    ('kg', 'deg', 'm')
    >>> unit_of(["machine", "ground", "points", "B1", 0])
    'm'
    >>> unit_of(["machine", "legs", 0, "bar", "section", "d"]), unit_of(["machine", "legs", 0, "bar", "J"])
    ('m', 'm^4')
    >>> unit_of(["masses", "platform", "J", 2]), unit_of(["wrench", "mz"]), unit_of(["pose", "rz_deg"])
    ('kg m^2', 'N m', 'deg')
    """
    names = [p for p in parts if isinstance(p, str)]
    while names and names[-1] in _SKIP and len(names) > 1:
        names.pop()
    if not names:
        return None
    key = names[-1]
    if len(names) >= 3 and names[-2] == "points" and names[-3] in ("ground", "platform"):
        return "m"  # a machine's named point: [y, z] or [x, y, z]
    if len(names) >= 2 and names[-2] == "section":
        return _SECTION.get(key)
    if key == "J" and len(names) >= 2 and names[-2] in _LINKS:
        return "m^4"  # the torsion constant of a spatial link's section
    if key.endswith("_deg"):
        return "deg"
    if key == "m" and "masses" in names[:1]:
        return "kg"
    return _BY_KEY.get(key)


def parameter_unit(targets) -> str | None:
    """The unit of a parameter: that of its key paths (``targets``: the parameter's
    ``(parts, spelled, times, plus)``), where they agree; None where unknown or mixed."""
    units = {unit_of(list(t[0])) for t in targets}
    return units.pop() if len(units) == 1 else None


_COLUMN_UNITS = {"moving_mass_kg": "kg", "bar_mass_kg": "kg", "fem_vs_analytic_max": "relative", "poses": "-",
                 "valid_poses": "-"}


def column_unit(column: str, parameters: dict | None = None) -> str | None:
    """The unit of a result column or (``parameters``: name -> unit) a parameter; None where
    unknown (a text column, a parameter of mixed keys).

    >>> column_unit("min_k_trans_min_fem"), column_unit("max_rot_ellipsoid_major_fem"), column_unit("square_side_m_fem")
    ('N/m', 'rad/(N m)', 'm')
    >>> column_unit("area", {"area": "m^2"}), column_unit("status")
    ('m^2', None)
    """
    from compare.studies.design.lower import UNITS as LOWER_UNITS
    from compare.studies.indices import UNITS as INDEX_UNITS

    INDEX_UNITS = {**INDEX_UNITS, **LOWER_UNITS}
    if parameters and column in parameters:
        return parameters[column]
    # the longest index name inside the column: rot_ellipsoid_major (rad/(N m)) holds ellipsoid_major (m/N)
    found = [name for name in INDEX_UNITS if f"_{name}_" in f"_{column}_"]
    if found:
        return INDEX_UNITS[max(found, key=len)]
    if column.startswith(("circle_radius_m", "square_side_m")):
        return "m"
    if column.startswith("largest_parasitic_"):  # a lower machine's dependent coordinate
        return "rad" if column.removeprefix("largest_parasitic_").startswith("r") else "m"
    if column.startswith("fraction_within_spec"):
        return "-"
    return _COLUMN_UNITS.get(column)
