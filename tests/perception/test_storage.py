import json

import numpy as np
import pytest

from acfbt.datasets.generate import generate_dataset
from acfbt.perception.dataset import ACFDataset
from acfbt.perception.storage import DatasetError, read_manifest, read_sample, write_sample
from acfbt.perception.synthetic import SyntheticSceneEnv


def _scene(seed=0):
    env = SyntheticSceneEnv(num_objects=3, width=64, height=48)
    env.reset(seed=seed)
    return env, env.observe(), env.ground_truth_parts()


def test_round_trip_keeps_frame_and_camera_frame_parts(tmp_path):
    env, obs, parts = _scene()
    frame = obs["left"]
    write_sample(tmp_path / "s.npz", frame, parts, {"clutter": "cluttered"})
    s = read_sample(tmp_path / "s.npz")
    assert np.array_equal(s.frame.rgb, frame.rgb)
    assert np.abs(s.frame.depth - frame.depth).max() <= 0.0005 + 1e-6
    assert np.array_equal(s.frame.part_seg, frame.part_seg)
    assert np.allclose(s.frame.cam2world, frame.cam2world)
    assert s.meta["clutter"] == "cluttered" and s.meta["camera"] == "left"
    assert s.frame.part_labels.keys() == frame.part_labels.keys()
    w2c = np.linalg.inv(frame.cam2world)
    for p, d in zip(s.parts, parts, strict=True):
        assert np.allclose(p.keypoint, w2c[:3, :3] @ np.array(d["keypoint"]) + w2c[:3, 3])
        assert np.allclose(np.linalg.norm(p.axis), 1.0)
        assert p.seg_id is None or frame.part_labels[p.seg_id].part == p.part.value


def test_missing_and_corrupt_files_name_the_path(tmp_path):
    with pytest.raises(DatasetError, match="nothere.npz"):
        read_sample(tmp_path / "nothere.npz")
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip file")
    with pytest.raises(DatasetError, match="bad.npz"):
        read_sample(bad)
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(DatasetError, match="other.npz.*lacks"):
        read_sample(tmp_path / "other.npz")
    with pytest.raises(DatasetError, match="manifest"):
        ACFDataset(tmp_path, "train")


def test_generate_resumes_after_interruption(tmp_path):
    calls = []

    def factory(**kw):
        calls.append(kw)
        return SyntheticSceneEnv(width=64, height=48, **kw)

    split = generate_dataset(
        tmp_path,
        scenes=2,
        split="val",
        seed=5,
        clutter="mixed",
        env_factory=factory,
        progress=False,
    )
    assert [r["scene"] for r in read_manifest(split)] == [0, 0, 1, 1]
    first = (split / "000001_left.npz").read_bytes()
    with open(split / "manifest.jsonl", "a") as f:
        f.write('{"file": "torn')  # an interrupted append
    generate_dataset(
        tmp_path,
        scenes=4,
        split="val",
        seed=5,
        clutter="mixed",
        env_factory=factory,
        progress=False,
    )
    recs = read_manifest(split)
    assert sorted({r["scene"] for r in recs}) == [0, 1, 2, 3]
    assert len(recs) == 8 and (split / "000001_left.npz").read_bytes() == first
    assert {r["clutter"] for r in recs} == {"uncluttered", "cluttered"}
    assert {c["clutter"] for c in calls} == {"uncluttered", "cluttered"}
    json.loads((split / "manifest.jsonl").read_text().splitlines()[0])


def test_dataset_items_have_consistent_dense_targets(tiny_dataset, small_config):
    ds = ACFDataset(tiny_dataset, "train", small_config)
    item = ds[0]
    assert item["image"].shape == (4, 48, 64) and item["cls"].shape == (48, 64)
    m = item["mask"]
    assert m.any() and (item["cls"][m] > 0).all()
    assert np.allclose(item["axis"].permute(1, 2, 0)[m].norm(dim=-1).numpy(), 1.0, atol=1e-5)
    assert np.allclose(
        item["paf"].permute(1, 2, 0)[item["paf_mask"]].norm(dim=-1).numpy(), 1.0, atol=1e-5
    )


def test_generate_with_worker_processes(tmp_path):
    from acfbt.perception.synthetic import synthetic_env

    split = generate_dataset(
        tmp_path,
        scenes=3,
        split="test",
        seed=1,
        workers=2,
        env_factory=synthetic_env,
        progress=False,
    )
    assert sorted(r["scene"] for r in read_manifest(split)) == [0, 0, 1, 1, 2, 2]
    assert len(ACFDataset(tmp_path, "test")) == 6


def test_a_part_made_of_several_shapes_is_labelled_whole():
    """A container's wall is dozens of render shapes, each with its own segmentation id: the
    part's mask, its visibility and its dense targets take all of them."""
    from acfbt.core.observation import CameraFrame, PartLabel
    from acfbt.perception.dense import build_targets, class_index, seed_grid
    from acfbt.perception.sample import Sample, attach_seg_ids

    h, w = 24, 32
    part_seg = np.zeros((h, w), np.int32)
    part_seg[4:12, 4:10], part_seg[12:20, 4:10], part_seg[4:8, 20:24] = 7, 8, 9
    labels = {
        7: PartLabel("mug_0", "mug", "container"),
        8: PartLabel("mug_0", "mug", "container"),
        9: PartLabel("mug_0", "mug", "handle"),
    }
    k = np.array([[30.0, 0, w / 2], [0, 30.0, h / 2], [0, 0, 1]])
    frame = CameraFrame(
        "left",
        np.zeros((h, w, 3), np.uint8),
        np.full((h, w), 0.5, np.float32),
        part_seg,
        np.zeros((h, w), np.int32),
        k,
        np.eye(4),
        part_labels=labels,
    )
    gt = [
        {
            "object_id": "mug_0",
            "category": "mug",
            "part": part,
            "keypoint": [0, 0, 0.5],
            "endpoints": [[0, 0, 0.45], [0, 0, 0.55]],
            "axis": [0, 0, 1],
        }
        for part in ("container", "handle")
    ]
    container, handle = attach_seg_ids(gt, frame)
    assert container.seg_ids == (7, 8) and handle.seg_ids == (9,)
    assert container.mask(part_seg).sum() == 96
    assert [p.part.value for p in Sample(frame, [container, handle]).visible_parts(60)] == [
        "container"
    ]
    t = build_targets(frame, [container, handle], seed_grid(frame, (w, h)))
    assert (t.cls == class_index(container.part)).sum() == 96


def test_a_dataset_reads_its_views_in_file_order_whatever_order_workers_wrote(tiny_dataset):
    """Parallel workers append scenes as they finish; training batches must not depend on
    that order."""
    import shutil

    from acfbt.perception.storage import MANIFEST

    split = tiny_dataset / "train"
    order = [r["file"] for r in ACFDataset(tiny_dataset, "train").records]
    assert order == sorted(order)
    shuffled = split.parent / "shuffled"
    shutil.copytree(split, shuffled)
    lines = (shuffled / MANIFEST).read_text().splitlines()
    (shuffled / MANIFEST).write_text("\n".join(reversed(lines)) + "\n")
    assert [r["file"] for r in ACFDataset(shuffled).records] == order
