"""The ``acfnet`` estimator: ACFNet on each camera, decoding, world-frame fusion."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np
import torch

from acfbt.core.acf import ObjectACFs, camera_to_world
from acfbt.core.observation import CameraFrame
from acfbt.errors import UserError
from acfbt.perception.dense import seed_grid
from acfbt.perception.estimators import (
    HANDLE_RULES,
    UTENSIL_RULES,
    check_category_rule,
    check_choice,
    register_estimator,
)
from acfbt.perception.fusion import fuse_objects, suppress_interpenetrating
from acfbt.perception.inference import (
    ROBOT_MIN_CONFIDENCE,
    DecodeConfig,
    PartDetection,
    decode_frame,
)
from acfbt.perception.network import ACFNet, NetworkConfig, network_input, to_prediction
from acfbt.perception.refine import refine_objects, refine_view

DEFAULT_CHECKPOINT = Path(__file__).parent / "checkpoints" / "acfnet.pt"
GENERAL_CHECKPOINT = DEFAULT_CHECKPOINT.with_name("acfnet_general.pt")
"""ACFNet fine-tuned on randomized appearance and rich shapes (README: its recipe)."""
TRAIN_HINT = (
    "acfbt dataset generate --out data/acf --scenes 2000 --split train --seed 0 && "
    "acfbt dataset generate --out data/acf --scenes 200 --split val --seed 1 && "
    f"acfbt perception train --data data/acf --out {DEFAULT_CHECKPOINT}"
)


class CheckpointError(UserError):
    """A checkpoint is missing or not an ACFNet checkpoint."""


def load_model(checkpoint: Path | str | None = None, device: str = "cpu") -> ACFNet:
    """Rebuild ACFNet from a checkpoint written by ``acfbt perception train`` (config inside)."""
    path = Path(checkpoint) if checkpoint is not None else DEFAULT_CHECKPOINT
    if not path.is_file():
        raise CheckpointError(
            f"ACFNet checkpoint {path} does not exist; train one with: {TRAIN_HINT}"
        )
    try:
        state = torch.load(path, map_location=device, weights_only=True)
        model = ACFNet(NetworkConfig(**state["config"]))
        model.load_state_dict(state["model"])
    except (KeyError, RuntimeError, TypeError, ValueError, EOFError) as exc:
        raise CheckpointError(f"{path} is not a valid ACFNet checkpoint: {exc}") from exc
    return model.to(device).eval()


class FramePredictor:
    """Runs ACFNet + decoding on single frames (camera frame); also used by evaluation."""

    def __init__(
        self,
        model: ACFNet,
        device: str = "cpu",
        decode: DecodeConfig | None = None,
        num_threads: int | None = None,
    ) -> None:
        self.model, self.device, self.decode = model.eval(), device, decode or DecodeConfig()
        self.num_threads = num_threads
        """torch threads of every prediction, in whichever thread predicts (None: as set)."""

    @torch.no_grad()
    def predict(
        self, frame: CameraFrame, points: np.ndarray | None = None
    ) -> tuple[list[PartDetection], list[ObjectACFs]]:
        """Parts and objects of one view (its camera frame); ``points``: the view's
        ``seen_points()`` where the caller has them (the depth fits use them)."""
        # torch's thread count is per thread: a thread that ran torch before it was set
        # (a skill's worker thread that read an oracle episode's tensors) keeps its own
        # count, so it is set here, in the thread that infers
        if self.num_threads is not None and torch.get_num_threads() != self.num_threads:
            torch.set_num_threads(self.num_threads)
        grid = seed_grid(frame, self.model.config.input_size)
        x = torch.from_numpy(network_input(frame, grid, self.model.config))[None].to(self.device)
        pred = to_prediction(self.model(x))
        parts, objects = decode_frame(
            pred, grid, frame.intrinsics, frame.name, self.decode, frame.cam2world
        )
        if self.decode.fits_depth:
            parts, objects = refine_view(
                parts, objects, frame, points, self.decode.handles, self.decode.utensils
            )
        return parts, objects


@register_estimator("acfnet")
class ACFNetEstimator:
    """The learned estimator; ``checkpoint`` defaults to the shipped ``checkpoints/acfnet.pt``."""

    def __init__(
        self,
        checkpoint: str | Path | None = None,
        device: str = "cpu",
        merge_radius_m: float = 0.03,
        num_threads: int = 1,
        min_keypoint_z: float | None = -0.02,
        categories: str = "height",
        handles: str = "network",
        utensils: str = "network",
    ) -> None:
        # one thread, whatever the cores or the evaluation's workers: torch's results differ
        # in the last bits with the thread count, and so would the episode (one drink serve
        # took 65.3 simulated seconds on one thread, 65.65 on two): `acfbt run` and an
        # evaluation worker give the same episode for a seed
        threads = max(1, num_threads)
        torch.set_num_threads(threads)
        check_category_rule(categories, "categories", source="acfnet: ")
        check_choice(handles, HANDLE_RULES, "handles", source="acfnet: ")
        check_choice(utensils, UTENSIL_RULES, "utensils", source="acfnet: ")
        decode = DecodeConfig(
            min_confidence=dict(ROBOT_MIN_CONFIDENCE),
            categories=categories,
            handles=handles,
            utensils=utensils,
        )
        model = load_model(checkpoint, device)
        self.predictor = FramePredictor(model, device, decode, num_threads=threads)
        self.merge_radius_m = merge_radius_m
        self.min_keypoint_z = min_keypoint_z
        self.last_latency_ms: float = 0.0

    def estimate(self, observation: dict[str, CameraFrame], env: Any = None) -> list[ObjectACFs]:
        t0 = time.perf_counter()
        world: list[ObjectACFs] = []
        decode = self.predictor.decode
        # each view's depth points, back-projected once for its own fit and the fused one
        seen = (
            {name: f.seen_points() for name, f in observation.items()} if decode.fits_depth else {}
        )
        for name, frame in observation.items():
            _, objects = self.predictor.predict(frame, points=seen.get(name))
            world += camera_to_world(objects, frame.cam2world)
        fused = fuse_objects(world, self.merge_radius_m)
        if self.min_keypoint_z is not None:  # nothing stands below the table top (z = 0)
            fused = [
                o
                for o in fused
                if min(a.keypoint[2] for a in o.parts.values()) >= self.min_keypoint_z
            ]
        fused = suppress_interpenetrating(fused)
        if seen:  # again, on both views' points
            points = np.concatenate(list(seen.values()))
            fused = refine_objects(fused, points, None, decode.handles, decode.utensils)
        self.last_latency_ms = (time.perf_counter() - t0) * 1000 / max(len(observation), 1)
        return fused


@register_estimator("acfnet-general")
def general_estimator(
    checkpoint: str | Path | None = None,
    categories: str = "shape",
    handles: str = "depth",
    utensils: str = "depth",
    **options,
) -> ACFNetEstimator:
    """``acfnet-general``: the network trained for objects it has not seen (appearance drawn
    apart from category, the rich shapes; never a YCB view), containers told by their
    shape, mugs' handles and lying utensils' stirs and scoops fitted to the depth points.
    ``acfnet`` stays the paper objects' estimator, as its results were measured."""
    return ACFNetEstimator(
        checkpoint or GENERAL_CHECKPOINT,
        categories=categories,
        handles=handles,
        utensils=utensils,
        **options,
    )
