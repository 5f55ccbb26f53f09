"""Grasp candidate sets per part (after the paper's released code) and their ranking.

The released code tried several grasps per part and fell back to a motion planner when a
straight move failed:

- mug handle: the handle frame rotated by ±10°, ±20° about the container axis and flipped
  (180° about the approach: fingers swapped); here also tilted down by 30° and 60° from the
  horizontal toward a top-down grasp of the handle;
- bottle: 8 approaches around the body axis, 45° apart, at the keypoint and 3 cm above it
  (a higher hand clears a spoon or a mug standing close; every family's body reaches
  more than 4 cm above its keypoint);
- spoon (stir part): 8 rotations about the stir axis, and offsets of ±3 cm along it;
  here also, as fallbacks, the top-down pinch turned by ±30°, then ±45°, about its approach
  (:func:`turned_spoon_candidates`): the hand is 20 cm wide across the handle, and a bowl
  or bottle standing 12-16 cm to either side of it is in the hand's way.

Each candidate carries the TCP grasp pose and its pre-grasp pose (backed off along -z).
:func:`rank_candidates` orders them for a robot: reachable and collision-free first
(grasp and pre-grasp), then by cost (joint distance from the current configuration plus
a penalty for approaching toward the robot base instead of away from it).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Literal, get_args

import numpy as np

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.core.vocabulary import Category, PartClass
from acfbt.skills.grasping.frames import (
    PANDA_BASE_POSITION,
    GraspGeometryError,
    bottle_frame,
    flip_fingers,
    mug_handle_frame,
    offset_along,
    pre_grasp,
    rotate_pose,
    spoon_frame,
    tilt_approach_down,
)
from acfbt.skills.motion.kinematics import Kinematics

PRE_GRASP_DISTANCE = 0.08
MUG_YAW_DEG = (0.0, 10.0, -10.0, 20.0, -20.0)
MUG_TILT_DEG = (0.0, 30.0, 60.0)
BOTTLE_DIRECTIONS = 8
BOTTLE_HEIGHTS = (0.0, 0.03)
SPOON_ROTATIONS = 8
SPOON_OFFSETS = (0.0, 0.03, -0.03)
SPOON_TURNS_DEG = ((30.0, -30.0), (45.0, -45.0))
"""Turned pinches, one set after the other: at 30° the handle squares up between the pads
to within a few tenths of a millimetre of the prediction; at 45° it stops about 10° short
(the scoop 1.5 cm off), so those come last."""
FINGERTIP_CLEARANCE = 0.013
"""Lowest TCP height above the table: the Panda's fingertips reach about 1.2 cm below the
TCP, so a top-down pinch of a handle lying flat (keypoint 9 mm up) must stop higher."""


@dataclass(frozen=True)
class GraspCandidate:
    """One grasp: the TCP ``pose`` and ``pre_grasp`` pose (4x4, world), what part it takes,
    and how it was derived (``label`` and ``params``; the first candidate of a set is the
    unperturbed rule)."""

    pose: np.ndarray
    pre_grasp: np.ndarray
    part: PartClass
    label: str
    params: dict = field(default_factory=dict)
    settles: np.ndarray | None = None
    """World transform the object is expected to undergo as the fingers close (a pinch
    turned across a straight handle squares the handle up between the pads); None: it
    stays where it lies."""

    def object_after_closing(self, acfs: ObjectACFs) -> ObjectACFs:
        """Where ``acfs`` (world) will be once the fingers have closed on it."""
        return acfs if self.settles is None else acfs.transformed(self.settles, "world")

    @property
    def approach(self) -> np.ndarray:
        return self.pose[:3, 2]

    @property
    def closing(self) -> np.ndarray:
        return self.pose[:3, 1]


def _candidate(pose, part, label, pre_distance, settles=None, **params) -> GraspCandidate:
    return GraspCandidate(
        np.asarray(pose), pre_grasp(pose, pre_distance), part, label, params, settles
    )


def mug_candidates(
    handle: ACF,
    container: ACF,
    *,
    yaw_deg: Sequence[float] = MUG_YAW_DEG,
    tilt_deg: Sequence[float] = MUG_TILT_DEG,
    flip: bool = True,
    depth: float = 0.0,
    pre_distance: float = PRE_GRASP_DISTANCE,
) -> list[GraspCandidate]:
    """len(yaw_deg) x len(tilt_deg) x (2 if flip else 1) handle grasps (30 by default):
    the handle frame tilted down, then rotated about the container axis (through the handle
    keypoint), then optionally flipped."""
    base = mug_handle_frame(handle, container, depth=depth)
    out = []
    for tilt in tilt_deg:
        tilted = tilt_approach_down(base, np.deg2rad(tilt))
        for yaw in yaw_deg:
            yawed = rotate_pose(tilted, container.axis, np.deg2rad(yaw), point=handle.keypoint)
            flips = (False, True) if flip else (False,)
            for flipped in flips:
                pose = flip_fingers(yawed) if flipped else yawed
                label = f"mug handle yaw {yaw:+.0f} tilt {tilt:.0f}{' flipped' if flipped else ''}"
                out.append(
                    _candidate(
                        pose,
                        PartClass.HANDLE,
                        label,
                        pre_distance,
                        yaw_deg=yaw,
                        tilt_deg=tilt,
                        flipped=flipped,
                    )
                )
    return out


def bottle_candidates(
    container: ACF,
    *,
    directions: int = BOTTLE_DIRECTIONS,
    heights: Sequence[float] = BOTTLE_HEIGHTS,
    depth: float = 0.0,
    base_position=PANDA_BASE_POSITION,
    pre_distance: float = PRE_GRASP_DISTANCE,
) -> list[GraspCandidate]:
    """``directions`` approaches around the body axis (360°/directions apart, the first
    from the robot base's side) x ``heights`` offsets (m) along the container axis."""
    base = bottle_frame(container, depth=depth, base_position=base_position)
    out = []
    for h in heights:
        for k in range(directions):
            angle = 2 * np.pi * k / directions
            pose = rotate_pose(base, container.axis, angle, point=container.keypoint)
            pose = offset_along(pose, container.axis, h)
            out.append(
                _candidate(
                    pose,
                    PartClass.CONTAINER,
                    f"bottle around {np.rad2deg(angle):.0f} height {h * 100:+.0f} cm",
                    pre_distance,
                    around_deg=float(np.rad2deg(angle)),
                    height=h,
                )
            )
    return out


def spoon_candidates(
    stir: ACF,
    *,
    rotations: int = SPOON_ROTATIONS,
    offsets: Sequence[float] = SPOON_OFFSETS,
    depth: float = 0.0,
    pre_distance: float = PRE_GRASP_DISTANCE,
    flip: bool = True,
) -> list[GraspCandidate]:
    """``rotations`` rotations about the stir axis (the first top-down) x ``offsets`` (m)
    along it (24 by default), each also ``flip``ped (180 deg about the approach axis: the
    same pinch for a parallel gripper, but another wrist angle, often inside the joint
    limits when the first is not; 48 then)."""
    base = spoon_frame(stir, depth=depth)
    out = []
    for off in offsets:
        for k in range(rotations):
            # 0, +45, -45, +90, -90, ...: nearest to top-down first
            step = (k + 1) // 2 * (1 if k % 2 else -1)
            angle = 2 * np.pi * step / rotations
            pose = rotate_pose(base, stir.axis, angle, point=stir.keypoint)
            pose = offset_along(pose, stir.axis, off)
            for flipped in (False, True) if flip else (False,):
                out.append(
                    _candidate(
                        flip_fingers(pose) if flipped else pose,
                        PartClass.STIR,
                        f"spoon rotation {np.rad2deg(angle):+.0f} offset {off * 100:+.0f} cm{' flipped' if flipped else ''}",
                        pre_distance,
                        rotation_deg=float(np.rad2deg(angle)),
                        offset=off,
                        flipped=flipped,
                    )
                )
    return out


def turned_spoon_candidates(
    stir: ACF,
    *,
    turns_deg: Sequence[float] = SPOON_TURNS_DEG[0],
    offsets: Sequence[float] = SPOON_OFFSETS,
    depth: float = 0.0,
    pre_distance: float = PRE_GRASP_DISTANCE,
) -> list[GraspCandidate]:
    """The top-down pinch of :func:`spoon_candidates` turned by ``turns_deg`` about its
    approach axis (through the TCP), x ``offsets`` along the stir axis, each also flipped.

    The hand's 20 cm width then lies across the handle at a slant, clear of what stands
    beside the spoon. Closing on a straight handle at a slant squares the handle up
    between the pads: the utensil turns with the hand, about the grasp point, and each
    candidate's ``settles`` says so, so the held frames are where the utensil ends up."""
    base = spoon_frame(stir, depth=depth)
    out = []
    for off in offsets:
        straight = offset_along(base, stir.axis, off)
        for turn in turns_deg:
            pose = rotate_pose(straight, straight[:3, 2], np.deg2rad(turn))
            settles = pose @ np.linalg.inv(straight)
            for flipped in (False, True):
                out.append(
                    _candidate(
                        flip_fingers(pose) if flipped else pose,
                        PartClass.STIR,
                        f"spoon turned {turn:+.0f} offset {off * 100:+.0f} cm{' flipped' if flipped else ''}",
                        pre_distance,
                        settles=settles,
                        turn_deg=float(turn),
                        offset=off,
                        flipped=flipped,
                    )
                )
    return out


def _grasp_part(obj: ObjectACFs, part: PartClass | str | None) -> PartClass:
    """``part``, or the category's grasp part (mug -> handle, spoon/spatula/hammer -> stir,
    bottle/bowl -> container); ``obj`` must be in the world frame."""
    if obj.frame != "world":
        raise GraspGeometryError(
            f"object {obj.object_id}: ACFs must be in the world frame, got {obj.frame}"
        )
    if part is None:
        part = {
            Category.MUG: PartClass.HANDLE,
            Category.SPOON: PartClass.STIR,
            Category.SPATULA: PartClass.STIR,
            Category.HAMMER: PartClass.STIR,
        }.get(obj.category, PartClass.CONTAINER)
    return PartClass(part)


def fallback_grasp_candidates(
    obj: ObjectACFs, part: PartClass | str | None = None, **kwargs
) -> list[list[GraspCandidate]]:
    """The sets after ``primary``, in order: for a utensil's stir part the turned pinches
    (:func:`turned_spoon_candidates`), the smaller turn first; none for other parts."""
    sets = [candidate_set(obj, part, name, **kwargs) for name in CANDIDATE_SETS[1:]]
    return [s for s in sets if s]


CandidateSet = Literal["primary", "turned_30", "turned_45"]
"""The candidate sets a ``grasp`` may try, by name: the part's own (``primary``), and a
utensil's pinches turned 30 or 45 degrees about the approach (empty for other parts)."""
CANDIDATE_SETS: tuple[str, ...] = get_args(CandidateSet)


def candidate_set(
    obj: ObjectACFs, part: PartClass | str | None, name: str, **kwargs
) -> list[GraspCandidate]:
    """The candidate set called ``name`` (one of :data:`CANDIDATE_SETS`) for ``obj``'s part."""
    if name == "primary":
        return grasp_candidates(obj, part, **kwargs)
    if name not in CANDIDATE_SETS:
        raise ValueError(f"unknown candidate set {name!r}; sets: {', '.join(CANDIDATE_SETS)}")
    if _grasp_part(obj, part) != PartClass.STIR:
        return []
    turns = SPOON_TURNS_DEG[CANDIDATE_SETS.index(name) - 1]
    return turned_spoon_candidates(obj.part(PartClass.STIR), turns_deg=turns, **kwargs)


def grasp_candidates(
    obj: ObjectACFs, part: PartClass | str | None = None, **kwargs
) -> list[GraspCandidate]:
    """The candidate set for grasping ``obj`` by ``part`` (default: the category's grasp
    part: mug -> handle, spoon/spatula/hammer -> stir, bottle/bowl -> container)."""
    part = _grasp_part(obj, part)
    if part == PartClass.HANDLE:
        return mug_candidates(obj.part(PartClass.HANDLE), obj.part(PartClass.CONTAINER), **kwargs)
    if part == PartClass.CONTAINER:
        return bottle_candidates(obj.part(PartClass.CONTAINER), **kwargs)
    if part == PartClass.STIR:
        return spoon_candidates(obj.part(PartClass.STIR), **kwargs)
    raise GraspGeometryError(f"no grasp rule for the {part.value} part")


HAND_OPENING = 0.08
"""The widest (m) the Panda's fingers open: a body wider across them cannot be grasped."""
PALM_CLEARANCE = 0.04
"""How far (m) a body may reach from the TCP toward the palm: the pads end about 4.5 cm in
front of the Panda's palm (TCP 10.34 cm, finger joints 5.84 cm from the hand's origin)."""


def _nearest_run(values: np.ndarray, reach: float, gap: float) -> float | None:
    """The far end of the run of sorted ``values`` (distances from the grasp point, >= 0)
    that starts nearest, points at most ``gap`` apart, up to ``reach``; None if empty."""
    values = np.sort(values[values < reach])
    if len(values) == 0:
        return None
    breaks = np.nonzero(np.diff(values) > gap)[0]
    return float(values[breaks[0]] if len(breaks) else values[-1])


def seen_extents(
    candidate: GraspCandidate,
    points: np.ndarray,
    *,
    slab: float = 0.01,
    band: float = 0.015,
    reach: float = 0.07,
    gap: float = 0.005,
) -> tuple[float | None, float | None]:
    """(width across the fingers, depth toward the palm) in metres of the seen surface
    around ``candidate``'s grasp point, from the depth ``points`` (world) within ``band``
    of the grasp point along the pads; None where no side was seen.

    Width: of the points in the slab through the grasp point square to the approach
    (``slab`` either way), the nearest run on each side across the closing direction
    (points at most ``gap`` apart, up to ``reach``: a neighbour further out is not the
    object), summed; a side not seen counts as wide as the other (a body about its axis).
    Depth: the same along the approach in the slab square to the closing direction, on the
    palm's side (else the far side: the same symmetry). For a bottle's candidates: the
    grasp point is on its axis."""
    pose = candidate.pose
    d = np.asarray(points, dtype=np.float64).reshape(-1, 3) - pose[:3, 3]
    pads, across, approach = d @ pose[:3, 0], d @ pose[:3, 1], d @ pose[:3, 2]
    level = np.abs(pads) < band
    near = level & (np.abs(approach) < slab)
    sides = [
        _nearest_run(side, reach, gap)
        for side in (across[near & (across > 0)], -across[near & (across < 0)])
    ]
    sides = [s for s in sides if s is not None]
    width = None if not sides else (sum(sides) if len(sides) == 2 else 2 * sides[0])
    inline = level & (np.abs(across) < slab)
    palm_side = _nearest_run(-approach[inline & (approach < 0)], reach, gap)
    far_side = _nearest_run(approach[inline & (approach > 0)], reach, gap)
    depth = palm_side if palm_side is not None else far_side
    return width, depth


def fitting_hand(
    candidates: Sequence[GraspCandidate],
    points: np.ndarray,
    opening: float = HAND_OPENING,
    palm: float = PALM_CLEARANCE,
) -> tuple[list[GraspCandidate], list[tuple[GraspCandidate, float]]]:
    """(the candidates that fit the hand as the depth points show the body, those that do
    not with their seen widths): a body wider across the fingers than ``opening`` is not
    tried; one reaching deeper toward the palm than ``palm`` is grasped that much nearer
    its surface (grasp and pre-grasp backed off along the approach), so the palm stops
    short of it. A bottle's body is as the points show it, not as a procedural family's.
    A candidate with nothing seen around it is kept as it is."""
    fits, wide = [], []
    for cand in candidates:
        width, depth = seen_extents(cand, points)
        if width is not None and width > opening:
            wide.append((cand, width))
            continue
        if depth is not None and depth > palm:
            back = depth - palm
            cand = replace(
                cand,
                pose=offset_along(cand.pose, -cand.approach, back),
                pre_grasp=offset_along(cand.pre_grasp, -cand.approach, back),
                label=f"{cand.label} backed off {back * 100:.1f} cm",
                params={**cand.params, "backed_off": back},
            )
        fits.append(cand)
    return fits, wide


def narrowest_seen_width(
    container: ACF, points: np.ndarray, table_z: float | None = None
) -> float | None:
    """The narrowest (m) the depth ``points`` (world) show a body across the fingers of
    its ``container`` part's grasps (``bottle_candidates``, raised ``above_table`` where
    ``table_z`` is given, as ``grasp`` tries them); None where nothing is seen around any.
    Wider than the open hand: no grasp of it can close around it."""
    candidates = bottle_candidates(container)
    if table_z is not None:
        candidates = above_table(candidates, table_z)
    widths = [w for w, _ in (seen_extents(c, points) for c in candidates) if w is not None]
    return min(widths) if widths else None


def above_table(
    candidates: Sequence[GraspCandidate], table_z: float, clearance: float = FINGERTIP_CLEARANCE
) -> list[GraspCandidate]:
    """Candidates whose TCP would sit lower than ``clearance`` above the table, raised
    straight up to it (grasp and pre-grasp together; the pinch stays around the part)."""
    out = []
    for c in candidates:
        lift = table_z + clearance - float(c.pose[2, 3])
        if lift <= 0:
            out.append(c)
            continue
        pose, pre = np.array(c.pose), np.array(c.pre_grasp)
        pose[2, 3] += lift
        pre[2, 3] += lift
        out.append(replace(c, pose=pose, pre_grasp=pre, params={**c.params, "raised": lift}))
    return out


# --------------------------------------------------------------------------------------
# ranking
# --------------------------------------------------------------------------------------
@dataclass
class RankedCandidate:
    """A candidate with what the robot makes of it. ``feasible``: both the pre-grasp and
    the grasp have a collision-free IK solution (``q_pre_grasp``, ``q_grasp``, the latter
    seeded from the former so the straight approach is short); ``reason`` says why not."""

    candidate: GraspCandidate
    feasible: bool
    cost: float
    reason: str = ""
    q_pre_grasp: np.ndarray | None = None
    q_grasp: np.ndarray | None = None
    tier: int = 0

    @property
    def label(self) -> str:
        return self.candidate.label


def approach_side_cost(candidate: GraspCandidate, base_position=PANDA_BASE_POSITION) -> float:
    """0 when the approach points straight away from the robot base (horizontally, from
    the base to the grasp point), 2 when it points back at the base."""
    d = candidate.pose[:3, 3] - np.asarray(base_position, dtype=np.float64)
    d[2] = 0.0
    n = np.linalg.norm(d)
    d = d / n if n > 1e-9 else np.array([1.0, 0.0, 0.0])
    return float(1.0 - np.dot(candidate.approach, d))


def rank_candidates(
    candidates: Sequence[GraspCandidate],
    kinematics: Kinematics,
    q_current,
    *,
    side_weight: float = 1.0,
    joint_weight: float = 1.0,
    base_position=None,
    limit: int | None = None,
    rest_seed=None,
) -> list[RankedCandidate]:
    """Order ``candidates`` for ``kinematics`` (the robot session or a ``MotionPlanner``) from ``q_current``.

    Tiers: 0 = pre-grasp and grasp both reachable collision-free; 1 = reachable only when
    collisions are ignored; 2 = unreachable (tiers 1 and 2 are told apart, and the
    colliding link named, only when no candidate is feasible: "not diagnosed" otherwise).
    Within a tier: cost = joint_weight x joint distance (rad, current -> pre-grasp ->
    grasp) + side_weight x approach_side_cost.
    ``limit``: stop evaluating IK once this many feasible candidates are found (the rest
    are left unranked at the end, tier 3)."""
    if base_position is None:
        base_position = kinematics.base_position
    q_arm = np.asarray(q_current, dtype=np.float64).reshape(-1)[:7]

    def reach(cand: GraspCandidate, thorough: bool):
        """IK at the pre-grasp, then at the grasp seeded from it; quick: each the seed's
        own branch, else one round of random restarts (thorough: and a second round)."""
        pre = kinematics.ik(cand.pre_grasp, q_current, nearest=True, retry=thorough)
        if not pre and rest_seed is not None:  # an odd start configuration: seed from rest
            pre = kinematics.ik(cand.pre_grasp, rest_seed, nearest=True, retry=thorough)
        grasp = kinematics.ik(cand.pose, pre[0], nearest=True, retry=thorough) if pre else []
        return pre, grasp

    ranked: list[RankedCandidate] = []
    feasible = 0
    pending = list(candidates)
    # the quick pass first; the thorough one (twice the restarts) only when it finds none
    for thorough in (False, True):
        infeasible: list[tuple[GraspCandidate, float, list]] = []
        for cand in pending:
            side = side_weight * approach_side_cost(cand, base_position)
            if limit is not None and feasible >= limit:
                ranked.append(RankedCandidate(cand, False, np.inf, "not evaluated", tier=3))
                continue
            pre, grasp = reach(cand, thorough)
            if pre and grasp:
                cost = (
                    joint_weight
                    * (np.linalg.norm(pre[0] - q_arm) + np.linalg.norm(grasp[0] - pre[0]))
                    + side
                )
                ranked.append(RankedCandidate(cand, True, float(cost), "", pre[0], grasp[0]))
                feasible += 1
                continue
            infeasible.append((cand, side, pre))
        if feasible:
            break
        pending = [cand for cand, _, _ in infeasible]
    # why the others failed (collision or reach) is only worth its IK calls when no
    # candidate is feasible: then it is the skill's failure message
    for cand, side, pre in infeasible:
        if feasible:
            ranked.append(RankedCandidate(cand, False, float(side), "not diagnosed", tier=1))
            continue
        what = "pre-grasp" if not pre else "grasp"
        free = kinematics.ik(
            cand.pre_grasp if not pre else cand.pose, q_current, check_collision=False
        )
        if free:
            pairs = kinematics.collisions(free[0])
            hit = f" ({pairs[0][0]}-{pairs[0][1]})" if pairs else ""
            ranked.append(
                RankedCandidate(
                    cand,
                    False,
                    float(side),
                    f"{what} in collision{hit}",
                    pre[0] if pre else None,
                    None,
                    tier=1,
                )
            )
        else:
            ranked.append(RankedCandidate(cand, False, float(side), f"{what} unreachable", tier=2))
    ranked.sort(key=lambda r: (r.tier, r.cost))
    return ranked
