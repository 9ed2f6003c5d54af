"""``python -m benchmarks --json`` without OpenSeesPy: every OpenSees field is null, never 0.

The OpenSees fields are named in the benchmark's docstring: ``opensees_us_per_pose``,
``opensees_setup_s``, ``opensees_poses``, ``opensees_variant`` (every key naming OpenSees), and the
two that compare against it, ``ratio`` (OpenSees time / ours) and ``max_rel_diff`` (|C - C_OpenSees|).
Without OpenSees none of them has a value; 0 would read as "OpenSees solved 0 poses" or "agrees".
"""
from __future__ import annotations

import json

from analytic import RobotParameters
from benchmarks.__main__ import EXTRA_KEYS, KEYS, analytic_rows, fem_rows, json_rows

COMPARED_WITH_OPENSEES = ("ratio", "max_rel_diff")


def _opensees_fields(row: dict) -> dict:
    return {k: v for k, v in row.items() if "opensees" in k or k in COMPARED_WITH_OPENSEES}


def test_every_opensees_field_of_the_json_is_null_without_opensees():
    params = RobotParameters()
    rows = fem_rows(params, [10], [1], repeat=1, sample=0, with_opensees=False)
    rows += analytic_rows(params, [10], repeat=1, variants=("C",))
    out = json.loads(json_rows(rows))
    assert [r["model"] for r in out] == ["fem", "analytic"]
    for row in out:
        fields = _opensees_fields(row)
        assert {"opensees_us_per_pose", "opensees_setup_s", "opensees_poses", "opensees_variant"} <= set(fields)
        assert fields == dict.fromkeys(fields), fields
        assert row["seconds"] > 0  # our own side did run


def test_the_json_rows_carry_every_documented_key():
    rows = json.loads(json_rows([{"model": "cli", "seconds": 1.0}]))
    assert list(rows[0]) == list(KEYS + EXTRA_KEYS)
