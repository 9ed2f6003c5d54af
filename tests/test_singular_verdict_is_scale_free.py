"""The singular-pose verdict and the stiffness do not depend on the unit of length (issue 20).

Scaling a machine geometrically by s (every length s, areas s^2, a screw's lead s; the material
E fixed) and its load consistently (forces fixed, the moment s, since N m = N x m):

- A (W = A F) keeps its force rows and its moment row scales as s, so F is unchanged and cond(A)
  -- computed with the moment row over the platform size L (also s) -- is the same number;
- every leg's stiffness scales as s: a bar's EA / L ~ s^2 / s; a linear drive k ~ E L (given
  as s); a screw drive k_tor (2 pi / lead)^2 / i^2 with k_tor a shaft's G J / l ~ s^4 / s = s^3
  (given as s^3) and lead ~ s gives s^3 / s^2 = s;
- hence K = A diag(k) A^T scales entry by entry as s * T K T with T = diag(1, 1, s) (N/m ~ s,
  N/rad ~ s^2, N m/rad ~ s^3), C = K^-1 as T^-1 C T^-1 / s, the deflection of P as 1 / s and the
  rotation as 1 / s^2 (dphi ~ dP / L).

Before the fix cond(A) mixed N and N m: the 3-RPR scaled by 1e-6 or 1e7 was refused as a
parallel singularity.
"""
from __future__ import annotations

import copy

import numpy as np
import pytest

from compare.models.machine import machine_of
from compare.casefiles import yaml12
from compare.casefiles.case import parse_case
from compare.studies.pose import run_case
from conftest import CASES

SCALES = (1e-6, 1e-3, 1e3, 1e7)


def _read(path) -> dict:
    return yaml12.load(path.read_text()).data


def _points(block: dict, s: float) -> None:
    for name, xy in block.items():
        block[name] = [s * v for v in xy]


def _law(value, factor: float):
    return {k: factor * v for k, v in value.items()} if isinstance(value, dict) else factor * value


def _drive(drive: dict, s: float) -> None:
    if "k" in drive:
        drive["k"] *= s  # a linear spring, N/m ~ E L
    if "lead" in drive:
        drive["lead"] *= s
        drive["k_tor"] *= s ** 3  # a shaft's G J / l


def scaled(data: dict, s: float) -> dict:
    """The case ``data`` with every length scaled by s, areas s^2, drives as the module says, the
    pose's y, z and the wrench's moment by s."""
    d = copy.deepcopy(data)
    if "robot" in d:
        r = d["robot"]
        r["a"] *= s
        for block in ("platform", "offsets"):
            r[block] = {k: s * v for k, v in r[block].items()}
        r["bars"]["length"] *= s
        r["bars"]["area"] = _law(r["bars"]["area"], s ** 2)
        _drive(r["drives"], s)
    else:
        m = d["machine"]
        _points(m["platform"]["points"], s)
        _points(m["ground"]["points"], s)
        for leg in m["legs"]:
            if "offset" in leg:
                leg["offset"] = [s * v for v in leg["offset"]]
            if "bar" in leg:
                leg["bar"]["length"] *= s
                leg["bar"]["area"] = _law(leg["bar"]["area"], s ** 2)
            _drive(leg["drive"], s)
    d["pose"]["y"] *= s
    d["pose"]["z"] *= s
    d["wrench"]["mx"] = s * d["wrench"].get("mx", 0.0)
    return d


CASE_FILES = {"robot: case1": CASES / "case1.yaml", "machine: 2prr-ppr": CASES / "machines" / "2prr-ppr.yaml",
              "machine: 3rpr": CASES / "machines" / "3rpr.yaml"}


def _with_moment(data: dict) -> dict:
    """The case with a moment in its wrench, so that every row of C and K carries load."""
    d = copy.deepcopy(data)
    d["wrench"]["mx"] = 10.0
    d.pop("reference", None)
    return d


@pytest.mark.parametrize("name", CASE_FILES)
def test_scaled_machines_get_the_same_verdict_and_scaled_stiffness(name):
    base = _with_moment(_read(CASE_FILES[name]))
    ref = run_case(parse_case(base), views=False)
    for s in SCALES:
        result = run_case(parse_case(scaled(base, s)), views=False)  # refused before the fix at 1e-6, 1e7
        T = np.diag([1.0, 1.0, s])
        Ti = np.diag([1.0, 1.0, 1.0 / s])
        for model in ("analytic", "fem"):
            a, b = getattr(ref, model), getattr(result, model)
            K = s * T @ a.stiffness[0] @ T
            C = Ti @ a.compliance[0] @ Ti / s
            assert np.max(np.abs(b.stiffness[0] - K)) <= 1e-9 * np.max(np.abs(K)), (model, s)
            assert np.max(np.abs(b.compliance[0] - C)) <= 1e-9 * np.max(np.abs(C)), (model, s)
            dP, dphi = a.displacement[0, :2] / s, a.displacement[0, 2] / s ** 2
            assert b.displacement[0, :2] == pytest.approx(dP, rel=1e-9, abs=1e-12 * np.max(np.abs(dP)))
            assert b.displacement[0, 2] == pytest.approx(dphi, rel=1e-9)
            np.testing.assert_allclose(b.joint_forces[0], a.joint_forces[0], rtol=1e-9,
                                       atol=1e-12 * np.max(np.abs(a.joint_forces[0])))
        assert result.analytic.condition[0] == pytest.approx(ref.analytic.condition[0], rel=1e-9)


@pytest.mark.parametrize("name, path, phi", [
    ("robot", CASES / "workspace_singular.yaml", np.radians(75.0)),
    ("machine", CASES / "machines" / "3rpr_workspace.yaml", np.radians(40.0)),
])
def test_the_refused_poses_of_a_map_are_the_same_at_every_scale(name, path, phi):
    """A map across a parallel singularity (workspace_singular.yaml; the 3-RPR at phi = 40 deg):
    the same poses refused (cond(A) above analysis.max_condition, here 1e3 so that the strip
    refused about the singular curve holds grid points: 1 to 9 of them) at every scale, the same cond(A) to 1e-6
    where it is below 1e8."""
    data = _read(path)
    data.pop("workspace")
    data["analysis"] = {"max_condition": 1e3}
    data["pose"] = {"y": 0.0, "z": 0.1, "phi_deg": 0.0}
    y = np.linspace(-0.33, 0.47, 161) if name == "robot" else np.linspace(-0.3, 0.3, 41)
    Y, Z = np.meshgrid(y, np.linspace(0.0, 0.6, 7) if name == "robot" else y, indexing="ij")
    grid = np.column_stack([Y.ravel(), Z.ravel(), np.full(Y.size, phi)])
    _, ref, _ = machine_of(parse_case(data)).conditions(grid, reasons=False)
    refused = ~(ref <= 1e3)
    assert refused.any() and not refused.all()  # the map crosses the singular curve
    for s in SCALES:
        case = parse_case(scaled(data, s))
        poses = grid * np.array([s, s, 1.0])
        _, cond, _ = machine_of(case).conditions(poses, reasons=False)
        np.testing.assert_array_equal(~(cond <= case.max_condition), refused)
        moderate = ref < 1e8
        np.testing.assert_allclose(cond[moderate], ref[moderate], rtol=1e-6)
