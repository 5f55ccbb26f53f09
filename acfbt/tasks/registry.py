"""Tasks by id: the library's task files, plugins' task files, and env construction.

Tasks are data (:mod:`acfbt.tasks.taskfile`). The built-ins are the files in
``acfbt/tasks/library/``; a package adds its own under the ``acfbt.tasks`` entry-point
group, ``"My-Task-v1" = "package.module:TASK_FILE"`` where ``TASK_FILE`` is the path of a
task file (a ``str`` or ``Path``). Looking tasks up parses YAML only: neither ManiSkill nor
the simulator is imported until :func:`make_env` builds one.
"""

from __future__ import annotations

import os
import re
from dataclasses import replace
from pathlib import Path
from typing import Any

from acfbt.core.registry import BUILTIN, Registry, RegistryError
from acfbt.errors import UserError
from acfbt.tasks.task import TaskDef

ENTRY_POINT_GROUP = "acfbt.tasks"
BUILTIN_MODULES = ("acfbt.tasks.library",)
LIBRARY = Path(__file__).parent / "library"


class TaskRegistryError(RegistryError):
    """A task could not be registered or loaded (duplicate id, broken plugin)."""


def _check(obj: Any) -> str | None:
    if isinstance(obj, TaskDef | str | os.PathLike):
        return None
    return "is not a task file path (a str or Path naming a task YAML file) or a TaskDef"


REGISTRY: Registry[Any] = Registry(
    "task", ENTRY_POINT_GROUP, BUILTIN_MODULES, check=_check, error=TaskRegistryError
)
"""Every task, built-in and plugin, by id: a ``TaskDef``, or a plugin's task-file path
(parsed on first use by :func:`get_task`)."""


def register_task_file(path: str | Path, source: str = BUILTIN) -> TaskDef:
    """Parse a task file and register it under its ``id`` (its file stem without one)."""
    from acfbt.tasks.taskfile import load_task_file

    task = load_task_file(path, source)
    REGISTRY.add(task.id, task, source)
    return task


_ID_LINE = re.compile(r"^id:\s*['\"]?([^\s'\"#]+)", re.MULTILINE)


def register_task_path(path: str | Path, source: str = BUILTIN) -> str:
    """Register a task file by path, unparsed, under the id its top-level ``id:`` line
    names (its file stem without one); :func:`get_task` parses it on first use."""
    path = Path(path)
    match = _ID_LINE.search(path.read_text(encoding="utf-8"))
    task_id = match.group(1) if match else path.stem
    REGISTRY.add(task_id, path, source)
    return task_id


def get_task(task_id: str) -> TaskDef:
    """The task registered as ``task_id``; a ``UserError`` naming the known ids otherwise
    (a plugin's broken task file gives its located errors)."""
    from acfbt.core.located import suggest
    from acfbt.tasks.taskfile import load_task_file

    try:
        entry = REGISTRY.get(task_id)
    except KeyError:
        known = task_ids()
        raise UserError(
            f"unknown task {task_id!r}{suggest(task_id, known)}; known tasks: {', '.join(known)}"
        ) from None
    if isinstance(entry.obj, TaskDef):
        return entry.obj
    task = load_task_file(entry.obj, entry.source)
    if task.id != task_id and task.id != Path(entry.obj).stem:
        raise UserError(
            f"plugin task {task_id!r} from {entry.source} points at {entry.obj}, whose id is {task.id!r}"
        )
    task = replace(task, id=task_id)
    REGISTRY.entries[task_id] = type(entry)(task_id, task, entry.source)
    return task


def task_ids() -> list[str]:
    """Every task id, built-in and plugin (plugins named, not imported)."""
    return sorted(set(REGISTRY.all()) | REGISTRY.plugin_names())


def tasks() -> dict[str, TaskDef]:
    """Every loadable task by id (a broken plugin's is left out; ``REGISTRY.broken`` says why)."""
    return {task_id: get_task(task_id) for task_id in REGISTRY.all()}


def make_env(task: str | TaskDef, **options):
    """Build the env of a task (an id or a ``TaskDef``) with the tree's options (clutter,
    split, num_distractors, num_particles, camera size, ...)."""
    import gymnasium as gym

    from acfbt.tasks.envs.scene import ENV_ID as SCENE_ENV_ID  # the dataset scene: no goal

    if task == SCENE_ENV_ID:
        return gym.make(SCENE_ENV_ID, **options)
    definition = task if isinstance(task, TaskDef) else get_task(task)
    from acfbt.tasks.envs.task_env import ENV_ID

    try:
        return gym.make(ENV_ID, task=definition, **options)
    except TypeError as exc:
        raise UserError(f"bad option for task {definition.id}: {exc}") from None
