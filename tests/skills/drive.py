"""Driving skills directly on real simulated episodes, the way the executor ticks them.

Shared by the skill tests and the scenario tests: a dict-backed ``Ports``, ``make`` /
``tick`` / ``run`` / ``perceive``, and ``slip``, the hand letting go as a slip would (the
``pool`` fixture, one ``EpisodePool`` per module, is in ``tests/conftest.py``).
"""

from __future__ import annotations

from py_trees.common import Status

from acfbt.skills import background
from acfbt.skills.motion.stream import GRIPPER_OPEN
from acfbt.skills.registry import get_skill
from acfbt.skills.testing import DictPorts
from acfbt.trees.spec import PerceptionSpec

BOTTLE = "ACF-GraspBottle-v1"
MUG = "ACF-GraspMug-v1"
ORACLE = PerceptionSpec("oracle")


def make(name: str, episode, ports: DictPorts | None = None, **params):
    return get_skill(name).cls(
        name=name, params=params, context=episode.context, ports=ports or DictPorts()
    )


def tick(skill, episode) -> Status:
    """One executor-style tick: a tick that sent no control step is followed by an idle
    step, or, while the skill thinks in the background, by a pause (the world waits)."""
    before = episode.sim_time()
    skill.tick_once()
    if skill.status == Status.RUNNING:
        assert isinstance(skill.feedback_message, str) and skill.feedback_message.strip(), (
            f"{skill.name} RUNNING without feedback"
        )
        if background.outstanding():
            background.wait(0.02)
        elif episode.sim_time() == before:
            episode.idle_step()
    return skill.status


def run(skill, episode, max_ticks: int = 2000) -> Status:
    ticks = 0
    while ticks < max_ticks:
        thinking = background.outstanding()
        status = tick(skill, episode)
        ticks += not (thinking and thinking == background.outstanding())
        if status != Status.RUNNING:
            assert skill.feedback_message.strip()
            return status
    raise AssertionError(f"{skill.name} still running after {max_ticks} ticks")


def perceive(episode, category: str) -> DictPorts:
    """detect + select ``category`` into a fresh ``DictPorts`` under the key ``obj``."""
    ports = DictPorts()
    assert run(make("detect", episode, ports), episode) == Status.SUCCESS
    select = make("select", episode, ports, category=category, **{"as": "obj"})
    assert run(select, episode) == Status.SUCCESS, select.feedback_message
    return ports


def slip(robot, running) -> None:
    """The hand lets go as a slip would: the gripper opens, and so does the command of the
    ``running`` skill's motion stream."""
    robot.gripper = GRIPPER_OPEN
    stream = getattr(running, "_stream", None)
    if stream is not None and hasattr(stream, "set_gripper"):
        stream.set_gripper(GRIPPER_OPEN)
