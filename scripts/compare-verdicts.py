"""Old Python evaluators against the task files' goals, on the same episodes.

Runs each library tree (oracle perception) on its task file for the given seeds and, in the
same episode, updates the evaluators that judged the six paper tasks before they became
task files (loaded from a checkout that still has them, ``acfbt/tasks/evaluators.py``):
one episode, two verdicts. Prints one JSON line per episode and a summary per task.

    git worktree add /tmp/old 1eb9900      # the last commit with the Python evaluators
    .venv/bin/python scripts/compare-verdicts.py /tmp/old --seeds 0-29 --out verdicts.jsonl
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import sys
from pathlib import Path

import numpy as np

from acfbt.run.episode_factory import EpisodePool
from acfbt.trees.executor import run_tree
from acfbt.trees.loader import load_tree

LIBRARY = Path(__file__).resolve().parents[1] / "acfbt" / "trees" / "library"
TREES = ("grasp_mug", "grasp_bottle", "grasp_spoon", "pour", "stir", "drink_serve")


def _old_evaluators(checkout: Path):
    path = checkout / "acfbt" / "tasks" / "evaluators.py"
    spec = importlib.util.spec_from_file_location("old_evaluators", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


class OldJudge:
    """The old env classes' ``track()`` and ``task_result()``, on the new env."""

    def __init__(self, old, u, task_id: str) -> None:
        self.old, self.u, self.task = old, u, task_id
        self.grasp = self.stir = None
        if task_id.startswith("ACF-Grasp"):
            self.grasp = old.GraspTracker(rest_z=float(u.object("target").actor.pose.sp.p[2]))
        if task_id in ("ACF-Stir-v1", "ACF-DrinkServe-v1"):
            self.stir = old.StirTracker()

    def step(self) -> None:
        u = self.u
        if self.grasp is not None:
            target = u.object("target")
            z = float(target.actor.pose.sp.p[2])
            grasped = (
                bool(u.agent.is_grasping(target.actor)[0])
                if z - self.grasp.rest_z > 0.02
                else False
            )
            self.grasp.update(u.sim_time, z, grasped)
        if self.stir is not None:
            spoon = u.object_acfs(u.object("spoon"))
            receiver = u.object("receiver")
            scoop = spoon.part("scoop").keypoint
            keypoint = u.object_acfs(receiver).part("container").keypoint
            local = np.linalg.inv(u.object_pose("receiver")) @ np.append(scoop, 1.0)
            inside = bool(receiver.model.cavity.contains(local[:3][None])[0])
            self.stir.update(scoop, keypoint, inside)

    def verdict(self) -> tuple[bool, str]:
        u, old = self.u, self.old
        if self.grasp is not None:
            return self.grasp.result(f"the {u.object('target').category}")[:2]
        if self.task == "ACF-Pour-v1":
            spec = u.plan.liquids[0]
            points = u.particle_positions("pourer")
            return old.pour_result(
                "the pourer",
                "the bowl",
                spec.count,
                int(u.in_cavity("pourer", points).sum()),
                int(u.in_cavity("receiver", points).sum()),
            )[:2]
        if self.task == "ACF-Stir-v1":
            return self.stir.result("the spoon", "the bowl")[:2]
        ok, reasons = True, []
        for source in ("mug", "bottle"):
            points = u.particle_positions(source)
            s, r, _ = old.pour_result(
                source,
                "bowl",
                u.num_particles or 40,
                int(u.in_cavity(source, points).sum()),
                int(u.in_cavity("receiver", points).sum()),
            )
            ok &= s
            reasons.append(r)
        s, r, _ = self.stir.result("the spoon", "the bowl")
        return ok and s, "; ".join([*reasons, r])


def _seeds(text: str) -> list[int]:
    out = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        out += list(range(int(lo), int(hi or lo) + 1))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("old_checkout", type=Path)
    parser.add_argument("--seeds", default="0-29")
    parser.add_argument("--trees", default=",".join(TREES))
    parser.add_argument("--out", type=Path, default=Path("verdicts.jsonl"))
    args = parser.parse_args()
    old = _old_evaluators(args.old_checkout)
    pool = EpisodePool()
    done = set()
    if args.out.exists():
        done = {(r["tree"], r["seed"]) for r in map(json.loads, args.out.read_text().splitlines())}
    with args.out.open("a") as out:
        for name in args.trees.split(","):
            spec = load_tree(LIBRARY / f"{name}.yaml")
            for seed in _seeds(args.seeds):
                if (name, seed) in done:
                    continue
                episode = pool.get(spec.task, spec.perception, seed)
                u = episode.u
                judge = OldJudge(old, u, spec.task.id)
                new_track = u.track
                u.track = lambda t=new_track, j=judge: (t(), j.step())
                try:
                    result = run_tree(spec, episode, 120.0, seed=seed)
                    old_ok, old_reason = judge.verdict()
                finally:
                    del u.track
                row = {
                    "tree": name,
                    "task": spec.task.id,
                    "seed": seed,
                    "old": bool(old_ok),
                    "new": bool(result.task_success),
                    "same": bool(old_ok) == bool(result.task_success),
                    "old_reason": old_reason,
                    "new_reason": result.reason,
                    "status": result.status,
                    "sim_time": result.sim_time,
                }
                out.write(json.dumps(row) + "\n")
                out.flush()
                print(json.dumps(row), flush=True)
    rows = [json.loads(line) for line in args.out.read_text().splitlines()]
    for name in args.trees.split(","):
        mine = [r for r in rows if r["tree"] == name]
        same = sum(r["same"] for r in mine)
        print(
            f"{name}: {same}/{len(mine)} same verdicts; old {sum(r['old'] for r in mine)}, "
            f"new {sum(r['new'] for r in mine)} successes"
        )
    pool.close()


if __name__ == "__main__":
    main()
