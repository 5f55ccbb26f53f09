"""What the drink-serve scenarios share: a drink-serve tree's pours alone."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from .runs import LIBRARY


def pours(
    folder: Path,
    edit: Callable[[str], str] = lambda tree: tree,
    tree: str = "ycb_drink_serve.yaml",
) -> Path:
    """The library drink-serve ``tree``'s pours (its subtrees and its header: task,
    perception, motion settings), without the spoon's part, written to
    ``folder/pours.yaml``; ``edit`` changes the library file's text first (a rule cut)."""
    library = edit((LIBRARY / tree).read_text())
    head = library[library.index("task:") : library.index("tree:")]
    head = "name: pours\n" + head.replace("include: [common.yaml]", "include: [acfbt:common.yaml]")
    body = library[library.index("tree:") : library.index("    - select: {category: spoon")]
    path = folder / "pours.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(head + body + library[library.index("subtrees:") :])
    return path
