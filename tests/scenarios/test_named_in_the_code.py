"""The code names its scenarios, never an episode seed."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SEED_ANECDOTE = re.compile(
    r"\bseeds? \d{3,}|(drink serve|pour|stir|grasp\w*|oracle|acfnet),? (seeds? )?1\d{3}\b",
    re.IGNORECASE,
)


def _code_text() -> str:
    """Every source file of acfbt (its library trees included: a rule may be a tree's),
    comment markers dropped and whitespace folded, so a scenario's name wrapped over
    comment lines reads as one phrase."""
    files = [*sorted((ROOT / "acfbt").rglob("*.py")), *sorted((ROOT / "acfbt").rglob("*.yaml"))]
    text = " ".join(p.read_text() for p in files)
    return re.sub(r"\s+", " ", text.replace("#", " "))


def test_no_code_comment_cites_an_episode_seed():
    for path in sorted((ROOT / "acfbt").rglob("*.py")):
        for i, line in enumerate(path.read_text().splitlines(), 1):
            assert not SEED_ANECDOTE.search(line), f"{path.relative_to(ROOT)}:{i}: {line.strip()}"
    wrapped = SEED_ANECDOTE.search(_code_text())  # "seed" and its number on two lines
    assert wrapped is None, wrapped


def test_every_scenario_is_named_in_the_code():
    code = _code_text()
    names = []
    for path in sorted(Path(__file__).parent.glob("test_*.py")):
        m = re.match(r'"""Scenario "([^"]+)"', path.read_text())
        if m:
            names.append(m.group(1))
            assert f'scenario "{m.group(1)}"' in code, f"no rule names scenario {m.group(1)!r}"
    assert len(names) >= 7
