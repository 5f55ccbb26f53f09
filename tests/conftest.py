"""Shared fixtures: simulated envs are expensive to create, so tests share them."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def env_cache():
    """Envs by (task, options) built once per session; closed at the end."""
    from acfbt.tasks.registry import make_env

    cache = {}

    def get(task_id: str, **options):
        key = (task_id, repr(sorted(options.items())))
        if key not in cache:
            cache[key] = make_env(task_id, **options)
        return cache[key]

    yield get
    for env in cache.values():
        env.close()


@pytest.fixture(scope="module")
def pool():
    """One ``EpisodePool`` (one env per task) for a module's simulated episodes."""
    from acfbt.run.episode_factory import EpisodePool

    p = EpisodePool()
    yield p
    p.close()


@pytest.fixture
def runner():
    """typer's CliRunner, stderr apart from stdout."""
    from typer.testing import CliRunner

    try:
        return CliRunner(mix_stderr=False)
    except TypeError:  # newer click always separates stderr
        return CliRunner()
