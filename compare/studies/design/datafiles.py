"""The data files of a finished study beside the CSV journal: ``<stem>.parquet`` (every design's
row, :mod:`.parquet`) and ``<stem>_best.nc`` (the best design's maps, :mod:`.netcdf`).

They need the optional extra ``data`` (pyarrow; xarray, with pandas, writing NetCDF through
scipy, a base dependency): ``pip install -e ".[data]"`` in a checkout, about 270 MB that a plain
install does not carry.  The design file's ``outputs: {parquet: true, netcdf: true}`` asks for
them: where the extra is missing such a study is refused before any design runs (exit 2).  Left
out (the default), each is written where its libraries are installed, else a note says why it is
not; the CSV journal is written either way.
"""
from __future__ import annotations

import importlib

KINDS = ("parquet", "netcdf")
NEEDS = {"parquet": ("pyarrow",), "netcdf": ("xarray",)}
"""The modules each file needs (xarray brings pandas; its NetCDF engine is scipy's netcdf3)."""
EXTRA = 'the extra "data": pip install -e ".[data]" in the checkout, or pip install pyarrow xarray'


def missing(kind: str) -> list[str]:
    """The modules of ``kind`` that do not import here (empty: the file can be written)."""
    out = []
    for name in NEEDS[kind]:
        try:
            importlib.import_module(name)
        except ImportError:
            out.append(name)
    return out


def refusal(kind: str, modules: list[str]) -> str:
    """The one-line reason a requested file cannot be written."""
    keeps = "the rows are in the CSV results file" if kind == "parquet" else \
        "the best design's maps are in its <stem>_best/ files"
    return (f"outputs.{kind}: needs {' and '.join(modules)}, not installed here ({EXTRA}); or leave "
            f"outputs.{kind} out: {keeps} either way")


def file_name(kind: str, stem: str) -> str:
    return f"{stem}.parquet" if kind == "parquet" else f"{stem}_best.nc"


def plan(requested: dict, base_kind: str, stem: str) -> tuple[list[str], list[str]]:
    """The files to write (kinds) and the notes on those left out, from the study's
    ``requested`` (kind -> True, False or None: the default)."""
    write, notes = [], []
    for kind in KINDS:
        asked = requested.get(kind)
        if asked is False or (kind == "netcdf" and base_kind == "pose"):
            continue
        gone = missing(kind)
        if not gone:
            write.append(kind)
        elif asked is None:
            keeps = f"the rows are in {stem}_designs.csv" if kind == "parquet" else \
                f"the best design's maps are in {stem}_best/"
            notes.append(f"note: no {file_name(kind, stem)}: {' and '.join(gone)} not installed ({EXTRA}); {keeps}")
    return write, notes
