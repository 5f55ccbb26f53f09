"""Commands that only read YAML or list names load neither the simulator nor torch."""

from __future__ import annotations

from pathlib import Path

import pytest

from acfbt.bench.validate import HEAVY_MODULES, run_command_probe

LIBRARY = Path(__file__).resolve().parents[1] / "acfbt" / "trees" / "library"


@pytest.mark.parametrize(
    "args",
    [
        ["validate", *sorted(map(str, LIBRARY.glob("*.yaml")))],
        ["schema"],
        ["skills"],
        ["skills", "--json"],
        ["tasks", "--json"],
    ],
    ids=["validate", "schema", "skills", "skills-json", "tasks"],
)
def test_no_simulator_or_network_is_imported(args):
    probe = run_command_probe(*args)
    assert probe["exit"] in (0, None), probe
    assert probe["heavy"] == [], f"acfbt {args[0]} loaded {probe['heavy']} of {HEAVY_MODULES}"
