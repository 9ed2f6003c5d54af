"""The batched FE compliance against OpenSeesPy, an independent FE code (skipped where the
openseespy wheel is not installed or cannot load: it is a benchmark extra, not a test need).

OpenSees builds the same machine from elasticBeamColumn elements with releases, rigidLink beam
constraints and zeroLength springs (benchmarks.opensees_model); the tuned variant, the
benchmark's reference, moves one model from pose to pose, so this also checks that moving it
(setNodeCoord, updateElementDomain, the rigid links made again) gives the model built afresh.
"""
from __future__ import annotations

import numpy as np
import pytest

from analytic import RobotParameters, inverse_kinematics
from benchmarks.__main__ import relative_difference, section_values, workspace_poses
from benchmarks.opensees_model import TunedOpenSees, compliance_opensees, quiet_exit
from compare.casefiles.case import FemOptions
from compare.models.paper_fem import FemBatchTemplate, build_frame

try:
    import openseespy.opensees as ops
except (ImportError, OSError) as exc:  # the wheel needs the system BLAS/LAPACK
    pytest.skip(f"openseespy unavailable ({str(exc)[:60]})", allow_module_level=True)
quiet_exit()  # OpenSees' exit line


@pytest.mark.parametrize("elements", [1, 10])
def test_batch_equals_opensees_pose_by_pose(elements):
    params = RobotParameters()
    config = inverse_kinematics(params, workspace_poses(params, 40))
    options = FemOptions(elements, "stepped")
    ours = FemBatchTemplate.build(params, config, options).compliance(config)
    frame = build_frame(params, config, options, 0)
    coords = frame.coordinates(config)
    values = section_values(frame)
    tuned = TunedOpenSees(ops, frame, values)
    moved = np.array([tuned.compliance(coords[k]) for k in range(len(coords))])
    fresh = np.array([compliance_opensees(ops, frame, coords[k], values) for k in range(0, len(coords), 8)])
    assert relative_difference(ours, moved) < 1e-12
    assert relative_difference(moved[::8], fresh) < 1e-12
