"""Skills never block a tick: their thinking runs in the background, the world waits for it,
and a halt stops it (on the fakes: no simulator)."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest
from py_trees.common import Status

from acfbt.skills import background
from acfbt.skills.scripted import HoldStream, Phase, ScriptedSkill, SkillFailure
from acfbt.skills.testing import DictPorts, FakeEpisode, FakeRobot, tick_until_done
from acfbt.trees.executor import run_tree
from acfbt.trees.loader import load_tree

SEARCH_S = 0.6
"""Wall seconds the slow skill searches before it answers."""


class SlowSearch(ScriptedSkill):
    """A skill whose script searches for ``SEARCH_S`` wall seconds (an IK candidate search,
    checkpointing between solves as ``solve_ik`` does), then holds the arm for 10 steps."""

    summary = "search slowly, then hold"
    stopped = threading.Event()

    def script(self):
        deadline = time.perf_counter() + SEARCH_S
        try:
            while time.perf_counter() < deadline:
                background.checkpoint()
                time.sleep(0.002)
        except background.Cancelled:
            self.stopped.set()
            raise
        q = self.robot.q()
        return [Phase("hold", lambda: HoldStream(q, 1.0, 10))]


def _skill(episode: FakeEpisode) -> SlowSearch:
    return SlowSearch(name="slow", params={}, context=episode.context, ports=DictPorts())


def test_a_tick_returns_at_once_while_the_skill_thinks_and_the_world_waits():
    episode = FakeEpisode(robot=FakeRobot())
    skill = _skill(episode)
    walls = []
    for _ in range(3):
        start = time.perf_counter()
        skill.tick_once()
        walls.append(time.perf_counter() - start)
        assert skill.status == Status.RUNNING
    assert max(walls) < SEARCH_S / 2, walls  # the search runs in the worker thread
    assert episode.sim_time() == 0.0 and background.outstanding()
    assert tick_until_done(skill) == Status.SUCCESS
    assert not background.outstanding()
    assert episode.sim_time() > 0.0  # the hold streamed once the search was done


@pytest.fixture
def slow_registered():
    """The built-ins and conditions, plus ``slow``, in an isolated skill registry."""
    from acfbt.skills.registry import REGISTRY, register_skill

    with REGISTRY.isolated(load_builtins=True):
        register_skill("slow", source="tests")(SlowSearch)
        yield


def test_the_executor_does_not_step_the_world_while_a_skill_thinks(tmp_path, slow_registered):
    tree = tmp_path / "t.yaml"
    tree.write_text("tree:\n  sequence: [slow: {}, slow: {}]\n")
    episode = FakeEpisode(robot=FakeRobot())
    ticks = []
    result = run_tree(load_tree(tree), episode, max_sim_time=5.0, on_tick=ticks.append)
    assert result.status == "SUCCESS"
    assert episode.idle_steps == 0  # no idle step was taken while the searches ran
    # two holds of 10 control steps each, nothing else: the world waited out the searches
    assert np.isclose(episode.sim_time(), 20 * episode.context.robot.control_timestep)
    waits = [t for t in ticks if t.waiting]
    assert waits and max(t.wall_ms for t in ticks) < SEARCH_S * 1000 / 2  # none waited it out
    assert result.ticks == len(ticks) - len(waits)  # waits are not counted


def test_a_wall_timeout_halts_the_search_and_the_arm_holds_still(tmp_path, slow_registered):
    tree = tmp_path / "t.yaml"
    tree.write_text("tree:\n  timeout: {wall_seconds: 0.15, child: {slow: {}}}\n")
    SlowSearch.stopped.clear()
    robot = FakeRobot()
    episode = FakeEpisode(robot=robot)
    start = time.perf_counter()
    result = run_tree(load_tree(tree), episode, max_sim_time=5.0)
    took = time.perf_counter() - start
    assert result.status == "FAILURE"
    assert SlowSearch.stopped.is_set()  # the search saw the halt at its next checkpoint
    assert took < SEARCH_S  # and did not run to its end
    assert episode.sim_time() == 0.0 and robot.hold_q is not None  # still, where it was
    assert not background.outstanding()


def test_a_failing_script_fails_in_a_later_tick_with_its_reason():
    class Fails(ScriptedSkill):
        def script(self):
            raise SkillFailure("no reachable pose")

    episode = FakeEpisode(robot=FakeRobot())
    skill = Fails(name="fails", params={}, context=episode.context, ports=DictPorts())
    assert tick_until_done(skill) == Status.FAILURE
    assert skill.feedback_message == "no reachable pose" and episode.sim_time() == 0.0


def test_a_job_renders_on_the_ticking_thread_between_ticks():
    """Rendering asked for inside a job (``robot.refresh_cloud``) runs on the thread that
    ticks, in the pause between two ticks, and the job gets the pictures."""
    ticking = threading.current_thread()
    ran_on = []

    def render():
        ran_on.append(threading.current_thread())
        return "picture"

    job = background.submit(lambda: [background.on_main(render), background.on_main(render)])
    while not job.done():
        background.wait(0.02)  # the executor's pause: serves one call per pause
    assert job.result() == ["picture", "picture"]
    assert ran_on == [ticking, ticking]
    assert background.on_main(render) == "picture"  # outside a job: called at once


def test_a_script_with_nothing_to_do_succeeds_without_moving():
    class Idle(ScriptedSkill):
        def script(self):
            return []

        def done_message(self) -> str:
            return "already there"

    episode = FakeEpisode(robot=FakeRobot())
    skill = Idle(name="idle", params={}, context=episode.context, ports=DictPorts())
    assert tick_until_done(skill) == Status.SUCCESS
    assert skill.feedback_message == "already there" and episode.sim_time() == 0.0
