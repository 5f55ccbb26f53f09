"""A mesh object in a task: built from its file and sidecar, it settles upright on the
table, the oracle sees its sidecar frames, and the robot grasps it by its handle."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
TREE = ROOT / "examples" / "meshes" / "grasp_jug.yaml"


def test_a_mesh_object_settles_upright_keeps_its_liquid_and_carries_its_sidecar_frames():
    from acfbt.tasks.registry import make_env
    from acfbt.tasks.taskfile import load_task_file

    task = load_task_file(ROOT / "examples" / "meshes" / "jug_on_table.yaml")
    env = make_env(task, evaluate_every_step=False)
    try:
        env.reset(seed=3)
        u = env.unwrapped
        jug = u.object("jug")
        assert jug.category == "mug" and jug.model.cavity is not None
        q = u.agent.robot.get_qpos()[0].numpy()
        for _ in range(30):  # 1.5 s holding still
            env.step(np.concatenate([q[:7], [1.0]]))
        pose = u.object_pose("jug")
        assert pose[2, 2] > np.cos(np.deg2rad(3)), "the jug tipped over"
        assert abs(pose[2, 3]) < 0.005, f"the jug is not on the table (z = {pose[2, 3]:.4f})"
        liquid = u.liquid_report("jug")
        assert liquid["total"] == 20 and liquid["jug"] >= 19, liquid  # it holds its fill
        acfs = {a["part"]: a for a in u.ground_truth_parts() if a["object_id"] == "jug"}
        local = np.linalg.inv(pose) @ np.append(acfs["handle"]["keypoint"], 1.0)
        np.testing.assert_allclose(local[:3], [0.076, 0.0, 0.055], atol=1e-3)
    finally:
        env.close()


@pytest.mark.slow
def test_the_robot_grasps_a_mesh_object_by_its_handle(tmp_path):
    run = subprocess.run(
        [sys.executable, "-m", "acfbt", "run", str(TREE), "--seed", "0", "--json"],
        capture_output=True,
        text=True,
        timeout=900,
        cwd=tmp_path,
    )
    result = json.loads(run.stdout.strip().splitlines()[-1])
    assert result["task_success"], result
    assert [g["predicate"] for g in result["goal"]] == ["lifted", "held"]
    assert result["goal"][1]["value"] == "handle"


def test_dataset_generation_renders_a_task_with_a_mesh_object(tmp_path):
    from acfbt.datasets.generate import TaskScenes, generate_dataset
    from acfbt.perception.storage import read_sample
    from acfbt.tasks.taskfile import load_task_file

    task = load_task_file(ROOT / "examples" / "meshes" / "jug_on_table.yaml")
    split = generate_dataset(
        tmp_path, scenes=1, clutter="uncluttered", env_factory=TaskScenes(task), progress=False
    )
    views = [read_sample(p) for p in sorted(split.glob("*.npz"))]
    assert len(views) == 2
    seen = set()
    for sample in views:
        frame = sample.frame
        for sid, label in frame.part_labels.items():
            if label.object_id == "jug" and (frame.part_seg == sid).sum() > 30:
                seen.add(label.part)
        assert {(p.object_id, p.part) for p in sample.parts} >= {
            ("jug", "container"),
            ("jug", "handle"),
        }
    assert seen == {"container", "handle"}
