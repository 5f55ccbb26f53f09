"""Scenario "scanned spoon's end on the bowl's floor".

The stir descends until the held spoon's scoop keypoint is just above the receiver's
container keypoint (the paper's rule). The scanned YCB spoon's scoop keypoint sits on its
bowl's top, 3 cm from its end, and the YCB bowl's container keypoint is 2.7 cm above the
table: head-down at that depth the spoon's end is at the table, under the bowl's 6 mm
floor, and the particles there jammed between them until the bowl was thrown. With the
rule (``stir``'s ``tip_clearance``, set in ``ycb_stir.yaml``) the descent stops where the
end of the held box, grown over what the cameras saw of the spoon, is that far above the
table; without ``tip_clearance`` the paper's depth is kept.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from acfbt.skills.builtin.stir import Stir, StirParams
from acfbt.skills.motion.held import TABLE_FILTER_Z, grow_to_seen, reach_beyond

from .test_scanned_spoon_outside_its_prior_box import TABLE_Z, pinched, scanned_spoon

BOWL_KEYPOINT = np.array([0.3, 0.0, 0.027])  # 024_bowl's container keypoint, standing
BOWL_FLOOR_Z = 0.006  # its cavity's floor (the sidecar's floor_z)
UP = np.array([0.0, 0.0, 1.0])


def descent_bottom(tip_clearance: float | None, held) -> np.ndarray:
    """Where the stir puts the scoop keypoint at the bottom of its descent."""
    params = StirParams.model_validate({"in": "{receiver}", "tip_clearance": tip_clearance})
    stir = SimpleNamespace(params=params, robot=SimpleNamespace(table_top_z=TABLE_Z, held=held))
    bottom = BOWL_KEYPOINT + params.clearance * UP
    return Stir._over_the_floor(stir, bottom, UP)


def test_the_descent_keeps_the_spoons_end_over_the_floor():
    vertices, acfs = scanned_spoon()
    held = pinched(acfs)
    grow_to_seen(held, acfs, [vertices[vertices[:, 2] > TABLE_Z + TABLE_FILTER_Z]], TABLE_Z)
    below_head = reach_beyond(held, "scoop")
    real = float(np.max((vertices - acfs.part("scoop").keypoint) @ acfs.part("stir").axis))
    assert 0.025 < below_head and abs(below_head - real) < 0.004  # the box ends where it does

    paper = descent_bottom(None, held)  # the situation: the end under the bowl's floor
    assert np.allclose(paper, BOWL_KEYPOINT + [0, 0, 0.006])
    assert paper[2] - below_head < BOWL_FLOOR_Z

    ruled = descent_bottom(0.01, held)
    assert abs(ruled[2] - below_head - (TABLE_Z + 0.01)) < 1e-9
    assert np.allclose(ruled[:2], BOWL_KEYPOINT[:2])
    # still within the task's reach of the keypoint (the ``stirred`` predicate's 2 cm)
    assert np.linalg.norm(ruled - BOWL_KEYPOINT) < 0.02


def test_a_deep_container_keeps_the_papers_depth():
    _, acfs = scanned_spoon()
    held = pinched(acfs)
    params = StirParams.model_validate({"in": "{receiver}", "tip_clearance": 0.01})
    stir = SimpleNamespace(params=params, robot=SimpleNamespace(table_top_z=TABLE_Z, held=held))
    deep = np.array([0.3, 0.0, 0.06])  # a tall mug's keypoint: its end is well clear
    assert np.allclose(Stir._over_the_floor(stir, deep, UP), deep)
