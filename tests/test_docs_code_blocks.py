"""Every code block of the documentation is tested, so no snippet is a fragment and no command is
stale: README.md, CONTRIBUTING.md, CHANGELOG.md and every docs/**/*.md.

- A ```python block runs standalone in a scratch folder (the package installed, nothing else).
- A ```sh / ```bash / ```console block runs as one script (the ``$`` lines of a console block)
  from a view of the repository root -- its entries linked into a scratch folder, ``cases/``
  copied, so that what a command writes (``--out out/``) lands in the scratch folder -- with a
  timeout, in a process group of its own (killed at the end, background jobs included), and
  must exit 0 with no traceback.  The default run takes the cheap blocks only: those whose
  commands are all ``python -m compare ...`` without ``--out`` (run in-process, a fraction of a
  second each) and none listed in :data:`SLOW`; every other block -- any other program, files
  written, a design study -- runs under the ``slow`` marker (CI runs it), so a long command added
  to a page cannot slow the default run down.
- A command that sets up an environment (a virtual environment, ``pip install``) or that cannot
  run here (a server, the test suite itself, minutes of timing runs) is taken out of its block's
  script: it must be listed, with its reason, in :data:`SET_UP` or :data:`NOT_RUN` (a command
  matching :data:`MUST_BE_LISTED` that is not listed fails), and every entry there must still
  appear in the docs; ``python -m pytest ...`` (the suite itself) is not run by rule (:data:`SUITE`).
- Every other block names its language from :data:`NOT_CODE` (program output is ```text), so a
  bare fence or a misspelt language (```py) cannot slip past untested.
"""
from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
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
    'pip install -e ".[data]"': "installs the data extra (CI: .ci/run, then the Parquet and NetCDF tests)",
}
# Commands that are not set-up but cannot run inside the test suite.
NOT_RUN = {
    "mkdocs serve": "a server that runs until stopped; tests/test_docs_site.py builds the same site",
    # timing runs of minutes each (past 600 s on the shared 2-core VM); the same code runs in
    # `python -m benchmarks --quick` and the reduced design benchmark of the same blocks, and in
    # tests/test_benchmark_smoke.py and tests/test_benchmark_design_output.py
    "python -m benchmarks": "the full timing table: minutes",
    "python -m benchmarks --json": "the full timing table as JSON: minutes",
    "python -m benchmarks --no-opensees": "the full timing table without OpenSees: minutes",
    "python -m benchmarks --design": "the 1,000-design benchmark: minutes",
}
# `python -m compare` commands that take more than ~5 s without --out: their block runs under the
# slow marker (so does every block with another program, or with --out: the figures alone take
# 5-10 s on a 2-core VM).
SLOW: set[str] = set()
DEFAULT_TIMEOUT_S = 120   # a block in the default run that takes this long belongs in SLOW
SLOW_TIMEOUT_S = 600
MUST_BE_LISTED = re.compile(r"pip install|-m venv|\bpytest\b|mkdocs serve|make_figures|pvbatch")


def doc_files() -> list[Path]:
    root = [ROOT / name for name in ("README.md", "CONTRIBUTING.md", "CHANGELOG.md")]
    return [p for p in root if p.is_file()] + sorted((ROOT / "docs").rglob("*.md"))


@dataclass(frozen=True)
class Block:
    path: Path
    index: int   # 1-based, in the file's order of code blocks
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


@dataclass(frozen=True)
class Command:
    text: str             # as the shell reads it, comments outside quotes removed
    lines: tuple          # the block's lines it spans (0-based)

    @property
    def head(self) -> str:
        """Its first line: how SET_UP, NOT_RUN and SLOW name it."""
        return self.text.split("\n", 1)[0].strip()


def _scan(line: str, quote: str | None) -> tuple[str, str | None]:
    """``line`` without a ``# comment`` outside quotes, and the quote still open at its end."""
    out, i = [], 0
    while i < len(line):
        c = line[i]
        if quote is None and c == "#" and (i == 0 or line[i - 1].isspace()):
            break
        if c == "\\" and quote != "'":
            out.append(line[i:i + 2])
            i += 2
            continue
        if c in "\"'" and quote in (None, c):
            quote = None if quote == c else c
        out.append(c)
        i += 1
    return "".join(out), quote


def commands(block: Block) -> list[Command]:
    """The commands of a shell block: a line continued over a trailing backslash or an open quote
    (``python -c "..."`` over several lines) is one command; blank and comment lines are none; in a
    console block only the ``$ `` lines and their continuations count (the rest is output)."""
    found, parts, spans, quote = [], [], [], None
    for k, raw in enumerate(block.text.splitlines()):
        if block.lang == "console" and not parts:
            if not raw.startswith("$ "):
                continue
            raw = raw[2:]
        code, quote = _scan(raw, quote)
        if not parts and not code.strip():
            continue
        parts.append(code if quote or (parts and "\n" in "".join(parts)) else code.strip())
        spans.append(k)
        if quote is not None:
            parts.append("\n")
            continue
        if parts[-1].rstrip().endswith("\\"):
            parts[-1] = parts[-1].rstrip()[:-1].rstrip() + " "
            continue
        found.append(Command("".join(parts).strip(), tuple(spans)))
        parts, spans = [], []
    if parts:
        found.append(Command("".join(parts).strip(), tuple(spans)))
    return found


ALL = [b for path in doc_files() for b in blocks(path)]
IN_ORDER = {"docs/design-data.md": "a notebook-style walk through a finished study: its blocks run one after the "
                                   "other on a small study by tests/test_design_data_walkthrough.py"}
# Pages whose ```python blocks are the cells of one session (each needs the ones before it).
PYTHON = [b for b in ALL if b.lang == "python" and b.path.relative_to(ROOT).as_posix() not in IN_ORDER]
SHELL_BLOCKS = [b for b in ALL if b.lang in SHELL]


# Not run, by rule: the test suite itself (a page naming the tests that check a claim); those
# tests run in every test run, and CI runs the suite.
SUITE = re.compile(r"python -m pytest\b[^\n&|;]*")


def listed(command: Command) -> bool:
    return command.head in SET_UP or command.head in NOT_RUN or bool(SUITE.fullmatch(command.text))


def script(block: Block) -> tuple[str, list[Command]]:
    """The block as the test runs it (the listed commands taken out) and the commands it runs."""
    lines = block.text.splitlines()
    runs = [c for c in commands(block) if not listed(c)]
    keep = {k for c in runs for k in c.lines}
    if block.lang != "console":
        keep |= {k for k, line in enumerate(lines) if not line.strip() or line.lstrip().startswith("#")}
    kept = [lines[k][2:] if block.lang == "console" and lines[k].startswith("$ ") else lines[k]
            for k in sorted(keep)]
    return "\n".join(kept).strip() + "\n", runs


IN_PROCESS = re.compile(r"python -m compare(?: [^|&;<>$`'\"\\()*?~\n]*)?")


def is_slow(command: Command) -> bool:
    """Not for the default run: listed in SLOW, writes files, or is not a plain ``python -m compare``."""
    words = command.text.split()
    return (command.head in SLOW or not IN_PROCESS.fullmatch(command.text)
            or bool({"--out", "--scheduler", "--workers"} & set(words)) or any("design" in w for w in words[3:]))


def test_the_docs_are_found():
    names = {p.relative_to(ROOT).as_posix() for p in doc_files()}
    assert {"README.md", "docs/index.md", "docs/cli.md", "docs/api.md"} <= names
    assert len(PYTHON) >= 3 and len(SHELL_BLOCKS) >= 3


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
    present = {c.head for b in SHELL_BLOCKS for c in commands(b)}
    stale = (set(SET_UP) | set(NOT_RUN) | SLOW) - present
    assert not stale, f"listed in this test but in no code block of the docs: {sorted(stale)}"
    assert not set(SET_UP) & set(NOT_RUN) and not SLOW & (set(SET_UP) | set(NOT_RUN))


@pytest.mark.parametrize("block", SHELL_BLOCKS, ids=lambda b: b.name)
def test_every_command_that_is_not_run_is_listed_with_its_reason(block):
    for command in script(block)[1]:
        assert not MUST_BE_LISTED.search(command.text), (
            f"{block.name}: {command.head!r} sets up an environment or cannot run in the suite: "
            "list it in SET_UP or NOT_RUN with the reason")


@pytest.fixture
def repository_view(tmp_path) -> Path:
    """The repository root as a command sees it, in a scratch folder: every entry linked but
    ``cases/`` (copied) and what a run or a build would create there (``out/``, ``site/``)."""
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


def _run_in_process(commands_: list[Command], cwd: Path, monkeypatch, capfd) -> None:
    """``python -m compare ARGS`` (no shell syntax) is ``compare.__main__.main(ARGS)``: the same
    code without an interpreter start, half a second less per command."""
    from compare.__main__ import main

    monkeypatch.chdir(cwd)
    for command in commands_:
        code = main(command.text.split()[3:])
        err = capfd.readouterr().err
        assert code == 0, f"{command.text!r} exited {code}:\n{err[-3000:]}"


def _run_script(text: str, cwd: Path, timeout: float) -> None:
    env = dict(os.environ, HOME=str(cwd.parent / "home"), MPLBACKEND="Agg",
               PATH=os.pathsep.join([str(Path(sys.executable).parent), os.environ.get("PATH", "")]))
    process = subprocess.Popen(["bash", "-e", "-o", "pipefail", "-c", text], cwd=cwd, env=env, text=True,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL,
                               start_new_session=True)
    try:
        out, err = process.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        pytest.fail(f"the block ran past {timeout} s" + ("" if timeout == SLOW_TIMEOUT_S else ": list it in SLOW"))
    finally:
        try:  # whatever the block left running in the background (a scheduler, workers)
            os.killpg(process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        process.wait()
    assert process.returncode == 0, f"exited {process.returncode}:\n{err[-3000:]}"
    assert "Traceback" not in err, err[-3000:]


def _shell_params():
    """Each distinct script once (README.md and docs/index.md share theirs), named by its first block."""
    seen: dict[str, list[Block]] = {}
    for block in SHELL_BLOCKS:
        text, runs = script(block)
        if runs:
            seen.setdefault(text, []).append(block)
    for text, where in seen.items():
        slow = any(is_slow(c) for c in script(where[0])[1])
        also = f" (and {len(where) - 1} more)" if len(where) > 1 else ""
        yield pytest.param(where[0], marks=[pytest.mark.slow] if slow else [], id=f"{where[0].name}{also}")


@pytest.mark.parametrize("block", list(_shell_params()))
def test_shell_block_runs(block, repository_view, monkeypatch, capfd):
    text, runs = script(block)
    if any(MUST_BE_LISTED.search(c.text) for c in runs):
        pytest.fail(f"{block.name}: a command that must be listed (test_every_command_that_is_not_run_is_listed)")
    slow = any(is_slow(c) for c in runs)
    if not slow:  # every command a plain python -m compare
        _run_in_process(runs, repository_view, monkeypatch, capfd)
    else:
        _run_script(text, repository_view, SLOW_TIMEOUT_S if slow else DEFAULT_TIMEOUT_S)


def test_the_command_parser_reads_continuations_quotes_and_console_prompts():
    """Hand-made blocks: a continued line and a multi-line quoted argument are one command each,
    comments and console output are none, and listed commands leave the script."""
    sh = Block(ROOT / "x.md", 1, 1, "sh", "# a comment\npython -m compare case1 \\\n  --quiet\n\n"
               "ls  # list '\npython -c \"\nimport sys  # a '\nprint(1)\n\"\nmkdocs serve\n")
    assert [c.text for c in commands(sh)] == ["python -m compare case1 --quiet", "ls",
                                              'python -c "\nimport sys  # a \'\nprint(1)\n"', "mkdocs serve"]
    assert [c.lines for c in commands(sh)] == [(1, 2), (4,), (5, 6, 7, 8), (9,)]
    text, runs = script(sh)
    assert "mkdocs serve" not in text and "print(1)" in text and [c.head for c in runs][-1] == 'python -c "'
    assert listed(Command("python -m pytest -q -n 0 tests/test_x.py", (0,)))
    assert not listed(Command("python -m pytest -q && rm -rf out", (0,)))
    console = Block(ROOT / "x.md", 1, 1, "console", "$ python -m compare --list\nbundled cases (...)\n$ echo \\\n ok\nok\n")
    assert [c.text for c in commands(console)] == ["python -m compare --list", "echo ok"]
    assert script(console)[0] == "python -m compare --list\necho \\\n ok\n"


def test_only_plain_compare_commands_are_in_the_default_run():
    def slow(text):
        return is_slow(Command(text, (0,)))
    assert not slow("python -m compare case1 --quiet") and not slow("python -m compare cases/machines/3rrr.yaml")
    assert slow("python -m compare cases/workspace.yaml --out out/") and slow("python -m benchmarks --quick")
    assert slow("python -m compare cases/design_2prr-ppr.yaml") and slow("python -m compare case1 | head -3")
