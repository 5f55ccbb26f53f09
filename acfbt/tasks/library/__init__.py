"""The built-in task files (the paper's six tasks and acfbt's own), registered on import."""

from pathlib import Path

from acfbt.tasks.registry import register_task_file

for _path in sorted(Path(__file__).parent.glob("*.yaml")):
    register_task_file(_path)
