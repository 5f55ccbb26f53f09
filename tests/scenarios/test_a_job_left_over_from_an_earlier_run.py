"""Scenario "a job left over from an earlier run".

A skill submitted background work in an earlier run (or an earlier test) and was never
ticked to its end nor halted: its job stays outstanding. The next run's executor, seeing
outstanding work, takes every tick for the robot thinking and never steps the world, so a
``delay`` waiting on simulated time waits for ever (until the executor's think limit).
With the rule (``acfbt.skills.background.abandon_all`` at the start of ``run_tree``) the
leftover is abandoned: the delay ends after its simulated time and the tree succeeds.
"""

from __future__ import annotations

import pytest

import acfbt.trees.executor as executor
from acfbt.skills import background, registry
from acfbt.trees.executor import run_tree
from acfbt.trees.loader import load_tree

from ..trees.conftest import FIXTURES
from ..trees.fakes import FakeEpisode, register_fakes


@pytest.fixture
def fakes(monkeypatch):
    import acfbt.trees.loader as loader

    monkeypatch.setattr(loader, "known_task_ids", lambda: None)
    monkeypatch.setattr(loader, "known_estimators", lambda: None)
    with registry.isolated():
        register_fakes()
        yield


def leave_a_job() -> background.Job:
    """Work an earlier run submitted and never collected."""
    job = background.submit(lambda: 42, "left over")
    background.drain()
    assert job.done() and job in background.outstanding()
    return job


def test_a_leftover_job_does_not_stop_the_world(fakes, monkeypatch):
    monkeypatch.setattr(executor, "MAX_THINK_S", 2.0)
    spec = load_tree(FIXTURES / "delay.yaml")

    rule = background.abandon_all
    leave_a_job()
    monkeypatch.setattr(background, "abandon_all", lambda: 0)  # without the rule
    with pytest.raises(RuntimeError, match="a skill thought for over 2 s"):
        run_tree(spec, FakeEpisode(), 30.0)
    monkeypatch.setattr(background, "abandon_all", rule)

    leave_a_job()
    result = run_tree(spec, FakeEpisode(), 30.0)
    assert result.status == "SUCCESS" and result.sim_time >= 0.3
    assert not background.outstanding()
