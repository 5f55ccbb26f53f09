"""Draw a tree: graphviz DOT text (written here, laid out by the ``dot`` binary) or ascii."""

from __future__ import annotations

import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from acfbt.errors import UserError
from acfbt.skills.condition import is_condition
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
"""Graphviz shape and glyph of each node type (from its declaration; a skill is a box, a
condition an ellipse)."""
CONDITION_SHAPE = ("ellipse", "◇")


def shape_of(node: NodeSpec) -> tuple[str, str]:
    """The graphviz shape and glyph a node is drawn with."""
    if node.skill is not None and is_condition(node.skill.cls):
        return CONDITION_SHAPE
    return SHAPES.get(node.kind, ("hexagon", ""))


MESSAGE_CHARS = 60
"""The most characters of a node's feedback message drawn under it."""


@dataclass(frozen=True)
class Shown:
    """What the picture shows of a node after a run: a status and its message."""

    status: str
    message: str = ""


def shown_statuses(records: list[dict[str, Any]]) -> dict[str, Shown]:
    """Per node path, its last status other than INVALID, with that moment's feedback.

    py_trees resets the children of a finished composite to INVALID, so the last status a
    trace holds for a failed branch is INVALID; the picture keeps what the node ended with
    (a failure stays red, with its reason)."""
    out: dict[str, Shown] = {}
    for rec in records:
        for n in rec.get("nodes", ()):
            if n["status"] != "INVALID":
                out[n["path"]] = Shown(n["status"], n.get("feedback") or "")
    return out


def tree_paths(spec: TreeSpec) -> list[str]:
    """Every node path of the expanded tree, in tree order (as a trace names them)."""
    out: list[str] = []

    def visit(node: NodeSpec, path: str) -> None:
        out.append(path)
        for child, seg in zip(node.children, child_paths(node), strict=True):
            visit(child, f"{path}/{seg}")

    visit(spec.root, spec.root.name)
    return out


def check_trace_matches(spec: TreeSpec, records: list[dict[str, Any]], trace: str) -> None:
    """``UserError`` (naming both) unless every node the trace names is a node of ``spec``."""
    known = set(tree_paths(spec))
    for rec in records:
        for n in rec.get("nodes", ()):
            if n["path"] not in known:
                root = n["path"].split("/", 1)[0]
                raise UserError(
                    f"{trace} is a trace of another tree: it names {n['path']!r} (root "
                    f"{root!r}), which tree {spec.name!r} (root {spec.root.name!r}) does not have"
                )


def legend(colours: bool = True) -> str:
    """One line saying what the picture's colours (or the text's brackets) mean."""
    if not colours:
        return "legend: [STATUS] the status a run ended the node with; [not run] never ticked"
    names = {"SUCCESS": "green", "FAILURE": "red", "RUNNING": "yellow", "INVALID": "grey"}
    shown = ", ".join(f"{names[s]} {s}" for s in STATUS_COLOURS)
    return f"legend: {shown}, white not run (failures keep their reason)"


def _legend_dot() -> list[str]:
    lines = ['  subgraph cluster_legend { label="legend"; fontname="Helvetica"; fontsize=10;']
    for i, (status, colour) in enumerate(STATUS_COLOURS.items()):
        lines.append(
            f"    legend{i} [label={_quote(status)}, shape=box, fillcolor={_quote(colour)}];"
        )
    lines.append('    legend_none [label="not run", shape=box, fillcolor="#ffffff"];')
    lines.append("  }")
    return lines


def to_dot(
    spec: TreeSpec,
    statuses: dict[str, Shown] | None = None,
    node_ids: dict[str, str] | None = None,
) -> str:
    """DOT text of the expanded tree; with ``statuses`` (path -> what a run ended with)
    nodes are filled, failures carry their reason, and a legend is drawn."""
    lines = [
        f"digraph {_quote(spec.name)} {{",
        "  graph [rankdir=TB, ordering=out];",
        '  node [fontname="Helvetica", fontsize=11, style="rounded,filled", fillcolor="#ffffff"];',
    ]
    counter = [0]

    def visit(node: NodeSpec, path: str) -> str:
        ident = f"n{counter[0]}"
        counter[0] += 1
        shape, mark = shape_of(node)
        label = f"{mark} {node.name}".strip()
        detail = _detail(node)
        if detail:
            label += "\\n" + detail
        shown = (statuses or {}).get(path)
        if shown is not None and shown.status == "FAILURE" and shown.message:
            label += "\\n✗ " + _short(shown.message)
        colour = STATUS_COLOURS.get(shown.status if shown else "", "#ffffff")
        extra = ""
        if node_ids is not None:  # the SVG element's id, for a page that colours it
            node_ids[path] = ident
            extra = f", id={_quote(ident)}"
        lines.append(
            f"  {ident} [label={_quote(label, escape_newline=False)}, shape={shape}, fillcolor={_quote(colour)}{extra}];"
        )
        for child, seg in zip(node.children, child_paths(node), strict=True):
            lines.append(f"  {ident} -> {visit(child, f'{path}/{seg}')};")
        return ident

    visit(spec.root, spec.root.name)
    if statuses is not None:
        lines += _legend_dot()
    lines.append("}")
    return "\n".join(lines) + "\n"


def _short(text: str) -> str:
    text = " ".join(text.split())
    return text if len(text) <= MESSAGE_CHARS else text[: MESSAGE_CHARS - 1] + "…"


def ascii_statuses(spec: TreeSpec, statuses: dict[str, Shown]) -> str:
    """The tree as indented text, each node with the status a run ended it with."""
    lines: list[str] = []

    def visit(node: NodeSpec, path: str, depth: int) -> None:
        shown = statuses.get(path)
        status = f" [{shown.status}]" if shown else " [not run]"
        why = f": {_short(shown.message)}" if shown and shown.message else ""
        _, mark = shape_of(node)
        lines.append(f"{'    ' * depth}{mark + ' ' if mark else ''}{node.name}{status}{why}")
        for child, seg in zip(node.children, child_paths(node), strict=True):
            visit(child, f"{path}/{seg}", depth + 1)

    visit(spec.root, spec.root.name, 0)
    return "\n".join(lines)


def _detail(node: NodeSpec) -> str:
    if node.kind == "skill" and node.params is not None:
        values = node.params.model_dump(
            mode="json", by_alias=True, exclude_defaults=True, warnings=False
        )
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
