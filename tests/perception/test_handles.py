"""A mug's handle fitted to the depth points standing out of its body (``perception.handles``)."""

from __future__ import annotations

import numpy as np
import pytest

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.core.vocabulary import PartClass
from acfbt.perception.handles import HandleFit, _runs, fit_handle
from acfbt.perception.refine import refine_handles, refine_view

RADIUS, HEIGHT = 0.04, 0.08
BAR = 0.066  # the bar's middle from the axis, as the YCB mug's (bar 0.062-0.070)


def _cylinder(centre, radius: float, z0: float, z1: float, rng, n: int = 4000) -> np.ndarray:
    """Points on the side of an upright cylinder about ``centre`` (x, y), z0 to z1."""
    phi = rng.uniform(0, 2 * np.pi, n)
    z = rng.uniform(z0, z1, n)
    return np.c_[centre[0] + radius * np.cos(phi), centre[1] + radius * np.sin(phi), z]


def _mug(rng, bearing_deg: float = 30.0, centre=(0.1, -0.05)) -> np.ndarray:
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


def _container(centre=(0.1, -0.05)) -> ACF:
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


def _box(lo, hi, rng, n: int = 3000) -> np.ndarray:
    """Points on the faces of an axis-aligned box from ``lo`` to ``hi`` (its bottom left out)."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    p = rng.uniform(lo, hi, (n, 3))
    face = rng.integers(0, 5, n)  # x-, x+, y-, y+, top
    for k, (axis, side) in enumerate([(0, lo), (0, hi), (1, lo), (1, hi), (2, hi)]):
        p[face == k, axis] = side[axis]
    return p


NEIGHBOURS = {
    # a lid 8 mm thick lying against the body: it stands on the table
    "a lid lying against it": (([0.141, -0.065, 0.0], [0.18, -0.035, 0.008]), {"table_gap": 0.006}),
    # a board 1 cm thick standing against it, twice as tall: it rises above the rim
    "a board standing against it": (([0.141, -0.07, 0.0], [0.151, -0.03, 0.16]), {"rim_gap": 1.0}),
    # a can lower than the rim 1 cm from the body: it goes on further out than a handle
    "a can beside it": ("can", {"beyond": 0.0}),
    # a low wall curving round the body: it spans a wider arc than a handle
    "a wall curving round it": ("arc", {"max_width_deg": 360.0}),
}


@pytest.mark.parametrize("kind", list(NEIGHBOURS))
def test_a_neighbour_beside_the_mug_is_not_its_handle(kind):
    """The mug's handle hidden behind it, a neighbour standing close at the front: each of
    the rules tells one neighbour apart (``HandleFit``), and without it the neighbour would
    be taken for the handle; with the handle seen on the other side, that is the one."""
    rng = np.random.default_rng(2)
    shape, without_rule = NEIGHBOURS[kind]
    if shape == "can":
        neighbour = _cylinder((0.1 + RADIUS + 0.01 + 0.033, -0.05), 0.033, 0.0, 0.06, rng)
    elif shape == "arc":
        phi = rng.uniform(-1.2, 1.2, 4000)
        r = rng.uniform(RADIUS + 0.02, RADIUS + 0.03, 4000)
        neighbour = np.c_[
            0.1 + r * np.cos(phi), -0.05 + r * np.sin(phi), rng.uniform(0.01, 0.05, 4000)
        ]
    else:
        neighbour = _box(*shape, rng)
    body = _cylinder((0.1, -0.05), RADIUS, 0.003, HEIGHT, rng)
    assert fit_handle(np.concatenate([body, neighbour]), _container()) is None
    unruled = fit_handle(
        np.concatenate([body, neighbour]), _container(), fit=HandleFit(**without_rule)
    )
    assert unruled is not None and unruled.keypoint[0] > 0.1 + RADIUS
    handle = fit_handle(np.concatenate([_mug(rng, 180.0), neighbour]), _container())
    assert handle is not None and handle.keypoint[0] < 0.1 - RADIUS


def test_bearing_runs_wrap_round_the_circle():
    runs = _runs(np.array([1, 1, 0, 0, 1, 0, 1, 1], bool))
    assert [r.tolist() for r in runs] == [[4], [6, 7, 0, 1]]
    assert _runs(np.zeros(4, bool)) == []
    assert [r.tolist() for r in _runs(np.ones(3, bool))] == [[0, 1, 2]]


def test_a_handle_across_the_first_bearing_bin():
    """A handle straddling the bins' start (bearing 0 of the search, here world +y) is one
    run, not two halves of it."""
    rng = np.random.default_rng(6)
    handle = fit_handle(_mug(rng, 90.0), _container())
    assert handle is not None
    assert np.linalg.norm(handle.keypoint - [0.1, -0.05 + BAR, 0.04]) < 0.003
    assert handle.axis @ [0, -1, 0] > np.cos(np.radians(1.5))


def test_a_tilted_mug_keeps_what_the_network_saw():
    """Only a mug standing near upright is fitted (a lying or tipped mug's height along its
    axis is not known): at 40 deg the network's handle stays."""
    rng = np.random.default_rng(3)
    tilt = np.radians(40.0)
    tipped = ACF(PartClass.CONTAINER, [0.1, -0.05, 0.04], [np.sin(tilt), 0.0, np.cos(tilt)])
    seen = ACF(PartClass.HANDLE, [0.1, -0.11, 0.04], [0, 1, 0], confidence=0.3)
    mug = ObjectACFs("det_0", "mug", {PartClass.CONTAINER: tipped, PartClass.HANDLE: seen})
    assert refine_handles([mug], _mug(rng, 0.0))[0] is mug
    upright = ObjectACFs(
        "det_0", "mug", {PartClass.CONTAINER: _container(), PartClass.HANDLE: seen}
    )
    assert refine_handles([upright], _mug(rng, 0.0))[0] is not upright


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
    cam2world = _look_at([0.6, 0.1, 0.4], [0.1, -0.05, 0.04])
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

    def predict(frame, points=None):
        mug = ObjectACFs(
            "det_0", "mug", {PartClass.CONTAINER: _container(), PartClass.HANDLE: wrong}
        )
        return [], [mug.transformed(np.linalg.inv(frame.cam2world), frame.name)]

    for handles, where in (("network", wrong.keypoint), ("depth", [0.1 + BAR, -0.05, 0.04])):
        estimator = ACFNetEstimator(handles=handles)
        monkeypatch.setattr(estimator.predictor, "predict", predict)
        (mug,) = estimator.estimate(views)
        assert np.linalg.norm(mug.part(PartClass.HANDLE).keypoint - where) < 0.008, handles
    assert fit_handle(views["right"].seen_points(), _container()) is None  # the bar unseen


def test_a_views_handle_detection_follows_the_fitted_handle():
    """``refine_view`` (what ``perception evaluate`` scores): the mug's own handle
    detection gives way to the fitted handle; other detections stay."""
    from acfbt.perception.inference import PartDetection

    rng = np.random.default_rng(7)
    k = np.array([[150.0, 0, 80], [0, 150.0, 60], [0, 0, 1]])
    cam2world = _look_at([0.6, 0.1, 0.4], [0.1, -0.05, 0.04])
    view = _depth_view("left", _mug(rng, 0.0), cam2world, k)
    to_cam = np.linalg.inv(cam2world)
    container = _container().transformed(to_cam, "left")
    wrong = ACF(PartClass.HANDLE, [0.1, -0.116, 0.04], [0, 1, 0], 0.4).transformed(to_cam, "left")
    other = ACF(PartClass.HANDLE, [0.3, 0.2, 0.04], [0, 1, 0], 0.2).transformed(to_cam, "left")
    parts = [
        PartDetection(a.part, a.keypoint, a.axis, a.confidence, 20)
        for a in (container, wrong, other)
    ]
    mug = ObjectACFs("det_0", "mug", {PartClass.CONTAINER: container, PartClass.HANDLE: wrong})
    parts_after, (fitted,) = refine_view(parts, [mug], view)
    handle = fitted.part(PartClass.HANDLE)
    assert (
        np.linalg.norm(handle.transformed(cam2world, "world").keypoint - [0.1 + BAR, -0.05, 0.04])
        < 0.008
    )
    handles = [p for p in parts_after if p.part is PartClass.HANDLE]
    assert len(handles) == 2 and len(parts_after) == 3
    assert any(np.allclose(p.keypoint, handle.keypoint) for p in handles)
    assert any(np.allclose(p.keypoint, other.keypoint) for p in handles)
    assert not any(np.allclose(p.keypoint, wrong.keypoint) for p in handles)
