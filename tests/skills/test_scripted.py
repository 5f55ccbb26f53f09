"""A candidate search's failure message counts its reasons."""

from __future__ import annotations

from acfbt.skills.scripted import summarise_reasons


def test_summary_counts_reasons_that_differ_only_in_numbers():
    reasons = [
        "transport: IK jumps 0.91 rad at waypoint 15 of 18",
        "transport: IK jumps 0.5 rad at waypoint 3 of 18",
        "tilt: no collision-free IK at waypoint 5 of 11",
        "pose above the container unreachable",
        "pose above the container unreachable",
        "pose above the container unreachable",
    ]
    assert summarise_reasons(reasons, most=2) == (
        "3x pose above the container unreachable; 2x transport: IK jumps N rad at waypoint "
        "N of N; 1 other reason"
    )
    assert summarise_reasons(["only one"]) == "only one"
    assert summarise_reasons([]) == "no candidates"
