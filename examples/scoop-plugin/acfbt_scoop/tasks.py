"""The plugin's task files, named under the ``acfbt.tasks`` entry-point group."""

from pathlib import Path

SCOOP_TASK = Path(__file__).with_name("scoop_task.yaml")
"""``ACF-Scoop-v1``: scoop liquid out of a bowl with a spoon."""
