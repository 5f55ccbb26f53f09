"""Scenario "a full bowl re-detected off its place".

After the pours the bowl is full of particles the network never saw in training; the next
detection puts it 2 cm off, less confidently than the first, clean look did. The bowl has
not moved. Without the rule the world model takes the worse frames and the stir aims 2 cm
off; with it (``acfbt.skills.world_model.STILL_GATE_M``) an unmoved object keeps its surer
frames. A re-detection that is as confident, or far enough to be a move, still replaces them.
"""

from __future__ import annotations

import numpy as np
import pytest

from acfbt.core.vocabulary import PartClass
from acfbt.skills import world_model
from acfbt.skills.world_model import WorldModel

from .objects import bowl

FIRST = np.array([0.03, -0.14, 0.03])


def bowl_after_redetection(shift_m: float, confidence: float) -> np.ndarray:
    world = WorldModel()
    (known,) = world.update([bowl(FIRST, 0.94)])
    world.update([bowl(FIRST + [shift_m, 0.0, 0.0], confidence)])
    return world.get(known).part(PartClass.CONTAINER).keypoint


def test_an_unmoved_bowl_keeps_its_surer_frames(monkeypatch):
    monkeypatch.setattr(world_model, "STILL_GATE_M", 0.0)  # the rule off
    assert bowl_after_redetection(0.02, 0.81) == pytest.approx(FIRST + [0.02, 0, 0])
    monkeypatch.undo()
    assert bowl_after_redetection(0.02, 0.81) == pytest.approx(FIRST)
    # as confident, or moved further than the gate: the fresh frames win
    assert bowl_after_redetection(0.02, 0.95) == pytest.approx(FIRST + [0.02, 0, 0])
    assert bowl_after_redetection(0.05, 0.81) == pytest.approx(FIRST + [0.05, 0, 0])
