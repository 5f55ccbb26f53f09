"""Grasp poses from ACFs: the paper's per-part rules (frames) and candidate sets."""

from acfbt.skills.grasping.candidates import (
    GraspCandidate,
    RankedCandidate,
    above_table,
    bottle_candidates,
    fallback_grasp_candidates,
    grasp_candidates,
    mug_candidates,
    rank_candidates,
    spoon_candidates,
    turned_spoon_candidates,
)
from acfbt.skills.grasping.frames import (
    GraspGeometryError,
    bottle_frame,
    mug_handle_frame,
    pre_grasp,
    spoon_frame,
)

__all__ = [
    "GraspCandidate",
    "GraspGeometryError",
    "RankedCandidate",
    "above_table",
    "bottle_candidates",
    "bottle_frame",
    "fallback_grasp_candidates",
    "grasp_candidates",
    "mug_candidates",
    "mug_handle_frame",
    "pre_grasp",
    "rank_candidates",
    "spoon_candidates",
    "spoon_frame",
    "turned_spoon_candidates",
]
