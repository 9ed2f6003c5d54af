"""A stiffness beyond what double precision can multiply is refused as an overflow, by its key.

The audit (issue 20): Young's modulus 1e300 was reported as "a mechanism" (then as
"ill-conditioned"): the flexibility determinant b0 b2 - b1^2 of the element underflowed to 0,
its stiffness became inf, and the inf / NaN pivots were read as a verdict on the structure.
Every element stiffness must lie in fem.scale.STIFFNESS_RANGE; outside, StiffnessScaleError
names the section (a case key path) and the value -- in the single-model and batched paths, and
the CLI prints it with exit 2.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from compare.__main__ import main
from fem import FrameModel, Section
from fem.batch import plan_batch, solve_batch
from fem.errors import StiffnessScaleError
from fem.scale import STIFFNESS_RANGE

CASES = Path(__file__).resolve().parents[1] / "cases"


def cantilever(section: Section, kink: float = 0.0) -> FrameModel:
    """Two elements from a clamp to a loaded tip, the middle node ``kink`` m off the line."""
    m = FrameModel()
    a, b, c = m.add_node(0.0, 0.0), m.add_node(0.05, kink), m.add_node(0.1, 0.0)
    m.add_beam(a, b, section)
    m.add_beam(b, c, section)
    m.fix(a)
    m.add_load(c, fz=1.0)
    return m


@pytest.mark.parametrize("E, A, I, flow", [(1e300, 3e-4, 2.5e-9, "overflows"), (1e200, 1.0, 1.0, "overflows"),
                                           (1e-300, 1e-4, 1e-9, "underflows"), (2e11, 1e300, 1e-9, "overflows")])
def test_out_of_range_stiffness_is_an_overflow_in_both_paths(E, A, I, flow):
    section = Section(E=E, A=A, I=I, name="machine.legs[0].bar")
    pattern = rf"machine\.legs\[0\]\.bar \(beam 0\): its stiffness {flow} double precision: .*machine\.legs\[0\]\.bar\.E"
    with pytest.raises(StiffnessScaleError, match=pattern) as info:
        cantilever(section).solve()
    assert info.value.section == "machine.legs[0].bar"
    assert not STIFFNESS_RANGE[0] <= info.value.value <= STIFFNESS_RANGE[1]
    with pytest.raises(StiffnessScaleError, match=pattern):
        plan_batch(cantilever(section), loaded_nodes=[2])


def test_a_large_stiffness_within_range_solves_in_both_paths():
    """E = 1e140 Pa (EA / L ~ 1e137 N/m): the batched bent chain's 3 x 3 flexibility inverse was
    taken on its raw entries, whose determinant (~1e-420) underflowed.  Cantilever tip P L^3 /
    (3 E I) (straight model), and batch = single model for the bent one."""
    E, A, I, L = 1e140, 1e-4, 1e-9, 0.1
    straight = cantilever(Section(E=E, A=A, I=I))
    assert straight.solve().displacement(2)[1] == pytest.approx(L**3 / (3 * E * I), rel=1e-12)
    bent = cantilever(Section(E=E, A=A, I=I), kink=0.01)
    single = bent.solve().displacement(2)
    plan = plan_batch(bent, loaded_nodes=[2])
    assert not plan.chains[0].straight and len(plan.chains[0].nodes) == 3
    loads = np.zeros((1, 3, 3))
    loads[0, 2, 1] = 1.0
    batch = solve_batch(plan, np.asarray(bent.nodes, dtype=float)[None], loads)
    assert np.allclose(batch.displacement(2)[0, 0], single, rtol=1e-10, atol=0)


def test_a_spring_beyond_the_range_is_refused_by_name():
    m = FrameModel()
    a = m.add_node(0.0, 0.0)
    with pytest.raises(StiffnessScaleError, match=r"drive 1: its stiffness overflows double precision: k = 1e\+200"):
        m.add_ground_spring(a, 1e200, (1.0, 0.0), name="drive 1")


@pytest.mark.parametrize("case, old, new, key", [
    ("case1.yaml", "E: 200.0e9", "E: 1.0e300", r"robot\.bars\.E = 1e\+300 Pa"),
    ("machines/3rrr.yaml", "bar: {length: 0.3, E: 200.0e9", "bar: {length: 0.3, E: 1.0e300",
     r"machine\.legs\[0\]\.bar\.E = 1e\+300 Pa"),
    ("machines/3rrr.yaml", "crank: {length: 0.3, E: 200.0e9", "crank: {length: 0.3, E: 1.0e300",
     r"machine\.legs\[0\]\.crank\.E = 1e\+300 Pa"),
])
def test_the_cli_names_the_key_of_an_overflowing_modulus(tmp_path, capsys, case, old, new, key):
    path = tmp_path / "case.yaml"
    path.write_text((CASES / case).read_text().replace(old, new, 1))
    assert main([str(path), "--quiet"]) == 2
    out, err = capsys.readouterr()
    error = [line for line in err.splitlines() if not line.startswith("warning:")]  # unit warnings may precede
    assert out == "" and len(error) == 1 and re.search(rf"{key}.*overflows double precision|overflows double "
                                                      rf"precision.*{key}", error[0]), err
    assert "mechanism:" not in err and "ill-conditioned" not in err
