import numpy as np
import pytest

from acfbt.core.acf import camera_to_world
from acfbt.core.vocabulary import PartClass
from acfbt.perception.dense import build_targets, prediction_from_targets, seed_grid
from acfbt.perception.evaluate import evaluate_samples
from acfbt.perception.fusion import fuse_objects
from acfbt.perception.inference import DecodeConfig, PartDetection, decode_frame, decode_objects
from acfbt.perception.sample import Sample, attach_seg_ids
from acfbt.perception.synthetic import SyntheticSceneEnv


def _scene(seed, categories=("mug", "bottle", "bowl", "spoon", "spatula", "hammer"), n=4):
    env = SyntheticSceneEnv(num_objects=n, width=160, height=120, categories=categories)
    env.reset(seed=seed)
    return env


def _perfect(frame, parts, variant="endpoints", table=True):
    grid = seed_grid(frame, (160, 120))
    return decode_frame(
        prediction_from_targets(build_targets(frame, parts, grid), variant),
        grid,
        frame.intrinsics,
        frame.name,
        cam2world=frame.cam2world if table else None,
    )


@pytest.mark.parametrize(
    "variant,table", [("endpoints", True), ("vector", True), ("endpoints", False)]
)
def test_perfect_predictions_recover_the_ground_truth_acfs(variant, table):
    env = _scene(seed=2)
    gt_world = {o.object_id: o for o in env.ground_truth_acfs()}
    fused_in = []
    for frame in env.observe().values():
        parts = attach_seg_ids(env.ground_truth_parts(), frame)
        visible = Sample(frame, parts).visible_parts(20)
        dets, objects = _perfect(frame, parts, variant, table)
        assert len(dets) == len(visible)
        for p in visible:
            d = min(
                (d for d in dets if d.part == p.part),
                key=lambda d: np.linalg.norm(d.keypoint - p.keypoint),
            )
            assert np.linalg.norm(d.keypoint - p.keypoint) < 1e-4
            assert np.dot(d.axis, p.axis) > 1 - 1e-6
            assert 0.5 < d.confidence <= 1.0
        # grouping and categories: each detected object equals one GT object
        for o in objects:
            kp = next(iter(o.parts.values())).keypoint
            match = [p for p in visible if np.linalg.norm(p.keypoint - kp) < 1e-4]
            assert match and o.category.value == match[0].category
            assert {p.part for p in visible if p.object_id == match[0].object_id} == set(o.parts)
        fused_in += camera_to_world(objects, frame.cam2world)
    fused = fuse_objects(fused_in)
    assert len(fused) == len(gt_world)
    for o in fused:
        gt = min(
            gt_world.values(),
            key=lambda g: min(
                np.linalg.norm(a.keypoint - g.parts[p].keypoint) if p in g.parts else 9
                for p, a in o.parts.items()
            ),
        )
        assert o.category == gt.category and set(o.parts) == set(gt.parts)
        for p, a in o.parts.items():
            assert np.linalg.norm(a.keypoint - gt.parts[p].keypoint) < 1e-4 and a.frame == "world"


def _detection(part, keypoint_world, cam2world, axis=(0.0, 0.0, 1.0)):
    rot, origin = cam2world[:3, :3], cam2world[:3, 3]
    kp = rot.T @ (np.asarray(keypoint_world) - origin)
    return PartDetection(PartClass(part), kp, rot.T @ np.asarray(axis), 0.8, 50, paf=None)


@pytest.mark.parametrize(
    "height,category", [(0.034, "bowl"), (0.040, "mug"), (0.047, "mug"), (0.09, "bottle")]
)
def test_container_height_above_the_table_decides_bowl_mug_bottle(height, category):
    """A handle linked to a bowl-high container is dropped (it was a false handle); a mug
    whose handle nobody saw is still a mug."""
    cam2world = np.eye(4)
    cam2world[:3, :3] = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]  # looking along world +x
    cam2world[:3, 3] = [-0.6, 0.0, 0.4]
    container = _detection("container", [0.0, 0.0, height], cam2world)
    handle = _detection("handle", [0.0, 0.06, height], cam2world, axis=(0.0, 1.0, 0.0))
    k = np.array([[200.0, 0, 80], [0, 200.0, 60], [0, 0, 1]])
    (with_handle,) = decode_objects([container, handle], k, "cam", cam2world=cam2world)
    assert with_handle.category.value == category
    assert (PartClass.HANDLE in with_handle.parts) == (category == "mug")
    (alone,) = decode_objects([container], k, "cam", cam2world=cam2world)
    expected = "bowl" if height < DecodeConfig().mug_min_height_m else category
    assert alone.category.value == expected and set(alone.parts) == {PartClass.CONTAINER}


@pytest.mark.parametrize(
    "head_height,category", [(0.008, "spoon"), (0.02, "hammer"), (0.003, "spatula")]
)
def test_the_heads_height_tells_spoon_spatula_hammer(head_height, category):
    """Voters within 1 cm of the keypoint: their 75th-percentile height is about 13 mm
    for the spoon's head, 8 mm for the spatula's; a head keypoint 2 cm up is a hammer's."""
    cam2world = np.eye(4)
    cam2world[:3, :3] = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]
    cam2world[:3, 3] = [-0.6, 0.0, 0.4]
    stir = _detection("stir", [0.0, 0.0, 0.01], cam2world, axis=(1.0, 0.0, 0.0))
    scoop = _detection("scoop", [0.08, 0.0, head_height], cam2world)
    # a concave head: its voters are not on one plane (a flat one would be a spatula)
    scoop.points = scoop.keypoint + np.random.default_rng(0).uniform(-0.01, 0.01, (30, 3))
    k = np.array([[200.0, 0, 80], [0, 200.0, 60], [0, 0, 1]])
    (obj,) = decode_objects([stir, scoop], k, "cam", cam2world=cam2world)
    assert obj.category.value == category
    assert (PartClass.SCOOP in obj.parts) == (category != "hammer")


def test_paf_links_the_right_handle_to_each_mug():
    env = _scene(seed=5, categories=("mug",), n=3)
    for frame in env.observe().values():
        parts = attach_seg_ids(env.ground_truth_parts(), frame)
        _, objects = _perfect(frame, parts)
        by_kp = {tuple(np.round(p.keypoint, 4)): p.object_id for p in parts}
        for o in objects:
            ids = {by_kp[tuple(np.round(a.keypoint, 4))] for a in o.parts.values()}
            assert len(ids) == 1


def test_evaluation_of_perfect_predictions_scores_one():
    samples = []
    for seed in (0, 1):
        env = _scene(seed)
        for frame in env.observe().values():
            samples.append(
                Sample(
                    frame,
                    attach_seg_ids(env.ground_truth_parts(), frame),
                    {"clutter": "uncluttered"},
                )
            )
    report, _ = evaluate_samples(
        samples,
        lambda f: _perfect(f, next(s.parts for s in samples if s.frame is f)),
        min_gt_pixels=20,
    )
    assert report["images"] == 4
    for k, v in report["map"]["mean"].items():
        assert v == pytest.approx(1.0), k
    assert report["detection_ap"]["mug_cluttered"] is None


def test_class_logit_bias_turns_unsure_pixels_to_the_rare_class():
    from acfbt.perception.inference import segmentation_labels

    # background, container, handle, stir, scoop at one pixel; a second pixel clearly container
    prob = np.array([[0.1, 0.05], [0.5, 0.9], [0.3, 0.02], [0.05, 0.02], [0.05, 0.01]])[:, None, :]
    assert segmentation_labels(prob, {}).tolist() == [[1, 1]]
    assert segmentation_labels(prob, {"handle": 1.0}).tolist() == [[2, 1]]


def test_min_confidence_drops_weak_parts_before_they_join_objects():
    """A mug whose handle is detected too weakly is a container alone (a bottle or a bowl
    by its shape), not a mug: the estimator's thresholds act before association."""
    from acfbt.perception.inference import DecodeConfig

    env = _scene(seed=5, categories=("mug",), n=1)
    grid = None
    for frame in env.observe().values():  # a view that shows the handle
        parts = attach_seg_ids(env.ground_truth_parts(), frame)
        grid = seed_grid(frame, (160, 120))
        pred = prediction_from_targets(build_targets(frame, parts, grid), "endpoints")
        _, kept = decode_frame(pred, grid, frame.intrinsics, frame.name)
        if [o.category.value for o in kept] == ["mug"]:
            break
    assert [o.category.value for o in kept] == ["mug"]
    strict = DecodeConfig(min_confidence={"handle": 1.01})
    dets, objects = decode_frame(pred, grid, frame.intrinsics, frame.name, strict)
    assert all(d.part.value != "handle" for d in dets)
    assert len(objects) == 1 and objects[0].category.value != "mug"
    assert "handle" not in {p.value for p in objects[0].parts}


def test_object_confidence_is_the_noisy_or_of_its_parts():
    from acfbt.perception.inference import object_confidence

    assert object_confidence([0.8]) == pytest.approx(0.8)
    assert object_confidence([0.8, 0.5]) == pytest.approx(0.9)
    # a second part never lowers an object's confidence (the mean would: 0.65)
    assert object_confidence([0.8, 0.5]) > object_confidence([0.8])
    assert object_confidence([1.2, 0.3]) == pytest.approx(1.0)  # clipped to [0, 1]


def _container(object_id: str, category, keypoint, confidence: float):
    from acfbt.core.acf import ACF, WORLD, ObjectACFs

    part = ACF.from_unnormalised(
        PartClass.CONTAINER,
        np.asarray(keypoint, float),
        [0, 0, 1.0],
        confidence=confidence,
        frame=WORLD,
    )
    return ObjectACFs(object_id, category, {PartClass.CONTAINER: part}, confidence=confidence)


def test_a_less_confident_container_inside_another_of_its_category_is_dropped():
    """A second bowl 7.7 cm from the real one (scenario "second bowl ghost beside a real
    one" shows what it costs downstream)."""
    from acfbt.core.vocabulary import Category
    from acfbt.perception.fusion import MIN_CONTAINER_SEPARATION_M, suppress_interpenetrating

    gap = MIN_CONTAINER_SEPARATION_M[Category.BOWL]
    real = _container("real", Category.BOWL, [0.03, -0.14, 0.03], 0.94)
    inside = _container("ghost", Category.BOWL, [0.03 + gap - 0.005, -0.14, 0.03], 0.44)
    beside = _container("next", Category.BOWL, [0.03, -0.14 + gap + 0.005, 0.03], 0.5)
    mug = _container("mug", Category.MUG, [0.05, -0.14, 0.03], 0.6)  # other category: kept
    kept = suppress_interpenetrating([inside, real, beside, mug])
    assert [o.object_id for o in kept] == ["real", "mug", "next"]
    # the more confident one stays, whichever comes first
    first = _container("first", Category.BOWL, [0.04, -0.14, 0.03], 0.3)
    assert [o.object_id for o in suppress_interpenetrating([first, real])] == ["real"]


def _standing(height, width, cam2world, handle=False):
    """A container detection ``height`` tall whose voters spread over ``width``, with a
    handle beside it when asked."""
    container = _detection("container", [0.0, 0.0, height / 2], cam2world)
    ring = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    rot, origin = cam2world[:3, :3], cam2world[:3, 3]
    world = np.stack(
        [width / 2 * np.cos(ring), width / 2 * np.sin(ring), np.linspace(0, height, 40)], 1
    )
    container.points = (world - origin) @ rot
    parts = [container]
    if handle:
        parts.append(
            _detection("handle", [0.0, width / 2 + 0.02, height / 2], cam2world, (0.0, -1.0, 0.0))
        )
    return parts


@pytest.mark.parametrize(
    "height,width,handle,category",
    [
        (0.055, 0.16, False, "bowl"),  # wide and low
        (0.09, 0.08, False, "mug"),  # as tall as wide: a mug whose handle went unseen
        (0.19, 0.08, False, "bottle"),  # tall and narrow
        (0.24, 0.14, True, "mug"),  # a pitcher: tall, with a handle
        (0.04, 0.15, True, "bowl"),  # a false handle beside a flat bowl is dropped
    ],
)
def test_the_shape_rule_tells_containers_by_height_over_width_and_a_handle(
    height, width, handle, category
):
    """``categories: shape``: a pitcher with a handle stands as tall as a bottle, so the
    keypoint height alone calls it a bottle; its handle and proportions make it a mug."""
    cam2world = np.eye(4)
    cam2world[:3, :3] = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]
    cam2world[:3, 3] = [-0.6, 0.0, 0.4]
    k = np.array([[200.0, 0, 80], [0, 200.0, 60], [0, 0, 1]])
    parts = _standing(height, width, cam2world, handle)
    shape = DecodeConfig(categories="shape")
    (obj,) = decode_objects(parts, k, "cam", cfg=shape, cam2world=cam2world)
    assert obj.category.value == category
    assert (PartClass.HANDLE in obj.parts) == (handle and category == "mug")
    if category == "mug" and height > 0.2:  # what the height rule makes of the pitcher
        (by_height,) = decode_objects(parts, k, "cam", cam2world=cam2world)
        assert by_height.category.value == "bottle"


def test_an_unknown_category_rule_is_refused():
    from acfbt.errors import UserError
    from acfbt.perception.acfnet import ACFNetEstimator

    with pytest.raises(UserError, match="unknown categories 'tall'"):
        ACFNetEstimator(categories="tall")
