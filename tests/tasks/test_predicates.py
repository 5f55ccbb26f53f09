"""Each goal predicate on constructed scene states (no simulator), and the combinators."""

from __future__ import annotations

import numpy as np
import pytest

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.tasks.objects.families import Cavity
from acfbt.tasks.predicate import build_goal, predicate_classes
from acfbt.tasks.task import GoalNode

CUP = Cavity(floor_z=0.005, rim_z=0.09, radius_bottom=0.035, radius_top=0.04)


def pose(x=0.0, y=0.0, z=0.0, tilt_deg=0.0) -> np.ndarray:
    t = np.deg2rad(tilt_deg)
    m = np.eye(4)
    m[:3, :3] = [[1, 0, 0], [0, np.cos(t), -np.sin(t)], [0, np.sin(t), np.cos(t)]]
    m[:3, 3] = [x, y, z]
    return m


class State:
    """A hand-built scene: poses, cavities, parts, particles, the gripper."""

    def __init__(self) -> None:
        self.t = 0.0
        self.poses: dict[str, np.ndarray] = {}
        self.rest: dict[str, np.ndarray] = {}
        self.cavities: dict[str, Cavity] = {}
        self.parts: dict[str, dict[str, np.ndarray]] = {}
        self.liquid: dict[str, np.ndarray] = {}
        self.start: dict[str, int] = {}
        self.held: str | None = None
        self.tcp_at = np.zeros(3)

    def add(self, name, at=(0.0, 0.0), cavity=None, parts=None):
        self.poses[name] = pose(*at)
        self.rest[name] = pose(*at)
        if cavity is not None:
            self.cavities[name] = cavity
        self.parts[name] = parts or {}

    # SceneState
    def time(self):
        return self.t

    def pose(self, name):
        return self.poses[name]

    def rest_pose(self, name):
        return self.rest[name]

    def acfs(self, name):
        world = self.poses[name]
        parts = {
            p: ACF(p, world[:3, :3] @ k + world[:3, 3], world[:3, :3] @ [0, 0, 1.0])
            for p, k in self.parts[name].items()
        }
        category = "spoon" if "scoop" in parts else "mug"
        return ObjectACFs(name, category, parts)

    def in_cavity(self, container, points, margin=0.0):
        points = np.asarray(points, float).reshape(-1, 3)
        if container not in self.cavities:
            return np.zeros(len(points), bool)
        inv = np.linalg.inv(self.poses[container])
        local = points @ inv[:3, :3].T + inv[:3, 3]
        return self.cavities[container].contains(local, margin=margin)

    def particles(self, source=None):
        if source is None:
            return np.concatenate(list(self.liquid.values()))
        return self.liquid[source]

    def particles_at_start(self, source):
        return self.start[source]

    def on_table(self, points):
        inside = np.zeros(len(points), bool)
        for name in self.cavities:
            inside |= self.in_cavity(name, points)
        return (points[:, 2] < 0.03) & ~inside

    def grasping(self, name):
        return self.held == name

    def tcp(self):
        return self.tcp_at


def node(yaml_goal: dict) -> GoalNode:
    ((name, body),) = yaml_goal.items()
    if name in ("all", "any"):
        return GoalNode(name, {}, tuple(node(c) for c in body))
    if name == "not":
        return GoalNode(name, {}, (node(body),))
    params = predicate_classes()[name].Params.model_validate(body)
    return GoalNode(name, params.model_dump(by_alias=True))


def goal(yaml_goal: dict):
    """A goal as a task file writes it, built for one episode."""
    return build_goal(node(yaml_goal))


def test_every_built_in_predicate_is_registered_and_documented():
    classes = predicate_classes()
    for name in ("lifted", "poured", "spilled", "stirred", "upright", "at", "inside", "held"):
        assert name in classes and classes[name].summary(), name


def test_lifted_needs_the_height_held_for_the_time_while_grasped():
    s = State()
    s.add("mug")
    g = goal({"lifted": {"object": "mug", "height": 0.1, "hold_s": 1.0}})
    g.reset(s)
    s.held = "mug"
    for i in range(25):
        s.t = 0.05 * i
        s.poses["mug"] = pose(z=0.15 if i < 10 else 0.12)
        g.step(s)
        if i == 10:
            v = g.value(s)
            assert not v.ok and "held only 0.50 s" in v.text
    v = g.value(s)
    assert v.ok and v.text == "lifted: mug lifted 0.150 m >= 0.10 m, held 1.0 s ok"
    assert v.measured == {"max_lift_m": 0.15, "longest_hold_s": 1.2}


def test_lifted_without_a_grasp_is_no_lift_and_a_release_is_a_drop():
    s = State()
    s.add("mug")
    g = goal({"lifted": {"object": "mug"}})
    g.reset(s)
    s.poses["mug"] = pose(z=0.2)  # tossed up, nobody holds it
    g.step(s)
    assert not g.value(s).ok and "held only 0.00 s" in g.value(s).text
    s.held = "mug"
    s.t = 0.05
    g.step(s)
    s.held, s.t = None, 0.1
    g.step(s)
    assert "dropped after 0.00 s" in g.value(s).text
    flat = goal({"lifted": {"object": "mug"}})
    flat.reset(s)
    s.poses["mug"] = pose(z=0.04)
    flat.step(s)
    assert flat.value(s).text == "lifted: mug not lifted 0.10 m (max lift 0.040 m) no"


def _pour_state(in_bowl: int, spilled: int, left: int = 0) -> State:
    s = State()
    s.add("bottle", at=(0.0, 0.0), cavity=CUP)
    s.add("bowl", at=(0.3, 0.0), cavity=CUP)
    points = [[0.3, 0.0, 0.02]] * in_bowl + [[0.6, 0.0, 0.005]] * spilled
    points += [[0.0, 0.0, 0.02]] * left
    s.liquid["bottle"] = np.array(points, float)
    s.start["bottle"] = in_bowl + spilled + left
    return s


def test_poured_is_received_over_lost_above_the_ratio():
    g = goal({"poured": {"from": "bottle", "into": "bowl", "ratio": 0.7}})
    s = _pour_state(in_bowl=33, spilled=7)
    v = g.value(s)
    assert v.ok and v.text == "poured: 33 of 40 particles from bottle in bowl (0.82 > 0.7) ok"
    assert v.measured["ratio"] == pytest.approx(0.825)
    s = _pour_state(in_bowl=28, spilled=12)  # exactly 0.7 is not more than 0.7 (the paper's rule)
    assert not g.value(s).ok and "(0.70 <= 0.7)" in g.value(s).text
    s = _pour_state(in_bowl=5, spilled=0, left=35)
    assert g.value(s).text == "poured: bottle poured only 5 of 40 particles no"


def test_spilled_counts_particles_on_the_table_in_no_container():
    g = goal({"spilled": {"max": 3}})
    assert g.value(_pour_state(30, 3)).ok
    v = g.value(_pour_state(30, 4))
    assert not v.ok and v.measured == 4 and v.text == "spilled: 4 particles on the table > 3 no"


def test_stirred_counts_travel_and_strokes_of_the_head_inside_the_container():
    s = State()
    s.add("bowl", cavity=CUP, parts={"container": np.array([0, 0, 0.045])})
    s.add("spoon", parts={"scoop": np.zeros(3), "stir": np.zeros(3)})
    g = goal({"stirred": {"in": "bowl", "with": "spoon", "strokes": 3, "travel": 0.04}})
    g.reset(s)
    xs = [0.0, 0.01, 0.02, 0.01, 0.0, -0.01, -0.02, -0.01, 0.0, 0.01, 0.02]  # 3 strokes
    for x in xs:
        s.poses["spoon"] = pose(x=x, z=0.04)
        g.step(s)
    v = g.value(s)
    assert v.ok, v.text
    assert v.measured["strokes"] == 3 and v.measured["travel_inside_m"] == pytest.approx(0.1)
    s2 = State()
    s2.add("bowl", cavity=CUP, parts={"container": np.array([0, 0, 0.045])})
    s2.add("spoon", parts={"scoop": np.zeros(3)})
    outside = goal({"stirred": {"in": "bowl", "with": "spoon"}})
    outside.reset(s2)
    for x in xs:
        s2.poses["spoon"] = pose(x=0.2 + x, z=0.04)  # beside the bowl: never inside
        outside.step(s2)
    assert "came no closer than 0.180 m" in outside.value(s2).text


def test_upright_at_inside_and_held_judge_the_end_state():
    s = State()
    s.add("mug", at=(0.1, 0.2), cavity=CUP, parts={"container": np.array([0, 0, 0.05])})
    s.add("spoon", at=(0.1, 0.2), parts={"scoop": np.array([0.0, 0.0, 0.03])})
    s.poses["mug"] = pose(0.1, 0.2, tilt_deg=4)
    assert goal({"upright": {"object": "mug", "tol_deg": 10}}).value(s).text == (
        "upright: mug tilted 4 deg <= 10 ok"
    )
    s.poses["mug"] = pose(0.1, 0.2, tilt_deg=30)
    assert not goal({"upright": {"object": "mug"}}).value(s).ok
    s.poses["mug"] = pose(0.1, 0.2)
    near = goal({"at": {"object": "mug", "position": [0.12, 0.2], "tolerance": 0.03}})
    assert near.value(s).ok and near.value(s).measured == pytest.approx(0.02)
    assert not goal({"at": {"object": "mug", "position": [0.2, 0.2]}}).value(s).ok
    s.poses["mug"] = pose(0.1, 0.2, z=0.08)  # over the spot, still in the hand
    hanging = near.value(s)
    assert not hanging.ok and hanging.text.endswith("0.080 m above the table no")
    assert goal({"at": {"object": "mug", "position": [0.12, 0.2], "on_table": False}}).value(s).ok
    s.poses["mug"] = pose(0.1, 0.2)
    inside = goal({"inside": {"object": "spoon", "container": "mug"}}).value(s)
    assert inside.ok and "spoon's origin, scoop inside mug" in inside.text
    s.poses["spoon"] = pose(0.5, 0.0)
    assert not goal({"inside": {"object": "spoon", "container": "mug"}}).value(s).ok
    s.parts["mug"]["handle"] = np.array([0.07, 0.0, 0.05])
    s.tcp_at = np.array([0.17, 0.2, 0.05])
    assert not goal({"held": {"object": "mug"}}).value(s).ok  # not in the gripper
    s.held = "mug"
    assert goal({"held": {"object": "mug", "part": "handle"}}).value(s).ok
    wrong = goal({"held": {"object": "mug", "part": "container"}}).value(s)
    assert not wrong.ok and "by its handle, not its container" in wrong.text


def test_all_any_not_combine_and_list_every_predicate():
    s = _pour_state(in_bowl=33, spilled=7)
    both = goal(
        {
            "all": [
                {"poured": {"from": "bottle", "into": "bowl"}},
                {"spilled": {"max": 5}},
            ]
        }
    )
    v = both.value(s)
    assert not v.ok and [leaf.predicate for leaf in v.leaves()] == ["poured", "spilled"]
    assert v.text == (
        "poured: 33 of 40 particles from bottle in bowl (0.82 > 0.7) ok; "
        "spilled: 7 particles on the table > 5 no"
    )
    either = goal({"any": [{"spilled": {"max": 5}}, {"spilled": {"max": 10}}]})
    assert either.value(s).ok
    assert goal({"not": {"spilled": {"max": 5}}}).value(s).ok


def test_the_scoop_plugins_scooped_counts_particles_on_the_scoop_out_of_the_bowl():
    import sys
    from pathlib import Path

    plugin = Path(__file__).resolve().parents[2] / "examples" / "scoop-plugin"
    sys.path.insert(0, str(plugin))
    try:
        from acfbt_scoop.predicate import Scooped
    finally:
        sys.path.remove(str(plugin))
    s = State()
    s.add("bowl", cavity=CUP)
    s.add("spoon", at=(0.0, 0.0), parts={"scoop": np.zeros(3), "stir": np.zeros(3)})
    s.poses["spoon"] = pose(z=0.2)  # lifted out of the bowl
    on_scoop = [[0.005, 0.0, 0.205], [-0.01, 0.005, 0.204]]
    s.liquid["bowl"] = np.array([*on_scoop, [0.0, 0.0, 0.02], [0.01, 0.0, 0.02]])
    s.start["bowl"] = 4
    scooped = Scooped(
        Scooped.Params.model_validate({"from": "bowl", "with": "spoon", "min_particles": 2})
    )
    v = scooped.value(s)
    assert v.ok and v.measured == 2, v.text
    s.poses["spoon"] = pose(z=0.03)  # back in the bowl: what it holds is in the bowl
    assert not scooped.value(s).ok
