"""Scenario "bottle put-down among spilled particles".

After the pours, particles lie spilled on the table around the spot the bottle was grasped
at, and the cameras see them. Without the rule every IK solution for the put-down puts the
held bottle's box into them and the place fails; with it
(``acfbt.skills.motion.held.DEBRIS_HEIGHT``) points lower than 2 cm under the held object's
footprint are debris it stands on, and the bottle is set down upright where it was.
"""

from __future__ import annotations

import numpy as np
from py_trees.common import Status

from acfbt.trees.spec import TaskSpec

from ..skills.drive import BOTTLE, ORACLE, DictPorts, make, perceive, run


def spilled_around(centre: np.ndarray, table_z: float) -> np.ndarray:
    """Camera points as particles spilled on the table around ``centre``: a disc 30 cm
    across, one point per centimetre, 11 mm up (the tops of 9 mm particles, some resting
    on others)."""
    grid = np.arange(-0.15, 0.1501, 0.01)
    return np.array(
        [
            [centre[0] + dx, centre[1] + dy, table_z + 0.011]
            for dx in grid
            for dy in grid
            if dx * dx + dy * dy <= 0.15**2
        ]
    )


def test_place_puts_a_bottle_down_among_spilled_particles(pool, monkeypatch):
    import acfbt.skills.motion.held as held_module

    debris = held_module.DEBRIS_HEIGHT

    def place_among_particles(debris_height: float):
        monkeypatch.setattr(held_module, "DEBRIS_HEIGHT", debris_height)
        episode = pool.get(TaskSpec(BOTTLE), ORACLE, 1)
        robot = episode.context.robot
        ports = perceive(episode, "bottle")
        assert run(make("grasp", episode, ports, object="{obj}"), episode) == Status.SUCCESS
        assert run(make("lift", episode, ports, height=0.1), episode) == Status.SUCCESS
        spot = robot.held.object_at_grasp.part("container").keypoint
        particles = spilled_around(spot, robot.planner.table_top_z)
        see = type(robot).refresh_cloud

        def see_the_particles() -> None:  # the cameras see them on every fresh picture
            see(robot)
            robot.camera_points.append(particles)

        monkeypatch.setattr(robot, "refresh_cloud", see_the_particles)
        place = make("place", episode, ports)
        return episode, spot, run(place, episode), place

    _, _, status, place = place_among_particles(0.0)
    assert status == Status.FAILURE
    assert "IK failed" in place.feedback_message, place.feedback_message
    episode, spot, status, place = place_among_particles(debris)
    assert status == Status.SUCCESS, place.feedback_message
    assert run(make("release", episode, DictPorts()), episode) == Status.SUCCESS
    bottle = episode.u.object_pose(episode.u.object("target").name)
    assert np.linalg.norm(bottle[:2, 3] - spot[:2]) < 0.03  # down where it was grasped
    assert bottle[2, 2] > np.cos(np.radians(10))  # standing upright
