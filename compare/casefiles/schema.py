"""Checked access to a nested mapping from a case file.

Every read names the key path in its error (``robot.bars.E: must be > 0, got -1.0``); keys that
nobody read are refused at ``close()`` with the nearest known key suggested.
"""
from __future__ import annotations

import difflib
import math
from typing import Any, Iterable

from compare.casefiles.errors import CaseError
from compare.casefiles.yaml12 import describe_character, refused_character, short

REQUIRED = object()
LINE_BREAKS = "\t\n\r\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029"
"""Tabs and what ``str.splitlines`` breaks at."""


def check_text(value: str, path: str, one_line: bool = False) -> str:
    """Refuse text holding a control or format character (``one_line``: also a line break or
    tab), naming the key path and the code point."""
    bad = refused_character(value, "" if one_line else "\t\n")
    if bad is not None:
        if one_line and bad in LINE_BREAKS:
            raise CaseError(f"{path}: must be one line of text, without {describe_character(bad)}", path)
        allowed = "a name is one line of printable text" if one_line else "text may hold line breaks and tabs only"
        raise CaseError(f"{path}: contains {describe_character(bad)}; {allowed}", path)
    return value


def _describe(value: Any) -> str:
    """What a value is, cut short (a hostile value is never echoed whole)."""
    if isinstance(value, str):
        return f"the string {short(value)}"
    if value is None:
        return "nothing (null)"
    if isinstance(value, dict):
        return short(value)
    if isinstance(value, list):
        return short(value)
    return f"{type(value).__name__} {short(value)}"


class Section:
    """A mapping of a case file at key path ``path``, read field by field."""

    def __init__(self, data: Any, path: str, known: Iterable[str] = ()):
        if not isinstance(data, dict):
            raise CaseError(f"{path or 'the case file'}: expected a mapping of keys, got {_describe(data)}", path)
        self.data = data
        self.path = path
        self.known = set(known)
        self.read: set[str] = set()

    def key_path(self, key: str) -> str:
        return f"{self.path}.{key}" if self.path else key

    def has(self, key: str) -> bool:
        self.known.add(key)
        return key in self.data

    def raw(self, key: str, default: Any = REQUIRED, alternative: str = "") -> Any:
        """The value of ``key``; ``default`` when the key is absent.  A key that is present but
        empty (``key:`` or ``key: ~``) is refused: a null is never read as the default."""
        self.known.add(key)
        self.read.add(key)
        if key not in self.data:
            if default is REQUIRED:
                typo = self.misspelling(key)
                extra = f"; found {short(typo, 40)} -- a misspelling?" if typo else ""
                alternative = f"; {alternative}" if alternative else ""
                raise CaseError(f"{self.key_path(key)}: missing (required{alternative}){extra}",
                                self.path if typo is None else self.key_path(typo), at_key=typo is not None)
            return default
        if self.data[key] is None:
            raise CaseError(f"{self.key_path(key)}: is empty (null); give a value, or leave the key out "
                            "for its default", self.key_path(key))
        return self.data[key]

    def number(
        self,
        key: str,
        default: Any = REQUIRED,
        *,
        positive: bool = False,
        nonnegative: bool = False,
        integer: bool = False,
    ) -> float:
        value = self.raw(key, default)
        if value is None:  # the default itself
            return None
        return check_number(value, self.key_path(key), positive=positive, nonnegative=nonnegative,
                            integer=integer)

    def string(self, key: str, default: Any = REQUIRED, choices: Iterable[str] | None = None) -> str:
        value = self.raw(key, default)
        path = self.key_path(key)
        if not isinstance(value, str):
            raise CaseError(f"{path}: must be text, got {_describe(value)}", path)
        check_text(value, path)  # an escape sequence would reach the user's terminal through the report
        if choices is not None and value not in choices:
            choices = list(choices)
            hint = difflib.get_close_matches(value[:100], choices, n=1)
            extra = f" (did you mean {hint[0]!r}?)" if hint else ""
            raise CaseError(f"{path}: {short(value)} is not one of {', '.join(map(repr, choices))}{extra}", path)
        return value

    def name(self, key: str, default: Any = REQUIRED) -> str:
        """A name shown on the terminal (the case's, a leg's): one line of printable text, stripped."""
        value = self.raw(key, default)
        if not isinstance(value, str):
            raise CaseError(f"{self.key_path(key)}: must be text, got {_describe(value)}", self.key_path(key))
        return check_text(value.strip(), self.key_path(key), one_line=True)

    def misspelling(self, *keys: str) -> str | None:
        """The key of this mapping nobody knows that is nearest to one of ``keys`` (a valid key
        is never offered as a misspelling of another)."""
        unknown = [str(k) for k in self.data if str(k) not in self.known and str(k) not in keys]
        for key in keys:
            typo = difflib.get_close_matches(key, unknown, n=1, cutoff=0.5)
            if typo:
                return typo[0]
        return None

    def section(self, key: str, required: bool = True) -> "Section | None":
        value = self.raw(key, REQUIRED if required else None)
        if value is None:
            return None
        return Section(value, self.key_path(key))

    def close(self) -> None:
        """Refuse keys that were never read, suggesting the nearest known key."""
        for key in self.data:
            if key in self.read:
                continue
            name = str(key)
            hint = difflib.get_close_matches(name[:100], sorted(self.known), n=1, cutoff=0.5)
            extra = f" (did you mean {hint[0]!r}?)" if hint else ""
            known = f"; known keys: {', '.join(sorted(self.known))}" if self.known else ""
            shown = name if len(name) <= 60 else short(name)
            raise CaseError(f"{self.path + '.' if self.path else ''}{shown}: unknown key{extra}{known}",
                            self.key_path(name), at_key=True)


def check_number(value: Any, path: str, *, positive: bool = False, nonnegative: bool = False,
                 integer: bool = False) -> float:
    """Check that ``value`` is a finite number (not bool), optionally > 0, >= 0, integral."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise CaseError(f"{path}: must be a number, got {_describe(value)}", path)
    try:
        value = float(value) if not integer else value
    except OverflowError:  # an integer beyond the float range
        raise CaseError(f"{path}: must be a finite number, got {short(value)}", path) from None
    if not math.isfinite(value):
        raise CaseError(f"{path}: must be a finite number, got {short(value)}", path)
    if integer and int(value) != value:
        raise CaseError(f"{path}: must be a whole number, got {short(value)}", path)
    if positive and not value > 0:
        raise CaseError(f"{path}: must be > 0, got {short(value)}", path)
    if nonnegative and not value >= 0:
        raise CaseError(f"{path}: must be >= 0, got {short(value)}", path)
    return int(value) if integer else float(value)
