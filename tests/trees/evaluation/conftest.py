"""Evaluation tests: worker processes use the fakes of ``trialfns`` by name."""

from __future__ import annotations

import pytest


@pytest.fixture
def calls(tmp_path, monkeypatch):
    """The folder the counting trial function writes one file per invocation into."""
    d = tmp_path / "calls"
    d.mkdir()
    monkeypatch.setenv("ACFBT_EVAL_TEST_DIR", str(d))
    monkeypatch.delenv("ACFBT_EVAL_CRASH", raising=False)
    return d
