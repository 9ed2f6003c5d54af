"""The FE model of a machine of lower mobility shares its members' sections between the poses of
one call (compare/models/lower_frame.py, benchmarks/lower_fem.py): the results equal the path
that made them per pose (to 1e-12; bit for bit in fact), and the frames share the objects."""
from __future__ import annotations

import numpy as np
import pytest

from compare.casefiles.case import load_case
from compare.models import lower_frame
from compare.models.lower import LowerMobilityModel
from conftest import ROOT


def _valid_config(name: str, count: int = 3):
    case = load_case(ROOT / "cases" / "machines" / f"{name}_workspace.yaml")
    machine = LowerMobilityModel(case)
    poses = case.study.poses
    valid = np.array([not why for why in machine.reasons(machine.solve(poses))], dtype=bool)
    return case, machine, machine.analyze(poses[valid][:count]).config


@pytest.mark.parametrize("name", [pytest.param("3prs", marks=pytest.mark.slow), "delta",
                                  pytest.param("orthoglide", marks=pytest.mark.slow), "tricept"])
def test_shared_sections_give_the_results_of_sections_made_per_pose(name, monkeypatch):
    """Every output of analyze_lower_fem (C, the deflection, the reactions, the conditioning) of
    the shipped map's first valid poses, sections shared against made per pose."""
    case, machine, config = _valid_config(name, 2)
    new = lower_frame.analyze_lower_fem(machine.model, config, case.wrench, elements=2)
    monkeypatch.setattr(lower_frame, "_REUSE_SECTIONS", False)
    old = lower_frame.analyze_lower_fem(machine.model, config, case.wrench, elements=2)
    for field in ("compliance", "displacement", "reactions", "stiffness_ratio"):
        a, b = getattr(new, field), getattr(old, field)
        scale = np.nanmax(np.abs(b))
        assert np.nanmax(np.abs(a - b)) <= 1e-12 * scale, field
        assert np.array_equal(np.isnan(a), np.isnan(b)), field
    assert np.array_equal(new.loops, old.loops)


def test_the_frames_of_one_machine_share_one_section_per_bar():
    """A Delta's two rods of a leg are one bar of the case: one section per leg's rods and
    crank, the same objects in every pose's frame (the cache holds the bar, so a bar made
    anew can never be given another's section through a reused id)."""
    _, machine, config = _valid_config("delta", 2)
    cache: dict = {}
    frames = [lower_frame.build_lower_frame(machine.model, config, i, sections=cache) for i in range(2)]
    assert frames[0].model.sections == frames[1].model.sections
    assert all(a is b for a, b in zip(frames[0].model.sections, frames[1].model.sections))
    bars = {id(b) for leg in machine.model.legs for b in leg.bars} | {id(leg.crank) for leg in machine.model.legs}
    assert len(cache) == len(bars) == len(frames[0].model.sections)
    assert all(bar is not None for bar, _ in cache.values())
