import json

import torch
from typer.testing import CliRunner

from acfbt.perception.acfnet import FramePredictor, load_model
from acfbt.perception.dataset import ACFDataset
from acfbt.perception.losses import acf_loss
from acfbt.perception.network import ACFNet, NetworkConfig, count_parameters
from acfbt.perception.train import TrainConfig, last_state_path, train


def _loss(model, ds):
    model.eval()
    with torch.no_grad():
        batch = torch.utils.data.default_collate([ds[i] for i in range(len(ds))])
        return acf_loss(model(batch["image"]), batch).total.item()


def test_short_training_lowers_the_loss_and_resumes(tiny_dataset, small_config, tmp_path):
    out = tmp_path / "ck" / "net.pt"
    ds = ACFDataset(tiny_dataset, "train", small_config)
    torch.manual_seed(0)
    before = _loss(ACFNet(small_config), ds)
    cfg = TrainConfig(epochs=8, batch_size=2, lr=3e-3)
    result = train(
        tiny_dataset, out, network=small_config, config=cfg, progress=False, num_threads=1
    )
    assert len(result["history"]) == 8 and out.is_file() and last_state_path(out).is_file()
    model = load_model(out)
    assert model.config == small_config
    assert _loss(model, ds) < 0.8 * before
    assert out.stat().st_size < 20 * 2**20
    again = train(
        tiny_dataset,
        out,
        config=TrainConfig(epochs=9, batch_size=2, lr=3e-3),
        resume=True,
        progress=False,
        num_threads=1,
    )
    assert [h["epoch"] for h in again["history"]] == list(range(9))
    parts, objects = FramePredictor(model).predict(ds.sample(0).frame)  # decodes without error
    assert all(0 <= p.confidence <= 1 for p in parts)


def test_vector_variant_trains(tiny_dataset, tmp_path):
    net = NetworkConfig(variant="vector", base_channels=8, input_width=48, input_height=36)
    out = tmp_path / "v.pt"
    train(
        tiny_dataset,
        out,
        network=net,
        config=TrainConfig(epochs=1, batch_size=2, max_steps_per_epoch=2),
        progress=False,
        num_threads=1,
    )
    assert load_model(out).config.variant == "vector"


def test_default_network_size():
    n = count_parameters(ACFNet(NetworkConfig()))
    assert 200_000 < n < 2_000_000


def test_cli_train_and_evaluate_json(tiny_dataset, tmp_path):
    import typer

    from acfbt.perception.cli import register

    app = typer.Typer()
    register(app)

    @app.callback()
    def _root() -> None:
        pass

    out = tmp_path / "c.pt"
    r = CliRunner().invoke(
        app,
        [
            "perception",
            "train",
            "--data",
            str(tiny_dataset),
            "--out",
            str(out),
            "--epochs",
            "1",
            "--batch-size",
            "3",
        ],
    )
    assert r.exit_code == 0, r.output
    png = tmp_path / "curves.png"
    r = CliRunner().invoke(
        app,
        [
            "perception",
            "evaluate",
            "--data",
            str(tiny_dataset),
            "--split",
            "val",
            "--checkpoint",
            str(out),
            "--json",
            "--plot",
            str(png),
        ],
    )
    assert r.exit_code == 0, r.output
    report = json.loads(r.output)
    assert set(report) == {"map", "detection_ap", "named", "latency_ms", "images"}
    assert report["images"] == 2
    assert set(report["map"]) == {"container", "handle", "stir", "scoop", "mean"}
    assert png.stat().st_size > 1000


def test_acfnet_estimator_returns_world_frame_objects(tiny_dataset, small_config, tmp_path):
    from acfbt.perception.estimators import make_estimator
    from acfbt.perception.synthetic import SyntheticSceneEnv

    out = tmp_path / "e.pt"
    train(
        tiny_dataset,
        out,
        network=small_config,
        config=TrainConfig(epochs=1, batch_size=2, max_steps_per_epoch=1),
        progress=False,
        num_threads=1,
    )
    env = SyntheticSceneEnv(width=96, height=72)
    env.reset(seed=0)
    est = make_estimator("acfnet", checkpoint=out, num_threads=1)
    objects = est.estimate(env.observe())
    assert all(o.frame == "world" and o.object_id.startswith("det_") for o in objects)


def test_init_starts_from_a_checkpoints_weights(tiny_dataset, small_config, tmp_path):
    """``--init``: a new run that starts where the given checkpoint's weights are (the
    fine-tuning recipe), with its network config, and refuses ``--resume`` beside it."""
    import pytest

    from acfbt.errors import UserError

    first = tmp_path / "first.pt"
    cfg = TrainConfig(epochs=3, batch_size=2, lr=3e-3)
    train(tiny_dataset, first, network=small_config, config=cfg, progress=False, num_threads=1)
    ds = ACFDataset(tiny_dataset, "train", small_config)
    trained = _loss(load_model(first), ds)
    scratch = tmp_path / "scratch.pt"
    tiny = TrainConfig(epochs=1, batch_size=2, lr=1e-6, max_steps_per_epoch=1)
    train(tiny_dataset, scratch, network=small_config, config=tiny, progress=False, num_threads=1)
    tuned = tmp_path / "tuned.pt"
    train(tiny_dataset, tuned, init=first, config=tiny, progress=False, num_threads=1)
    assert load_model(tuned).config == small_config
    # one step at a tiny rate: the fine-tuned net is still the first one, not a fresh one
    assert abs(_loss(load_model(tuned), ds) - trained) < 0.02 * trained
    assert _loss(load_model(scratch), ds) > 1.2 * trained
    with pytest.raises(UserError, match="--resume"):
        train(tiny_dataset, tuned, init=first, resume=True, progress=False, num_threads=1)
    with pytest.raises(UserError, match="no such checkpoint"):
        train(tiny_dataset, tuned, init=tmp_path / "none.pt", progress=False, num_threads=1)
