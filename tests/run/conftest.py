"""Evaluation tests: worker processes use the fakes of ``trialfns`` by name; in this
process the tree tests' fakes and fixtures apply."""

from __future__ import annotations

import pytest

from ..trees.conftest import fake_skills, fixtures, no_registries  # noqa: F401


@pytest.fixture
def calls(tmp_path, monkeypatch):
    """The folder the counting trial function writes one file per invocation into."""
    d = tmp_path / "calls"
    d.mkdir()
    monkeypatch.setenv("ACFBT_EVAL_TEST_DIR", str(d))
    monkeypatch.delenv("ACFBT_EVAL_CRASH", raising=False)
    return d
