"""The run layer, the composition root: the episode factory (env + robot + estimator for
one episode), trials in worker processes, evaluation with local and Ray backends, success
rates with Wilson intervals, crash-safe JSON Lines results with resume, the paper's table,
and the results page.

Entry points: ``acfbt eval`` and ``acfbt report`` (:mod:`acfbt.run.cli`),
:func:`acfbt.run.runner.evaluate`, :func:`acfbt.run.episode_factory.make_episode`.
"""

from acfbt.run.runner import evaluate
from acfbt.run.stats import RowStats, summarize, wilson
from acfbt.run.suite import PAPER_SUITE, Row, Trial, paper_rows, plan_trials, tree_rows
from acfbt.run.trial import (
    DEFAULT_PROVIDER_FN,
    DEFAULT_TRIAL_FN,
    EpisodeProvider,
    FactoryProvider,
    WorkerContext,
    default_provider,
    run_trial,
)

__all__ = [
    "DEFAULT_PROVIDER_FN",
    "DEFAULT_TRIAL_FN",
    "PAPER_SUITE",
    "EpisodeProvider",
    "FactoryProvider",
    "Row",
    "RowStats",
    "Trial",
    "WorkerContext",
    "default_provider",
    "evaluate",
    "paper_rows",
    "plan_trials",
    "run_trial",
    "summarize",
    "tree_rows",
    "wilson",
]
