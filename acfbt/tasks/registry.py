"""Task ids, summaries and construction, with clear errors for unknown ids or options."""

from __future__ import annotations

import inspect

import gymnasium as gym

from acfbt.errors import UserError

TASK_PREFIX = "ACF-"


def _ensure_registered() -> None:
    import acfbt.tasks.envs.tasks  # noqa: F401  (registers the envs)


def _env_classes() -> dict[str, type]:
    _ensure_registered()
    from mani_skill.utils.registration import REGISTERED_ENVS

    return {k: v.cls for k, v in sorted(REGISTERED_ENVS.items()) if k.startswith(TASK_PREFIX)}


def task_ids() -> list[str]:
    """Every registered ACF task id."""
    return list(_env_classes())


def task_summaries() -> dict[str, str]:
    """Task id -> the first line of its docstring's task description."""
    rows = {}
    for task_id, cls in _env_classes().items():
        doc = inspect.getdoc(cls) or ""
        first = doc.split("\n\n")[0].replace("**Task:**", "").strip()
        rows[task_id] = " ".join(first.split())
    return rows


def make_env(task_id: str, **options):
    """Build an ACF task env (``gym.make``); unknown ids fail listing the known ones."""
    classes = _env_classes()
    if task_id not in classes:
        import difflib

        near = difflib.get_close_matches(task_id, classes, n=1)
        hint = f"; did you mean {near[0]!r}?" if near else ""
        raise UserError(f"unknown task {task_id!r}{hint} Known tasks: {', '.join(classes)}")
    try:
        return gym.make(task_id, **options)
    except TypeError as exc:
        raise UserError(f"bad option for task {task_id}: {exc}") from None
