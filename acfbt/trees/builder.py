"""Build py_trees behaviours from a validated ``TreeSpec``."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Any

from py_trees.behaviour import Behaviour
from py_trees.blackboard import Blackboard
from py_trees.common import Status

from acfbt.skills.api import ref_key
from acfbt.skills.context import SkillContext
from acfbt.trees.nodes import NODE_KINDS, NodeKind
from acfbt.trees.ports import BlackboardKeyError, BlackboardPorts
from acfbt.trees.spec import NodeSpec, Scope, TreeSpec


@dataclass
class BuiltTree:
    """A built tree: its root, every behaviour with its path (tree order) and the write log."""

    root: Behaviour
    nodes: list[tuple[Behaviour, str]]
    write_log: list[str] = field(default_factory=list)

    def path_of(self) -> dict[int, str]:
        """Path by ``id(behaviour)``."""
        return {id(b): p for b, p in self.nodes}


def build_tree(spec: TreeSpec, context: SkillContext, *, clear: bool = True) -> BuiltTree:
    """Build the behaviours of ``spec`` with ``context`` and seed the blackboard.

    The py_trees blackboard is cleared first (``clear``) and gets the ``blackboard:`` entries
    and every subtree call's literal parameters.
    """
    if clear:
        Blackboard.storage.clear()
    builder = _Builder(context)
    root_ports = builder.ports(Scope())
    for key, value in spec.blackboard.items():
        root_ports.write(key, value)
    root = builder.build(spec.root, spec.root.name)
    return BuiltTree(root=root, nodes=builder.nodes, write_log=builder.log)


class _Builder:
    def __init__(self, context: SkillContext) -> None:
        self.context = context
        self.log: list[str] = []
        self.nodes: list[tuple[Behaviour, str]] = []
        self._ports: dict[Scope, BlackboardPorts] = {}

    def ports(self, scope: Scope) -> BlackboardPorts:
        ports = self._ports.get(scope)
        if ports is None:
            ports = self._ports[scope] = BlackboardPorts(scope, self.log)
        return ports

    def build(self, node: NodeSpec, path: str) -> Behaviour:
        index = len(self.nodes)
        self.nodes.append((None, path))  # type: ignore[arg-type]  # filled below, keeps tree order
        children = [
            self.build(c, f"{path}/{p}")
            for c, p in zip(node.children, child_paths(node), strict=True)
        ]
        behaviour = self._make(node, children)
        self.nodes[index] = (behaviour, path)
        return behaviour

    def _make(self, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
        kind, name, opts = node.kind, node.name, node.options
        if kind == "skill":  # a skill or a condition
            assert node.skill is not None and node.params is not None
            skill = node.skill.cls(
                name=name, params=node.params, context=self.context, ports=self.ports(node.scope)
            )
            skill.declared_at = f"{node.file}:{node.line}" if node.file else ""
            return skill
        if kind == "call":
            self._seed_call(node)
        declared = NODE_KINDS[kind]
        ported = {o: ref_key(v) for o, v in opts.items() if declared.attribute(o) and ref_key(v)}
        if ported:  # built with a stand-in, the entry's value set each time the node starts
            opts = {**opts, **{o: _STAND_IN[declared.option(o).kind] for o in ported}}
        behaviour = declared.build(name, opts, children, self.context, self.ports(node.scope))
        if ported:
            bind_option_ports(behaviour, declared, ported, self.ports(node.scope), node)
        return behaviour

    def _seed_call(self, node: NodeSpec) -> None:
        """Write a call's literal parameters into the subtree's scope."""
        body = node.children[0]
        ports = self.ports(body.scope)
        for p, value in node.bindings.items():
            if ref_key(value) is None:
                ports.write(p, value)


_STAND_IN = {int: 1, float: 1.0}


def bind_option_ports(
    behaviour: Behaviour, kind: NodeKind, ported: dict[str, str], ports: Any, node: NodeSpec
) -> None:
    """Make ``behaviour`` read its ``"{key}"`` options each time it starts (status not
    RUNNING): each entry is read, checked like a literal and set on its attribute; a missing
    entry or a bad value stops the run with the node's place (``BlackboardKeyError``)."""
    where = f"{node.file}:{node.line}: " if node.file else ""
    tick = behaviour.tick

    def bound_tick():
        if behaviour.status != Status.RUNNING:
            for option, key in ported.items():
                try:
                    value = ports.read(key)
                except KeyError as exc:
                    raise BlackboardKeyError(f"{where}{kind.name} {option}: {exc}") from None
                problem = kind.option(option).check(value)
                if problem:
                    raise BlackboardKeyError(
                        f"{where}{kind.name}: {problem} (from blackboard entry {key!r})"
                    )
                setattr(behaviour, kind.attribute(option), value)
        yield from tick()

    behaviour.tick = bound_tick


def child_paths(node: NodeSpec) -> list[str]:
    """Path segments of a node's children: their names, ``[i]`` added where names repeat."""
    names = [c.name for c in node.children]
    counts = Counter(names)
    seen: Counter[str] = Counter()
    out = []
    for n in names:
        if counts[n] > 1:
            out.append(f"{n}[{seen[n]}]")
            seen[n] += 1
        else:
            out.append(n)
    return out
