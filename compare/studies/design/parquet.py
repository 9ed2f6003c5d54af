"""A finished design study as one Parquet file (pyarrow): every design's row, the columns of the
CSV journal plus the marks a data tool filters on, each column's unit in its field metadata and
the study's description in the file's.

Read it with ``pandas.read_parquet``, ``polars.read_parquet`` or ``dask.dataframe.read_parquet``;
the units with ``pyarrow.parquet.read_schema(path).field(name).metadata[b"unit"]`` or, for all,
``json.loads(schema.metadata[b"pkm_stiffness"])["units"]``.  An unknown value (NaN in the
journal: no valid pose, an index that does not exist) is a null.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

from compare.studies.design.journal import INT_COLUMNS, TEXT_COLUMNS

MARKS = ("meets_constraints", "broken_constraints", "on_pareto_front")
"""The columns added to the journal's: whether a design with a valid pose meets every constraint
on the results (null where it has no valid pose), which it breaks ("; "-joined, "" for none), and
whether it is on the summary's Pareto front."""


def table(result, summary: dict):
    """The study's rows as a :class:`pyarrow.Table` (design order), units in the metadata."""
    import pyarrow as pa

    from compare.studies.design.evaluate import STATUS_OK, Evaluator
    from compare.studies.design.summary import broken
    from compare.studies.design.units import column_unit

    study = result.study
    rows = [r for r in result.rows if r is not None]
    columns = Evaluator.of(study).columns
    parameters = {p["name"]: p.get("unit") for p in summary["parameters"]}
    breaking = broken(study, rows)
    front = {e["design"] for e in (summary.get("pareto") or {}).get("front", [])}
    ok = [r["status"] == STATUS_OK for r in rows]
    data = {c: _array(pa, c, [r[c] for r in rows]) for c in columns}
    data["meets_constraints"] = pa.array([(r["design"] not in breaking) if good else None for r, good in zip(rows, ok)],
                                         type=pa.bool_())
    data["broken_constraints"] = pa.array(["; ".join(breaking.get(r["design"], [])) if good else None
                                           for r, good in zip(rows, ok)], type=pa.string())
    data["on_pareto_front"] = pa.array([r["design"] in front for r in rows], type=pa.bool_())
    units = {c: column_unit(c, parameters) for c in data}
    fields = [pa.field(c, data[c].type, metadata={"unit": units[c]} if units[c] else None) for c in data]
    meta = {"study": summary["case"], "file": summary.get("file"), "units": {c: u for c, u in units.items() if u},
            "objectives": summary["objectives"], "pareto": list(study.pareto),
            "parameters": summary["parameters"], "sampling": summary["sampling"],
            "result_constraints": [c.text for c in study.result_constraints], "fingerprint": study.fingerprint()}
    schema = pa.schema(fields, metadata={"pkm_stiffness": json.dumps(meta, default=str)})
    return pa.Table.from_arrays(list(data.values()), schema=schema)


def _array(pa, column: str, values: list):
    if column in TEXT_COLUMNS:
        return pa.array(values, type=pa.string())
    if column in INT_COLUMNS:
        return pa.array(values, type=pa.int64())
    return pa.array([None if math.isnan(v) else float(v) for v in values], type=pa.float64())


def write_parquet(path: Path, result, summary: dict) -> Path:
    """Write :func:`table` to ``path`` (zstd-compressed) and return it."""
    import pyarrow.parquet as pq

    pq.write_table(table(result, summary), path, compression="zstd")
    return Path(path)
