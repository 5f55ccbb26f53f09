"""Batch evaluation of trees: many seeded trials in worker processes, success rates with
Wilson intervals, crash-safe JSON Lines results with resume, the paper's table.

Entry points: ``acfbt eval`` (:mod:`acfbt.trees.evaluation.cli`) and
:func:`acfbt.trees.evaluation.runner.evaluate`.
"""

from acfbt.trees.evaluation.runner import (
    DEFAULT_PROVIDER_FN,
    DEFAULT_TRIAL_FN,
    EpisodeProvider,
    FactoryProvider,
    WorkerContext,
    default_provider,
    evaluate,
    run_trial,
)
from acfbt.trees.evaluation.stats import RowStats, summarize, wilson
from acfbt.trees.evaluation.suite import PAPER_SUITE, Row, Trial, paper_rows, plan_trials, tree_rows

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
