"""README.md is the front door, not the manual: at most 12 KB (issue 21: "README.md <= 12 KB"),
with the Quick start CI depends on -- the test command exactly as .ci/run runs it, and the plain
``pip install .`` beside the editable one -- and relative links that all lead somewhere."""
from __future__ import annotations

import re

from conftest import ROOT

README = ROOT / "README.md"


def test_readme_is_at_most_12_kb():
    size = len(README.read_bytes())
    assert size <= 12 * 1024, f"README.md is {size} bytes; the manual belongs in docs/"


def test_readme_quick_start_has_the_ci_test_command_and_both_installs():
    text = README.read_text(encoding="utf-8")
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    command = 'python -m pip install -e ".[test]" && python -m pytest -q'
    assert f"```sh\n{command}\n```" in text and f"\n{command}\n" in ci
    assert "pip install -e . && python -m compare" in text and "pip install . && cd ~ && python -m compare" in text


def test_readme_relative_links_exist():
    targets = re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", README.read_text(encoding="utf-8"))
    relative = [t for t in targets if "://" not in t and not t.startswith("mailto:")]
    assert relative, "the README links to the docs pages"
    assert [t for t in relative if not (ROOT / t).exists()] == []
