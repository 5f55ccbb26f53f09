"""Fixtures of the task tests: a copy of the shipped YCB assets to break, and an editor."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from acfbt.tasks.objects import ycb


@pytest.fixture
def assets(tmp_path, monkeypatch):
    """A copy of the shipped assets to break, in place of acfbt/assets/ycb."""
    root = tmp_path / "ycb"
    shutil.copytree(ycb.ASSETS, root)
    monkeypatch.setattr(ycb, "ASSETS", root)
    return root


@pytest.fixture
def edit():
    """``edit(path, old, new)``: replace a text that must be there."""

    def replace(path: Path, old: str, new: str) -> None:
        text = path.read_text()
        assert old in text, old
        path.write_text(text.replace(old, new))

    return replace
