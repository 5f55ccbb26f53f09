import numpy as np
import pytest

from acfbt.perception import estimators
from acfbt.perception.acfnet import CheckpointError
from acfbt.perception.estimators import (
    Estimator,
    EstimatorRegistryError,
    estimator_names,
    make_estimator,
    register_estimator,
)
from acfbt.perception.metrics import axis_angle_deg
from acfbt.perception.synthetic import SyntheticSceneEnv


@pytest.fixture
def env():
    e = SyntheticSceneEnv(num_objects=4, width=64, height=48)
    e.reset(seed=3)
    return e


def test_builtins_are_registered_and_unknown_names_are_listed():
    assert {"oracle", "acfnet"} <= set(estimator_names())
    with pytest.raises(ValueError, match="known estimators: .*acfnet.*oracle"):
        make_estimator("nope")


def test_duplicate_names_name_both_sources():
    class A:
        def estimate(self, observation, env=None):
            return []

    class B(A):
        pass

    register_estimator("dup_test", source="pkg-a")(A)
    try:
        with pytest.raises(EstimatorRegistryError, match="pkg-a.*pkg-b"):
            register_estimator("dup_test", source="pkg-b")(B)
    finally:
        estimators.REGISTRY.entries.pop("dup_test", None)


def test_oracle_without_noise_is_ground_truth(env):
    est = make_estimator("oracle")
    assert isinstance(est, Estimator)
    out = est.estimate(env.observe(), env=env)
    assert [o.object_id for o in out] == [o.object_id for o in env.ground_truth_acfs()]
    with pytest.raises(ValueError, match="needs the env"):
        est.estimate({})


def _errors(est, env, calls=60):
    truth = {(o.object_id, p): a for o in env.ground_truth_acfs() for p, a in o.parts.items()}
    kp, ang = [], []
    for _ in range(calls):
        for o in est.estimate({}, env=env):
            for p, a in o.parts.items():
                t = truth[(o.object_id, p)]
                kp.append(np.linalg.norm(a.keypoint - t.keypoint))
                ang.append(axis_angle_deg(a.axis, t.axis))
    return np.array(kp), np.array(ang)


def test_oracle_noise_is_deterministic_and_has_the_requested_magnitude(env):
    a = _errors(make_estimator("oracle", keypoint_noise_m=0.01, axis_noise_deg=5.0, seed=7), env)
    b = _errors(make_estimator("oracle", keypoint_noise_m=0.01, axis_noise_deg=5.0, seed=7), env)
    c = _errors(make_estimator("oracle", keypoint_noise_m=0.01, axis_noise_deg=5.0, seed=8), env)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    assert not np.array_equal(a[0], c[0])
    kp, ang = a
    assert np.sqrt(np.mean(kp**2)) == pytest.approx(0.01, rel=0.1)
    assert np.sqrt(np.mean(ang**2)) == pytest.approx(5.0, rel=0.1)


def test_acfnet_missing_checkpoint_says_how_to_train(tmp_path):
    with pytest.raises(CheckpointError, match="acfbt perception train"):
        make_estimator("acfnet", checkpoint=tmp_path / "missing.pt")


def test_acfnet_infers_on_one_thread_whatever_the_cores(monkeypatch):
    """torch's results change in the last bits with its thread count, and so would the
    episode: the estimator takes one thread unless asked, even where OpenMP is given two."""
    import torch

    before = torch.get_num_threads()
    monkeypatch.setenv("OMP_NUM_THREADS", "2")
    try:
        torch.set_num_threads(2)
        make_estimator("acfnet")
        assert torch.get_num_threads() == 1
        make_estimator("acfnet", num_threads=2)
        assert torch.get_num_threads() == 2
    finally:
        torch.set_num_threads(before)


def test_acfnet_infers_on_its_thread_count_in_a_thread_that_ran_torch_before(env):
    """Scenario: a skill's worker thread ran torch (an oracle episode's tensors, at two
    threads) before the acfnet estimator was made. torch's thread count is per thread, so
    its estimates must still take the estimator's one thread, and give the same numbers
    as in the thread that made it: the same seed, the same episode."""
    from concurrent.futures import ThreadPoolExecutor

    import torch

    before = torch.get_num_threads()
    worker = ThreadPoolExecutor(max_workers=1)
    try:

        def earlier_torch_work() -> int:
            torch.set_num_threads(3)  # the count that thread's torch took, before acfnet's
            return torch.get_num_threads()  # torch's per-thread start-up, done now

        assert worker.submit(earlier_torch_work).result() == 3
        est = make_estimator("acfnet")
        frame = next(iter(env.observe().values()))
        seen: list[tuple[int, dict[str, torch.Tensor]]] = []

        def record(module, inputs, output: dict[str, torch.Tensor]) -> None:
            seen.append((torch.get_num_threads(), {k: v.clone() for k, v in output.items()}))

        hook = est.predictor.model.register_forward_hook(record)
        est.predictor.predict(frame)
        worker.submit(est.predictor.predict, frame).result()
        hook.remove()
        (here, here_out), (there, there_out) = seen
        assert here == there == 1
        assert here_out.keys() == there_out.keys()
        assert all(torch.equal(here_out[k], there_out[k]) for k in here_out)
    finally:
        worker.shutdown()
        torch.set_num_threads(before)


def test_listed_names_are_the_loaded_ones():
    from acfbt.perception import estimators

    listed = estimators.estimator_names()
    estimators.REGISTRY.load()
    assert set(listed) == set(estimators.REGISTRY.entries)


def test_acfnet_general_is_the_general_checkpoint_deciding_containers_by_shape():
    import torch

    from acfbt.perception.acfnet import GENERAL_CHECKPOINT, load_model

    general, paper = make_estimator("acfnet-general"), make_estimator("acfnet")
    assert general.predictor.decode.categories == "shape"
    assert paper.predictor.decode.categories == "height"
    shipped = load_model(GENERAL_CHECKPOINT).state_dict()
    for name, weights in general.predictor.model.state_dict().items():
        assert torch.equal(weights, shipped[name])
