"""Tree tests run against an isolated skill registry holding only the fakes."""

from __future__ import annotations

from pathlib import Path

import pytest

from acfbt.skills import registry

from .fakes import Timed, register_fakes

HERE = Path(__file__).parent
FIXTURES = HERE / "fixtures"


@pytest.fixture(autouse=True)
def fake_skills():
    with registry.isolated() as reg:
        register_fakes()
        Timed.log.clear()
        yield reg


@pytest.fixture(autouse=True)
def no_registries(monkeypatch):
    """Skip the task / estimator checks (their registries import the simulator, slowly)."""
    import acfbt.trees.loader as loader

    monkeypatch.setattr(loader, "known_task_ids", lambda: None)
    monkeypatch.setattr(loader, "known_estimators", lambda: None)


@pytest.fixture
def fixtures() -> Path:
    return FIXTURES
