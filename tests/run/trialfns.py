"""Trial and provider functions the evaluation tests hand to worker processes by name.

Workers are fresh "spawn" processes: ``fake_provider`` registers the fake skills there (an
isolated registry for the process's life) and returns FakeEpisodes; ``counting_trial``
records every invocation as a file in ``$ACFBT_EVAL_TEST_DIR`` and can crash its process:
``$ACFBT_EVAL_CRASH`` is a comma list of ``exit:SEED`` (``os._exit(1)``), ``kill:SEED``
(SIGKILL itself), ``segv:SEED`` (SIGSEGV itself) or ``parent:SEED`` (SIGKILL the evaluating process).
"""

from __future__ import annotations

import os
import signal
import uuid
from pathlib import Path

from acfbt.run.suite import Trial
from acfbt.run.trial import WorkerContext, run_trial

from ..trees.fakes import FakeEpisode, register_fakes

_ready = False
_isolation = None  # kept referenced: a collected context manager would restore the registry


def ensure_fakes() -> None:
    """Fake skills and no task/estimator registries, for the rest of this process."""
    global _ready, _isolation
    if _ready:
        return
    from acfbt.skills import registry
    from acfbt.trees import loader

    _isolation = registry.isolated()
    _isolation.__enter__()
    register_fakes()
    loader.known_task_ids = lambda: None
    loader.known_estimators = lambda: None
    _ready = True


class FakeProvider:
    """Reuses one "env" per (task, perception); the verdict depends on the seed only."""

    def __init__(self) -> None:
        self.builds = 0
        self.envs: dict[tuple[str, str], int] = {}

    def get(self, task_spec, perception_spec, seed):
        key = (task_spec.id, perception_spec.name)
        if key not in self.envs:
            self.builds += 1
            self.envs[key] = self.builds
        return FakeEpisode(success=seed % 3 != 0, reason="fake verdict", camera=True)

    def release(self, episode) -> None:
        episode.close()


def fake_provider() -> FakeProvider:
    ensure_fakes()
    return FakeProvider()


def counting_trial(trial: Trial, worker: WorkerContext):
    ensure_fakes()
    out = Path(os.environ["ACFBT_EVAL_TEST_DIR"])
    out.mkdir(parents=True, exist_ok=True)
    provider = worker.provider
    name = f"{Path(trial.tree).stem}.{trial.seed}.{os.getpid()}.{id(provider)}.{uuid.uuid4().hex}"
    threads = {
        k: os.environ.get(k) for k in ("OMP_NUM_THREADS", "LP_NUM_THREADS", "OPENBLAS_NUM_THREADS")
    }
    (out / name).write_text(" ".join(f"{k}={v}" for k, v in threads.items()))
    for item in filter(None, os.environ.get("ACFBT_EVAL_CRASH", "").split(",")):
        how, _, seed = item.partition(":")
        if int(seed) == trial.seed:
            if how == "exit":
                os._exit(1)
            if how == "kill":
                os.kill(os.getpid(), signal.SIGKILL)
            if how == "segv":
                signal.signal(signal.SIGSEGV, signal.SIG_DFL)
                os.kill(os.getpid(), signal.SIGSEGV)
            if how == "parent":
                os.kill(os.getppid(), signal.SIGKILL)
                os._exit(1)
    return run_trial(trial, worker)


def invocations(directory: Path) -> list[tuple[str, int]]:
    """(tree stem, seed) of every recorded invocation."""
    out = []
    for p in Path(directory).iterdir():
        stem, seed, *_ = p.name.split(".")
        out.append((stem, int(seed)))
    return sorted(out)


def workers_and_providers(directory: Path) -> set[tuple[str, str]]:
    return {tuple(p.name.split(".")[2:4]) for p in Path(directory).iterdir()}


TRIAL_FN = f"{__name__}:counting_trial"
PROVIDER_FN = f"{__name__}:fake_provider"
