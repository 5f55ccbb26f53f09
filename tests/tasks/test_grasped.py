"""The env's ``grasped`` (one pass over the contacts) decides as ManiSkill's
``Panda.is_grasping`` does, object by object, through a pour: reaching, closing on the
pourer, carrying it among moving particles, and letting it go."""

from __future__ import annotations

from pathlib import Path

from acfbt.skills.robot import RobotSession
from acfbt.trees.executor import run_tree
from acfbt.trees.loader import load_tree

LIBRARY = Path(__file__).resolve().parents[2] / "acfbt" / "trees" / "library"


def test_grasped_is_is_grasping_at_every_step_of_a_pour(pool, monkeypatch):
    spec = load_tree(LIBRARY / "pour.yaml")
    episode = pool.get(spec.task, spec.perception, 0)
    env = episode.context.env
    names = [o.name for o in env.plan.objects]
    seen = {"steps": 0, "grasping": 0, "differ": []}
    step = RobotSession.step

    def checked(self, action):
        step(self, action)
        expected = [n for n in names if bool(env.agent.is_grasping(env.object(n).actor)[0])]
        got = env.grasped(names)
        seen["steps"] += 1
        seen["grasping"] += bool(expected)
        if got != expected:
            seen["differ"].append((env.sim_time, expected, got))

    monkeypatch.setattr(RobotSession, "step", checked)
    result = run_tree(spec, episode, 60.0, seed=0)
    assert result.task_success, result.reason
    assert seen["differ"] == []
    assert seen["grasping"] > 50 and seen["steps"] - seen["grasping"] > 20  # both answers seen
