"""The built-in task files (the paper's six tasks and acfbt's own), registered on import.

Each file is registered by path under the id its ``id:`` line names (its stem without one)
and parsed on first use (:func:`acfbt.tasks.registry.get_task`): validating a tree that
names one task reads only that task's file.
"""

from pathlib import Path

from acfbt.tasks.registry import register_task_path

for _path in sorted(Path(__file__).parent.glob("*.yaml")):
    register_task_path(_path)
