"""What the drink-serve scenarios share: the YCB tree's pours alone."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from .runs import LIBRARY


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
