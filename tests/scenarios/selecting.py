"""Running ``select`` on detections built by hand, with a library tree's own parameters."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import yaml
from py_trees.common import Status

from acfbt.core.acf import ObjectACFs
from acfbt.core.robot import ROBOT_BASE
from acfbt.core.vocabulary import PartClass
from acfbt.skills.builtin.perceive import Select
from acfbt.skills.testing import DictPorts
from acfbt.skills.world_model import WorldModel

from .runs import LIBRARY


def library_selects(tree: str) -> list[dict]:
    """The parameters of each ``select`` in the library tree ``tree``'s main sequence."""
    steps = yaml.safe_load((LIBRARY / tree).read_text())["tree"]["sequence"]
    return [step["select"] for step in steps if "select" in step]


def library_select(tree: str) -> dict:
    """The parameters of the first ``select`` in the library tree ``tree``'s main sequence."""
    return library_selects(tree)[0]


def library_select_as(tree: str, key: str) -> dict:
    """The parameters of the ``select`` in the library tree ``tree``'s main sequence that
    writes ``key`` (its ``as``)."""
    return next(p for p in library_selects(tree) if p["as"] == key)


def run_select(
    seen: list[ObjectACFs], points: list[np.ndarray], params: dict
) -> tuple[Status, str, ObjectACFs | None]:
    """``select`` with ``params`` on the world model of ``seen`` and the cameras'
    ``points`` (world): (status, feedback, the object chosen, else None)."""
    world = WorldModel()
    world.update(seen)
    robot = SimpleNamespace(
        held=None, base_position=np.asarray(ROBOT_BASE), camera_points=points, table_top_z=0.0
    )
    ports = DictPorts()
    skill = Select(
        name="select", params=params, context=SimpleNamespace(world=world, robot=robot), ports=ports
    )
    skill.tick_once()
    chosen = world.get(ports.read(params["as"])) if skill.status == Status.SUCCESS else None
    return skill.status, skill.feedback_message, chosen


def chosen_at(seen: list[ObjectACFs], points: list[np.ndarray], params: dict) -> tuple:
    """Where (x, y, to the millimetre) the object ``select`` with ``params`` chooses lies:
    its container's keypoint, else its stir part's; the test fails where it chooses none."""
    status, feedback, obj = run_select(seen, points, params)
    assert status == Status.SUCCESS, feedback
    part = PartClass.CONTAINER if PartClass.CONTAINER in obj.parts else PartClass.STIR
    return tuple(float(v) for v in np.round(obj.part(part).keypoint[:2], 3))


def without(params: dict, key: str) -> dict:
    """``params`` with the rule under ``key`` off (left to ``select``'s default)."""
    return {k: v for k, v in params.items() if k != key}
