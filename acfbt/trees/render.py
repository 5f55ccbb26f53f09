"""Draw a tree: graphviz DOT text (written here, laid out by the ``dot`` binary) or ascii."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from acfbt.errors import UserError
from acfbt.trees.builder import build_tree, child_paths
from acfbt.trees.nodes import NODE_KINDS
from acfbt.trees.spec import NodeSpec, TreeSpec

STATUS_COLOURS = {
    "SUCCESS": "#8fd18f",
    "FAILURE": "#f08a8a",
    "RUNNING": "#f5d76e",
    "INVALID": "#dddddd",
}
SHAPES = {name: (k.shape, k.mark) for name, k in NODE_KINDS.items()} | {"skill": ("box", "")}
"""Graphviz shape and glyph of each node type (from its declaration; a skill is a box)."""


def to_dot(spec: TreeSpec, statuses: dict[str, str] | None = None) -> str:
    """DOT text of the expanded tree; with ``statuses`` (path -> status) nodes are filled."""
    lines = [
        f"digraph {_quote(spec.name)} {{",
        "  graph [rankdir=TB, ordering=out];",
        '  node [fontname="Helvetica", fontsize=11, style="rounded,filled", fillcolor="#ffffff"];',
    ]
    counter = [0]

    def visit(node: NodeSpec, path: str) -> str:
        ident = f"n{counter[0]}"
        counter[0] += 1
        shape, mark = SHAPES.get(node.kind, ("hexagon", ""))
        label = f"{mark} {node.name}".strip()
        detail = _detail(node)
        if detail:
            label += "\\n" + detail
        colour = STATUS_COLOURS.get((statuses or {}).get(path, ""), "#ffffff")
        lines.append(
            f"  {ident} [label={_quote(label, escape_newline=False)}, shape={shape}, fillcolor={_quote(colour)}];"
        )
        for child, seg in zip(node.children, child_paths(node), strict=True):
            lines.append(f"  {ident} -> {visit(child, f'{path}/{seg}')};")
        return ident

    visit(spec.root, spec.root.name)
    lines.append("}")
    return "\n".join(lines) + "\n"


def _detail(node: NodeSpec) -> str:
    if node.kind == "skill" and node.params is not None:
        values = node.params.model_dump(by_alias=True, exclude_defaults=True)
        text = ", ".join(f"{k}: {v}" for k, v in values.items())
        return (
            text
            if node.name == (node.skill.name if node.skill else "")
            else f"[{node.skill.name if node.skill else ''}] {text}"
        )
    if node.kind == "call":
        return ", ".join(f"{k}: {v}" for k, v in node.bindings.items())
    opts = {k: v for k, v in node.options.items() if v is not None}
    if node.name != node.kind:
        return f"[{node.kind}] " + ", ".join(f"{k}: {v}" for k, v in opts.items())
    return ", ".join(f"{k}: {v}" for k, v in opts.items())


def _quote(text: str, escape_newline: bool = True) -> str:
    text = text.replace("\\", "\\\\") if escape_newline else text
    return '"' + text.replace('"', '\\"') + '"'


def write_graph(dot: str, output: Path) -> None:
    """Write ``dot`` as .dot text, or lay it out with graphviz into .svg / .png."""
    suffix = output.suffix.lower().lstrip(".")
    if suffix == "dot":
        output.write_text(dot, encoding="utf-8")
        return
    if suffix not in ("svg", "png", "pdf"):
        raise UserError(f"{output}: the output must end in .svg, .png, .pdf or .dot")
    exe = shutil.which("dot")
    if exe is None:
        raise UserError("graphviz 'dot' is not installed; write a .dot file instead")
    done = subprocess.run(
        [exe, f"-T{suffix}", "-o", str(output)],
        input=dot.encode(),
        capture_output=True,
        check=False,
    )
    if done.returncode != 0:
        raise UserError(f"dot failed: {done.stderr.decode(errors='replace').strip()}")


def ascii_tree(spec: TreeSpec) -> str:
    """py_trees' ascii drawing of the built tree (built with an empty skill context)."""
    import py_trees

    from acfbt.skills.context import SkillContext

    built = build_tree(spec, SkillContext(env=None), clear=False)
    return py_trees.display.ascii_tree(built.root)
