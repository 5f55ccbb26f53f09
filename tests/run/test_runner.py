"""The runner with local worker processes: crashes are recorded, resume redoes nothing,
workers keep their env, failure reasons name the failed node."""

from __future__ import annotations

from collections import Counter

import pytest

from acfbt import provenance
from acfbt.errors import UserError
from acfbt.run.results import read_results
from acfbt.run.runner import evaluate
from acfbt.run.stats import summarize
from acfbt.run.suite import plan_trials, tree_rows

from ..trees.helpers import write
from .trialfns import PROVIDER_FN, TRIAL_FN, invocations, workers_and_providers

FAKES = {"trial_fn": TRIAL_FN, "provider_fn": PROVIDER_FN}

FAILING = """\
name: failing
task: Fake-v1
tree:
  sequence:
    - detect: {}
    - fail: {times: 5}
"""


def test_crashes_are_kept_apart_and_resume_reruns_them(tmp_path, calls, fixtures, monkeypatch):
    """A worker that dies (exit, SIGKILL as the OOM killer sends, SIGSEGV) leaves a CRASH
    record with its cause: no task outcome, out of the success rate, and run again by
    resume, which redoes nothing else."""
    monkeypatch.setenv("ACFBT_EVAL_CRASH", "exit:2,kill:4,segv:5")
    rows = tree_rows([fixtures / "scoping.yaml"], trials=7)
    plan = plan_trials(rows, seed=0)
    out = tmp_path / "results.jsonl"
    records = evaluate(plan, workers=2, out=out, **FAKES)

    assert [r.seed for r in records] == list(range(7))
    by_seed = {r.seed: r for r in records}
    for s in (2, 4, 5):
        assert by_seed[s].status == "CRASH" and by_seed[s].crashed and "seed" in by_seed[s].error
    assert by_seed[2].failure_reason == "crash: worker died (exit code 1)"
    assert by_seed[4].failure_reason == (
        "crash: worker died (killed by signal 9 (SIGKILL; out of memory?))"
    )
    assert by_seed[5].failure_reason == "crash: worker died (killed by signal 11 (SIGSEGV))"
    for s in (0, 1, 3, 6):
        assert by_seed[s].status == "SUCCESS"
        assert by_seed[s].task_success is (s % 3 != 0)
    assert by_seed[0].failure_reason == "evaluator: fake verdict"
    assert all(r.commit == provenance.commit() and r.machine["cores"] >= 1 for r in records)
    # crashes are no trials: 4 trials (seeds 0, 3, 6 failed), 3 crashes shown apart
    (stats,) = summarize(rows, records, 0)
    assert (stats.trials, stats.successes, stats.crashes) == (4, 1, 3)
    assert "crash" not in " ".join(stats.failures)
    assert invocations(calls) == [("scoping", s) for s in range(7)]  # each exactly once
    assert sorted(r.seed for r in read_results(out)) == list(range(7))
    # each worker process built its provider (env) once and kept it
    pids = Counter(pid for pid, _ in workers_and_providers(calls))
    assert all(n == 1 for n in pids.values())

    monkeypatch.delenv("ACFBT_EVAL_CRASH")
    again = evaluate(plan, workers=2, out=out, resume=True, **FAKES)
    assert [r.seed for r in again] == list(range(7))
    assert not any(r.crashed for r in again)  # the crashed three ran again, and now ended
    assert [r for r in again if r.seed not in (2, 4, 5)] == [
        r for r in records if r.seed not in (2, 4, 5)
    ]  # the others read back as they were
    assert invocations(calls) == sorted([("scoping", s) for s in range(7)] + [("scoping", 2),
                                        ("scoping", 4), ("scoping", 5)])  # fmt: skip
    assert len(out.read_text().splitlines()) == 10  # the crash records stay in the file
    (stats,) = summarize(rows, again, 0)
    assert (stats.trials, stats.crashes) == (7, 0)

    before = len(invocations(calls))
    evaluate(plan, workers=2, out=out, resume=True, **FAKES)
    assert len(invocations(calls)) == before  # nothing left to redo

    more = plan_trials(tree_rows([fixtures / "scoping.yaml"], trials=9), seed=0)
    evaluate(more, workers=1, out=out, resume=True, **FAKES)
    assert sorted(set(invocations(calls)) - {("scoping", s) for s in range(7)}) == [
        ("scoping", 7), ("scoping", 8)
    ]  # fmt: skip


def test_existing_results_need_resume(tmp_path, fixtures):
    out = tmp_path / "results.jsonl"
    out.write_text("\n")
    plan = plan_trials(tree_rows([fixtures / "scoping.yaml"], trials=1))
    with pytest.raises(UserError, match="pass --resume to continue it or --out another file"):
        evaluate(plan, out=out, **FAKES)
    with pytest.raises(UserError, match="unknown backend 'slurm'"):
        evaluate(plan, backend="slurm", **FAKES)
    with pytest.raises(UserError, match="cannot import"):
        evaluate(plan, trial_fn="no.such.module:fn")


def test_failure_reasons(tmp_path, calls, fixtures):
    failing = write(tmp_path, FAILING, "failing.yaml")
    rows = tree_rows([failing, fixtures / "timeout.yaml"], trials=1)
    plan = plan_trials(rows, seed=3, max_sim_time=0.3)  # seed 3: the fake evaluator says no
    got = {r.row: r for r in evaluate(plan, workers=1, **FAKES)}
    assert got["failing"].status == "FAILURE"
    assert got["failing"].failure_reason == "failing/fail: failed run 1"
    assert got["timeout_demo"].status == "TIMEOUT"
    assert got["timeout_demo"].failure_reason.startswith("timeout: timeout_demo/")


def test_failure_reason_names_the_failed_skill_inside_a_retry():
    import json

    from acfbt.run.trial import failure_reason
    from acfbt.trees.executor import RunResult

    def rec(*nodes):
        return json.dumps({"nodes": [{"path": p, "status": s, "feedback": f} for p, s, f in nodes]})

    trace = "\n".join(
        [
            rec(("t/retry/seq/grasp", "FAILURE", "no reachable grasp among 16 candidates")),
            rec(("t/retry/seq", "FAILURE", ""), ("t/retry", "RUNNING", "1 failure from 3")),
            rec(("t/retry/seq/grasp", "FAILURE", "gripper closed on nothing")),
            rec(("t", "FAILURE", ""), ("t/retry", "FAILURE", "final failure [3 from 3]")),
        ]
    )
    result = RunResult("t", None, 0, "FAILURE", False, "", 1.0, 1.0, 3)
    assert failure_reason(result, trace) == "t/retry/seq/grasp: gripper closed on nothing"


def test_workers_share_the_cores_without_oversubscription(tmp_path, calls, fixtures, monkeypatch):
    from acfbt.run.backends import THREAD_VARIABLES, worker_threads

    assert worker_threads(1, cores=2) == 2
    assert worker_threads(2, cores=2) == 1
    assert worker_threads(3, cores=2) == 1
    assert worker_threads(2, cores=16) == 8
    for name in (*THREAD_VARIABLES, "OPENBLAS_NUM_THREADS"):
        monkeypatch.delenv(name, raising=False)
    plan = plan_trials(tree_rows([fixtures / "scoping.yaml"], trials=4), seed=0)
    evaluate(plan, workers=2, **FAKES)
    seen = {p.read_text() for p in calls.iterdir()}
    share = worker_threads(2)
    # numpy's BLAS gets one thread whatever the share (its second thread only spins)
    assert seen == {f"OMP_NUM_THREADS={share} LP_NUM_THREADS={share} OPENBLAS_NUM_THREADS=1"}
    # a budget the user set is kept
    monkeypatch.setenv("OMP_NUM_THREADS", "3")
    for p in calls.iterdir():
        p.unlink()
    evaluate(plan, workers=2, **FAKES)
    assert {p.read_text() for p in calls.iterdir()} == {
        f"OMP_NUM_THREADS=3 LP_NUM_THREADS={share} OPENBLAS_NUM_THREADS=1"
    }


def test_resume_continues_a_file_begun_in_another_checkout(tmp_path, calls, fixtures):
    """A library tree is the same trial wherever the checkout lies (a clone made to run
    an evaluation at one commit): ``--resume`` in another clone skips what the first did. A
    user's tree elsewhere stays its own trial."""
    text = (fixtures / "scoping.yaml").read_text()
    trees = {}
    for clone in ("first", "second", "mine"):
        folder = tmp_path / clone / ("trees" if clone == "mine" else "acfbt/trees/library")
        folder.mkdir(parents=True)
        trees[clone] = folder / "scoping.yaml"
        trees[clone].write_text(text)
    out = tmp_path / "results.jsonl"
    evaluate(plan_trials(tree_rows([trees["first"]], trials=3), seed=0), out=out, **FAKES)
    assert len(invocations(calls)) == 3

    resumed = evaluate(
        plan_trials(tree_rows([trees["second"]], trials=4), seed=0), out=out, resume=True, **FAKES
    )
    assert [r.seed for r in resumed] == [0, 1, 2, 3]
    assert invocations(calls) == [("scoping", s) for s in (0, 1, 2, 3)]  # only seed 3 ran

    evaluate(
        plan_trials(tree_rows([trees["mine"]], trials=1), seed=0), out=out, resume=True, **FAKES
    )
    assert invocations(calls) == [("scoping", s) for s in (0, 0, 1, 2, 3)]  # a tree of its own
