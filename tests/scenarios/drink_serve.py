"""Pieces the drink-serve scenarios share: the YCB tree's pours alone, and a slip of the hand."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from acfbt.skills.motion.stream import GRIPPER_OPEN

LIBRARY = Path(__file__).resolve().parents[2] / "acfbt" / "trees" / "library"


def ycb_pours(folder: Path, edit: Callable[[str], str] = lambda tree: tree) -> Path:
    """``ycb_drink_serve.yaml``'s pours (its subtrees too), without the spoon's part, written
    to ``folder/pours.yaml``; ``edit`` changes the library file's text first (a rule cut)."""
    library = edit((LIBRARY / "ycb_drink_serve.yaml").read_text())
    tree = library[library.index("tree:") : library.index("    - select: {category: spoon")]
    head = "name: pours\ntask: ACF-YCB-DrinkServe-v1\nperception: oracle\n"
    head += "include: [acfbt:common.yaml]\n"
    path = folder / "pours.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(head + tree + library[library.index("subtrees:") :])
    return path


def slip(robot, running) -> None:
    """The hand lets go as a slip would: the gripper opens, and so does the command of the
    ``running`` skill's motion stream."""
    robot.gripper = GRIPPER_OPEN
    stream = getattr(running, "_stream", None)
    if stream is not None and hasattr(stream, "set_gripper"):
        stream.set_gripper(GRIPPER_OPEN)
