"""Constraints between design parameters, ``"bar_length >= 1.5 * rail_distance"``, and on a
design's results, ``"moving_mass_kg <= 80"``.

A tiny parser of arithmetic over the parameters' names, the result columns' names and numbers
(``+ - * /``, parentheses, unary minus) with one comparison (``<= >= < >``): the case text is
never evaluated as Python.  A constraint that names parameters only is evaluated on the whole
sample at once, before any design runs, a design kept where the inequality holds.  One that names
a result column (:attr:`Constraint.on_results`) is evaluated on the finished rows
(:func:`breaches`): a design that breaks it is kept in the results, marked, and left out of the
best designs and the Pareto front.  A value that is unknown (NaN: no valid pose, an index that
does not exist) does not meet any inequality.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Callable

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.errors import CaseError

_TOKEN = re.compile(r"\s*(?:(\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?)|([A-Za-z_][A-Za-z0-9_]*)|(<=|>=|[-+*/()<>]))")
OPERATORS = {"<=": np.less_equal, ">=": np.greater_equal, "<": np.less, ">": np.greater}
MAX_LENGTH = 500


@dataclass(frozen=True)
class Constraint:
    """One inequality; ``holds(columns)`` -> (n,) bool over a sample given by parameter name."""

    text: str
    evaluate: Callable[[dict[str, NDArray]], NDArray[np.bool_]]
    names: tuple = ()
    """The parameters it names, in the parameters' order."""
    results: tuple = ()
    """The result columns it names, in the columns' order (none: a constraint on the sample)."""

    @property
    def on_results(self) -> bool:
        """It names a result column: applied to the finished rows, not to the sample."""
        return bool(self.results)

    def holds(self, columns: dict[str, NDArray]) -> NDArray[np.bool_]:
        with np.errstate(all="ignore"):
            return np.asarray(self.evaluate(columns), dtype=bool)


@dataclass(frozen=True)
class _Node:
    """A parsed sub-expression: ``evaluate(columns)``, and its value where it names no parameter
    (folded at parse time, in float64: ``0 / 0`` is refused there, never raised later)."""

    evaluate: Callable[[dict[str, NDArray]], NDArray | np.float64]
    value: np.float64 | None = None

    def __call__(self, cols):
        return self.evaluate(cols)


def _constant(value: np.float64) -> _Node:
    return _Node(lambda cols: value, value)


def _apply(operation, *nodes: _Node) -> _Node:
    if all(n.value is not None for n in nodes):
        with np.errstate(all="ignore"):
            return _constant(np.float64(operation(*(n.value for n in nodes))))
    return _Node(lambda cols: operation(*(n(cols) for n in nodes)))


def _tokens(text: str, where: str) -> list[tuple[str, str]]:
    out, pos = [], 0
    while pos < len(text):
        if text[pos:].strip() == "":
            break
        match = _TOKEN.match(text, pos)
        if match is None:
            raise CaseError(f"{where}: cannot read {text[pos:pos + 20]!r} (a constraint is names, numbers, "
                            "+ - * / ( ) and one of <= >= < >)", where)
        number, name, op = match.groups()
        out.append(("num", number) if number else ("name", name) if name else ("op", op))
        pos = match.end()
    return out


def parse_constraint(text: str, names: list[str], where: str, results: list[str] = ()) -> Constraint:
    """Parse ``text`` over the parameter ``names`` and the result columns ``results``;
    :class:`CaseError` at ``where`` naming the problem (an unknown name, a missing comparison, a
    stray token).

    >>> c = parse_constraint("b >= 2 * a - 0.1", ["a", "b"], "constraints[0]")
    >>> c.holds({"a": np.array([0.5, 1.0]), "b": np.array([1.0, 1.0])}).tolist()
    [True, False]
    >>> m = parse_constraint("moving_mass_kg <= 80", ["a"], "constraints[1]", ["moving_mass_kg"])
    >>> m.on_results, m.holds({"moving_mass_kg": np.array([79.0, 81.0, np.nan])}).tolist()
    (True, [True, False, False])
    """
    if not isinstance(text, str) or not text.strip():
        raise CaseError(f"{where}: must be an inequality as text, e.g. \"bar_length >= 1.5 * rail_distance\"", where)
    if len(text) > MAX_LENGTH:
        raise CaseError(f"{where}: longer than {MAX_LENGTH} characters", where)
    tokens = _tokens(text, where)
    pos = 0

    def peek():
        return tokens[pos] if pos < len(tokens) else ("end", "")

    def take():
        nonlocal pos
        pos += 1
        return tokens[pos - 1]

    used: list[str] = []

    def factor(depth: int) -> _Node:
        if depth > 50:
            raise CaseError(f"{where}: nested too deeply", where)
        kind, value = take() if pos < len(tokens) else ("end", "")
        if kind == "num":
            return _constant(np.float64(value))
        if kind == "name":
            if value not in names and value not in results:
                raise CaseError(f"{where}: {_unknown(value, names, results)}", where)
            used.append(value)
            return _Node(lambda cols: cols[value])
        if (kind, value) == ("op", "-"):
            return _apply(np.negative, factor(depth + 1))
        if (kind, value) == ("op", "("):
            inner = expression(depth + 1)
            if peek() != ("op", ")"):
                raise CaseError(f"{where}: a '(' is not closed", where)
            take()
            return inner
        shown = value or "the end"
        raise CaseError(f"{where}: expected a name, a number or '(' before {shown!r}", where)

    def term(depth: int) -> _Node:
        left = factor(depth)
        while peek() in (("op", "*"), ("op", "/")):
            op = take()[1]
            right = factor(depth)
            if op == "/" and right.value is not None and right.value == 0:
                raise CaseError(f"{where}: divides by zero (a constant divisor of 0 in {text.strip()!r})", where)
            left = _apply(np.multiply if op == "*" else np.divide, left, right)
        return left

    def expression(depth: int = 0) -> _Node:
        left = term(depth + 1)
        while peek() in (("op", "+"), ("op", "-")):
            op = take()[1]
            left = _apply(np.add if op == "+" else np.subtract, left, term(depth))
        return left

    lhs = expression()
    kind, op = peek()
    if kind != "op" or op not in OPERATORS:
        raise CaseError(f"{where}: needs one comparison (<=, >=, < or >) between two expressions", where)
    take()
    rhs = expression()
    if pos != len(tokens):
        raise CaseError(f"{where}: unexpected {tokens[pos][1]!r} after the inequality (one comparison only)", where)
    if not used:
        raise CaseError(f"{where}: names no parameter ({text.strip()!r} is the same for every design; the "
                        f"parameters: {', '.join(names)})", where)
    compare = OPERATORS[op]
    return Constraint(text.strip(), lambda cols: compare(lhs(cols), rhs(cols)),
                      tuple(n for n in names if n in used), tuple(c for c in results if c in used and c not in names))


TEXT_COLUMNS = ("status",)
"""The result columns that hold text (a constraint compares numbers)."""


def _unknown(name: str, names: list[str], results) -> str:
    """Why ``name`` is refused: neither a parameter nor a result column, with the nearest one."""
    import difflib

    if name in TEXT_COLUMNS:
        return f"{name!r} is a result column of text, not a number to constrain"
    hint = difflib.get_close_matches(name, [*names, *results], n=1)
    extra = f"; did you mean {hint[0]!r}?" if hint else ""
    return (f"{name!r} is not a parameter or a result column (the parameters: {', '.join(names)}; a result "
            f"column, e.g. moving_mass_kg or min_k_trans_min_fem{extra})") if results else \
        f"{name!r} is not a parameter (the parameters: {', '.join(names)}{extra})"


def breaches(constraints, rows: list[dict]) -> list[list[str]]:
    """Per row, the texts of the result ``constraints`` it breaks (empty: it meets them all).

    ``rows`` are design rows (column -> value); only the constraints with
    :attr:`Constraint.on_results` are applied.  A NaN value breaks the constraint (it is not
    known to hold).

    >>> c = parse_constraint("m <= 80", ["a"], "constraints[0]", ["m"])
    >>> breaches([c], [{"a": 1.0, "m": 70.0}, {"a": 2.0, "m": 90.0}])
    [[], ['m <= 80']]
    """
    on_rows = [c for c in constraints if c.on_results]
    out: list[list[str]] = [[] for _ in rows]
    if not on_rows or not rows:
        return out
    for c in on_rows:
        columns = {n: np.array([float(r[n]) for r in rows]) for n in (*c.names, *c.results)}
        for k in np.flatnonzero(~c.holds(columns)):
            out[k].append(c.text)
    return out
