"""Dataset storage: one compressed ``.npz`` per camera view plus a ``manifest.jsonl``.

Layout of a split directory (``DIR/<split>/``)::

    manifest.jsonl          one JSON line per finished sample, appended as samples finish
    000012_front.npz        rgb uint8 HxWx3, depth uint16 mm, part_seg int16, object_seg int16,
                            intrinsics 3x3 f64, cam2world 4x4 f64, meta (JSON string)

``meta`` holds the camera name, scene index/seed, clutter level, ``part_labels``,
``object_labels`` and the GT parts table in the WORLD frame (``ground_truth_parts()``).
A file is written to a temporary name and renamed, so a sample is either whole or absent.
"""

from __future__ import annotations

import json
import os
import zipfile
from pathlib import Path

import numpy as np

from acfbt.core.observation import CameraFrame, PartLabel
from acfbt.errors import UserError
from acfbt.perception.sample import Sample, attach_seg_ids

MANIFEST = "manifest.jsonl"
FORMAT_VERSION = 1
_ARRAYS = ("rgb", "depth_mm", "part_seg", "object_seg", "intrinsics", "cam2world", "meta")


class DatasetError(UserError):
    """A dataset file is missing, unreadable or malformed (the message names the path)."""


def write_sample(
    path: Path, frame: CameraFrame, parts_world: list[dict], meta: dict | None = None
) -> None:
    """Store one camera view and its world-frame GT parts table at ``path`` (.npz)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    depth = np.nan_to_num(np.asarray(frame.depth, np.float64), nan=0.0, posinf=0.0)
    depth_mm = np.clip(np.round(depth * 1000.0), 0, 65535).astype(np.uint16)
    for name, seg in (("part_seg", frame.part_seg), ("object_seg", frame.object_seg)):
        if seg.size and (seg.max() > np.iinfo(np.int16).max or seg.min() < 0):
            raise ValueError(f"{name} ids must fit int16 [0, 32767] to be stored")
    full_meta = {
        "format_version": FORMAT_VERSION,
        "camera": frame.name,
        "part_labels": {
            str(k): {
                "object_id": v.object_id,
                "category": str(getattr(v.category, "value", v.category)),
                "part": str(getattr(v.part, "value", v.part)),
            }
            for k, v in frame.part_labels.items()
        },
        "object_labels": {str(k): str(v) for k, v in frame.object_labels.items()},
        "parts": [_jsonable(p) for p in parts_world],
        **(meta or {}),
    }
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez_compressed(
        tmp,
        rgb=np.asarray(frame.rgb, np.uint8),
        depth_mm=depth_mm,
        part_seg=np.asarray(frame.part_seg).astype(np.int16),
        object_seg=np.asarray(frame.object_seg).astype(np.int16),
        intrinsics=np.asarray(frame.intrinsics, np.float64),
        cam2world=np.asarray(frame.cam2world, np.float64),
        meta=np.array(json.dumps(full_meta)),
    )
    os.replace(tmp, path)


def read_sample(path: Path) -> Sample:
    """Load one stored view; GT parts come back in the CAMERA frame with their ``seg_id``."""
    path = Path(path)
    if not path.is_file():
        raise DatasetError(f"dataset sample {path} does not exist")
    try:
        with np.load(path, allow_pickle=False) as z:
            missing = [k for k in _ARRAYS if k not in z.files]
            if missing:
                raise DatasetError(
                    f"dataset sample {path} lacks arrays {missing} (not an acfbt sample?)"
                )
            arrays = {k: z[k] for k in _ARRAYS}
        meta = json.loads(str(arrays["meta"]))
    except DatasetError:
        raise
    except (OSError, ValueError, zipfile.BadZipFile, EOFError, KeyError) as exc:
        raise DatasetError(f"dataset sample {path} is corrupt or unreadable: {exc}") from exc
    rgb = arrays["rgb"]
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.shape[:2] != arrays["depth_mm"].shape:
        raise DatasetError(
            f"dataset sample {path}: rgb {rgb.shape} and depth {arrays['depth_mm'].shape} disagree"
        )
    frame = CameraFrame(
        name=meta.get("camera", path.stem),
        rgb=rgb,
        depth=arrays["depth_mm"].astype(np.float32) / 1000.0,
        part_seg=arrays["part_seg"].astype(np.int32),
        object_seg=arrays["object_seg"].astype(np.int32),
        intrinsics=arrays["intrinsics"],
        cam2world=arrays["cam2world"],
        part_labels={int(k): PartLabel(**v) for k, v in meta.get("part_labels", {}).items()},
        object_labels={int(k): v for k, v in meta.get("object_labels", {}).items()},
    )
    try:
        parts = attach_seg_ids(meta.get("parts", []), frame)
    except (KeyError, ValueError) as exc:
        raise DatasetError(f"dataset sample {path}: malformed parts table: {exc}") from exc
    info = {k: v for k, v in meta.items() if k not in ("parts", "part_labels", "object_labels")}
    return Sample(frame=frame, parts=parts, meta=info)


def append_manifest(split_dir: Path, records: list[dict]) -> None:
    """Append finished samples' records to ``split_dir/manifest.jsonl`` (flushed, fsynced)."""
    with open(Path(split_dir) / MANIFEST, "a", encoding="utf-8") as f:
        for r in records:
            f.write(json.dumps(r) + "\n")
        f.flush()
        os.fsync(f.fileno())


def repair_manifest(split_dir: Path) -> None:
    """Drop a torn (newline-less) last line left by an interrupted append, so appends stay valid."""
    path = Path(split_dir) / MANIFEST
    if not path.is_file():
        return
    data = path.read_bytes()
    if data and not data.endswith(b"\n"):
        with open(path, "r+b") as f:
            f.truncate(data.rfind(b"\n") + 1)


def read_manifest(split_dir: Path) -> list[dict]:
    """The manifest's records; a torn last line (interrupted write) is ignored."""
    path = Path(split_dir) / MANIFEST
    if not path.is_file():
        raise DatasetError(
            f"no dataset manifest at {path} (generate one with `acfbt dataset generate`)"
        )
    lines = path.read_text(encoding="utf-8").splitlines()
    out = []
    for i, line in enumerate(lines):
        if not line.strip():
            continue
        try:
            out.append(json.loads(line))
        except json.JSONDecodeError as exc:
            if i == len(lines) - 1:
                break
            raise DatasetError(f"{path}:{i + 1}: malformed manifest line: {exc}") from exc
    return out


def _jsonable(value):
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if hasattr(value, "value") and isinstance(value.value, str):
        return value.value
    return value
