"""What to evaluate: rows (a tree, its trial count, the paper's rate) and their trials.

``--suite paper`` is the paper's success-rate table: the library trees on their tasks with
the rates and trial counts the paper reports. ``--suite ycb`` is the same table with the
YCB objects (``ycb_*.yaml``: the same trees on the ``ACF-YCB-*`` tasks), 100 trials a row,
beside the paper's rate on its own objects. Trial ``i`` of a row uses seed ``seed + i``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

from acfbt.errors import UserError
from acfbt.run.results import trial_key

PAPER_SUITE: tuple[tuple[str, str, float, int], ...] = (
    ("Grasp Mug", "grasp_mug.yaml", 62.65, 340),
    ("Grasp Bottle", "grasp_bottle.yaml", 70.99, 162),
    ("Grasp Spoon", "grasp_spoon.yaml", 63.81, 152),
    ("Pour", "pour.yaml", 78.46, 130),
    ("Stir", "stir.yaml", 71.43, 133),
    ("Drink serve", "drink_serve.yaml", 37.06, 143),
)
"""(row name, library file, paper success rate in %, paper trial count)."""

YCB_TRIALS = 100
YCB_SUITE: tuple[tuple[str, str, float, int], ...] = tuple(
    (name, f"ycb_{file}", rate, YCB_TRIALS) for name, file, rate, _ in PAPER_SUITE
)
"""The paper's rows with YCB objects: (row name, library file, paper rate in %, trials)."""

SUITES = {"paper": PAPER_SUITE, "ycb": YCB_SUITE}
DEFAULT_TRIALS = 10
"""Trials per row of a tree named on the command line when ``--trials`` is not given."""


def library_dir() -> Path:
    """The tree library of the installed package."""
    import acfbt.trees

    return Path(acfbt.trees.__file__).parent / "library"


@dataclass(frozen=True)
class Row:
    """One row of the table: ``trials`` runs of ``tree`` with seeds ``seed .. seed+trials-1``.

    ``perception`` is the effective estimator name (the override or the tree's own), part of
    the resume key; ``perception_override`` is what replaces the tree's ``perception:``.
    ``paper_rate`` is a fraction in [0, 1] (None for rows not in the paper).
    """

    name: str
    tree: Path
    trials: int
    perception: str
    perception_override: str | None = None
    paper_rate: float | None = None

    def key(self, seed: int) -> tuple[str, str, int]:
        """The key of this row's trial with ``seed``, as its records' (:func:`trial_key`)."""
        return trial_key(str(self.tree), self.perception, seed)


@dataclass(frozen=True)
class Trial:
    """One episode to run: picklable, self-contained (workers load the tree themselves)."""

    row: str
    tree: str
    seed: int
    perception: str
    perception_override: str | None = None
    max_sim_time: float | None = None
    """None: the task's own ``max_sim_time``."""
    video_dir: str | None = None

    @property
    def key(self) -> tuple[str, str, int]:
        return trial_key(self.tree, self.perception, self.seed)


def _load_row(
    name: str | None, path: Path, trials: int, perception: str | None, paper: float | None
) -> Row:
    from acfbt.trees.loader import load_tree

    if not path.is_file():
        raise UserError(f"{path}: no such tree file")
    spec = load_tree(path)  # TreeValidationError is a UserError: every located error
    if spec.task is None:
        raise UserError(f"{path}: the tree has no 'task:' to run on")
    effective = perception if perception is not None else spec.perception.name
    return Row(
        name=name if name is not None else (spec.name or path.stem),
        tree=path.resolve(),
        trials=trials,
        perception=effective,
        perception_override=perception,
        paper_rate=paper,
    )


def _check_trials(trials: int | None) -> None:
    if trials is not None and trials < 1:
        raise UserError(f"--trials must be >= 1, got {trials}")


def paper_rows(
    trials: int | None = None, perception: str | None = None, suite: str = "paper"
) -> list[Row]:
    """The rows of the paper's table (``suite``: ``paper`` or its YCB form, ``ycb``);
    ``trials`` replaces the suite's trial counts when given."""
    _check_trials(trials)
    lib = library_dir()
    rows = []
    for name, file, rate, count in SUITES[suite]:
        path = lib / file
        if not path.is_file():
            raise UserError(f"suite {suite!r}: library tree {path} is missing (row {name!r})")
        rows.append(_load_row(name, path, trials or count, perception, rate / 100.0))
    return rows


def tree_rows(
    paths: list[Path], trials: int | None = None, perception: str | None = None
) -> list[Row]:
    """One row per tree file, named by the tree's ``name:`` (the file when names repeat)."""
    _check_trials(trials)
    rows = []
    names: set[str] = set()
    for path in paths:
        path = Path(path)
        row = _load_row(None, path, trials or DEFAULT_TRIALS, perception, None)
        if row.name in names:
            row = replace(row, name=str(path))
        names.add(row.name)
        rows.append(row)
    return rows


def suite_rows(
    suite: str | None,
    paths: list[Path],
    trials: int | None = None,
    perception: str | None = None,
) -> list[Row]:
    """The rows of ``--suite`` (if any) followed by one per tree file."""
    _check_trials(trials)
    rows: list[Row] = []
    if suite is not None:
        if suite not in SUITES:
            raise UserError(f"unknown suite {suite!r}; known: {', '.join(SUITES)}")
        rows += paper_rows(trials, perception, suite)
    rows += tree_rows(paths, trials, perception)
    if not rows:
        raise UserError("nothing to evaluate: name tree files or pass --suite paper")
    return rows


def plan_trials(
    rows: list[Row],
    seed: int = 0,
    max_sim_time: float | None = None,
    video_dir: str | Path | None = None,
) -> list[Trial]:
    """Every trial of every row, row after row."""
    if max_sim_time is not None and max_sim_time <= 0:
        raise UserError("--max-sim-time must be > 0")
    video = str(video_dir) if video_dir is not None else None
    return [
        Trial(
            row=row.name,
            tree=str(row.tree),
            seed=seed + i,
            perception=row.perception,
            perception_override=row.perception_override,
            max_sim_time=max_sim_time,
            video_dir=video,
        )
        for row in rows
        for i in range(row.trials)
    ]
