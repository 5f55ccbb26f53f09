"""The example plugin ``examples/scoop-plugin``: installed into this venv, it registers
``scoop`` through the ``acfbt.skills`` entry point, trees using it validate, and it runs.

Entry points are read when the registry first loads, so every check runs ``acfbt`` in a
fresh subprocess that sees the newly installed distribution."""

from __future__ import annotations

import importlib
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PLUGIN = ROOT / "examples" / "scoop-plugin"
TREE = PLUGIN / "scoop.yaml"


def _acfbt(*args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", "from acfbt.cli import main; main()", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


@pytest.fixture(scope="module")
def installed_plugin() -> None:
    """Install the plugin editable, offline (idempotent: reinstalling is a no-op change)."""
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--quiet",
            "--no-deps",
            "--no-build-isolation",
            "--no-index",
            "-e",
            str(PLUGIN),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    # The new distribution's entry point is visible to this process at once, but its
    # editable path hook is read only at interpreter start: make it importable here too,
    # so later tests in this process that load the skill registry can import the plugin.
    if str(PLUGIN) not in sys.path:
        sys.path.append(str(PLUGIN))
    importlib.invalidate_caches()


def test_plugin_registers_scoop_and_its_tree_validates(installed_plugin) -> None:
    listed = _acfbt("skills", "--json")
    assert listed.returncode == 0, listed.stderr
    rows = {row["name"]: row for row in json.loads(listed.stdout)}
    assert "scoop" in rows, f"scoop not listed; skills: {sorted(rows)}"
    scoop = rows["scoop"]
    assert scoop["source"] == "acfbt-scoop"
    assert "from" in scoop["params"]["properties"]
    assert "from" in scoop["params"].get("required", [])
    assert {"tilt_deg", "lift"} <= set(scoop["params"]["properties"])
    assert "stir" in rows and rows["stir"]["source"] == "built-in"

    checked = _acfbt("validate", str(TREE))
    assert checked.returncode == 0, checked.stdout + checked.stderr


def test_plugin_adds_its_task_file_and_goal_predicate(installed_plugin) -> None:
    listed = _acfbt("tasks", "--json")
    assert listed.returncode == 0, listed.stderr
    rows = {row["id"]: row for row in json.loads(listed.stdout)}
    scoop = rows["ACF-Scoop-v1"]
    assert scoop["source"] == "acfbt-scoop"
    assert scoop["goal"] == "1+ particles scooped out of bowl on spoon's scoop"
    assert scoop["objects"].startswith("spoon: spoon, bowl: bowl")
    assert rows["ACF-Pour-v1"]["source"] == "built-in"


@pytest.mark.slow
def test_plugin_scoop_runs_in_simulation(installed_plugin, tmp_path) -> None:
    trace = tmp_path / "trace.jsonl"
    ran = _acfbt("run", str(TREE), "--seed", "0", "--json", "--trace", str(trace), timeout=900)
    assert ran.stdout.strip(), ran.stderr
    result = json.loads(ran.stdout.strip().splitlines()[-1])
    assert result["status"] == "SUCCESS", result
    assert result["task"] == "ACF-Scoop-v1" and result["goal"][0]["predicate"] == "scooped"
    assert result["task_success"], result  # development seed 0 carries liquid out
    final = {}
    for line in trace.read_text().splitlines():
        for node in json.loads(line).get("nodes", []):
            final[node["path"]] = node
    scoop = final["scoop/scoop"]
    assert scoop["status"] == "SUCCESS", scoop
    assert re.fullmatch(r"scooped from \S+", scoop["feedback"]), scoop
