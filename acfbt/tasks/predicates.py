"""The built-in goal predicates (``@register_predicate``), each judged on simulator state.

Episode-long predicates (``lifted``, ``stirred``) watch every control step; the others are
asked once, at the end of the episode. Defaults follow the paper's success rules: a grasp
lifts 10 cm and holds 1 s; a pour keeps more than 70 % of what left the pourer.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from acfbt.core.angles import lean_deg
from acfbt.core.vocabulary import OBJECT_PARTS, PartClass
from acfbt.tasks.predicate import (
    ObjectRef,
    Predicate,
    SceneState,
    Value,
    default_object,
    register_predicate,
)

UTENSILS = {c.value for c, parts in OBJECT_PARTS.items() if PartClass.STIR in parts}
GRASP_CHECK_LIFT = 0.02
"""Below this lift the grasp is not asked for (an object resting on the table is not held)."""


@register_predicate("lifted")
class Lifted(Predicate):
    """The object was lifted ``height`` above its rest height and held there ``hold_s`` seconds.

    Seen during the episode: once held that long it stays true. The hold counts only while
    the gripper grasps the object (a toss does not count).
    """

    phrase = "{object} lifted {height} m and held {hold_s} s"

    tracks = True

    class Params(Predicate.Params):
        object: ObjectRef
        height: float = Field(0.10, gt=0)
        hold_s: float = Field(1.0, ge=0)

    def reset(self, state: SceneState) -> None:
        self.rest_z = float(state.rest_pose(self.p.object)[2, 3])
        self.max_lift, self.longest, self.since = 0.0, 0.0, None
        self.done = self.dropped = False

    def step(self, state: SceneState) -> None:
        lift = float(state.pose(self.p.object)[2, 3]) - self.rest_z
        self.max_lift = max(self.max_lift, lift)
        grasped = lift > GRASP_CHECK_LIFT and state.grasping(self.p.object)
        t = state.time()
        if lift >= self.p.height and grasped:
            self.since = t if self.since is None else self.since
            self.longest = max(self.longest, t - self.since)
            self.done = self.done or t - self.since >= self.p.hold_s - 1e-6
        else:
            if self.since is not None and not grasped and not self.done:
                self.dropped = True
            self.since = None

    def value(self, state: SceneState) -> Value:
        got = {"max_lift_m": round(self.max_lift, 4), "longest_hold_s": round(self.longest, 3)}
        o, h = self.p.object, self.p.height
        if self.done:
            text = f"{o} lifted {self.max_lift:.3f} m >= {h:.2f} m, held {self.p.hold_s:.1f} s"
        elif self.dropped:
            text = f"{o} dropped after {self.longest:.2f} s (lifted {self.max_lift:.3f} m)"
        elif self.max_lift < h:
            text = f"{o} not lifted {h:.2f} m (max lift {self.max_lift:.3f} m)"
        else:
            text = f"{o} lifted but held only {self.longest:.2f} s of {self.p.hold_s:.1f} s"
        return self.result(self.done, text, got)


@register_predicate("poured")
class Poured(Predicate):
    """Of the particles that left ``from``, more than ``ratio`` rest inside ``into`` (paper:
    received / poured > 0.7), and at least ``min_poured`` of ``from``'s liquid left it (an
    untouched pourer is no pour)."""

    phrase = (
        "more than {ratio} of what leaves {from} (at least {min_poured} of it) poured into {into}"
    )

    class Params(Predicate.Params):
        from_: ObjectRef = Field(alias="from")
        into: ObjectRef
        ratio: float = Field(0.7, ge=0, le=1)
        min_poured: float = Field(0.3, ge=0, le=1)

    def value(self, state: SceneState) -> Value:
        source, receiver = self.p.from_, self.p.into
        points = state.particles(source)
        initial = state.particles_at_start(source)
        lost = initial - int(state.in_cavity(source, points).sum())
        received = int(state.in_cavity(receiver, points).sum())
        ratio = received / lost if lost > 0 else 0.0
        got = {"initial": initial, "lost": lost, "received": received, "ratio": round(ratio, 4)}
        if lost < self.p.min_poured * initial:
            text = f"{source} poured only {lost} of {initial} particles"
            return self.result(False, text, got)
        text = f"{received} of {lost} particles from {source} in {receiver} ({ratio:.2f}"
        ok = ratio > self.p.ratio
        return self.result(ok, f"{text} {'>' if ok else '<='} {self.p.ratio})", got)


@register_predicate("spilled")
class Spilled(Predicate):
    """At most ``max`` particles (of ``from``'s liquid, or of all) lie on the table, inside
    no container."""

    phrase = "at most {max} particles spilled"

    class Params(Predicate.Params):
        max: int = Field(0, ge=0)
        from_: ObjectRef | None = Field(None, alias="from")

    def value(self, state: SceneState) -> Value:
        points = state.particles(self.p.from_)
        count = int(state.on_table(points).sum())
        ok = count <= self.p.max
        return self.result(
            ok, f"{count} particles on the table {'<=' if ok else '>'} {self.p.max}", count
        )


@register_predicate("stirred")
class Stirred(Predicate):
    """The utensil's head (``with``'s scoop keypoint) came within ``reach`` of ``in``'s
    container keypoint and moved inside its cavity: ``travel`` metres in all and at least
    ``strokes`` strokes (a stroke ends where the head turns back by more than 90 degrees)."""

    phrase = "{with} stirred in {in}: {strokes}+ strokes, {travel} m"

    tracks = True
    STROKE_MIN = 0.01
    """A stroke is counted once the head has moved this far in one direction."""

    class Params(Predicate.Params):
        in_: ObjectRef = Field(alias="in")
        with_: ObjectRef = Field(alias="with")
        strokes: int = Field(1, ge=0)
        reach: float = Field(0.02, gt=0)
        travel: float = Field(0.04, ge=0)

    @classmethod
    def complete(cls, params: dict, scene) -> dict:
        """``with`` defaults to the scene's one utensil (an object with a stir part)."""
        return default_object(params, "with", scene, UTENSILS)

    def reset(self, state: SceneState) -> None:
        self.closest, self.moved, self.count = np.inf, 0.0, 0
        self.last: np.ndarray | None = None
        self.direction: np.ndarray | None = None
        self.segment = 0.0

    def _head(self, state: SceneState) -> np.ndarray:
        utensil = state.acfs(self.p.with_)
        part = "scoop" if utensil.has("scoop") else "stir"
        return utensil.part(part).keypoint

    def step(self, state: SceneState) -> None:
        head = self._head(state)
        keypoint = state.acfs(self.p.in_).part("container").keypoint
        self.closest = min(self.closest, float(np.linalg.norm(head - keypoint)))
        if not state.in_cavity(self.p.in_, head[None])[0]:
            self.last = None
            return
        if self.last is not None:
            move = head - self.last
            self.moved += float(np.linalg.norm(move))
            flat = move[:2]
            if np.linalg.norm(flat) > 1e-6:
                unit = flat / np.linalg.norm(flat)
                if self.direction is not None and float(unit @ self.direction) < 0:
                    self.segment = 0.0  # turned back: a new stroke begins
                self.direction = unit
                before = self.segment
                self.segment += float(np.linalg.norm(flat))
                if before < self.STROKE_MIN <= self.segment:
                    self.count += 1
        self.last = np.array(head)

    def value(self, state: SceneState) -> Value:
        got = {
            "min_distance_m": round(self.closest, 4) if np.isfinite(self.closest) else None,
            "travel_inside_m": round(self.moved, 4),
            "strokes": self.count,
        }
        spoon, bowl = self.p.with_, self.p.in_
        if self.closest >= self.p.reach:
            d = "never" if not np.isfinite(self.closest) else f"{self.closest:.3f} m"
            text = f"{spoon}'s head came no closer than {d} to {bowl}'s keypoint (need < {self.p.reach} m)"
            return self.result(False, text, got)
        if self.moved < self.p.travel or self.count < self.p.strokes:
            text = (
                f"{spoon} stirred only {self.moved:.3f} m, {self.count} strokes inside {bowl} "
                f"(need {self.p.travel} m, {self.p.strokes} strokes)"
            )
            return self.result(False, text, got)
        text = f"{spoon} stirred {self.moved:.3f} m, {self.count} strokes inside {bowl}"
        return self.result(True, text, got)


@register_predicate("upright")
class Upright(Predicate):
    """At the end the object stands upright: its z axis within ``tol_deg`` of the world's."""

    phrase = "{object} upright within {tol_deg} deg"

    class Params(Predicate.Params):
        object: ObjectRef
        tol_deg: float = Field(10.0, gt=0, le=180)

    def value(self, state: SceneState) -> Value:
        tilt = lean_deg(state.pose(self.p.object)[:3, 2])
        ok = tilt <= self.p.tol_deg
        return self.result(
            ok,
            f"{self.p.object} tilted {tilt:.0f} deg {'<=' if ok else '>'} {self.p.tol_deg:g}",
            round(tilt, 2),
        )


@register_predicate("at")
class At(Predicate):
    """At the end the object's frame origin lies within ``tolerance`` of ``position`` (world
    x, y in metres) on the table plane, and (``on_table``) the object rests on the table:
    its origin within 1 cm of its rest height, not hanging above the spot."""

    phrase = "{object} within {tolerance} m of {position}"
    REST = 0.01

    class Params(Predicate.Params):
        object: ObjectRef
        position: tuple[float, float]
        tolerance: float = Field(0.03, gt=0)
        on_table: bool = True

    def value(self, state: SceneState) -> Value:
        pose = state.pose(self.p.object)
        xy = pose[:2, 3]
        d = float(np.linalg.norm(xy - np.asarray(self.p.position)))
        height = float(pose[2, 3] - state.rest_pose(self.p.object)[2, 3])
        near = d <= self.p.tolerance
        resting = not self.p.on_table or abs(height) <= self.REST
        where = f"({xy[0]:.3f}, {xy[1]:.3f})"
        text = f"{self.p.object} at {where}, {d:.3f} m from the spot {'<=' if near else '>'} {self.p.tolerance:g}"
        if not resting:
            text += f", {height:.3f} m above the table"
        return self.result(near and resting, text, round(d, 4))


@register_predicate("inside")
class Inside(Predicate):
    """At the end a part keypoint of the object (a spoon's scoop, say) or its frame origin
    lies inside ``container``'s cavity (up to ``margin`` above the rim)."""

    phrase = "{object} inside {container}"

    class Params(Predicate.Params):
        object: ObjectRef
        container: ObjectRef
        margin: float = Field(0.01, ge=0)

    def value(self, state: SceneState) -> Value:
        acfs = state.acfs(self.p.object)
        names = ["origin", *(p.value for p in acfs.parts)]
        points = np.stack(
            [state.pose(self.p.object)[:3, 3], *(a.keypoint for a in acfs.parts.values())]
        )
        mask = state.in_cavity(self.p.container, points, margin=self.p.margin)
        hits = [n for n, m in zip(names, mask) if m]
        ok = bool(hits)
        what = f"{self.p.object}'s {', '.join(hits)}" if ok else f"no point of {self.p.object}"
        return self.result(ok, f"{what} inside {self.p.container}", hits)


@register_predicate("held")
class Held(Predicate):
    """At the end the gripper holds the object, by ``part`` when given (the part whose
    keypoint is nearest the gripper's tool centre point)."""

    @classmethod
    def words(cls, params: dict) -> str:
        by = f" by its {params['part']}" if params.get("part") else ""
        return f"{params['object']} in the gripper{by}"

    class Params(Predicate.Params):
        object: ObjectRef
        part: str | None = None

    def value(self, state: SceneState) -> Value:
        if not state.grasping(self.p.object):
            return self.result(False, f"{self.p.object} not in the gripper", None)
        parts = state.acfs(self.p.object).parts
        tcp = state.tcp()
        nearest = min(parts, key=lambda k: float(np.linalg.norm(parts[k].keypoint - tcp))).value
        ok = self.p.part is None or nearest == self.p.part
        by = f" by its {nearest}" + ("" if ok else f", not its {self.p.part}")
        return self.result(ok, f"{self.p.object} in the gripper{by}", nearest)
