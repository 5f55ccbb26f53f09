"""Dataset generation from the simulated world (``ACF-Scene-v1``), resumable.

Each scene is reset with its own seed, its appearance randomised (when the env offers
``randomize_appearance``), and every camera view stored with ``write_sample``. The scene's
manifest lines are appended once all its views are on disk, so an interrupted run resumes
at the first scene missing from ``manifest.jsonl``.
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing as mp
from collections.abc import Callable
from pathlib import Path

import numpy as np

from acfbt.errors import UserError
from acfbt.perception.storage import (
    MANIFEST,
    append_manifest,
    read_manifest,
    repair_manifest,
    write_sample,
)
from acfbt.tasks.appearance import APPEARANCES
from acfbt.tasks.objects.rich import SHAPES

SPLITS = ("train", "val", "test", "novel", "ycb")
"""``ycb``: the YCB objects' scenes (``--objects ycb``), for testing only."""
OBJECTS = ("procedural", "ycb")
YCB_SCENE_TASK = "ACF-YCB-Scene-v1"
"""The task whose scenes ``--objects ycb`` renders (acfbt/tasks/library/ycb_scene.yaml)."""
CLUTTER = ("uncluttered", "cluttered", "mixed")


def default_appearance(split: str) -> str:
    """The appearance a split is rendered with unless told: training and model selection
    see ``randomized`` scenes; the test splits (test, novel, ycb) ``plain`` ones, the
    objects in the colours their scene gives them."""
    return "randomized" if split in ("train", "val") else "plain"


EnvFactory = Callable[..., object]


def default_env_factory(**kwargs):
    """``acfbt.tasks.registry.make_env("ACF-Scene-v1", **kwargs)``."""
    try:
        from acfbt.tasks.envs.scene import ENV_ID as SCENE_ENV_ID
        from acfbt.tasks.registry import make_env
    except ImportError as exc:
        raise UserError(
            f"the simulated world is not available (acfbt.tasks.registry: {exc})"
        ) from exc

    return make_env(SCENE_ENV_ID, **kwargs)


class TaskScenes:
    """An env factory giving a task's scenes (its objects, mesh objects included, and its
    distractors) in place of ACF-Scene-v1's random ones; ``--num-objects`` sets the number
    of distractors. Picklable, for worker processes."""

    def __init__(self, task) -> None:
        self.task = task

    def __call__(self, **kwargs):
        from acfbt.tasks.registry import make_env

        count = kwargs.pop("num_objects", None)
        if count is not None:
            kwargs["num_distractors"] = count
        return make_env(self.task, **kwargs)


def ycb_scenes() -> TaskScenes:
    """The env factory of ``--objects ycb``: the scenes of ``ACF-YCB-Scene-v1``."""
    from acfbt.tasks.registry import get_task

    return TaskScenes(get_task(YCB_SCENE_TASK))


def scene_clutter(clutter: str, scene: int) -> str:
    """The clutter level of scene ``scene`` ("mixed" alternates, even scenes uncluttered)."""
    if clutter == "mixed":
        return "uncluttered" if scene % 2 == 0 else "cluttered"
    return clutter


def scene_seed(seed: int, scene: int) -> int:
    return int(np.random.SeedSequence([seed, scene]).generate_state(1)[0])


class SceneWriter:
    """Renders and stores scenes; holds one env per clutter level."""

    def __init__(
        self,
        split_dir: Path,
        split: str,
        seed: int,
        clutter: str,
        num_objects: int | None,
        env_factory: EnvFactory | None = None,
        appearance: str = "plain",
        shapes: str = "paper",
    ) -> None:
        self.dir, self.split, self.seed, self.clutter = Path(split_dir), split, seed, clutter
        self.appearance, self.shapes = appearance, shapes
        self.num_objects = num_objects
        self.factory = env_factory or default_env_factory
        self.envs: dict[str, object] = {}

    def env(self, clutter: str):
        if clutter not in self.envs:
            # val and test scenes use the training shape ranges (new seeds); novel the held-out ones
            kw = {"clutter": clutter, "split": "novel" if self.split == "novel" else "train"}
            if self.num_objects is not None:
                kw["num_objects"] = self.num_objects
            if self.shapes != "paper":
                kw["shapes"] = self.shapes
            self.envs[clutter] = self.factory(**kw)
        return self.envs[clutter]

    def write_scene(self, scene: int) -> list[dict]:
        """Store every camera view of ``scene``; returns its manifest records."""
        clutter = scene_clutter(self.clutter, scene)
        env = self.env(clutter)
        s = scene_seed(self.seed, scene)
        env.reset(seed=s)
        world = getattr(env, "unwrapped", env)
        if hasattr(world, "randomize_appearance"):
            world.randomize_appearance(
                np.random.default_rng([self.seed, scene, 1]), appearance=self.appearance
            )
        obs = world.observe()
        parts = world.ground_truth_parts()
        records = []
        for camera, frame in sorted(obs.items()):
            name = f"{scene:06d}_{camera}.npz"
            meta = {
                "scene": scene,
                "scene_seed": s,
                "split": self.split,
                "clutter": clutter,
                "appearance": self.appearance,
                "shapes": self.shapes,
            }
            write_sample(self.dir / name, frame, parts, meta)
            records.append(
                {
                    "file": name,
                    "scene": scene,
                    "camera": camera,
                    "clutter": clutter,
                    "split": self.split,
                }
            )
        return records


_WORKER: SceneWriter | None = None


def _init_worker(args: tuple) -> None:
    global _WORKER
    _WORKER = SceneWriter(*args)


def _run_scene(scene: int) -> list[dict]:
    assert _WORKER is not None
    return _WORKER.write_scene(scene)


def generate_dataset(
    out: Path,
    scenes: int,
    split: str = "train",
    seed: int = 0,
    clutter: str = "mixed",
    workers: int = 1,
    num_objects: int | None = None,
    env_factory: EnvFactory | None = None,
    progress: bool = True,
    appearance: str | None = None,
    shapes: str = "paper",
) -> Path:
    """Write ``scenes`` scenes into ``out/split`` (resuming); returns the split directory.
    ``appearance`` (default: :func:`default_appearance` of the split) is how scenes are
    randomised; the YCB split keeps its objects' own colours. ``shapes="rich"`` draws most
    of ACF-Scene-v1's objects from the richer variants (not for a task's scenes)."""
    if split not in SPLITS:
        raise UserError(f"unknown split {split!r}; expected one of: {', '.join(SPLITS)}")
    appearance = appearance or default_appearance(split)
    if appearance not in APPEARANCES:
        raise UserError(
            f"unknown appearance {appearance!r}; expected one of: {', '.join(APPEARANCES)}"
        )
    if shapes not in SHAPES:
        raise UserError(f"unknown shapes {shapes!r}; expected one of: {', '.join(SHAPES)}")
    if shapes != "paper" and env_factory is not None:
        raise UserError("--shapes rich widens ACF-Scene-v1's objects; a task's scenes keep theirs")
    if split == "ycb" and appearance != "plain":
        raise UserError(
            "the YCB split shows the YCB objects in their own colours: --appearance plain"
        )
    if clutter not in CLUTTER:
        raise UserError(f"unknown clutter {clutter!r}; expected one of: {', '.join(CLUTTER)}")
    if scenes < 0 or workers < 1:
        raise UserError("--scenes must be >= 0 and --workers >= 1")
    split_dir = Path(out) / split
    split_dir.mkdir(parents=True, exist_ok=True)
    repair_manifest(split_dir)
    done = (
        {r["scene"] for r in read_manifest(split_dir)}
        if (split_dir / MANIFEST).is_file()
        else set()
    )
    todo = [i for i in range(scenes) if i not in done]
    bar = _progress(progress)
    with bar:
        task = bar.add_task(f"generate {split}", total=scenes, completed=scenes - len(todo))
        if workers == 1 or len(todo) <= 1:
            writer = SceneWriter(
                split_dir, split, seed, clutter, num_objects, env_factory, appearance, shapes
            )
            for i in todo:
                append_manifest(split_dir, writer.write_scene(i))
                bar.advance(task)
        else:
            args = (
                split_dir, split, seed, clutter, num_objects, env_factory, appearance, shapes
            )  # fmt: skip
            with cf.ProcessPoolExecutor(
                workers,
                mp_context=mp.get_context("spawn"),
                initializer=_init_worker,
                initargs=(args,),
            ) as pool:
                for records in (
                    f.result() for f in cf.as_completed([pool.submit(_run_scene, i) for i in todo])
                ):
                    append_manifest(split_dir, records)
                    bar.advance(task)
    return split_dir


def _progress(enabled: bool):
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeRemainingColumn,
    )

    return Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        disable=not enabled,
    )


def write_synthetic_dataset(
    out: Path, scenes: int, split: str = "train", seed: int = 0, **env_options
) -> Path:
    """Generate ``scenes`` synthetic scenes (two views each) into ``out/split`` with the real generator."""
    from acfbt.perception.synthetic import SyntheticSceneEnv

    return generate_dataset(
        out,
        scenes=scenes,
        split=split,
        seed=seed,
        env_factory=lambda **kw: SyntheticSceneEnv(**{**kw, **env_options}),
        progress=False,
    )
