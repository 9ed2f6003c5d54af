"""The case files shipped with the tool (``cases/`` of the project) and finding one by its name.

``python -m compare case1.yaml`` from anywhere: a bare name that is not a file in the working
directory is looked up among the bundled cases (``.yaml`` may be left out); if it is not there
either, the nearest bundled names are suggested.
"""
from __future__ import annotations

import difflib
from pathlib import Path

from compare.casefiles.errors import CaseError


def _folder() -> Path:
    """Where the bundled cases are: inside the installed package (``compare/bundled_cases``, where
    a wheel puts the project's ``cases/`` folder, setup.py), else the checkout's ``cases/`` next to
    this package (an editable install, or ``python -m compare`` run from the checkout)."""
    package = Path(__file__).resolve().parent.parent  # compare/
    installed = package / "bundled_cases"
    return installed if installed.is_dir() else package.parent / "cases"


FOLDER = _folder()
"""The bundled cases: the project's ``cases/`` folder (with its subfolders), wherever it was installed."""


def bundled_cases() -> list[Path]:
    """Every bundled case file, sorted by its path relative to :data:`FOLDER`."""
    if not FOLDER.is_dir():
        return []
    return sorted(FOLDER.rglob("*.yaml"), key=lambda p: p.relative_to(FOLDER).as_posix())


def resolve(name: str) -> Path:
    """The case file ``name`` names: itself if it exists, else a bundled case of that name.

    Raises :class:`CaseError` with the nearest bundled names when neither exists.
    """
    if not name.strip():
        raise CaseError("the case file name is empty: give a case file (python -m compare --list shows the bundled ones)")
    path = Path(name)
    if path.exists() or path.is_symlink():
        return path
    candidates = bundled_cases()
    relative = {p.relative_to(FOLDER).as_posix(): p for p in candidates}
    for key in (name, f"{name}.yaml", name.removeprefix("cases/"), f"{name.removeprefix('cases/')}.yaml"):
        if key in relative:
            return relative[key]
    by_name = {p.name: p for p in candidates}
    for key in (path.name, f"{path.name}.yaml"):
        if len(path.parts) == 1 and key in by_name:
            return by_name[key]
    names = list(relative)
    near = difflib.get_close_matches(name.removeprefix("cases/"), names, n=3, cutoff=0.4) or \
        difflib.get_close_matches(path.name, [p.name for p in candidates], n=3, cutoff=0.4)
    hint = f"; did you mean {', '.join(near)}?" if near else ""
    where = f"not a file here, nor a bundled case in {FOLDER}" if candidates else "no such file"
    raise CaseError(f"{name}: no such case file ({where}){hint} -- python -m compare --list shows them")


def describe(path: Path) -> str:
    """The one-line name of a bundled case (its ``name`` key), or why it cannot be read."""
    from compare.casefiles import yaml12

    try:
        data = yaml12.load(path.read_text(encoding="utf-8")).data
        return str(data.get("name", "")).strip() if isinstance(data, dict) else ""
    except (OSError, ValueError) as exc:
        return f"(unreadable: {str(exc)[:60]})"


def listing() -> str:
    """``python -m compare --list``: every bundled case with its name, one per line."""
    cases = bundled_cases()
    if not cases:
        return f"no bundled cases (no folder {FOLDER})\n"
    rows = [(p.relative_to(FOLDER).as_posix(), describe(p)) for p in cases]
    width = max(len(r[0]) for r in rows)
    lines = [f"bundled cases ({FOLDER}); run one with python -m compare NAME:"]
    lines += [f"  {name.ljust(width)}  {text}" for name, text in rows]
    return "\n".join(lines) + "\n"
