"""CLI: ``acfbt assets list | check | build``: the YCB objects shipped as scene objects."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import typer
from rich.console import Console

assets_app = typer.Typer(
    help="YCB objects as scene objects: list, check, build.", no_args_is_help=True
)
console = Console()
PICTURE_EYE = np.array([0.12, -0.24, 0.20])
"""Where the picture's camera stands, in the object's frame (m): a handle on +x in view."""
PICTURE_TARGET = np.array([0.0, 0.0, 0.03])
"""Where it looks, from the object's origin (world axes, m)."""


def _ids(ids: list[str] | None) -> list[str]:
    from acfbt.tasks.objects.ycb import read_asset, ycb_ids

    chosen = list(ids) if ids else ycb_ids()
    for asset_id in chosen:
        read_asset(asset_id)  # an unknown id is a UserError with the nearest one
    return chosen


@assets_app.command("list")
def list_command(as_json: bool = typer.Option(False, "--json", help="print JSON")) -> None:
    """The YCB assets: id, category, parts, source file, licence."""
    from acfbt.tasks.objects.sidecar import read_sidecar
    from acfbt.tasks.objects.ycb import read_asset, ycb_ids

    rows = []
    for asset_id in ycb_ids():
        asset = read_asset(asset_id)
        sidecar, _ = read_sidecar(asset.acfs)
        rows.append(
            {
                "id": asset_id,
                "category": sidecar.category if sidecar else None,
                "parts": sorted(sidecar.parts) if sidecar else [],
                "file": asset.file,
                "licence": asset.licence,
                "repairs": [next(iter(r)) for r in asset.repairs],
            }
        )
    if as_json:
        print(json.dumps(rows, indent=2))
        return
    for r in rows:
        console.print(f"{r['id']}: {r['category']} ({', '.join(r['parts'])}), {r['licence']}")


def _picture(env, path: Path) -> None:
    """The settled object from close by (the human-view camera moved to it), its
    ground-truth ACFs drawn: keypoint dots and axis arrows."""
    import imageio.v2 as imageio
    from mani_skill.utils import sapien_utils

    from acfbt.tasks.cameras import HUMAN_CAMERA
    from acfbt.trees.video import draw_acfs

    u = env.unwrapped
    object_pose = u.object_pose("object")
    centre, turn = object_pose[:3, 3], object_pose[:3, :3]
    pose = sapien_utils.look_at(eye=centre + turn @ PICTURE_EYE, target=centre + PICTURE_TARGET)
    u.scene.human_render_cameras[HUMAN_CAMERA].camera.set_local_pose(pose.sp)
    frame = u.render_human()
    k, cam2world = u.human_camera_model()
    path.parent.mkdir(parents=True, exist_ok=True)
    imageio.imwrite(path, draw_acfs(frame, u.ground_truth_acfs(), k, cam2world))


@assets_app.command("check")
def check_command(
    ids: list[str] = typer.Argument(None, help="asset ids (default: all)"),
    as_json: bool = typer.Option(False, "--json", help="print JSON"),
    no_sim: bool = typer.Option(False, "--no-sim", help="only the checks without the simulator"),
    pictures: Path = typer.Option(
        None, "--pictures", help="write FOLDER/ID.png: the settled object with its ACFs"
    ),
    seed: int = typer.Option(0, "--seed", help="the scene's seed (the object's yaw)"),
) -> None:
    """Collision parts present, cavity open (< 1 % blocked), upright after a 3 cm drop,
    liquid kept at rest; exit 1 when any check fails."""
    from acfbt.tasks.objects.asset_check import check_asset

    results = []
    for asset_id in _ids(ids):
        result = check_asset(asset_id, sim=not no_sim, seed=seed)
        scene = result.pop("scene", None)
        if scene is not None:
            try:
                if pictures is not None:
                    _picture(scene["env"], pictures / f"{asset_id}.png")
            finally:
                scene["env"].close()
        results.append(result)
        if not as_json:
            mark = "[green]ok[/green]" if result["ok"] else "[red]FAILED[/red]"
            console.print(f"{asset_id}: {mark}")
            for c in result["checks"]:
                sign = "ok  " if c["ok"] else "FAIL"
                console.print(f"  {sign} {c['name']}: {c['text']}", highlight=False)
    if as_json:
        print(json.dumps(results, indent=2))
    if not all(r["ok"] for r in results):
        raise typer.Exit(1)


@assets_app.command("build")
def build_command(ids: list[str] = typer.Argument(..., help="asset ids")) -> None:
    """Make an asset's convex parts with coacd (its sidecar's collision settings, from its
    mesh after repairs) and write them into its collision/ folder, to be committed."""
    import shutil

    from acfbt.tasks.objects.decompose import decompose
    from acfbt.tasks.objects.sidecar import read_sidecar
    from acfbt.tasks.objects.ycb import mesh_path, read_asset

    for asset_id in _ids(ids):
        asset = read_asset(asset_id)
        sidecar, errors = read_sidecar(asset.acfs)
        if sidecar is None:
            from acfbt.core.located import TreeValidationError

            raise TreeValidationError(errors)
        result = decompose(mesh_path(asset), sidecar.collision)
        target = asset.collision
        if target.exists():
            shutil.rmtree(target)
        target.mkdir(parents=True)
        shutil.copyfile(result.folder / "decomposition.json", target / "decomposition.json")
        for hull in result.hulls:
            shutil.copyfile(hull, target / hull.name)
        console.print(
            f"{asset_id}: {len(result.hulls)} convex parts in {target} "
            f"(coacd {result.seconds:.0f} s{', cached' if result.cached else ''})"
        )


def register(app: typer.Typer) -> None:
    app.add_typer(assets_app, name="assets")
