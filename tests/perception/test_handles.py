"""A mug's handle fitted to the depth points standing out of its body (``perception.handles``)."""

from __future__ import annotations

import numpy as np
import pytest

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.core.vocabulary import PartClass
from acfbt.perception.handles import fit_handle, refine_handles

RADIUS, HEIGHT = 0.04, 0.08
BAR = 0.066  # the bar's middle from the axis, as the YCB mug's (bar 0.062-0.070)


def _cylinder(centre, radius, z0, z1, rng, n=4000):
    """Points on the side of an upright cylinder about ``centre`` (x, y), z0 to z1."""
    phi = rng.uniform(0, 2 * np.pi, n)
    z = rng.uniform(z0, z1, n)
    return np.c_[centre[0] + radius * np.cos(phi), centre[1] + radius * np.sin(phi), z]


def _mug(rng, bearing_deg=30.0, centre=(0.1, -0.05)):
    """A mug's seen surface: its body, and a D-shaped handle at ``bearing_deg`` (a bar
    8 mm thick from 1.5 to 6.5 cm up, joined to the wall by two arms)."""
    body = _cylinder(centre, RADIUS, 0.003, HEIGHT, rng)
    b = np.radians(bearing_deg)
    out, side = np.array([np.cos(b), np.sin(b)]), np.array([-np.sin(b), np.cos(b)])
    r = rng.uniform(BAR - 0.004, BAR + 0.004, 600)
    w = rng.uniform(-0.006, 0.006, 600)
    bar = np.c_[centre + r[:, None] * out + w[:, None] * side, rng.uniform(0.015, 0.065, 600)]
    arms = []
    for z in (0.015, 0.065):
        r = rng.uniform(RADIUS, BAR, 200)
        w = rng.uniform(-0.006, 0.006, 200)
        arms.append(np.c_[centre + r[:, None] * out + w[:, None] * side, np.full(200, z)])
    return np.concatenate([body, bar, *arms])


def _container(centre=(0.1, -0.05)):
    return ACF(PartClass.CONTAINER, [centre[0], centre[1], HEIGHT / 2], [0, 0, 1])


@pytest.mark.parametrize("bearing", [30.0, 200.0])
def test_the_handle_is_what_stands_out_of_the_body(bearing):
    rng = np.random.default_rng(0)
    handle = fit_handle(_mug(rng, bearing), _container())
    b = np.radians(bearing)
    out = np.array([np.cos(b), np.sin(b), 0.0])
    expected = np.array([0.1, -0.05, 0.04]) + BAR * out
    assert handle is not None and handle.part is PartClass.HANDLE
    assert np.linalg.norm(handle.keypoint - expected) < 0.006
    assert handle.axis @ -out > np.cos(np.radians(3.0))  # outer side -> cup wall


def test_a_body_with_nothing_standing_out_has_no_handle():
    rng = np.random.default_rng(1)
    assert fit_handle(_cylinder((0.1, -0.05), RADIUS, 0.003, HEIGHT, rng), _container()) is None


def test_a_neighbour_beside_the_mug_is_not_its_handle():
    """A bottle standing 1 cm from the body (its handle hidden behind it): what stands out
    of the body there stands on the table and rises above the rim."""
    rng = np.random.default_rng(2)
    body = _cylinder((0.1, -0.05), RADIUS, 0.003, HEIGHT, rng)
    bottle = _cylinder((0.1 + RADIUS + 0.01 + 0.03, -0.05), 0.03, 0.0, 0.2, rng)
    assert fit_handle(np.concatenate([body, bottle]), _container()) is None
    # with the handle seen on the other side, that is the one
    handle = fit_handle(np.concatenate([_mug(rng, 180.0), bottle]), _container())
    assert handle is not None and handle.keypoint[0] < 0.1 - RADIUS


def test_a_lying_mug_keeps_what_the_network_saw():
    rng = np.random.default_rng(3)
    lying = ACF(PartClass.CONTAINER, [0.1, -0.05, 0.04], [1.0, 0.0, 0.0])
    assert fit_handle(_mug(rng), lying) is None


def test_a_handle_seen_in_the_wrong_place_is_moved_to_the_bar():
    """The network's handle on the far side of the body (the shapes it was not trained
    on: a thin bar of a few pixels) gives way to the one the depth points show; other
    objects pass unchanged."""
    rng = np.random.default_rng(4)
    wrong = ACF(PartClass.HANDLE, [0.1, -0.05 - 0.066, 0.04], [0, 1, 0], confidence=0.4)
    mug = ObjectACFs("det_0", "mug", {PartClass.CONTAINER: _container(), PartClass.HANDLE: wrong})
    bowl = ObjectACFs("det_1", "bowl", {PartClass.CONTAINER: _container((0.3, 0.1))})
    fitted, same = refine_handles([mug, bowl], _mug(rng, 0.0))
    assert same is bowl
    handle = fitted.part(PartClass.HANDLE)
    assert np.linalg.norm(handle.keypoint - [0.1 + BAR, -0.05, 0.04]) < 0.006
    assert handle.confidence == pytest.approx(0.4)
    # a mug whose handle the network did not see gets one, in its own (camera) frame
    cam2world = np.eye(4)
    cam2world[:3, 3] = [0.0, 0.0, 0.5]
    world2cam = np.linalg.inv(cam2world)
    unseen = ObjectACFs(
        "det_2", "mug", {PartClass.CONTAINER: _container().transformed(world2cam, "cam")}
    )
    (added,) = refine_handles([unseen], _mug(rng, 90.0), cam2world)
    kp = added.part(PartClass.HANDLE).transformed(cam2world, "world").keypoint
    assert added.part(PartClass.HANDLE).frame == "cam"
    assert np.linalg.norm(kp - [0.1, -0.05 + BAR, 0.04]) < 0.006


def test_an_unknown_handle_rule_is_refused():
    from acfbt.errors import UserError
    from acfbt.perception.acfnet import ACFNetEstimator

    with pytest.raises(UserError, match="unknown handles 'guess'"):
        ACFNetEstimator(handles="guess")


def _look_at(eye, target) -> np.ndarray:
    """cam2world of a camera at ``eye`` looking at ``target`` (x right, y down, z ahead)."""
    z = np.asarray(target, float) - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    pose = np.eye(4)
    pose[:3, :3] = np.c_[x, np.cross(z, x), z]
    pose[:3, 3] = eye
    return pose


def _depth_view(name, points, cam2world, k, shape=(120, 160)):
    """A camera frame whose depth is the nearest of ``points`` (world) in each pixel."""
    from acfbt.core.observation import CameraFrame

    cam = (points - cam2world[:3, 3]) @ cam2world[:3, :3]
    uv = (cam @ k.T)[:, :2] / cam[:, 2:3]
    u, v = np.rint(uv[:, 0]).astype(int), np.rint(uv[:, 1]).astype(int)
    h, w = shape
    inside = (u >= 0) & (u < w) & (v >= 0) & (v < h) & (cam[:, 2] > 0)
    depth = np.full(shape, np.inf, np.float32)
    np.minimum.at(depth, (v[inside], u[inside]), cam[inside, 2].astype(np.float32))
    depth[np.isinf(depth)] = 0.0
    blank = np.zeros(shape, np.int32)
    return CameraFrame(name, np.zeros((*shape, 3), np.uint8), depth, blank, blank, k, cam2world)


def test_the_estimator_fits_the_handle_on_both_cameras_points(monkeypatch):
    """``acfnet`` with ``handles: depth``: after fusing the two views the handle is fitted
    again on both cameras' depth points; where only one camera sees the bar, the fit
    from the other view's points alone could not find it."""
    from acfbt.perception.acfnet import ACFNetEstimator

    rng = np.random.default_rng(5)
    world = _mug(rng, 0.0)
    k = np.array([[150.0, 0, 80], [0, 150.0, 60], [0, 0, 1]])
    target = [0.1, -0.05, 0.04]
    views = {
        "left": _depth_view("left", world, _look_at([0.6, 0.1, 0.4], target), k),
        "right": _depth_view("right", world, _look_at([-0.35, -0.2, 0.45], target), k),
    }
    wrong = ACF(PartClass.HANDLE, [0.1, -0.05 - 0.066, 0.04], [0, 1, 0], confidence=0.4)

    def predict(frame):
        mug = ObjectACFs(
            "det_0", "mug", {PartClass.CONTAINER: _container(), PartClass.HANDLE: wrong}
        )
        return [], [mug.transformed(np.linalg.inv(frame.cam2world), frame.name)]

    for handles, where in (("network", wrong.keypoint), ("depth", [0.1 + BAR, -0.05, 0.04])):
        estimator = ACFNetEstimator(handles=handles)
        monkeypatch.setattr(estimator.predictor, "predict", predict)
        (mug,) = estimator.estimate(views)
        assert np.linalg.norm(mug.part(PartClass.HANDLE).keypoint - where) < 0.008, handles
    from acfbt.perception.handles import seen_points

    assert fit_handle(seen_points(views["right"]), _container()) is None  # the bar unseen
