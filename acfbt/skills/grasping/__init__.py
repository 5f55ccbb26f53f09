"""Grasp poses from ACFs: the paper's per-part rules (frames) and candidate sets."""

from acfbt.skills.grasping.candidates import (
    CANDIDATE_SETS,
    CandidateSet,
    GraspCandidate,
    RankedCandidate,
    above_table,
    bottle_candidates,
    candidate_set,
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
    "CANDIDATE_SETS",
    "CandidateSet",
    "GraspCandidate",
    "GraspGeometryError",
    "RankedCandidate",
    "above_table",
    "bottle_candidates",
    "bottle_frame",
    "candidate_set",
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
