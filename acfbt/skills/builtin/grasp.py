"""``grasp``: take an object by one of its parts, with the paper's candidate search.

The grasp frame comes from the part's ACF (``acfbt.skills.grasping``): a mug at the
handle keypoint with the frame from the handle and container axes, a bottle at the
container keypoint closing across the body (only where the body is seen to be narrower
than the open hand: an oval bottle fits one way), a spoon at the stir part aligned with
the stir axis. Candidates (the paper's released code) are ranked by IK feasibility,
collision and approach cost; each is tried in turn: free move to the pre-grasp pose,
straight approach along the approach axis, close, check that the fingers hold something.
When none is reachable or holds, the part's fallback sets follow, one set at a time (a
utensil's pinch turned about its approach: the object squares up as the fingers close).
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

import numpy as np
from pydantic import Field

from acfbt.core.robot import PANDA_REST_QPOS
from acfbt.core.vocabulary import PartClass
from acfbt.skills.api import Ref, SkillParams, strategies
from acfbt.skills.grasping import (
    CANDIDATE_SETS,
    HAND_OPENING,
    CandidateSet,
    above_table,
    candidate_set,
    fitting_hand,
    rank_candidates,
    seen_extents,
)
from acfbt.skills.motion.planner import STRAIGHT, STRAIGHT_OR_FREE
from acfbt.skills.motion.stream import GRIPPER_CLOSED, GRIPPER_OPEN
from acfbt.skills.registry import register_skill
from acfbt.skills.scripted import (
    Phase,
    ScriptedSkill,
    SkillFailure,
    gripping,
    planned,
    summarise_reasons,
)

FREE_MOVE_CLEARANCE = 0.025
"""Buffer (m) around obstacle points tried first for the free move to a pre-grasp pose."""
WIDTH_STEP = 0.005
"""Seen widths (m) this close are one to ``order: narrowest``, which then goes by cost."""


PreDistance = Annotated[float, Field(gt=0.0, le=0.2)]
"""A pre-grasp back-off (m) along the approach axis."""


class GraspParams(SkillParams):
    object: Ref = Field(description="blackboard reference to the object (from `select`)")
    part: PartClass | None = Field(
        default=None, description="part to grasp; default the category's grasp part"
    )
    attempts: int = Field(default=4, ge=1, le=30, description="candidates to try before failing")
    pre_distance: PreDistance | Annotated[list[PreDistance], Field(min_length=1)] = Field(
        default=0.08,
        description="pre-grasp back-off along the approach axis (m); a list: tried in this "
        "order, every candidate set with the first, then all again with the next once none "
        "is left that is reachable or holds (at the table's far edge an 8 cm pre-grasp is "
        "out of the arm's reach where a 4 cm one is not)",
    )
    candidates: list[CandidateSet] = strategies(
        list(CANDIDATE_SETS),
        "candidate sets to try, in this order, each ranked once the one before "
        "has none left that is reachable or holds: the part's own (primary), a utensil's "
        "pinches turned 30 or 45 degrees about the approach (the handle squares up between "
        "the pads; empty for other parts)",
    )
    berths: list[Annotated[float, Field(ge=0.0, le=0.1)]] = strategies(
        [FREE_MOVE_CLEARANCE, 0.0],
        "buffers (m) kept around the seen points for the free move to each "
        "pre-grasp pose, tried in this order (0: the planner's own 1 cm); a wide one first: "
        "with 1 cm a finger brushing past a tall bottle's unseen far side knocked it over",
    )
    opening: float = Field(
        default=HAND_OPENING,
        gt=0.0,
        le=HAND_OPENING,
        description="the widest (m) the hand closes across: a container's candidates where "
        "the depth points show the body wider across the fingers are not tried",
    )
    held_box: Literal["prior", "seen"] = Field(
        default="prior",
        description="the box standing in for the held object while planning: its "
        "category's size prior (prior), or that grown over the depth points seen of it "
        "where it stood (seen), for objects not shaped like the procedural families",
    )
    depth: float = Field(
        default=0.0,
        ge=-0.02,
        le=0.02,
        description="how far (m) past the part's keypoint along the approach the grasp "
        "frame sits: a top-down pinch of a lying utensil whose keypoint the depth points "
        "put on its seen top closes around its middle half a handle's thickness lower "
        "(the TCP stays the fingertips' clearance above the table)",
    )
    hold: Literal["any", "end"] = Field(
        default="any",
        description="end: take a utensil toward its handle's end first (candidates offset "
        "against the stir axis), so the hand stays high above a container the head goes into",
    )
    order: Literal["cost", "narrowest"] = Field(
        default="cost",
        description="the order reachable candidates are tried in: by joint distance and "
        "approach side (cost), or a container's narrowest across the fingers as the depth "
        "points show it first (narrowest): an oval body held across its narrow side is "
        "held across opposite faces; across its diagonal it turns in the hand and slips",
    )

    def pre_distances(self) -> list[float]:
        """The pre-grasp back-offs to try, in order."""
        d = self.pre_distance
        return list(d) if isinstance(d, list) else [d]


@register_skill("grasp")
class Grasp(ScriptedSkill):
    """Grasp an object by its part's ACF, trying ranked candidates until one holds."""

    summary = "grasp an object by a part's ACF (candidate search: move, approach, close, check)"
    Params = GraspParams

    def script(self):
        robot, world = self.robot, self.context.world
        if robot.held is not None:
            raise SkillFailure(f"already holding {robot.held.object_id}; release it first")
        ref = self.arg("object")
        obj = world.get(ref)
        self._object = obj
        sets = [
            candidate_set(
                obj, self.params.part, name, pre_distance=distance, depth=self.params.depth
            )
            for distance in dict.fromkeys(self.params.pre_distances())
            for name in dict.fromkeys(self.params.candidates)
        ]
        if not any(sets):
            raise SkillFailure(
                f"no candidates in the sets {', '.join(self.params.candidates)} for "
                f"{obj.object_id}'s {self.params.part or 'grasp'} part"
            )
        sets = [s for s in sets if s]
        if robot.table_top_z is not None:
            sets = [above_table(s, robot.table_top_z) for s in sets]
        robot.refresh_cloud()
        self._widths: dict[int, float] = {}
        points = np.concatenate(robot.camera_points) if robot.camera_points else None
        sets = [self._fitting(s, obj, points) for s in sets]
        candidates, fallback = sets[0], sets[1:]
        self._without_target = robot.object_exclusion(obj)
        robot.set_obstacles(exclude=self._without_target)  # the grasp pose touches the target
        preferred = candidates
        if self.params.hold == "end":
            preferred = [c for c in candidates if c.params.get("offset", 0.0) < 0.0]
            if not preferred:
                raise SkillFailure(
                    f"hold: end needs a utensil's stir part; {obj.object_id} has no such candidates"
                )
        ranked = self._rank(preferred)
        if preferred is not candidates and not any(r.feasible for r in ranked):
            chosen = {id(c) for c in preferred}
            ranked += self._rank([c for c in candidates if id(c) not in chosen])
        self._queue = [r for r in ranked if r.feasible]
        self._fallback = fallback
        self._total = len(candidates) + sum(map(len, fallback))
        self._tried: list[str] = []
        if not self._queue:
            ranked += self._rank_fallback()
        if not self._queue:
            reasons = summarise_reasons([r.reason for r in ranked if r.reason], most=2)
            raise SkillFailure(f"no reachable grasp among {self._total} candidates ({reasons})")
        return self._candidate_phases()

    def _fitting(self, candidates, obj, points):
        """The candidates that fit the hand around a container's body as the depth
        ``points`` (world; None: none seen) show it (``fitting_hand``: too wide ones are not
        tried, deep ones are backed off); a failure naming the widths when none fits."""
        across = [c for c in candidates if c.part is PartClass.CONTAINER]
        if not across or points is None:
            return candidates
        fits, wide = fitting_hand(across, points, self.params.opening)
        if self.params.order == "narrowest":
            for cand in fits:
                width = seen_extents(cand, points)[0]
                self._widths[id(cand)] = np.inf if width is None else width
        if not fits:
            seen = min(width for _, width in wide)
            raise SkillFailure(
                f"{obj.object_id} is seen at least {seen * 100:.1f} cm across every grasp "
                f"({len(wide)}); the hand opens {self.params.opening * 100:.1f} cm"
            )
        fitted = iter(fits)
        dropped = {id(c) for c, _ in wide}
        return [
            next(fitted) if c.part is PartClass.CONTAINER else c
            for c in candidates
            if id(c) not in dropped
        ]

    def _rank_fallback(self):
        """Rank fallback sets into the queue, one after another until one has a feasible
        candidate, when the queue has run out: grasps that square the object up as they
        close only come after every grasp that leaves it where it lies."""
        ranked = []
        while self._fallback and not self._queue:
            self.robot.set_obstacles(exclude=self._without_target)
            this_set = self._rank(self._fallback.pop(0))
            self._queue += [r for r in this_set if r.feasible]
            ranked += this_set
        return ranked

    def _rank(self, candidates):
        """Reachable candidates first; among them by cost, or (``order: narrowest``) by the
        seen width across the fingers, narrowest first (an oval bottle's narrow side; scenario
        "an oval bottle taken across its diagonal"). The narrowest are searched for IK
        first, so the ``attempts`` found are the narrowest reachable ones."""
        narrowest = self.params.order == "narrowest" and bool(self._widths)
        if narrowest:
            candidates = sorted(candidates, key=self._width)
        ranked = rank_candidates(
            candidates,
            self.robot,
            self.robot.q(),
            limit=self.params.attempts,
            rest_seed=PANDA_REST_QPOS,
        )
        if narrowest:  # stable: the unreachable keep their order after the reachable
            ranked.sort(
                key=lambda r: (0, self._width_class(r.candidate), r.cost) if r.feasible else (1,)
            )
        return ranked

    def _width(self, candidate) -> float:
        """The seen width across the fingers of a container's candidate (inf: not seen)."""
        return self._widths.get(id(candidate), float("inf"))

    def _width_class(self, candidate) -> float:
        """The seen width in steps of ``WIDTH_STEP``: within one, the cost decides (the two
        faces of a narrow side are the same width but for the depth points' noise)."""
        width = self._width(candidate)
        return width if math.isinf(width) else float(math.floor(width / WIDTH_STEP))

    def _candidate_phases(self) -> list[Phase]:
        robot = self.robot
        ranked = self._queue.pop(0)
        cand = ranked.candidate
        self._current = cand.label
        self._tried.append(cand.label)
        # a failed close backs off as far as this candidate's pre-grasp
        self._back_off = math.dist(cand.pre_grasp[:3, 3], cand.pose[:3, 3])

        def to_pre_grasp():
            robot.set_obstacles()  # the free move must avoid the target too
            result = robot.plan_qpos_with_berths(
                ranked.q_pre_grasp, "pre-grasp", self.params.berths
            )
            if not result.success:
                raise SkillFailure(
                    f"planner found no path to pre-grasp ({cand.label}): {result.status}"
                )
            return robot.stream(result, GRIPPER_OPEN)

        def approach():
            robot.set_obstacles(exclude=self._without_target)
            return planned(robot, cand.pose, "approach", planners=STRAIGHT)()

        def holds():
            if not robot.holds_something():
                return f"gripper closed on nothing ({cand.label})"
            robot.take_hold(
                self._object.object_id,
                cand.object_after_closing(self._object),
                part=cand.part.value,
                seen_at_rest=self._object if self.params.held_box == "seen" else None,
            )
            return None

        return [
            Phase(f"move to pre-grasp ({cand.label})", to_pre_grasp, gripper=GRIPPER_OPEN),
            Phase(f"approach ({cand.label})", approach),
            Phase(
                "close gripper",
                gripping(robot, GRIPPER_CLOSED, 0.6),
                check=holds,
                gripper=GRIPPER_CLOSED,
            ),
        ]

    def recover(self, phase: Phase, message: str):
        self._last_error = message
        if len(self._tried) >= self.params.attempts:
            return None
        if not self._queue:
            self._rank_fallback()
        if not self._queue:
            return None
        robot = self.robot
        phases = []
        if robot.gripper < 0:  # a failed close: open and back off before the next candidate
            back = self._back_off

            def back_off():
                tcp = robot.tcp_pose()
                tcp[:3, 3] -= back * tcp[:3, 2]
                return tcp

            phases += [
                Phase("open gripper", gripping(robot, GRIPPER_OPEN, 0.4), gripper=GRIPPER_OPEN),
                Phase("back off", planned(robot, back_off, "back off", planners=STRAIGHT_OR_FREE)),
            ]
        return phases + self._candidate_phases()

    def update(self):
        status = super().update()
        if status.name == "FAILURE" and getattr(self, "_tried", None) and len(self._tried) > 1:
            self.feedback_message = f"no grasp held after {len(self._tried)} of {self._total} candidates; last: {self.feedback_message}"
        return status

    def done_message(self) -> str:
        return f"grasped {self._object.object_id} ({self._current})"
