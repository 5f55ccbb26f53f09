"""The world model: detected objects and their ACFs, kept across re-detections.

A re-detection is matched to the objects already known (same category, nearest anchor
keypoint within a gate), so a reference taken earlier keeps pointing at the same object,
now with fresher frames; unless the object is where it was (within ``STILL_GATE_M``) and
was seen more confidently before: then the earlier, surer frames stay.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from acfbt.core.acf import ObjectACFs

MATCH_GATE_M = 0.08

STILL_GATE_M = 0.03
"""A re-detection this close (m, anchors) to a known object is the object not moved: it
replaces the known frames only when at least as confident (scenario "a full bowl
re-detected off its place": after the pours, a bowl full of particles the network never saw
in training is seen 2 cm off, less confidently, and the stir would aim there)."""


@dataclass(frozen=True)
class ObjectRef:
    """A blackboard value that names one object of the world model."""

    object_id: str
    category: str

    def __str__(self) -> str:
        return f"{self.category}:{self.object_id}"


def anchor(obj: ObjectACFs) -> np.ndarray:
    """A representative point of an object: the mean of its part keypoints."""
    return np.mean([a.keypoint for a in obj.parts.values()], axis=0)


class WorldModel:
    """Objects known so far, by stable id."""

    def __init__(self) -> None:
        self._objects: dict[str, ObjectACFs] = {}
        self._next = 0
        self.held: str | None = None
        self.last_seen: set[str] = set()
        """Ids of the objects the latest detection saw."""
        self.version = 0
        """Counts the changes (a trace records the objects when it moves)."""

    def __len__(self) -> int:
        return len(self._objects)

    def objects(self) -> list[ObjectACFs]:
        return list(self._objects.values())

    def get(self, ref: ObjectRef | str) -> ObjectACFs:
        key = ref.object_id if isinstance(ref, ObjectRef) else str(ref)
        if key not in self._objects:
            raise KeyError(
                f"object {key} is not in the world model (known: {', '.join(self._objects) or 'none'})"
            )
        return self._objects[key]

    def snapshot(self) -> list[dict]:
        """The objects as plain data (for traces): id, category, confidence, whether the
        latest detection saw it, and each part's keypoint and axis (world, m, rounded)."""
        return [
            {
                "id": o.object_id,
                "category": o.category.value,
                "confidence": round(float(o.confidence), 3),
                "seen": o.object_id in self.last_seen,
                "parts": {
                    p.value: {
                        "keypoint": [round(float(v), 4) for v in a.keypoint],
                        "axis": [round(float(v), 4) for v in a.axis],
                    }
                    for p, a in o.parts.items()
                },
            }
            for o in self._objects.values()
        ]

    def ref(self, object_id: str) -> ObjectRef:
        return ObjectRef(object_id, self._objects[object_id].category.value)

    def set(self, obj: ObjectACFs) -> None:
        """Replace the ACFs of an already known object (for instance a held one)."""
        self._objects[obj.object_id] = obj
        self.version += 1

    def update(self, detections: list[ObjectACFs], keep: set[str] | None = None) -> list[str]:
        """Merge a fresh detection; returns the stable ids of the detected objects in order.

        Each detection is matched greedily (by distance of anchors) to a known object of the
        same category within ``MATCH_GATE_M``; unmatched ones get new ids. Objects in
        ``keep`` (the held object) are not overwritten by a detection.
        """
        keep = keep or set()
        known = {k: v for k, v in self._objects.items() if k not in keep}
        pairs = []
        for i, det in enumerate(detections):
            for k, obj in known.items():
                if obj.category == det.category:
                    pairs.append((float(np.linalg.norm(anchor(det) - anchor(obj))), i, k))
        pairs.sort()
        assigned: dict[int, str] = {}
        used: set[str] = set()
        for dist, i, k in pairs:
            if dist > MATCH_GATE_M or i in assigned or k in used:
                continue
            assigned[i] = k
            used.add(k)
        ids = []
        for i, det in enumerate(detections):
            stable = assigned.get(i)
            if stable is None:
                stable = f"{det.category.value}_{self._next}"
                self._next += 1
            known_obj = self._objects.get(stable)
            still = (
                known_obj is not None
                and np.linalg.norm(anchor(det) - anchor(known_obj)) < STILL_GATE_M
            )
            if not (still and known_obj.confidence > det.confidence):
                self._objects[stable] = ObjectACFs(stable, det.category, det.parts, det.confidence)
            ids.append(stable)
        self.last_seen = set(ids)
        self.version += 1
        return ids
