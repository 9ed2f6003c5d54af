"""The machine figure draws the platform as the polygon of its legs' attachment points (in
angular order about their centroid) and the tool point P as a marked point -- not a dart through P.

Expected vertices come from the case file by hand: A_i = p + R(phi) a_i (the pose and the
platform points as written), and a deformed vertex is its rigid-body image
A_i + s (u_P + dphi k x R(phi) a_i) (s the figure's magnification).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from matplotlib.patches import Polygon

from compare.casefiles.case import load_case
from compare.outputs.machine_figure import figure_machine
from compare.studies.pose import run_case
from conftest import CASES

MACHINES = ["3rpr", "3prr", "3rrr", "2prr-ppr"]


def _platform_patches(fig):
    """(undeformed outline, deformed platform) polygons of the figure."""
    polygons = [p for p in fig.axes[0].patches if isinstance(p, Polygon)]
    deformed = [p for p in polygons if "platform" in (p.get_label() or "")]
    undeformed = [p for p in polygons if p not in deformed]
    assert len(deformed) == 1 and len(undeformed) == 1
    return undeformed[0], deformed[0]


def _vertices(patch) -> np.ndarray:
    xy = np.asarray(patch.get_xy())
    return xy[:-1] if np.allclose(xy[0], xy[-1]) else xy  # a closed path repeats its first vertex


@pytest.mark.parametrize("name", MACHINES)
def test_platform_is_the_polygon_of_the_attachment_points_and_P_a_marker(name):
    path = CASES / "machines" / f"{name}.yaml"
    doc = yaml.safe_load(path.read_text())
    pose = doc["pose"]
    p = np.array([pose["y"], pose["z"]])
    phi = pose.get("phi", math.radians(pose.get("phi_deg", 0.0)))
    R = np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])
    local = doc["machine"]["platform"]["points"]
    attached = [leg["platform"] for leg in doc["machine"]["legs"]]
    a = np.array([local[n] for n in attached], dtype=float) @ R.T  # R a_i, (3, 2)
    result = run_case(load_case(path))
    fig, scale = figure_machine(result)
    undeformed, deformed = _platform_patches(fig)

    got = _vertices(undeformed)
    assert len(got) == 3
    expected = p + a
    for point in expected:  # each attachment point is a vertex, and nothing else is
        assert np.min(np.hypot(*(got - point).T)) < 1e-9
    assert np.min(np.hypot(*(got - p).T)) > 1e-3  # P is not a corner

    # angular order about the centroid: a simple (non-self-intersecting) polygon, here convex
    centre = got.mean(axis=0)
    angles = np.unwrap(np.arctan2(*(got - centre).T[::-1]))
    assert np.all(np.diff(angles) > 0) or np.all(np.diff(angles) < 0)

    u = result.fem.displacement[0]
    rigid = p + a + scale * (u[:2] + u[2] * np.column_stack([-a[:, 1], a[:, 0]]))
    got = _vertices(deformed)
    assert len(got) == 3
    for point in rigid:
        assert np.min(np.hypot(*(got - point).T)) < 1e-6 * np.ptp(rigid)

    markers = [line for line in fig.axes[0].lines if line.get_label() == "tool point P, deformed"]
    assert len(markers) == 1 and markers[0].get_marker() == "o"
    assert np.allclose(np.ravel(markers[0].get_xydata()), p + scale * u[:2], atol=1e-9)
    fig.clf()
