"""Every code block of the documentation is tested, so no snippet is a fragment and no command is
stale: README.md, CONTRIBUTING.md, CHANGELOG.md and every docs/**/*.md.

- A ```python block runs standalone in a scratch folder (the package installed, nothing else).
- A ```sh / ```bash / ```console block: each command (a ``$`` line of a console block) runs from
  a view of the repository root (its files linked into a scratch folder, ``cases/`` copied, so
  what a command writes -- ``--out out/`` -- lands in the scratch folder), with a timeout, and
  must exit 0 with no traceback; the long ones are listed in :data:`SLOW` and run under the
  ``slow`` marker.  A command that sets up an environment (a virtual environment, ``pip
  install``) or that cannot run here (a server, the test suite itself) is not run: it must be
  listed, with its reason, in :data:`SET_UP` or :data:`NOT_RUN`, and every entry there must still
  appear in the docs.
- Every other block names its language from :data:`NOT_CODE` (program output is ```text), so a
  bare fence or a misspelt language (```py) cannot slip past untested.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import pytest
from markdown_it import MarkdownIt

from conftest import ROOT

SHELL = {"sh", "bash", "console"}
NOT_CODE = {"text", "yaml", "json", "csv", "toml"}  # data and program output: read, not run

# Set-up commands: they make an environment, which the test run already is.  CI (.ci/run) runs
# the test command exactly and builds, installs and runs the wheel of the plain `pip install .`.
SET_UP = {
    "python3 -m venv .venv && . .venv/bin/activate && pip install -e . && python -m compare cases/case1.yaml":
        "the Quick start: a virtual environment and an editable install (CI: .ci/run)",
    "python3 -m venv .venv && . .venv/bin/activate && pip install . && cd ~ && python -m compare case1":
        "the Quick start's plain install (CI builds and installs the wheel and runs case1 outside the checkout)",
    'python -m pip install -e ".[test]" && python -m pytest -q':
        "the test suite itself: CI runs this exact command",
    'pip install -e ".[docs]"': "installs the docs extra (CI: .ci/run, then mkdocs build --strict)",
}
# Commands that are not set-up but cannot run inside the test suite.
NOT_RUN = {
    "mkdocs serve": "a server that runs until stopped; tests/test_docs_site.py builds the same site",
    "python -m pytest -q -m slow": "the test suite itself (CI runs it)",
    "python -m pytest -q -n 0 tests/test_cli.py": "the test suite itself",
}
# Commands that take more than ~5 s run under the slow marker (CI runs them): those listed here,
# and every one that writes files with --out (the figures alone take 5-10 s on a 2-core VM).
SLOW = {
    "python -m benchmarks --quick",   # 4.5 s; tests/test_benchmark_smoke.py runs it too
}
DEFAULT_TIMEOUT_S = 120   # a command in the default run that takes this long belongs in SLOW
SLOW_TIMEOUT_S = 600
MUST_BE_LISTED = re.compile(r"pip install|-m venv|\bpytest\b|mkdocs serve|make_figures|pvbatch|dask (scheduler|worker)")


def doc_files() -> list[Path]:
    root = [ROOT / name for name in ("README.md", "CONTRIBUTING.md", "CHANGELOG.md")]
    return [p for p in root if p.is_file()] + sorted((ROOT / "docs").rglob("*.md"))


@dataclass(frozen=True)
class Block:
    path: Path
    index: int   # 1-based, in the file's order of fences
    line: int    # 1-based line of the opening fence
    lang: str
    text: str

    @property
    def name(self) -> str:
        return f"{self.path.relative_to(ROOT).as_posix()}:{self.line} (block {self.index}, {self.lang or 'no language'})"


def blocks(path: Path) -> list[Block]:
    tokens = MarkdownIt("commonmark").parse(path.read_text(encoding="utf-8"))
    fences = [t for t in tokens if t.type in ("fence", "code_block")]
    return [Block(path, k + 1, t.map[0] + 1, (t.info.split() or [""])[0].lower() if t.type == "fence" else "indented",
                  t.content) for k, t in enumerate(fences)]


ALL = [b for path in doc_files() for b in blocks(path)]
PYTHON = [b for b in ALL if b.lang == "python"]


def commands(block: Block) -> list[str]:
    """The commands of a shell block: lines joined over a trailing backslash, blank and comment
    lines dropped; in a console block only the ``$ `` lines (the rest is output)."""
    lines, pending = [], ""
    for raw in block.text.splitlines():
        if block.lang == "console":
            if not pending:
                if not raw.startswith("$ "):
                    continue
                raw = raw[2:]
        line = pending + raw.strip()
        if line.endswith("\\"):
            pending = line[:-1].rstrip() + " "
            continue
        pending = ""
        if line and not line.startswith("#"):
            lines.append(line)
    return lines


def _bare(command: str) -> str:
    """The command without a trailing ``# comment``, as SET_UP, NOT_RUN and SLOW name it."""
    return re.sub(r"\s+#.*$", "", command).strip()


COMMANDS = [(b, _bare(c)) for b in ALL if b.lang in SHELL for c in commands(b)]


def test_the_docs_are_found():
    names = {p.relative_to(ROOT).as_posix() for p in doc_files()}
    assert {"README.md", "docs/index.md", "docs/cli.md", "docs/api.md"} <= names
    assert len(PYTHON) >= 3 and len(COMMANDS) >= 3


@pytest.mark.parametrize("block", [b for b in ALL if b.lang not in SHELL | {"python"}], ids=lambda b: b.name)
def test_every_other_block_names_a_language_of_data_or_output(block):
    assert block.lang in NOT_CODE, (
        f"{block.name}: a block that is neither python nor {sorted(SHELL)} must be one of {sorted(NOT_CODE)} "
        "(program output: ```text), so that no code block goes untested")


@pytest.mark.parametrize("block", PYTHON, ids=lambda b: b.name)
def test_python_block_runs(block, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a block may write files (cantilever.vtu)
    exec(compile(block.text, block.name, "exec"), {"__name__": "docs_block"})


def test_every_listed_command_is_in_the_docs():
    """SET_UP, NOT_RUN and SLOW name commands of the docs: an entry no page has any more is stale."""
    present = {c for _, c in COMMANDS}
    stale = (set(SET_UP) | set(NOT_RUN) | SLOW) - present
    assert not stale, f"listed in this test but in no code block of the docs: {sorted(stale)}"
    assert not set(SET_UP) & set(NOT_RUN) and not SLOW & (set(SET_UP) | set(NOT_RUN))


@pytest.fixture
def repository_view(tmp_path) -> Path:
    """The repository root as a command sees it, in a scratch folder: every entry linked but
    ``cases/`` (copied) and the folders a run would create (``out/``)."""
    view = tmp_path / "repo"
    view.mkdir()
    for entry in ROOT.iterdir():
        if entry.name in (".git", "out", "site", ".venv") or entry.name.endswith(".egg-info"):
            continue
        if entry.name == "cases":
            shutil.copytree(entry, view / "cases")
        else:
            (view / entry.name).symlink_to(entry)
    (tmp_path / "home").mkdir()
    return view


def is_slow(command: str) -> bool:
    return command in SLOW or "--out" in command.split()


IN_PROCESS = re.compile(r"python -m compare(?: [^|&;<>$`'\"\\()*?~]*)?")


def _run_in_process(command: str, cwd: Path, monkeypatch, capfd) -> None:
    """``python -m compare ARGS`` (no shell syntax) is ``compare.__main__.main(ARGS)``: the same
    code without an interpreter start, half a second less per command."""
    from compare.__main__ import main

    monkeypatch.chdir(cwd)
    code = main(command.split()[3:])
    err = capfd.readouterr().err
    assert code == 0, f"{command!r} exited {code}:\n{err[-3000:]}"


def _run(command: str, cwd: Path, timeout: float) -> None:
    env = dict(os.environ, HOME=str(cwd.parent / "home"), MPLBACKEND="Agg",
               PATH=os.pathsep.join([str(Path(sys.executable).parent), os.environ.get("PATH", "")]))
    start = time.perf_counter()
    try:
        done = subprocess.run(["bash", "-o", "pipefail", "-c", command], cwd=cwd, env=env, capture_output=True,
                              text=True, timeout=timeout, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{command!r} ran past {timeout} s" + ("" if timeout == SLOW_TIMEOUT_S else ": list it in SLOW"))
    took = time.perf_counter() - start
    assert done.returncode == 0, f"{command!r} exited {done.returncode} after {took:.1f} s:\n{done.stderr[-3000:]}"
    assert "Traceback" not in done.stderr, done.stderr[-3000:]


def _command_params():
    """Each distinct command once (README.md and docs/index.md share theirs), named by its first block."""
    seen: dict[str, list[Block]] = {}
    for block, command in COMMANDS:
        seen.setdefault(command, []).append(block)
    for command, where in seen.items():
        if command in SET_UP or command in NOT_RUN:
            continue
        marks = [pytest.mark.slow] if is_slow(command) else []
        also = f" (and {len(where) - 1} more)" if len(where) > 1 else ""
        yield pytest.param(where[0], command, marks=marks, id=f"{where[0].name}{also}: {command}")


@pytest.mark.parametrize(("block", "command"), list(_command_params()))
def test_shell_command_runs(block, command, repository_view, monkeypatch, capfd):
    assert not MUST_BE_LISTED.search(command), (
        f"{block.name}: {command!r} sets up an environment or cannot run in the suite: "
        "list it in SET_UP or NOT_RUN with the reason")
    if IN_PROCESS.fullmatch(command) and not is_slow(command):
        _run_in_process(command, repository_view, monkeypatch, capfd)
    else:
        _run(command, repository_view, SLOW_TIMEOUT_S if is_slow(command) else DEFAULT_TIMEOUT_S)


def test_the_command_parser_joins_continuations_and_reads_console_prompts():
    """Hand-made blocks: a continued line is one command, comments and output lines are not commands."""
    sh = Block(ROOT / "x.md", 1, 1, "sh", "# a comment\npython -m compare case1 \\\n  --quiet\n\nls  # list\n")
    assert commands(sh) == ["python -m compare case1 --quiet", "ls  # list"]
    console = Block(ROOT / "x.md", 1, 1, "console", "$ python -m compare --list\nbundled cases (...)\n$ echo \\\n ok\nok\n")
    assert commands(console) == ["python -m compare --list", "echo ok"]
    assert _bare("ls  # list") == "ls"
