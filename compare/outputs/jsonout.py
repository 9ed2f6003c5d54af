"""JSON output that stays valid JSON: NaN and infinities (an unreachable point, a singular
pose) become null."""
from __future__ import annotations

import json
import math
from typing import Any


def clean(value: Any) -> Any:
    """A copy of ``value`` with non-finite floats replaced by None (lists, tuples, dicts walked)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [clean(v) for v in value]
    return value


def dumps(value: Any) -> str:
    """Indented, strictly valid JSON with a final newline.

    >>> dumps({"a": float("nan"), "b": [1.0, float("inf")]})
    '{\\n  "a": null,\\n  "b": [\\n    1.0,\\n    null\\n  ]\\n}\\n'
    """
    return json.dumps(clean(value), indent=2, allow_nan=False) + "\n"
