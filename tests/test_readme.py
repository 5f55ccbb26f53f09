"""The README tells the truth: its listings are the shipped files, its sample output is what
the command prints today, its links stay inside the repository, and the CLI answers
``--version`` and ``-h``."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def block(marker: str) -> str:
    """The fenced block right after ``<!-- readme-test: MARKER -->``."""
    m = re.search(
        rf"<!-- readme-test: {re.escape(marker)} -->\n```[a-z]*\n(.*?)```", README, re.DOTALL
    )
    assert m, f"README has no block marked {marker!r}"
    return m.group(1)


def acfbt(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "acfbt", *args], cwd=cwd, capture_output=True, text=True,
        timeout=120,
    )  # fmt: skip


def test_the_drink_serve_listing_is_the_shipped_file():
    shipped = (ROOT / "acfbt" / "trees" / "library" / "drink_serve.yaml").read_text()
    assert block("the shipped drink_serve.yaml") == shipped


def test_the_sample_errors_are_what_validate_prints_for_the_broken_file(tmp_path):
    (tmp_path / "broken.yaml").write_text(block("broken.yaml"))
    sample = block("acfbt validate broken.yaml").splitlines()
    assert sample[0] == "$ acfbt validate broken.yaml"
    res = acfbt("validate", "broken.yaml", cwd=tmp_path)
    assert res.returncode == 2
    assert (res.stdout + res.stderr).splitlines() == sample[1:]


def test_no_link_or_path_points_outside_the_repository():
    assert "shared/" not in README
    for target in re.findall(r"\]\(([^)]+)\)", README):
        assert not re.match(r"[a-z]+://", target), f"README links outside: {target}"
        path = (ROOT / target.split("#")[0]).resolve()
        assert path.is_relative_to(ROOT) and path.exists(), f"README links to {target}"
    assert "arXiv 2010.08202" in README


def test_version_and_short_help():
    from acfbt import __version__

    res = acfbt("--version")
    assert res.returncode == 0 and res.stdout.strip() == f"acfbt {__version__}"
    res = acfbt("-h")
    assert res.returncode == 0 and "Usage: acfbt" in res.stdout and "validate" in res.stdout


def test_the_node_table_documents_every_built_in_node_and_condition_with_an_example():
    from acfbt.skills.condition import conditions
    from acfbt.trees.nodes import NODE_KINDS

    rows = {}
    for line in README.splitlines():
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip().strip("|"))]
        if line.startswith("| `") and len(cells) == 4:
            for name in re.findall(r"`([a-z_]+)`", cells[0]):
                rows[name] = cells[3]
    for name in [*NODE_KINDS, *conditions()]:
        assert name in rows, f"README's node tables do not document {name!r}"
        assert rows[name].startswith("`"), f"{name!r} has no example in the README"


def test_the_predicate_table_documents_every_built_in_predicate_and_its_parameters():
    from acfbt.core.registry import BUILTIN
    from acfbt.tasks.predicate import REGISTRY

    rows = {}
    for line in README.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("| `") and len(cells) == 3:
            rows[cells[0].strip("`")] = cells[1]
    for name, entry in REGISTRY.all().items():
        if entry.source != BUILTIN:
            continue
        assert name in rows, f"README's predicate table does not document {name!r}"
        for field, info in entry.obj.Params.model_fields.items():
            assert f"`{info.alias or field}`" in rows[name], f"{name}: {field} undocumented"
