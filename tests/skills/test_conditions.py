"""The built-in conditions on constructed states (no simulator): each answers in the tick
it is ticked, SUCCESS or FAILURE, from the world model, the gripper or the blackboard."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import py_trees
import pytest

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.skills.condition import conditions, is_condition
from acfbt.skills.context import SkillContext
from acfbt.skills.testing import DictPorts
from acfbt.skills.world_model import ObjectRef, WorldModel

S = py_trees.common.Status


def mug(object_id: str, at=(0.0, 0.0, 0.05), axis=(0.0, 0.0, 1.0)) -> ObjectACFs:
    return ObjectACFs(
        object_id,
        "mug",
        {
            "container": ACF("container", np.array(at), np.array(axis)),
            "handle": ACF("handle", np.array(at) + [0.05, 0, 0], np.array([0.0, 0, 1])),
        },
    )


def robot(holds: bool = False, held: str | None = None, part: str | None = None, gripper=1.0):
    return SimpleNamespace(
        holds_something=lambda: holds,
        held=SimpleNamespace(object_id=held, part=part) if held else None,
        gripper=gripper,
        held_acfs_world=lambda: None,
    )


def world(*objects: ObjectACFs, seen: tuple[str, ...] = ()) -> WorldModel:
    w = WorldModel()
    for o in objects:
        w.set(o)
    w.last_seen = set(seen)
    return w


def tick(name: str, params: dict, *, robot=None, world=None, ports=None) -> tuple[S, str]:
    cls = conditions()[name].cls
    ctx = SkillContext(env=None, robot=robot, world=world or WorldModel())
    node = cls(name=name, params=params, context=ctx, ports=ports or DictPorts())
    node.tick_once()
    assert node.status in (S.SUCCESS, S.FAILURE)  # never RUNNING
    return node.status, node.feedback_message


def test_every_built_in_condition_is_registered_as_one():
    names = set(conditions())
    assert {"holding", "visible", "upright", "near", "gripper_open", "check"} <= names
    assert all(is_condition(e.cls) for e in conditions().values())


def test_holding():
    ports = DictPorts(cup=ObjectRef("mug_0", "mug"))
    assert tick("holding", {}, robot=robot(holds=False))[0] == S.FAILURE
    assert tick("holding", {}, robot=robot(holds=True, held="mug_0"))[0] == S.SUCCESS
    ok = tick("holding", {"object": "{cup}"}, robot=robot(True, "mug_0", "handle"), ports=ports)
    assert ok[0] == S.SUCCESS
    other = tick("holding", {"object": "{cup}"}, robot=robot(True, "bottle_1"), ports=ports)
    assert other == (S.FAILURE, "holds bottle_1, not mug_0")
    by = tick("holding", {"part": "container"}, robot=robot(True, "mug_0", "handle"))
    assert by == (S.FAILURE, "holds it by its handle, not its container")
    # a closed hand on nothing is not holding, whatever was grasped before
    assert tick("holding", {}, robot=robot(holds=False, held="mug_0"))[0] == S.FAILURE


def test_visible():
    w = world(mug("mug_0"), mug("mug_1"), seen=("mug_1",))
    ports = DictPorts(cup=ObjectRef("mug_0", "mug"))
    assert tick("visible", {"category": "mug"}, world=w) == (
        S.SUCCESS,
        "1 mug seen by the latest detection",
    )
    assert tick("visible", {"category": "bowl"}, world=w)[0] == S.FAILURE
    assert tick("visible", {"object": "{cup}"}, world=w, ports=ports)[0] == S.FAILURE
    w.last_seen = {"mug_0"}
    assert tick("visible", {"object": "{cup}"}, world=w, ports=ports)[0] == S.SUCCESS


def test_upright():
    tipped = mug("mug_0", axis=(np.sin(np.radians(30)), 0.0, np.cos(np.radians(30))))
    ports = DictPorts(cup=ObjectRef("mug_0", "mug"))
    w = world(tipped)
    status, why = tick("upright", {"object": "{cup}", "tol_deg": 15}, world=w, ports=ports)
    assert status == S.FAILURE and why.startswith("mug_0 leans 30 deg")
    assert tick("upright", {"object": "{cup}", "tol_deg": 45}, world=w, ports=ports)[0] == S.SUCCESS
    # an object the world model does not know fails with the reason, not an exception
    missing = DictPorts(cup=ObjectRef("mug_9", "mug"))
    status, why = tick("upright", {"object": "{cup}"}, world=w, ports=missing)
    assert status == S.FAILURE and "mug_9 is not in the world model" in why


def test_near_an_object_or_a_point():
    w = world(mug("mug_0", at=(0.0, 0.0, 0.05)), mug("mug_1", at=(0.04, 0.0, 0.05)))
    ports = DictPorts(a=ObjectRef("mug_0", "mug"), b=ObjectRef("mug_1", "mug"))
    params = {"object": "{a}", "to": "{b}", "distance": 0.05}
    assert tick("near", params, world=w, ports=ports)[0] == S.SUCCESS
    assert tick("near", {**params, "distance": 0.03}, world=w, ports=ports)[0] == S.FAILURE
    # a 2-D point is compared horizontally (the anchor is the mean keypoint: x = 0.025)
    point = {"object": "{a}", "to": [0.025, 0.0], "distance": 0.001}
    assert tick("near", point, world=w, ports=ports)[0] == S.SUCCESS


def test_near_refuses_a_bare_name():
    with pytest.raises(ValueError, match="must be an object reference"):
        conditions()["near"].cls.Params.model_validate({"object": "{a}", "to": "bowl"})


def test_gripper_open():
    assert tick("gripper_open", {}, robot=robot(gripper=1.0))[0] == S.SUCCESS
    assert tick("gripper_open", {}, robot=robot(gripper=-1.0))[0] == S.FAILURE


def test_check():
    ports = DictPorts(phase="carrying", n=3)
    assert tick("check", {"key": "phase", "equals": "carrying"}, ports=ports)[0] == S.SUCCESS
    assert tick("check", {"key": "phase", "equals": "pouring"}, ports=ports)[0] == S.FAILURE
    assert tick("check", {"key": "n", "less": 4}, ports=ports)[0] == S.SUCCESS
    assert tick("check", {"key": "n", "greater": 4}, ports=ports)[0] == S.FAILURE
    assert tick("check", {"key": "phase", "less": 4}, ports=ports)[0] == S.FAILURE  # not a number
    assert tick("check", {"key": "n", "exists": True}, ports=ports)[0] == S.SUCCESS
    assert tick("check", {"key": "gone", "exists": False}, ports=ports)[0] == S.SUCCESS
    assert tick("check", {"key": "gone", "exists": True}, ports=ports)[0] == S.FAILURE
