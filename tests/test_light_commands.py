"""Commands that only read YAML or list names load neither the simulator nor torch."""

from __future__ import annotations

from pathlib import Path

import pytest

from acfbt.bench.validate import HEAVY_MODULES, run_command_probe

ROOT = Path(__file__).resolve().parents[1]
LIBRARY = ROOT / "acfbt" / "trees" / "library"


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


def test_each_command_module_registers_the_commands_the_cli_maps_it_to():
    import typer

    from acfbt.cli import COMMAND_MODULES

    for module, names in COMMAND_MODULES.items():
        app = typer.Typer()
        __import__(module, fromlist=["register"]).register(app)
        registered = {c.name for c in app.registered_commands} | {
            g.name for g in app.registered_groups
        }
        assert registered == set(names), module


def test_a_command_imports_no_other_commands_module():
    import json
    import subprocess
    import sys

    probe = (
        "import sys; sys.argv = ['acfbt', 'validate', 'acfbt/trees/library/stir.yaml']\n"
        "from acfbt.cli import main, COMMAND_MODULES\n"
        "try:\n    main()\nexcept SystemExit as e:\n    code = e.code\n"
        "print(json.dumps([code, sorted(m for m in COMMAND_MODULES if m in sys.modules)]))"
    )
    out = subprocess.run(
        [sys.executable, "-c", "import json\n" + probe], capture_output=True, text=True, cwd=ROOT
    )
    code, loaded = json.loads(out.stdout.strip().splitlines()[-1])
    assert code in (0, None) and loaded == ["acfbt.trees.cli"], out.stderr


def test_timed_commands_run_with_bytecode_caches_written(monkeypatch):
    """The speed benches time children that write and reuse Python's bytecode caches:
    with ``PYTHONDONTWRITEBYTECODE`` passed on, each would compile every module changed
    since the caches were written, which an installed acfbt never does."""
    import subprocess
    import sys

    from acfbt.bench.validate import warm_cache_env

    monkeypatch.setenv("PYTHONDONTWRITEBYTECODE", "1")
    monkeypatch.setenv("ACFBT_PROBE_KEEP", "kept")
    env = warm_cache_env()
    code = "import os, sys; print(sys.dont_write_bytecode, os.environ['ACFBT_PROBE_KEEP'])"
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert done.stdout.split() == ["False", "kept"]
