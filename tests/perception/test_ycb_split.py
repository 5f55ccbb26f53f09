"""The YCB perception split: ``acfbt dataset generate --objects ycb --split ycb`` renders the
YCB objects' scenes with ground truth from their sidecars; it is for testing only, and
training refuses it."""

from __future__ import annotations

import json
import shutil

import pytest

from acfbt.errors import UserError
from acfbt.perception.storage import read_manifest
from acfbt.perception.train import TrainConfig, train


def _cli():
    from acfbt.cli import _register_subcommands, app

    _register_subcommands([])
    return app


@pytest.mark.parametrize(
    "args,error",
    [
        (["--split", "ycb"], "use --objects ycb with it"),
        (["--objects", "ycb", "--split", "test"], "use --objects ycb with it"),
        (["--objects", "ycb", "--split", "ycb", "--task", "ACF-Pour-v1"], "--task names another"),
        (["--objects", "scans", "--split", "ycb"], "unknown --objects 'scans'"),
    ],
)
def test_the_ycb_split_holds_the_ycb_scenes_and_only_them(runner, tmp_path, args, error):
    result = runner.invoke(
        _cli(), ["dataset", "generate", "--out", str(tmp_path), "--scenes", "1", *args]
    )
    assert result.exit_code == 2
    assert error in result.output + result.stderr
    assert not (tmp_path / "ycb").exists()


def test_training_refuses_the_ycb_split(tiny_dataset, tmp_path, small_config):
    data = tmp_path / "data"
    shutil.copytree(tiny_dataset, data)
    manifest = data / "val" / "manifest.jsonl"
    records = [dict(r, split="ycb") for r in read_manifest(data / "val")]
    manifest.write_text("".join(json.dumps(r) + "\n" for r in records))
    with pytest.raises(UserError, match="the YCB split is for testing only"):
        train(data, tmp_path / "m.pt", config=TrainConfig(epochs=1), network=small_config)


@pytest.mark.slow
def test_a_ycb_scene_is_rendered_with_the_ycb_objects_ground_truth(tmp_path):
    import numpy as np

    from acfbt.datasets.generate import generate_dataset, ycb_scenes

    split = generate_dataset(
        tmp_path, scenes=1, split="ycb", env_factory=ycb_scenes(), progress=False
    )
    records = read_manifest(split)
    assert records and all(r["split"] == "ycb" for r in records)
    sample = np.load(split / records[0]["file"], allow_pickle=True)
    meta = json.loads(str(sample["meta"]))
    parts = {(p["category"], p["part"]) for p in meta["parts"]}
    # the YCB mug and spoon, with their sidecars' parts, and at least one YCB distractor
    assert {("mug", "container"), ("mug", "handle"), ("spoon", "stir"), ("spoon", "scoop")} <= parts
    assert len({p["object_id"] for p in meta["parts"]}) >= 3
