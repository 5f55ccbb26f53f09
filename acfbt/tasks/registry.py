"""Task ids, summaries and construction, with clear errors for unknown ids or options.

Tasks are ManiSkill env classes registered by id in the project's one registry type
(:class:`acfbt.core.registry.Registry`): built-ins with ``@register_task`` in
``acfbt.tasks.envs.tasks``, plugins under the ``acfbt.tasks`` entry-point group
(``"My-Task-v1" = "package.module:MyEnv"``). Each is registered with ManiSkill as it is
added, so ``gym.make`` builds it. Importing this module loads neither ManiSkill nor the
simulator; looking a task up does.
"""

from __future__ import annotations

import inspect
from typing import Any

from acfbt.core.registry import BUILTIN, Registry, RegistryError
from acfbt.errors import UserError

ENTRY_POINT_GROUP = "acfbt.tasks"
BUILTIN_MODULES = ("acfbt.tasks.envs.tasks",)
MAX_EPISODE_STEPS = 100000
"""ManiSkill's step limit for every task: episodes end by the tree's simulated-time limit."""


class TaskRegistryError(RegistryError):
    """A task could not be registered or loaded (duplicate id, broken plugin)."""


def _check(obj: Any) -> str | None:
    if not inspect.isclass(obj) or not callable(getattr(obj, "task_result", None)):
        return "is not a task env class (an acfbt.tasks ACFTableEnv subclass with task_result())"
    return None


def _register_with_maniskill(task_id: str, cls: type) -> None:
    from mani_skill.utils.registration import REGISTERED_ENVS, register_env

    if task_id not in REGISTERED_ENVS or REGISTERED_ENVS[task_id].cls is not cls:
        register_env(task_id, max_episode_steps=MAX_EPISODE_STEPS)(cls)


REGISTRY: Registry[type] = Registry(
    "task",
    ENTRY_POINT_GROUP,
    BUILTIN_MODULES,
    check=_check,
    on_add=_register_with_maniskill,
    error=TaskRegistryError,
)
"""Every task env class, built-in and plugin, by id."""


def register_task(task_id: str, *, source: str = BUILTIN):
    """Class decorator registering an ACF task env class as ``task_id``."""
    return REGISTRY.decorator(task_id, source=source)


def _env_classes() -> dict[str, type]:
    return {task_id: entry.obj for task_id, entry in REGISTRY.all().items()}


def task_ids() -> list[str]:
    """Every registered task id."""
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
    """Build a task env (``gym.make``); unknown ids fail listing the known ones."""
    import gymnasium as gym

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
