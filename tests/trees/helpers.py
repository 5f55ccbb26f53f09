"""Small helpers shared by the tree tests."""

from __future__ import annotations

import textwrap
from pathlib import Path

from acfbt.trees.loader import validate_file


def write(tmp_path: Path, text: str, name: str = "t.yaml") -> Path:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def errors(tmp_path: Path, text: str, name: str = "t.yaml") -> list[str]:
    """The errors of ``text`` as ``LINE:COL: message`` (file name dropped)."""
    path = write(tmp_path, text, name)
    out = []
    for e in validate_file(path):
        assert e.file == str(path), e
        out.append(f"{e.line}:{e.col}: {e.message}")
    return out
