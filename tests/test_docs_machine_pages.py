"""The [machines] docs pages show what the tool prints, and their example case files are valid.

In docs/describe-your-machine.md, docs/dynamics.md, docs/machines.md, docs/case-files.md and
docs/reading-results.md, every ```sh block that is one ``python -m compare ...`` command followed
at once by a ```text block is run from the repository root, and the text block is compared line
by line with what it prints: a ``...`` line stands for lines left out (at the start: the output
may begin anywhere; at the end: it may go on).  Numbers at the level of rounding (absolute value
below 1e-12: the FE - analytic differences, which move with the BLAS and the machine) are
masked; every other number must match as printed.  The error lines the walk-through shows are
made again from the example case with the change its text names.  The expected text is the
page's, written from a run of the tool; a change of the tool's output fails here until the page
says the same.
"""
from __future__ import annotations

import re
import shlex

import pytest

from compare import load_case
from compare.__main__ import main
from conftest import ROOT

PAGES = ("describe-your-machine.md", "dynamics.md", "machines.md", "case-files.md", "reading-results.md")
SLOW = ("docs/examples/my_machine_workspace.yaml",)
"""Commands that take longer than a unit test may (about 10 s on a 2-core VM): run with -m slow."""
NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?")
PAIR = re.compile(r"```sh\n([^`]*?)```\s*```text\n(.*?)```", flags=re.S)


def _rounding_masked(line: str) -> str:
    return NUMBER.sub(lambda m: "~0" if abs(float(m.group())) < 1e-12 else m.group(), line)


def _shown_runs() -> list[tuple[str, str, str]]:
    """(page, command, expected text) of every sh block with one compare command and its output."""
    runs = []
    for page in PAGES:
        for command, text in PAIR.findall((ROOT / "docs" / page).read_text(encoding="utf-8")):
            lines = [ln for ln in command.strip().splitlines() if ln.strip()]
            if len(lines) == 1 and lines[0].startswith("python -m compare "):
                runs.append((page, lines[0].split("#")[0].strip(), text))
    return runs


RUNS = _shown_runs()


def _matches(expected: list[str], printed: list[str]) -> bool:
    """True if the chunks of ``expected`` between ``...`` lines appear in ``printed`` in order,
    each as consecutive lines, anchored at the start and the end unless ``...`` stands there."""
    chunks, chunk = [], []
    for line in expected:
        if line.strip() == "...":
            chunks.append(chunk)
            chunk = []
        else:
            chunk.append(line)
    chunks.append(chunk)
    position = 0
    for k, chunk in enumerate(chunks):
        if not chunk:
            continue
        starts = [position] if k == 0 else range(position, len(printed) - len(chunk) + 1)
        found = next((s for s in starts if printed[s:s + len(chunk)] == chunk), None)
        if found is None:
            return False
        position = found + len(chunk)
    return not chunks[-1] or position == len(printed)


def test_the_pages_show_runs_of_the_example_machine_and_its_modes():
    commands = [command for _, command, _ in RUNS]
    assert "python -m compare docs/examples/my_machine.yaml" in commands
    assert "python -m compare docs/examples/my_machine_modes.yaml --modes 4" in commands
    assert len(RUNS) >= 4


def test_a_chunk_out_of_place_or_a_changed_number_does_not_match():
    printed = ["a 1.5", "b 2.5", "c 3.5"]
    assert _matches(["a 1.5", "..."], printed) and _matches(["...", "b 2.5", "c 3.5"], printed)
    assert not _matches(["b 2.5", "..."], printed)          # anchored at the start
    assert not _matches(["...", "b 2.5"], printed)          # anchored at the end
    assert not _matches(["a 1.5", "...", "b 2.6", "..."], printed)
    assert _rounding_masked("to 6.5e-16 x") == _rounding_masked("to 9.0e-16 x") != _rounding_masked("to 6.5e-6 x")


@pytest.mark.parametrize("page, command, text", [
    pytest.param(*run, id=f"{run[0]}: {run[1][18:]}",
                 marks=[pytest.mark.slow] if any(s in run[1] for s in SLOW) else [])
    for run in RUNS])
def test_the_output_shown_is_what_the_command_prints(page, command, text, monkeypatch, capfd, tmp_path):
    monkeypatch.chdir(ROOT)
    argv = shlex.split(command)[3:]
    if "--out" in argv:  # the page writes to out/; the test to a scratch folder
        argv[argv.index("--out") + 1] = str(tmp_path / "out")
    assert main(argv) == 0
    printed = [_rounding_masked(line) for line in capfd.readouterr().out.splitlines()]
    expected = [_rounding_masked(line) for line in text.rstrip("\n").splitlines()]
    assert _matches(expected, printed), f"{page}: the text shown after `{command}` is not what it prints"


def _shown_error(marker: str) -> str:
    """The error line of describe-your-machine.md's text block that begins with ``marker``."""
    page = (ROOT / "docs" / "describe-your-machine.md").read_text(encoding="utf-8")
    return next(line for line in page.splitlines() if line.startswith(marker))


@pytest.mark.parametrize("change, marker", [
    (lambda lines: lines.__setitem__(18, lines[18].replace("actuated", "acuated")), "error: my_machine.yaml:19:7:"),
    (lambda lines: lines.__setitem__(next(i for i, ln in enumerate(lines) if ln.startswith("pose:")),
                                     "pose: {y: -0.3, z: 0.0, phi_deg: 0.0, branch: \"+-+\"}"),
     "error: unreachable pose"),
], ids=["a misspelt key", "a pose out of reach"])
def test_the_errors_shown_are_what_the_changed_example_prints(change, marker, monkeypatch, capfd, tmp_path):
    lines = (ROOT / "docs" / "examples" / "my_machine.yaml").read_text(encoding="utf-8").splitlines()
    change(lines)
    (tmp_path / "my_machine.yaml").write_text("\n".join(lines) + "\n", encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    assert main(["my_machine.yaml"]) == 2
    assert capfd.readouterr().err.strip() == _shown_error(marker)


@pytest.mark.parametrize("name", sorted(p.name for p in (ROOT / "docs" / "examples").glob("*.yaml")))
def test_every_example_case_of_the_docs_loads(name):
    case = load_case(ROOT / "docs" / "examples" / name)
    assert case.machine is not None and case.machine.n_legs == 3


def test_the_examples_copied_in_the_walk_through_are_the_files():
    """Each yaml block of the walk-through that names machine keys appears, line by line (comments
    aside), in the example files it describes."""
    page = (ROOT / "docs" / "describe-your-machine.md").read_text(encoding="utf-8")
    files = "\n".join(p.read_text(encoding="utf-8") for p in (ROOT / "docs" / "examples").glob("my_machine*.yaml"))
    written = {line.split("#")[0].rstrip() for line in files.splitlines()}
    blocks = re.findall(r"```yaml\n(.*?)```", page, flags=re.S)
    own = [b for b in blocks if "type: RPR" not in b and "type: PPR" not in b]  # RPR/PPR: other machines
    assert len(own) >= 5
    for block in own:
        for line in block.splitlines():
            code = line.split("#")[0].rstrip()
            if code:
                assert code in written, f"walk-through line not in docs/examples: {code!r}"
