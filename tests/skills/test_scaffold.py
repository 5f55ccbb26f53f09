"""``acfbt new skill NAME`` / ``acfbt new condition NAME`` write plugin packages that
``pip install -e`` makes usable at once: listed by ``acfbt skills``, their trees validate,
their own tests pass (without the simulator)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from acfbt.errors import UserError
from acfbt.skills.scaffold import write_plugin


def _run(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=300)


def _acfbt(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return _run(sys.executable, "-c", "from acfbt.cli import main; main()", *args, cwd=cwd)


@pytest.mark.parametrize("kind,name", [("skill", "wipe_table"), ("condition", "tcp_high")])
def test_a_new_plugin_installs_lists_validates_and_passes_its_tests(tmp_path, kind, name):
    made = _acfbt("new", kind, name, cwd=tmp_path)
    assert made.returncode == 0, made.stderr
    folder = tmp_path / f"acfbt-{name.replace('_', '-')}"
    pip = (sys.executable, "-m", "pip")
    installed = _run(
        *pip, "install", "--quiet", "--no-deps", "--no-build-isolation", "--no-index", "-e",
        str(folder), cwd=tmp_path,
    )  # fmt: skip
    assert installed.returncode == 0, installed.stdout + installed.stderr
    try:
        listed = _acfbt("skills", "--json", cwd=tmp_path)
        rows = {r["name"]: r for r in json.loads(listed.stdout)}
        assert rows[name]["kind"] == kind and rows[name]["source"] == folder.name
        checked = _acfbt("validate", str(folder / f"{name}.yaml"), cwd=tmp_path)
        assert checked.returncode == 0, checked.stdout + checked.stderr
        tested = _run(
            sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(folder / "tests"),
            cwd=folder,
        )  # fmt: skip
        assert tested.returncode == 0, tested.stdout + tested.stderr
    finally:
        _run(*pip, "uninstall", "-y", "-q", folder.name, cwd=tmp_path)


def test_bad_names_and_existing_folders_are_refused(tmp_path):
    with pytest.raises(UserError, match="'Wipe' is not a node name"):
        write_plugin("skill", "Wipe", tmp_path / "a")
    write_plugin("skill", "wipe", tmp_path / "b")
    with pytest.raises(UserError, match="exists and is not empty"):
        write_plugin("skill", "wipe", tmp_path / "b")
