"""Case files as YAML 1.2 (core schema), with the line and column of every value.

ruamel.yaml's safe loader implements YAML 1.2: ``010`` is the integer 10, ``1:30`` is text,
``yes``/``on`` are text, ``2e11`` and ``200.0e9`` are numbers.  On top of it this loader refuses
what a case file never needs and a hostile one uses:

- aliases (``*name``, also ``<<: *name``): a few hundred bytes of them expand to gigabytes;
- tags other than the core schema's (``!!python/object``, ``!custom``);
- duplicate keys in a mapping (the later one would silently win);
- keys that are not plain scalars, and nesting deeper than :data:`MAX_DEPTH`;
- more than one document.

Every value's position is kept by its key path (``robot.bars.E``, ``trajectory.poses[3].y``)
in :attr:`Document.marks`, so errors can say ``case.yaml:12:7``.
"""
from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass, field
from typing import Any

MAX_DEPTH = 32
"""Deepest nesting of mappings and lists accepted (a case needs 4)."""
CORE_TAGS = {f"tag:yaml.org,2002:{t}" for t in ("str", "int", "float", "bool", "null", "map", "seq")}
RESOLVER_EXTRAS = {f"tag:yaml.org,2002:{t}" for t in ("timestamp", "merge", "value", "yaml")}
"""Types ruamel's resolver gives plain scalars beyond the core schema: those are text here."""


REFUSED_CATEGORIES = ("Cc", "Cf", "Zl", "Zp")
"""Unicode categories no text of a case may hold (controls, format characters such as the bidi
override U+202E, line and paragraph separators): they would reach the user's terminal."""


def refused_character(text: str, allowed: str = "") -> str | None:
    r"""The first character of ``text`` in :data:`REFUSED_CATEGORIES` other than ``allowed``,
    or None.

    >>> refused_character("leg\u202e1"), refused_character("a\tb", allowed="\t"), refused_character("Möller")
    ('\u202e', None, None)
    """
    if text.isprintable():  # the common case, in C
        return None
    return next((c for c in text if c not in allowed and unicodedata.category(c) in REFUSED_CATEGORIES), None)


def describe_character(c: str) -> str:
    """'the control character U+001B', 'the format character U+202E (RIGHT-TO-LEFT OVERRIDE)'."""
    kind = {"Cc": "control", "Cf": "format", "Zl": "line separator", "Zp": "paragraph separator"}.get(
        unicodedata.category(c), "unprintable")
    name = unicodedata.name(c, "")
    return f"the {kind} character U+{ord(c):04X}" + (f" ({name})" if name else "")


class YamlError(ValueError):
    """Text that is not an acceptable case document; ``line`` and ``column`` are 1-based (0: unknown)."""

    def __init__(self, message: str, line: int = 0, column: int = 0):
        super().__init__(message)
        self.line, self.column = line, column


@dataclass(frozen=True)
class Mark:
    line: int
    column: int

    def __str__(self) -> str:
        return f"{self.line}:{self.column}"


@dataclass
class Document:
    """Parsed YAML: plain dicts, lists, str, int, float, bool and None, and the positions.

    ``marks[path]`` is where the value at key path ``path`` starts; ``key_marks[path]`` where
    its key does (for mapping entries).
    """

    data: Any
    marks: dict[str, Mark] = field(default_factory=dict)
    key_marks: dict[str, Mark] = field(default_factory=dict)


def short(value: Any, limit: int = 60) -> str:
    """repr of ``value`` cut to about ``limit`` characters (a value is never echoed whole).

    >>> short("x" * 1000)[:12], len(short("x" * 1000)) < 90
    ("'xxxxxxxxxxx", True)
    """
    try:
        text = repr(value) if not isinstance(value, (dict, list)) else _outline(value)
    except RecursionError:
        text = "<nested too deep>"
    return text if len(text) <= limit else text[:limit] + f"... ({len(text):,} characters)"


def _outline(value) -> str:
    if isinstance(value, dict):
        keys = ", ".join(str(k)[:20] for k in list(value)[:5])
        return "{" + keys + (", ..." if len(value) > 5 else "") + "} (a mapping)"
    return f"a list of {len(value)} items"


_QUOTED_OR_COMMENT = re.compile(r"""'(?:[^']|'')*'|"(?:[^"\\]|\\.)*"|(?:(?<=\s)|^)#[^\n]*""", re.M)


def check_flow_depth(text: str) -> None:
    """Refuse flow collections (``[[[...``, ``{{{...``) nested deeper than MAX_DEPTH, in linear
    time, before the parser sees them (its time grows with the square of the depth)."""
    import numpy as np

    plain = _QUOTED_OR_COMMENT.sub(lambda m: re.sub(r"[^\n]", " ", m.group()), text)
    codes = np.frombuffer(plain.encode("utf-32-le"), dtype=np.uint32)
    step = np.zeros(len(codes), dtype=np.int64)
    step[(codes == ord("[")) | (codes == ord("{"))] = 1
    step[(codes == ord("]")) | (codes == ord("}"))] = -1
    depth = np.cumsum(step)
    deep = np.flatnonzero(depth > MAX_DEPTH)
    if deep.size:
        at = int(deep[0])
        line = plain.count("\n", 0, at) + 1
        column = at - (plain.rfind("\n", 0, at) + 1) + 1
        raise YamlError(f"nested deeper than {MAX_DEPTH} levels", line, column)


def load(text: str) -> Document:
    """Parse one YAML 1.2 document; raise :class:`YamlError` with the line and column.

    One pass over ruamel's parser events builds the data and the marks (no node graph, so an
    alias is refused where it stands, before anything could expand it).
    """
    from ruamel.yaml import YAML
    from ruamel.yaml.error import MarkedYAMLError, YAMLError

    check_flow_depth(text)
    try:
        doc = _from_events(YAML(typ="safe", pure=True).parse(text))
    except YamlError:
        raise
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        problem = (exc.problem or exc.context or "not valid YAML").strip()
        problem = problem if len(problem) <= 120 else problem[:120] + "..."
        raise YamlError(f"not valid YAML: {problem}",
                        *((mark.line + 1, mark.column + 1) if mark is not None else (0, 0))) from None
    except RecursionError:
        raise YamlError(f"nested deeper than {MAX_DEPTH} levels") from None
    except (YAMLError, AssertionError, ValueError, TypeError) as exc:  # ruamel asserts on %YAML 1.3
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise YamlError(f"not valid YAML: {short(first, 120)}") from None
    if doc is None:
        raise YamlError("the file holds no YAML document (it is empty or only comments)")
    return doc


class _Open:
    """A mapping or list being built: its path, depth and (mappings) the key waiting for a value."""

    __slots__ = ("value", "path", "depth", "key", "key_marks")

    def __init__(self, value, path: str, depth: int):
        self.value, self.path, self.depth = value, path, depth
        self.key, self.key_marks = None, {}


def _from_events(events) -> Document | None:
    from ruamel.yaml.events import (AliasEvent, DocumentStartEvent, MappingEndEvent, MappingStartEvent,
                                    ScalarEvent, SequenceEndEvent, SequenceStartEvent)

    doc, stack, documents = Document(None), [], 0
    for event in events:
        m = event.start_mark
        mark = Mark(m.line + 1, m.column + 1)
        if isinstance(event, AliasEvent):
            raise YamlError(f"alias *{str(event.anchor)[:30]} -- aliases are not accepted in a case file "
                            "(they can expand without bound); write the value out", mark.line, mark.column)
        if isinstance(event, DocumentStartEvent):
            documents += 1
            if documents > 1:
                raise YamlError("not valid YAML: expected a single document in the stream (a case file holds one)",
                                mark.line, mark.column)
            if event.version not in (None, (1, 2)):
                version = ".".join(map(str, event.version))
                raise YamlError(f"%YAML {version}: case files are read as YAML 1.2 (where 010 is 10 and 1:30 is text); "
                                "remove the directive", mark.line, mark.column)
            continue
        if isinstance(event, (MappingEndEvent, SequenceEndEvent)):
            done = stack.pop()
            if not stack:
                doc.data = done.value
            continue
        if not isinstance(event, (ScalarEvent, MappingStartEvent, SequenceStartEvent)):
            continue  # stream and document ends
        parent = stack[-1] if stack else None
        if parent is not None and isinstance(parent.value, dict) and parent.key is None:
            parent.key = _key(event, mark, parent, doc)  # a mapping's key
            continue
        if parent is None:
            path, depth = "", 0
        elif isinstance(parent.value, dict):
            path, depth = _join(parent.path, parent.key), parent.depth + 1
        else:
            path, depth = f"{parent.path}[{len(parent.value)}]", parent.depth + 1
        doc.marks[path] = mark
        if depth > MAX_DEPTH:
            raise YamlError(f"nested deeper than {MAX_DEPTH} levels", mark.line, mark.column)
        kind = {ScalarEvent: "str", MappingStartEvent: "map", SequenceStartEvent: "seq"}[type(event)]
        tag = _tag(event, kind, mark)
        if isinstance(event, ScalarEvent):
            value = core_scalar(event.value, event.style, tag, mark)
        else:
            value = {} if kind == "map" else []
        if parent is not None:
            if isinstance(parent.value, dict):
                parent.value[parent.key] = value
                parent.key = None
            else:
                parent.value.append(value)
        elif isinstance(event, ScalarEvent):
            doc.data = value
        if not isinstance(event, ScalarEvent):
            stack.append(_Open(value, path, depth))
    return doc if documents else None


def _tag(event, kind: str, mark: Mark) -> str:
    """The core-schema tag of a node: its explicit tag (which must be a core one) or its kind."""
    tag = event.tag
    if tag is None or str(tag) in ("!", ""):
        return f"tag:yaml.org,2002:{kind}"
    tag = str(tag)
    if tag.startswith("!!"):
        tag = "tag:yaml.org,2002:" + tag[2:]
    if tag not in CORE_TAGS:
        raise YamlError(f"tag {short(tag, 60)} is not accepted (only the YAML 1.2 core types: text, numbers, "
                        "true/false, null, mappings, lists)", mark.line, mark.column)
    return tag


def _key(event, mark: Mark, parent: _Open, doc: Document):
    from ruamel.yaml.events import ScalarEvent

    if not isinstance(event, ScalarEvent):
        raise YamlError("a key must be plain text", mark.line, mark.column)
    key = core_scalar(event.value, event.style, _tag(event, "str", mark), mark)
    bad = refused_character(str(key))
    if bad is not None:  # keys are names: point names, reference columns; they reach the terminal
        raise YamlError(f"a key contains {describe_character(bad)}; a key is one line of printable text",
                        mark.line, mark.column)
    if key in parent.value or key in parent.key_marks:
        first = parent.key_marks[key]
        raise YamlError(f"duplicate key {short(str(key), 40)} in {parent.path or 'the top level'} "
                        f"(first at line {first.line}): each key may appear once", mark.line, mark.column)
    parent.key_marks[key] = mark
    doc.key_marks[_join(parent.path, key)] = mark
    return key


_CORE = {
    "null": re.compile(r"null|Null|NULL|~|"),
    "bool": re.compile(r"true|True|TRUE|false|False|FALSE"),
    "int": re.compile(r"[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+"),
    "float": re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?|[-+]?\.(inf|Inf|INF)|\.(nan|NaN|NAN)"),
}


def core_scalar(value: str, style, tag: str, mark: Mark):
    """A scalar by the YAML 1.2 core schema: a plain one is null, bool, int, float or text by its
    form alone (ruamel's extensions -- 1_000, 0b101, timestamps -- are text here, and .5e3 is a
    float); a quoted one is text unless a core tag is written on it.

    >>> [core_scalar(v, None, "", Mark(1, 1)) for v in ("010", "1:30", ".5e3", "1_000", "yes", "~")]
    [10, '1:30', 500.0, '1_000', 'yes', None]
    """
    kind = tag.rsplit(":", 1)[-1]
    if style is not None and kind == "str":
        return value
    if style is None:
        kind = next((k for k, pattern in _CORE.items() if pattern.fullmatch(value)), "str")
    elif not _CORE.get(kind, re.compile("")).fullmatch(value):  # !!int "x"
        raise YamlError(f"{short(value)} is not a valid {kind}", mark.line, mark.column)
    if kind == "null":
        return None
    if kind == "bool":
        return value.lower() == "true"
    if kind == "int":
        return int(value[2:], 8) if value.startswith("0o") else int(value[2:], 16) if value.startswith("0x") \
            else int(value)
    if kind == "float":
        text = value.lstrip("+").lower()
        number = float(text.replace(".inf", "inf").replace(".nan", "nan"))
        if number == 0.0 and re.search(r"[1-9]", value.split("e")[0].split("E")[0]):
            raise YamlError(f"{short(value)} underflows to 0 in double precision", mark.line, mark.column)
        return number
    return value


def _join(path: str, key) -> str:
    return f"{path}.{key}" if path else str(key)
