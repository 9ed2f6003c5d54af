"""Key paths into a case file's mapping: ``robot.bars.area.start``, ``machine.legs[0].bar.length``,
``machine.ground.points.G1[0]`` -- the spelling every error message of the case loader uses.
A design parameter's key path may also say ``[*]`` for every item of a list
(``machine.legs[*].bar.section.d``: the six legs of a hexapod), which :func:`expand` spells out."""
from __future__ import annotations

import difflib
import re
from typing import Any

from compare.casefiles.errors import CaseError

_SEGMENT = re.compile(r"([^.\[\]]+)((?:\[\d+\])*)")


def parse(path: str) -> list[str | int]:
    """``"machine.legs[0].bar.length"`` -> ``["machine", "legs", 0, "bar", "length"]``.

    >>> parse("machine.ground.points.G1[0]")
    ['machine', 'ground', 'points', 'G1', 0]
    """
    if not isinstance(path, str) or not path.strip():
        raise ValueError("a key path must be text such as robot.bars.length")
    out: list[str | int] = []
    for part in path.strip().split("."):
        match = _SEGMENT.fullmatch(part)
        if match is None:
            raise ValueError(f"{path!r} is not a key path (keys separated by '.', list items as [0])")
        out.append(match.group(1))
        out.extend(int(i) for i in re.findall(r"\[(\d+)\]", match.group(2)))
    return out


def spell(parts: list[str | int]) -> str:
    """The inverse of :func:`parse`."""
    text = ""
    for p in parts:
        text += f"[{p}]" if isinstance(p, int) else (f".{p}" if text else str(p))
    return text


def lookup(data: Any, path: str, where: str) -> float:
    """The number at ``path`` in ``data``; :class:`CaseError` (at ``where``) naming the first
    segment the base case lacks, with the nearest key it has."""
    node = node_at(data, path, where)
    if isinstance(node, bool) or not isinstance(node, (int, float)):
        raise CaseError(f"{where}: {path}: is not a number in the base case (a design parameter replaces a "
                        "number of the base case)", where)
    return float(node)


def node_at(data: Any, path: str, where: str) -> Any:
    """What ``path`` reaches in ``data`` (a number, a list, a mapping); :class:`CaseError` as
    :func:`lookup`."""
    node = data
    parts = parse_or_raise(path, where)
    for k, part in enumerate(parts):
        here = spell(parts[:k]) or "the base case"
        if isinstance(part, int):
            if not isinstance(node, list) or part >= len(node):
                size = f"a list of {len(node)}" if isinstance(node, list) else "not a list"
                raise CaseError(f"{where}: {path}: {here} has no item [{part}] ({size})", where)
        else:
            if not isinstance(node, dict) or part not in node:
                keys = [str(key) for key in node] if isinstance(node, dict) else []
                hint = difflib.get_close_matches(part, keys, n=1, cutoff=0.5)
                extra = f" (did you mean {hint[0]!r}?)" if hint else (f"; it has {', '.join(sorted(keys))}" if keys else "")
                raise CaseError(f"{where}: {path}: {here} has no key {part!r}{extra}", where)
        node = node[part]
    return node


WILDCARD = "[*]"


def expand(data: Any, path: str, where: str) -> list[str]:
    """The key paths ``path`` stands for in ``data``: itself, or, where it has ``[*]``, one path per
    item of that list (nested ``[*]`` expand in turn); :class:`CaseError` (at ``where``) where the
    part before a ``[*]`` is not a list of the base case, or an empty one.

    >>> expand({"legs": [{"k": 1.0}, {"k": 2.0}]}, "legs[*].k", "p")
    ['legs[0].k', 'legs[1].k']
    """
    if not isinstance(path, str) or WILDCARD not in path:
        return [path]
    head, tail = path.split(WILDCARD, 1)
    node = node_at(data, head, where) if head else data
    if not isinstance(node, list) or not node:
        what = "an empty list" if isinstance(node, list) else "not a list"
        raise CaseError(f"{where}: {path}: {head or 'the base case'} is {what} in the base case ([*] stands for "
                        "every item of a list)", where)
    return [q for i in range(len(node)) for q in expand(data, f"{head}[{i}]{tail}", where)]


def parse_or_raise(path: str, where: str) -> list[str | int]:
    try:
        return parse(path)
    except ValueError as exc:
        raise CaseError(f"{where}: {exc}", where) from None


def assign(data: Any, parts: list[str | int], value: float) -> None:
    """Set the number at ``parts`` (checked by :func:`lookup` beforehand) to ``value``."""
    node = data
    for part in parts[:-1]:
        node = node[part]
    node[parts[-1]] = value
