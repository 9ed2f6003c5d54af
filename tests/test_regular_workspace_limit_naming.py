"""The limit a regular region is bounded by (compare.studies.region_refiner.Refiner.limit_at):
named from rings at the sampling spacing, and at an eighth of it where the first ring that meets
a limit meets two -- which one is met first then lies between the coarse samples.

Reference: a hand-made predicate around the unit disc (exact geometry, no machine).  Limit "a"
is met first: a strip 0.024 rad wide just beyond r = 1.001, placed between two samples of the
coarse rings, widening to the sector 1.0..1.5 rad beyond r = 1.008; limit "b" holds everywhere
else beyond r = 1.008.  The coarse rings (0.05 m apart along the ring) miss the strip, so their
first ring to meet a limit (r = 1.010) meets both, "b" more often; the fine rings (0.00625 m)
find the strip alone on the first ring (r = 1.005).
"""
import numpy as np

from compare.studies.region_refiner import AMBIGUOUS, Refiner, Verdict

STEP = 2 * np.pi / 127  # the coarse rings' angle between samples at r = 1.005 and 1.010 (127 points each)


def predicate(points: np.ndarray) -> Verdict:
    r = np.hypot(points[:, 0], points[:, 1])
    angle = np.mod(np.arctan2(points[:, 1], points[:, 0]), 2 * np.pi)
    strip = (np.abs(angle - 0.5 * STEP) < 0.012) & (r > 1.001)
    sector = (angle > 1.0) & (angle < 1.5) & (r > 1.008)
    reason = np.where(strip | sector, 1, np.where(r > 1.008, 2, 0))
    return Verdict(reason.astype(np.int64), np.ones(len(points), dtype=np.int64))


def test_two_limits_on_the_coarse_ring_are_named_from_the_fine_rings():
    coarse = Refiner("circle", predicate, (np.array([-5.0, -5.0]), np.array([5.0, 5.0])), 0.05, 0.01,
                     names=("a", "b"), side=1)
    centre = np.zeros(2)
    assert coarse.limit_at(centre, 1.0, 0.05) == "b"  # the most frequent on the coarse ring: not the first met
    assert coarse.limit_at(centre, 1.0, 0.05, unanimous=True) == AMBIGUOUS
    fine = coarse.like(0.05 / 8)
    assert fine.limit_at(centre, 1.0, 0.05 / 8) == "a"


def test_one_limit_on_the_coarse_ring_is_named_from_it():
    """Without the strip and the sector, "b" alone is met: the coarse ring names it."""
    def only_b(points):
        r = np.hypot(points[:, 0], points[:, 1])
        return Verdict(np.where(r > 1.008, 2, 0).astype(np.int64), np.ones(len(points), dtype=np.int64))

    coarse = Refiner("circle", only_b, (np.array([-5.0, -5.0]), np.array([5.0, 5.0])), 0.05, 0.01,
                     names=("a", "b"), side=1)
    assert coarse.limit_at(np.zeros(2), 1.0, 0.05, unanimous=True) == "b"
