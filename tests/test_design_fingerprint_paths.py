"""A design study is one study however its file's path is typed: the journal of a run started
as ``cases/x.yaml`` is continued by ``./cases/x.yaml``, by the absolute path and through a
symbolic link (the fingerprint holds the base file's real path, the folder its relative files
are read from); a journal written before, with the path as typed, still continues from that
spelling, and its manifest then gets today's fingerprint.  (Found by a new user's walk through
docs/design-studies.md: an absolute path was refused as "another study".)"""
import json
import os

import pytest

from compare.casefiles.errors import CaseError
from compare.studies.design.journal import Journal
from compare.studies.design.study import run_study
from test_design_studies import design, study_of


def _file(tmp_path):
    folder = tmp_path / "cases"
    folder.mkdir()
    path = folder / "x.yaml"
    path.write_text(json.dumps(design(parameters={"area": {"keys": ["robot.bars.area.start", "robot.bars.area.end"],
                                                            "values": [0.001, 0.002]}})))
    return path


def test_every_spelling_of_the_path_is_one_study(tmp_path, monkeypatch):
    path = _file(tmp_path)
    monkeypatch.chdir(tmp_path)
    data = json.loads(path.read_text())
    out = tmp_path / "out"
    first = run_study(study_of(data, path.relative_to(tmp_path)), out, "x", workers=1, progress=False)
    assert first.execution.computed == 2
    (tmp_path / "link").symlink_to(tmp_path / "cases")
    for spelling in (os.path.join(".", "cases", "x.yaml"), str(path), os.path.join("link", "x.yaml")):
        again = run_study(study_of(data, type(path)(spelling)), out, "x", workers=1, progress=False)
        assert (again.execution.computed, again.execution.read_back) == (0, 2), spelling
    other = tmp_path / "elsewhere"
    other.mkdir()
    (other / "x.yaml").write_text(path.read_text())  # another folder: its relative files could differ
    with pytest.raises(CaseError, match="holds the results of another study"):
        run_study(study_of(data, other / "x.yaml"), out, "x", workers=1, progress=False)


def test_an_older_journal_continues_from_its_own_spelling(tmp_path, monkeypatch):
    path = _file(tmp_path)
    monkeypatch.chdir(tmp_path)
    data = json.loads(path.read_text())
    study = study_of(data, path.relative_to(tmp_path))
    now, typed = study.fingerprints
    out = tmp_path / "out"
    run_study(study, out, "x", workers=1, progress=False)
    manifest = out / "x_study.json"
    meta = json.loads(manifest.read_text())
    assert meta["fingerprint"] == now
    meta["fingerprint"] = typed  # as the version before wrote it
    manifest.write_text(json.dumps(meta))
    rows = (out / "x_designs.csv").read_text().splitlines()
    (out / "x_designs.csv").write_text("\n".join(rows[:-1]) + "\n")  # one design to compute again
    again = run_study(study, out, "x", workers=1, progress=False)
    assert (again.execution.computed, again.execution.read_back) == (1, 1)
    assert json.loads(manifest.read_text())["fingerprint"] == now
    with pytest.raises(CaseError, match="holds the results of another study"):
        Journal(out, "x", ["design"], "0" * 64, 2)
