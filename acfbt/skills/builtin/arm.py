"""Arm skills: ``lift``, ``retreat``, ``home``, ``wait``, ``release``, ``place``."""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from acfbt.core.acf import ObjectACFs
from acfbt.core.robot import PANDA_READY_QPOS
from acfbt.skills.api import SkillParams, strategies
from acfbt.skills.motion.cartesian import rotate_pose_about_point, rotation_about
from acfbt.skills.motion.kinematics import Kinematics
from acfbt.skills.motion.planner import STRAIGHT, MovePlanner, move_planners
from acfbt.skills.motion.stream import GRIPPER_OPEN
from acfbt.skills.placement import clear_spots, ways_in
from acfbt.skills.registry import register_skill
from acfbt.skills.scripted import (
    HoldStream,
    Phase,
    ScriptedSkill,
    SkillFailure,
    gripping,
    holding_phase,
    planned,
    still_holding,
)
from acfbt.skills.world_model import anchor


def _translated(pose: np.ndarray, delta) -> np.ndarray:
    out = pose.copy()
    out[:3, 3] += np.asarray(delta, dtype=np.float64)
    return out


LIFT_MAX_TRAVEL = 1.0
"""Most a joint may turn (rad) on the way to a lift's goal: further is another IK branch,
and an arm swinging between branches with a full bottle spills it (scenario "a lift's only
goal on another IK branch")."""


def lift_target(
    kinematics: Kinematics,
    tcp: np.ndarray,
    q: np.ndarray,
    height: float,
    draw_in: float,
    min_height: float | None = None,
    step: float = 0.04,
    max_travel: float = LIFT_MAX_TRAVEL,
) -> tuple[np.ndarray, float, float, np.ndarray | None]:
    """Where to lift to: the TCP pose ``height`` straight above ``tcp``, or, where IK
    cannot reach it, drawn toward the robot base in ``step``s up to ``draw_in`` m, or, where
    no such pose is reachable either (the wrist at a joint limit, not the arm at full
    stretch), as high as reachable down to ``min_height``, in 2 cm steps:
    (pose, height reached, metres drawn in, its IK solution). ``q`` may carry the finger
    joints (a closed hand collides differently). A solution more than ``max_travel`` rad
    from ``q`` in any joint is another IK branch, not a lift, and does not count. The
    straight-up pose and no solution come back when none is reachable (the planner then
    says why)."""
    q_arm = np.asarray(q, dtype=np.float64).reshape(-1)[:7]
    inward = kinematics.base_position - tcp[:3, 3]
    inward[2] = 0.0
    inward /= max(float(np.linalg.norm(inward)), 1e-9)
    lowest = height if min_height is None else min(min_height, height)
    heights = np.arange(height, lowest - 1e-9, -0.02)
    for rise in heights:
        up = _translated(tcp, [0, 0, rise])
        for pull in np.arange(0.0, draw_in + 1e-9, step):
            candidate = _translated(up, pull * inward)
            solutions = kinematics.ik(candidate, q, nearest=True)
            if solutions and np.max(np.abs(solutions[0] - q_arm)) <= max_travel:
                return candidate, float(rise), float(pull), solutions[0]
    return _translated(tcp, [0, 0, height]), float(height), 0.0, None


LiftPlanner = Literal["line", "joint_line", "upright_rrt", "rrt"]
"""How a lift reaches its goal: ``line``, the straight move up; ``joint_line`` and
``upright_rrt``, for a held container, the joint line to the found goal along which it
leans at most 15 deg, and RRTConnect on the manifold where it leans at most 5 deg; ``rrt``,
RRTConnect to the found goal (without one, to the pose by a fresh IK: never for a held
container, which a fresh IK branch may swing over)."""

LIFT_PLANNERS: tuple[LiftPlanner, ...] = ("line", "joint_line", "upright_rrt", "rrt")
"""The default order. ``rrt`` comes last: from a start touching seen points the upright
planners refuse to start, while the free planner's start clears them (scenario "lift from a
start touching seen points", ``tests/scenarios``)."""


def plan_lift(robot, pose: np.ndarray, q_goal: np.ndarray | None, planners=LIFT_PLANNERS):
    """The lift's motion to ``pose`` (goal joints ``q_goal`` where :func:`lift_target` found
    them) by the first of ``planners`` (:data:`LiftPlanner`) that finds one."""
    held = robot.held.acfs_in_tcp if robot.held is not None else None
    container = held is not None and held.has("container")
    # without a goal of its own, a free RRT plans to the pose in the same request as the line
    free_to_pose = q_goal is None and not container and "rrt" in planners
    why: list[str] = []
    if "line" in planners or free_to_pose:
        line = STRAIGHT if "line" in planners else ()
        result = robot.plan_pose(pose, "lift", planners=line + (("rrt",) if free_to_pose else ()))
        if result.success:
            return robot.stream(result)
        why.append(result.status)
    if q_goal is not None:
        for planner in planners:
            if planner in ("joint_line", "upright_rrt") and container:
                # near a joint limit a fresh IK may miss the solution just found: go to it
                path, why_upright = robot.upright_path(
                    q_goal, held.part("container").axis, planners=(planner,)
                )
                if path is not None:
                    return robot.stream_path(path)
                why.append(f"upright: {why_upright}")
            elif planner == "rrt":
                result = robot.plan_qpos(q_goal, "lift")
                if result.success:
                    return robot.stream(result)
                why.append(result.status)
    raise SkillFailure(f"planner found no path to lift: {'; '.join(why) or 'no planner applies'}")


class LiftParams(SkillParams):
    height: float = Field(default=0.15, gt=0.0, le=0.4, description="metres straight up")
    draw_in: float = Field(
        default=0.12,
        ge=0.0,
        le=0.3,
        description="where the hand cannot reach `height` straight up (an object at the edge "
        "of the workspace), draw it up to this many metres toward the robot while lifting",
    )
    min_height: float = Field(
        default=0.08,
        gt=0.0,
        le=0.4,
        description="where `height` is out of reach even drawn in (the wrist at a joint "
        "limit), lift as high as reachable, but at least this many metres",
    )
    planners: list[LiftPlanner] = strategies(
        list(LIFT_PLANNERS),
        "tried in this order: line (straight up), joint_line and upright_rrt (a "
        "held container kept upright, to the goal found), rrt (free, to the goal found)",
    )


@register_skill("lift")
class Lift(ScriptedSkill):
    """Lift the gripper (and what it holds) straight up."""

    summary = "move the gripper straight up by `height` metres; fails if a held object slipped"
    Params = LiftParams

    def script(self):
        robot = self.robot
        p = self.params
        self._drawn_in, self._height = 0.0, p.height

        def lift():
            pose, self._height, self._drawn_in, q_goal = lift_target(
                robot, robot.tcp_pose(), robot.qpos(), p.height, p.draw_in, p.min_height
            )
            return plan_lift(robot, pose, q_goal, tuple(p.planners))

        return [
            Phase(
                f"lift {self.params.height:.2f} m",
                lift,
                check=still_holding(robot, "object slipped during lift"),
            )
        ]

    def done_message(self) -> str:
        drawn = f", drawn {self._drawn_in:.2f} m toward the robot" if self._drawn_in else ""
        short = (
            f" ({self.params.height:.2f} m is out of reach)"
            if self._height < self.params.height - 1e-9
            else ""
        )
        return f"lifted {self._height:.2f} m{short}{drawn}"


class RetreatParams(SkillParams):
    distance: float = Field(
        default=0.1, gt=0.0, le=0.4, description="metres back along the approach axis"
    )
    planners: list[MovePlanner] = strategies(
        ["line", "rrt"],
        "planners of the move back, tried in this order: line (straight), rrt (any free path)",
    )


@register_skill("retreat")
class Retreat(ScriptedSkill):
    """Back the gripper away along its approach axis (TCP -z)."""

    summary = "move the gripper back along its approach axis by `distance` metres"
    Params = RetreatParams

    def script(self):
        robot = self.robot
        tcp = robot.tcp_pose()
        target = _translated(tcp, -self.params.distance * tcp[:3, 2])
        planners = move_planners(self.params.planners)
        return [Phase("retreat", planned(robot, target, "retreat", planners=planners))]


class HomeParams(SkillParams):
    pass


@register_skill("home")
class Home(ScriptedSkill):
    """Move the arm to the ready configuration the episode started in (hand high, clear of
    every object)."""

    summary = "move the arm to the ready configuration (hand high above the table)"
    Params = HomeParams

    def script(self):
        robot = self.robot

        def start():
            result = robot.plan_qpos(PANDA_READY_QPOS, "home")
            if not result.success:
                raise SkillFailure(f"planner found no path home: {result.status}")
            return robot.stream(result)

        return [Phase("go home", start)]


class WaitParams(SkillParams):
    seconds: float = Field(
        default=1.0, ge=0.0, le=60.0, description="simulated seconds to hold still"
    )


@register_skill("wait")
class Wait(ScriptedSkill):
    """Hold still for some simulated time (let liquid settle, say)."""

    summary = "hold still for `seconds` of simulated time"
    Params = WaitParams

    def script(self):
        robot = self.robot
        steps = int(round(self.params.seconds / robot.control_timestep))
        return [
            Phase(
                f"wait {self.params.seconds:.1f} s",
                lambda: HoldStream(robot.hold_q, robot.gripper, steps),
            )
        ]


BackOff = Literal["approach", "up"]
"""Which way ``release`` backs off: along the approach axis, or straight up."""


class ReleaseParams(SkillParams):
    back_off: float = Field(
        default=0.06,
        ge=0.0,
        le=0.3,
        description="metres to back off after opening (0: open only)",
    )
    directions: list[BackOff] = strategies(
        ["approach", "up"],
        "ways to back off, tried in this order: approach (back along the approach "
        "axis), up (straight up: a hand low beside a neighbour); none free fails the skill, "
        "with the object let go",
    )
    planners: list[MovePlanner] = strategies(
        ["line", "rrt"],
        "planners of each back-off, tried in this order: line (straight), rrt (any free path)",
    )


@register_skill("release")
class Release(ScriptedSkill):
    """Open the gripper, forget the held object, and back off along the approach axis."""

    summary = "open the gripper and back off along the approach axis (else up)"
    Params = ReleaseParams

    def script(self):
        robot = self.robot
        let_go = robot.held.object_id if robot.held is not None else None

        def forget():
            robot.release_hold()
            if self.params.back_off <= 0:
                see_it_again()
            return None

        def see_it_again():
            # the object's points left the collision world when it was grasped; it now
            # stands here, in the way of what follows (seen with the hand backed off, so the
            # points about the fingers are not cleared as the hand's own)
            robot.refresh_cloud()
            robot.set_obstacles()
            return None

        if robot.held is None and robot.gripper == GRIPPER_OPEN and self.params.back_off <= 0:
            see_it_again()  # an open, empty hand has nothing to open: look again, done
            return []
        phases = [
            Phase(
                "open gripper",
                gripping(robot, GRIPPER_OPEN, 0.5),
                check=forget,
                gripper=GRIPPER_OPEN,
            )
        ]
        if self.params.back_off > 0:

            def back_off():
                tcp = robot.tcp_pose()
                targets = {
                    "approach": ("back off", _translated(tcp, -self.params.back_off * tcp[:3, 2])),
                    "up": ("back off upward", _translated(tcp, [0, 0, self.params.back_off])),
                }
                planners = move_planners(self.params.planners)
                why = []
                for direction in self.params.directions:
                    label, target = targets[direction]
                    result = robot.plan_pose(target, label, planners=planners)
                    if result.success:
                        return robot.stream(result)
                    why.append(f"{direction}: {result.status}")
                done = f"let go of {let_go}" if let_go else "opened"
                raise SkillFailure(f"{done}, but no free back-off ({'; '.join(why)})")

            phases.append(Phase("back off", back_off, check=see_it_again))
        return phases

    def done_message(self) -> str:
        return "released"


def standing_point(obj: ObjectACFs) -> np.ndarray:
    """Where an object stands on the table: under its container keypoint, else its anchor."""
    return obj.part("container").keypoint if obj.has("container") else anchor(obj)


PlaceSpot = Literal["grasp_spot", "beside", "clear"]
"""Where a plain ``place`` may put the object down (see ``PlaceParams.spots``)."""

PlaceCloud = Literal["fresh", "before"]
"""Which obstacle cloud the carry is planned in (see ``PlaceParams.clouds``)."""

NEARBY_RADII = (0.04, 0.08)
"""Rings (m) around where a held object was grasped: the ``beside`` spots."""


class PlaceParams(SkillParams):
    at: list[float] | None = Field(
        default=None,
        min_length=2,
        max_length=2,
        description="world x, y to put the object down at; default where it was grasped",
    )
    clearance: float = Field(
        default=0.01, ge=0.0, le=0.05, description="metres above the resting height to stop at"
    )
    lift: float = Field(
        default=0.08,
        ge=0.0,
        le=0.3,
        description="metres to lift straight up first (a spoon still over the bowl it stirred)",
    )
    spots: list[PlaceSpot] = strategies(
        ["grasp_spot", "beside"],
        "without `at`: where to put it down, tried in this order (the first "
        "whose put-down and the pose above it have IK): grasp_spot (where it was grasped), "
        "beside (4 or 8 cm from there), clear (the spots nearest there that stand in no "
        "other known object's corridor from the robot: the next grasp's way)",
    )
    keep_clear: bool = Field(default=False, description="shorthand for `spots: [clear]`")
    clouds: list[PlaceCloud] = strategies(
        ["fresh", "before"],
        "obstacle clouds the carry above the spot is planned in, tried in this "
        "order: fresh (new pictures: a stale cloud may have lost a rim the planner dropped "
        "around the hand) and before (the cloud the skill started with)",
    )
    turns_deg: list[Annotated[float, Field(ge=-180.0, le=180.0)]] = strategies(
        [0.0],
        "turns of the object about its vertical axis (degrees) tried in this order "
        "at each spot: the hand keeps its grip, the object lands turned (a far spot the "
        "grasp's own heading cannot reach)",
    )
    planners: list[MovePlanner] = strategies(
        ["line", "rrt"],
        "planners of the lift clear (best effort: where none is free, the carry starts from here) and of the lowering to the table, tried in this order: line (straight), rrt (any free path)",
    )

    @model_validator(mode="after")
    def _one_way_to_say_where(self) -> PlaceParams:
        given = self.model_fields_set
        if self.at is not None and ({"spots", "keep_clear"} & given):
            raise ValueError("give `at` or `spots`/`keep_clear`, not both")
        if self.keep_clear and "spots" in given:
            raise ValueError("give `spots: [clear]` or `keep_clear: true`, not both")
        return self

    def spot_kinds(self) -> list[PlaceSpot]:
        """The spot kinds to try, ``keep_clear`` resolved."""
        return ["clear"] if self.keep_clear else list(self.spots)


@register_skill("place")
class Place(ScriptedSkill):
    """Put the held object down upright: back where it was grasped, or at `at`."""

    summary = "put the held object down upright where it was grasped (or at `at`)"
    Params = PlaceParams

    def script(self):
        robot = self.robot
        if robot.held is None:
            raise SkillFailure("place needs a held object; nothing is held")
        grasp_tcp = robot.held.grasp_tcp_world
        planners = move_planners(self.params.planners)  # the lift clear's and the lowering's

        def put_down(shift_xy, turn_deg: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
            """The TCP poses putting it down shifted by ``shift_xy`` and turned by
            ``turn_deg`` about its vertical axis, and 8 cm above."""
            turned = grasp_tcp
            if turn_deg:
                axis_point = np.array([*origin[:2], 0.0])
                turned = rotate_pose_about_point(
                    grasp_tcp,
                    rotation_about(np.array([0.0, 0.0, 1.0]), np.deg2rad(turn_deg)),
                    axis_point,
                )
            down = _translated(turned, [*shift_xy, self.params.clearance])
            return down, _translated(down, [0, 0, 0.08])

        origin = anchor(robot.held.object_at_grasp)
        base = robot.base_position
        if self.params.at is not None:
            # `at` is where the object stands: its container's axis (a mug's handle off to
            # the side does not count), else its anchor
            origin = standing_point(robot.held.object_at_grasp)
            spots = [np.asarray(self.params.at, dtype=np.float64)]
        else:
            others = [
                point
                for o in self.context.world.objects()
                if o.object_id != robot.held.object_id
                for point in ways_in(o)
            ]
            kinds = {
                "grasp_spot": lambda: [origin[:2]],
                "beside": lambda: clear_spots(origin, [], base, radii=NEARBY_RADII),
                "clear": lambda: clear_spots(origin, others, base),
            }
            spots = [spot for kind in self.params.spot_kinds() for spot in kinds[kind]()]
        fallback = spots[0] if self.params.at is not None else origin[:2]
        chosen: dict[str, np.ndarray] = {}

        def choose_spot() -> np.ndarray:
            """The first spot whose put-down and the pose above it have IK, with the debris
            under the held object there cleared; else ``fallback`` (the planner says why).
            Only the chosen spot's debris stays cleared."""
            seen = robot.camera_points

            def cleared_at(spot, turn: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
                down, above = put_down(spot - origin[:2], turn)
                if robot.camera_points is not seen:  # the last spot's clearing undone
                    robot.see(seen)
                    robot.set_obstacles()
                robot.clear_debris_under(down)
                return down, above

            def first_reachable():
                """The first reachable spot, its turn and poses, and whether one was found."""
                for spot in spots:
                    for turn in self.params.turns_deg:
                        down, above = cleared_at(spot, turn)
                        if all(robot.ik_from_here(pose) for pose in (down, above)):
                            return spot, turn, down, above, True
                spot, turn = fallback, self.params.turns_deg[0]
                return (spot, turn, *cleared_at(spot, turn), False)

            spot, turn, down, above, found = first_reachable()
            chosen["down"] = down
            self._where = self._describe(spot, origin) + (f", turned {turn:g} deg" if turn else "")
            if not found and self.params.at is None:
                kinds = "/".join(self.params.spot_kinds())
                self._where += (
                    f" (none of the {len(spots)} {kinds} spots within reach)"
                    if spots
                    else f" (no {kinds} spot on the table)"
                )
            return above

        def carry():
            # the clouds in turn: fresh pictures first (a start in collision, the spoon's box
            # reaching into the bowl, made the planner drop the points around the hand, the
            # bowl's rim among them); the spot is chosen in the first
            before = robot.camera_points
            failure = None
            for i, cloud in enumerate(self.params.clouds):
                if cloud == "fresh":
                    robot.refresh_cloud()
                else:
                    robot.see(before)
                robot.set_obstacles()
                if i == 0:
                    above = choose_spot()
                else:
                    robot.clear_debris_under(chosen["down"])
                try:
                    return planned(robot, above, "above place")()
                except SkillFailure as exc:
                    failure = exc
            raise failure

        def lift_clear():
            # best effort: where no straight lift is free, the carry plans from here
            up = _translated(robot.tcp_pose(), [0, 0, self.params.lift])
            result = robot.plan_pose(up, "lift clear", planners=planners)
            if not result.success:
                return HoldStream(robot.q(), robot.gripper, 1)
            return robot.stream(result)

        # an object that slipped on the way was not put down (scenario "an object slips from
        # the hand on its way down")
        phases = [("lift clear", lift_clear)] if self.params.lift > 0 else []
        phases += [
            ("carry above the place", carry),
            (
                "lower to the table",
                planned(robot, lambda: chosen["down"], "place", planners=planners),
            ),
        ]
        return [holding_phase(robot, "the held object", label, start) for label, start in phases]

    def _describe(self, spot: np.ndarray, origin: np.ndarray) -> str:
        if self.params.at is not None:
            return f"at {self.params.at}"
        off = float(np.linalg.norm(spot - origin[:2]))
        if off < 1e-6:
            return "where it was grasped"
        clear = ", clear of the others' way" if "clear" in self.params.spot_kinds() else ""
        return f"{off * 100:.0f} cm from where it was grasped{clear}"

    def done_message(self) -> str:
        return f"placed {self._where}"
