"""A run killed outright (SIGKILL of the evaluating process) loses nothing that finished;
``--resume`` runs only the missing trials."""

from __future__ import annotations

import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

from acfbt.run.results import read_results
from acfbt.run.runner import evaluate
from acfbt.run.suite import plan_trials, tree_rows

from . import trialfns
from .trialfns import PROVIDER_FN, TRIAL_FN, invocations

TESTS = Path(__file__).resolve().parents[2]
DRIVER = f"""
import sys
sys.path.insert(0, {str(TESTS)!r})
from {trialfns.__name__} import ensure_fakes, TRIAL_FN, PROVIDER_FN
ensure_fakes()
from acfbt.run.runner import evaluate
from acfbt.run.suite import plan_trials, tree_rows
plan = plan_trials(tree_rows([sys.argv[1]], trials=int(sys.argv[3])))
evaluate(plan, workers=2, out=sys.argv[2], trial_fn=TRIAL_FN, provider_fn=PROVIDER_FN)
"""


def test_resume_after_killed_run(tmp_path, calls, fixtures, monkeypatch):
    tree, out, n = fixtures / "scoping.yaml", tmp_path / "results.jsonl", 8
    monkeypatch.setenv("ACFBT_EVAL_CRASH", "parent:5")
    proc = subprocess.run(
        [sys.executable, "-c", DRIVER, str(tree), str(out), str(n)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == -9, proc.stderr
    time.sleep(0.5)  # orphaned workers notice the closed pipe and exit
    first = {r.seed for r in read_results(out)}
    assert first and 5 not in first and first < set(range(n))
    before = Counter(s for _, s in invocations(calls))

    monkeypatch.delenv("ACFBT_EVAL_CRASH")
    records = evaluate(
        plan_trials(tree_rows([tree], trials=n)), workers=2, out=out, resume=True,
        trial_fn=TRIAL_FN, provider_fn=PROVIDER_FN,
    )  # fmt: skip
    assert [r.seed for r in records] == list(range(n))
    assert sorted(r.seed for r in read_results(out)) == list(range(n))  # one record per trial
    after = Counter(s for _, s in invocations(calls))
    for seed in range(n):
        redone = after[seed] - before[seed]
        assert redone == (0 if seed in first else 1), (seed, first, before, after)
