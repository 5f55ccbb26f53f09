"""Load and validate a YAML tree file into a ``TreeSpec``, reporting every error at once.

Validation happens before anything runs: YAML syntax, node types and options, each skill's
parameters (its own pydantic model), ``{key}`` reads that nothing writes, subtree calls and
their parameters, include paths and cycles, task ids and estimator names.
"""

from __future__ import annotations

import importlib
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from acfbt.core.located import TreeError, TreeValidationError, suggest
from acfbt.core.yamlnodes import YamlLoadError, YNode, parse_yaml
from acfbt.skills.api import KEY_PATTERN, REF_PATTERN, ref_key
from acfbt.skills.condition import broken_leaves, is_condition, leaf_nodes
from acfbt.skills.registry import SkillEntry
from acfbt.trees.nodes import (
    ALIASES,
    BUILTIN_NODES,
    COMPOSITE_OPTIONS,
    COMPOSITES,
    DECORATOR_OPTIONS,
    NODE_KINDS,
    PARALLEL_POLICIES,
    PARAM_TYPES,
    Option,
    literal_matches,
)
from acfbt.trees.spec import MotionSpec, NodeSpec, PerceptionSpec, Scope, TaskSpec, TreeSpec

TOP_KEYS = (
    "name",
    "description",
    "task",
    "perception",
    "motion",
    "tree",
    "subtrees",
    "include",
    "blackboard",
)
SUBTREE_KEYS = ("params", "tree", "description")
NODE_HINT = "a node is a mapping with one key, its type (such as 'sequence: [...]' or 'detect: {}')"

MAX_FILE_BYTES = 1_000_000
"""Largest tree file read (bytes); checked before the file is read or parsed."""


def load_tree(path: str | os.PathLike[str]) -> TreeSpec:
    """Load and validate a tree file; ``TreeValidationError`` (exit code 2) lists every error."""
    spec, errors = _Validator().run(str(path))
    if errors or spec is None:
        raise TreeValidationError(errors)
    return spec


def validate_file(path: str | os.PathLike[str]) -> list[TreeError]:
    """Every error of a tree file (an empty list when it is valid)."""
    return sorted(set(_Validator().run(str(path))[1]))


def known_task_ids() -> set[str] | None:
    """Registered task ids, or None when the task registry is not importable."""
    return _lazy_names("acfbt.tasks.registry", "task_ids")


def known_estimators() -> set[str] | None:
    """Registered estimator names, or None when the perception registry is not importable."""
    return _lazy_names("acfbt.perception.estimators", "estimator_names")


def _option_choices(estimator: str) -> dict[str, tuple[str, ...]]:
    """The fixed-choice options of a built-in estimator (none when unknown)."""
    try:
        from acfbt.perception.estimators import BUILTIN_OPTION_CHOICES
    except ImportError:
        return {}
    return BUILTIN_OPTION_CHOICES.get(estimator, {})


def _lazy_names(module: str, function: str) -> set[str] | None:
    try:
        mod = importlib.import_module(module)
    except ImportError:
        return None
    fn = getattr(mod, function, None)
    return None if fn is None else set(fn())


LIBRARY_DIR = Path(__file__).parent / "library"
"""The tree library (``acfbt/trees/library``): its files are includable from anywhere."""
LIBRARY_PREFIX = "acfbt:"
"""An include naming a library file: ``include: [acfbt:common.yaml]``."""


@dataclass
class _SubtreeDef:
    name: str
    node: YNode
    params: dict[str, str]
    param_nodes: dict[str, YNode]
    tree: YNode | None
    defaults: dict[str, YNode] = field(default_factory=dict)  # literal values of optional params


@dataclass
class _Ctx:
    """The state of one blackboard scope while it is being expanded."""

    scope: Scope
    params: set[str] = field(default_factory=set)
    unbound: set[str] = field(default_factory=set)  # params whose value is unknown (generic check)
    subst: dict[str, YNode] = field(default_factory=dict)  # params bound to a literal
    readable: set[str] = field(default_factory=set)  # keys written before the tree starts
    known: dict[str, Any] = field(default_factory=dict)  # their initial values (types)
    stack: tuple[str, ...] = ()
    writes: set[str] = field(default_factory=set)
    reads: list[tuple[str, YNode, bool]] = field(default_factory=list)  # key, where, written before
    calls: dict[str, int] = field(default_factory=dict)
    subtree: str | None = None

    def read(self, key: str, where: YNode) -> None:
        """Note a read of ``key`` at ``where``, and whether something wrote it before."""
        self.reads.append((key, where, key in self.writes))


class _Validator:
    def __init__(self) -> None:
        self.errors: list[TreeError] = []
        self.subtrees: dict[str, _SubtreeDef] = {}
        self.loaded: set[Path] = set()
        self.skills: dict[str, SkillEntry] = leaf_nodes()

    # --- files -----------------------------------------------------------------------------
    def run(self, path: str) -> tuple[TreeSpec | None, list[TreeError]]:
        top = self._parse_file(path, path)
        if top is None:
            return None, self.errors
        self.loaded.add(Path(path).resolve())
        self._file_body(top, path, (Path(path).resolve(),), main=True)
        spec = self._main(top, path)
        for name in sorted(self.subtrees):  # every subtree on its own, called or not
            self._generic_subtree(self.subtrees[name])
        return spec, self.errors

    def _parse_file(self, path: str, display: str) -> YNode | None:
        try:
            size = Path(path).stat().st_size
            if size > MAX_FILE_BYTES:  # refused before reading: no parse of a huge file
                self.errors.append(
                    TreeError(
                        display, 1, 1,
                        f"file too large: {size / 1e6:.1f} MB (a tree file may be at most "
                        f"{MAX_FILE_BYTES / 1e6:.0f} MB; split it with `include:`)",
                    )
                )  # fmt: skip
                return None
            text = Path(path).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            self.errors.append(TreeError(display, 1, 1, f"cannot read file: {exc}"))
            return None
        try:
            top = parse_yaml(text, display)
        except YamlLoadError as exc:
            self.errors.extend(exc.errors)
            return None
        if not top.is_map:
            self.errors.append(top.error("a tree file must be a mapping with keys such as 'tree:'"))
            return None
        return top

    def _file_body(self, top: YNode, display: str, stack: tuple[Path, ...], main: bool) -> None:
        """Top-level keys, includes and subtree definitions of one file."""
        for key, key_node in top.keys.items():
            if key not in TOP_KEYS:
                self.errors.append(
                    key_node.error(f"unknown top-level key {key!r}{suggest(key, TOP_KEYS)}")
                )
        if "include" in top.value:
            self._includes(top.value["include"], display, stack)
        if "subtrees" in top.value:
            self._subtree_defs(top.value["subtrees"])

    def _includes(self, node: YNode, display: str, stack: tuple[Path, ...]) -> None:
        entries = node.value if node.is_list else [node]
        folder = stack[-1].parent
        for entry in entries:
            rel = entry.value
            if not isinstance(rel, str) or not rel:
                self.errors.append(
                    entry.error(
                        "an include is a relative path to a YAML file, or acfbt:NAME.yaml for "
                        "a file of the tree library (acfbt:common.yaml)"
                    )
                )
                continue
            base = folder
            if rel.startswith(LIBRARY_PREFIX):  # the tree library's own files
                base, rel = LIBRARY_DIR, rel[len(LIBRARY_PREFIX) :]
            if os.path.isabs(rel) or rel.startswith("~"):
                self.errors.append(entry.error(f"include path {rel!r} must be relative"))
                continue
            target = (base / rel).resolve()
            if not target.is_relative_to(base.resolve()):
                where = (
                    "the tree library"
                    if base is LIBRARY_DIR
                    else "the folder of the including file"
                )
                self.errors.append(entry.error(f"include path {rel!r} leaves {where}"))
                continue
            if target in stack:
                cycle = " -> ".join(p.name for p in (*stack[stack.index(target) :], target))
                self.errors.append(entry.error(f"include cycle: {cycle}"))
                continue
            if not target.is_file():
                self.errors.append(entry.error(f"included file {entry.value!r} not found"))
                continue
            if target in self.loaded:
                continue
            self.loaded.add(target)
            sub_display = (
                str(target)
                if base is LIBRARY_DIR
                else os.path.normpath(os.path.join(os.path.dirname(display), rel))
            )
            top = self._parse_file(str(target), sub_display)
            if top is not None:
                self._file_body(top, sub_display, (*stack, target), main=False)

    def _subtree_defs(self, node: YNode) -> None:
        if not node.is_map:
            self.errors.append(
                node.error("'subtrees' must be a mapping of subtree name to definition")
            )
            return
        for name, body in node.value.items():
            key_node = node.key_node(name)
            if not KEY_PATTERN.match(name):
                self.errors.append(key_node.error(f"subtree name {name!r} must be an identifier"))
                continue
            if name in self.subtrees:
                first = self.subtrees[name].node
                self.errors.append(
                    key_node.error(
                        f"subtree {name!r} is defined twice (first at {first.file}:{first.line})"
                    )
                )
                continue
            if not body.is_map:
                self.errors.append(body.error(f"subtree {name!r} must be a mapping with 'tree:'"))
                continue
            for key, k_node in body.keys.items():
                if key not in SUBTREE_KEYS:
                    self.errors.append(
                        k_node.error(f"unknown subtree key {key!r}{suggest(key, SUBTREE_KEYS)}")
                    )
            params, param_nodes, defaults = self._param_decls(name, body.value.get("params"))
            tree = body.value.get("tree")
            if tree is None:
                self.errors.append(key_node.error(f"subtree {name!r} has no 'tree:'"))
            self.subtrees[name] = _SubtreeDef(name, key_node, params, param_nodes, tree, defaults)

    def _param_decls(
        self, name: str, node: YNode | None
    ) -> tuple[dict[str, str], dict[str, YNode], dict[str, YNode]]:
        """Parameter types, where each is declared, and the defaults of optional ones
        (``p: type``, or ``p: {type: type, default: value}``)."""
        params: dict[str, str] = {}
        nodes: dict[str, YNode] = {}
        defaults: dict[str, YNode] = {}
        if node is None or node.value is None:
            return params, nodes, defaults
        if not node.is_map:
            self.errors.append(node.error(f"'params' of subtree {name!r} must map names to types"))
            return params, nodes, defaults
        for p, t in node.value.items():
            if not KEY_PATTERN.match(p):
                self.errors.append(
                    node.key_node(p).error(f"parameter name {p!r} must be an identifier")
                )
                continue
            default = None
            if t.is_map:
                for key in t.value:
                    if key not in ("type", "default"):
                        self.errors.append(
                            t.key_node(key).error(
                                f"unknown key {key!r} in parameter {p!r}{suggest(key, ('type', 'default'))}"
                                " (a parameter is `name: type` or `name: {type: T, default: V}`)"
                            )
                        )
                if "type" not in t.value:
                    self.errors.append(t.error(f"parameter {p!r} needs a 'type'"))
                    continue
                default = t.value.get("default")
                t = t.value["type"]
            if t.value not in PARAM_TYPES:
                self.errors.append(
                    t.error(
                        f"unknown parameter type {t.value!r} for {p!r}{suggest(str(t.value), PARAM_TYPES)}"
                        f" (types: {', '.join(PARAM_TYPES)})"
                    )
                )
                continue
            if default is not None:
                if ref_key(default.value) is not None or not literal_matches(
                    t.value, default.value
                ):
                    self.errors.append(
                        default.error(
                            f"default of parameter {p!r} must be {_TYPE_NAMES[t.value]} literal"
                            f" (got {_short(default.plain())})"
                        )
                    )
                    continue
                defaults[p] = default
            params[p] = t.value
            nodes[p] = node.key_node(p)
        return params, nodes, defaults

    # --- main file ---------------------------------------------------------------------------
    def _main(self, top: YNode, path: str) -> TreeSpec | None:
        v = top.value
        name = v.get("name")
        if name is not None and not (isinstance(name.value, str) and name.value):
            self.errors.append(name.error("'name' must be a non-empty string"))
        description = v.get("description")
        blackboard = self._blackboard(v.get("blackboard"))
        task = self._task(v["task"], path) if "task" in v else None
        perception = self._perception(v["perception"]) if "perception" in v else PerceptionSpec()
        motion = self._motion(v["motion"]) if "motion" in v else MotionSpec()
        if "tree" not in v:
            if "subtrees" in v or "include" in v:
                return None  # a library of subtrees: validated, nothing to run
            self.errors.append(top.error("missing 'tree:' (the root node of the tree)"))
            return None
        ctx = _Ctx(scope=Scope(), readable=set(blackboard), known=dict(blackboard))
        root = self._node(v["tree"], ctx)
        self._check_reads(ctx)
        if root is None:
            return None
        tree_name = (
            name.value if name is not None and isinstance(name.value, str) else Path(path).stem
        )
        if "name" not in _node_fields(v["tree"]):
            root.name = tree_name  # the root is named after the tree unless it has its own name
        return TreeSpec(
            name=tree_name,
            file=path,
            root=root,
            task=task,
            perception=perception or PerceptionSpec(),
            motion=motion,
            blackboard=blackboard,
            subtrees=tuple(sorted(self.subtrees)),
            description=str(description.value) if description is not None else "",
        )

    def _blackboard(self, node: YNode | None) -> dict[str, Any]:
        if node is None or node.value is None:
            return {}
        if not node.is_map:
            self.errors.append(node.error("'blackboard' must map keys to initial values"))
            return {}
        out = {}
        for key, value in node.value.items():
            if not KEY_PATTERN.match(key):
                self.errors.append(
                    node.key_node(key).error(f"blackboard key {key!r} must be an identifier")
                )
                continue
            out[key] = value.plain()
        return out

    def _task(self, node: YNode, path: str) -> TaskSpec | None:
        """``task: ID``, ``task: {id: ID, <options>}``, or an inline task (``scene:`` and
        ``goal:``, with options beside them)."""
        from acfbt.tasks.taskfile import TASK_OPTIONS, check_options, parse_task
        from acfbt.tasks.taskfile import TOP_KEYS as TASK_KEYS

        id_node, options = node, {}
        if node.is_map and ("scene" in node.value or "goal" in node.value):
            body = {k: n for k, n in node.value.items() if k not in TASK_OPTIONS}
            rest = {k: n for k, n in node.value.items() if k in TASK_OPTIONS}
            check_options(YNode(rest, node.file, node.line, node.col, node.keys), self.errors)
            default_id = f"{Path(path).stem}-task"
            inline = YNode(body, node.file, node.line, node.col, node.keys)
            definition = parse_task(
                inline, self.errors, base_dir=Path(path).parent, default_id=default_id, source=path
            )
            if definition is None:
                return None
            return TaskSpec(definition.id, {k: n.plain() for k, n in rest.items()}, definition)
        if node.is_map:
            if "id" not in node.value:
                self.errors.append(
                    node.error(
                        "'task' needs an 'id' (a registered task id), or 'scene' and 'goal' "
                        f"(an inline task; keys: {', '.join(TASK_KEYS)})"
                    )
                )
                return None
            id_node = node.value["id"]
            check_options(node, self.errors)
            options = {k: n.plain() for k, n in node.value.items() if k != "id"}
        if not isinstance(id_node.value, str) or not id_node.value:
            self.errors.append(id_node.error("'task' must be a task id or a mapping with 'id'"))
            return None
        known = known_task_ids()
        if known is not None and id_node.value not in known:
            self.errors.append(
                id_node.error(f"unknown task {id_node.value!r}{suggest(id_node.value, known)}")
            )
        return TaskSpec(id=id_node.value, options=options)

    def _motion(self, node: YNode) -> MotionSpec:
        """``motion: {velocity_scaling: V, acceleration_scaling: A, ik_restarts: N}``: each
        scaling in (0, 1], the restarts a whole number >= 1."""
        keys = tuple(MotionSpec.__dataclass_fields__)
        if not node.is_map:
            self.errors.append(
                node.error(f"'motion' must be a mapping with any of {', '.join(keys)}")
            )
            return MotionSpec()
        values = {}
        for key, value in node.value.items():
            if key not in keys:
                self.errors.append(
                    node.key_node(key).error(f"unknown 'motion' key {key!r}{suggest(key, keys)}")
                )
                continue
            number = value.value
            if key == "ik_restarts":
                if isinstance(number, bool) or not isinstance(number, int) or number < 1:
                    self.errors.append(
                        value.error(
                            f"'ik_restarts' must be a whole number >= 1 (random IK restarts "
                            f"per query), got {number!r}"
                        )
                    )
                    continue
                values[key] = number
                continue
            if (
                isinstance(number, bool)
                or not isinstance(number, int | float)
                or not 0 < number <= 1
            ):
                self.errors.append(
                    value.error(
                        f"'{key}' must be a number in (0, 1] (a fraction of the Panda's "
                        f"datasheet joint limits), got {number!r}"
                    )
                )
                continue
            values[key] = float(number)
        return MotionSpec(**values)

    def _perception(self, node: YNode) -> PerceptionSpec | None:
        name_node, options = node, {}
        if node.is_map:
            if "name" not in node.value:
                self.errors.append(node.error("'perception' needs a 'name' (an estimator name)"))
                return None
            name_node = node.value["name"]
            options = {k: n.plain() for k, n in node.value.items() if k != "name"}
        if not isinstance(name_node.value, str) or not name_node.value:
            self.errors.append(
                name_node.error("'perception' must be an estimator name or a mapping with 'name'")
            )
            return None
        known = known_estimators()
        if known is not None and name_node.value not in known:
            self.errors.append(
                name_node.error(
                    f"unknown estimator {name_node.value!r}{suggest(name_node.value, known)}"
                )
            )
        choices = _option_choices(name_node.value)
        for key, allowed in choices.items():
            if key in options and options[key] not in allowed:
                self.errors.append(
                    node.value[key].error(
                        f"{name_node.value} option {key!r} is {options[key]!r}; expected one "
                        f"of: {', '.join(allowed)}"
                    )
                )
        return PerceptionSpec(name=name_node.value, options=options)

    # --- nodes ------------------------------------------------------------------------------
    def _node(self, y: YNode, ctx: _Ctx) -> NodeSpec | None:
        if not y.is_map or not y.value:
            self.errors.append(y.error(f"expected a node: {NODE_HINT}"))
            return None
        if "call" in y.value:
            return self._call(y, ctx)
        types = [k for k in y.value if k != "name"]
        if not types:
            expected = ", ".join((*BUILTIN_NODES, *sorted(self.skills)))
            self.errors.append(
                y.error(
                    "'name' is only a display name: a node needs a type key beside it "
                    f"(one of: {expected}); e.g. '- {{name: pick, grasp: {{...}}}}'"
                )
            )
            return None
        if len(types) != 1:
            what = ", ".join(repr(k) for k in types)
            self.errors.append(y.error(f"a node has exactly one type key, got {what}; {NODE_HINT}"))
            return None
        kind = types[0]
        key_node, value = y.key_node(kind), y.value[kind]
        display = self._display_name(y.value.get("name"), kind)
        if kind in COMPOSITES:
            return self._composite(kind, key_node, value, ctx, display)
        if kind in DECORATOR_OPTIONS:
            return self._decorator(kind, key_node, value, ctx, display)
        if kind == "set":
            return self._set(key_node, value, ctx, display)
        if kind == "guard":
            return self._guard(key_node, value, ctx, display)
        entry = self.skills.get(kind)
        if entry is None:
            broken = broken_leaves().get(kind)
            if broken is not None:
                self.errors.append(
                    key_node.error(f"node {kind!r} comes from a plugin that is broken: {broken}")
                )
                return None
            known = (*BUILTIN_NODES, *self.skills)
            hint = suggest(kind, known) or (
                " (if a plugin provides it, install its package: 'acfbt skills' lists the"
                " skills and conditions installed)"
            )
            self.errors.append(key_node.error(f"unknown node {kind!r}{hint}"))
            return None
        return self._skill(entry, key_node, value, ctx, display)

    def _display_name(self, node: YNode | None, default: str) -> str:
        if node is None:
            return default
        if not isinstance(node.value, str) or not node.value.strip():
            self.errors.append(node.error("'name' must be a non-empty string"))
            return default
        if "/" in node.value:
            self.errors.append(node.error("'name' must not contain '/' (it separates node paths)"))
            return default
        return node.value

    def _options(
        self, kind: str, key_node: YNode, mapping: YNode, options: tuple[Option, ...], ctx: _Ctx
    ) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for opt in options:
            node = mapping.value.get(opt.name)
            if node is None:
                if opt.required:
                    self.errors.append(key_node.error(f"{kind!r} needs {opt.name!r} ({opt.doc})"))
                else:
                    out[opt.name] = opt.default
                continue
            node = self._subst(node, ctx)
            if self._is_unbound_ref(node, ctx):
                out[opt.name] = opt.default
                continue
            key = ref_key(node.value)
            kind_decl = NODE_KINDS.get(ALIASES.get(kind, kind))
            if key is not None and kind_decl is not None and kind_decl.attribute(opt.name):
                # a port: read when the node starts; checked now against a known initial value
                ctx.read(key, node)
                if key in ctx.known:
                    problem = opt.check(ctx.known[key])
                    if problem:
                        self.errors.append(
                            node.error(
                                f"{kind}: {problem}, the initial value of blackboard entry {key!r}"
                            )
                        )
                out[opt.name] = node.value
                continue
            problem = opt.check(node.value)
            if problem:
                self.errors.append(node.error(f"{kind}: {problem}"))
            out[opt.name] = node.value
        return out

    def _unknown_keys(self, kind: str, mapping: YNode, allowed: tuple[str, ...]) -> None:
        for key, k_node in mapping.keys.items():
            if key not in allowed:
                self.errors.append(
                    k_node.error(f"unknown option {key!r} for {kind!r}{suggest(key, allowed)}")
                )

    def _composite(
        self, kind: str, key_node: YNode, value: YNode, ctx: _Ctx, display: str
    ) -> NodeSpec | None:
        canonical = ALIASES.get(kind, kind)
        options: dict[str, Any] = {}
        if value.is_list:
            children_node = value
            opts = COMPOSITE_OPTIONS[canonical]
            options = {o.name: o.default for o in opts}
        elif value.is_map:
            allowed = ("children", "name", *(o.name for o in COMPOSITE_OPTIONS[canonical]))
            if canonical == "parallel":
                allowed = (*allowed, "policy")
            self._unknown_keys(kind, value, allowed)
            options = self._options(kind, key_node, value, COMPOSITE_OPTIONS[canonical], ctx)
            display = self._display_name(value.value.get("name"), display)
            if canonical == "parallel":
                options["policy"] = self._policy(value.value.get("policy"))
            children_node = value.value.get("children")
            if children_node is None:
                self.errors.append(key_node.error(f"{kind!r} needs 'children' (a list of nodes)"))
                return None
            if not children_node.is_list:
                self.errors.append(
                    children_node.error(f"'children' of {kind!r} must be a list of nodes")
                )
                return None
        else:
            self.errors.append(
                value.error(f"{kind!r} takes a list of children or a mapping with 'children'")
            )
            return None
        if canonical == "parallel":
            options.setdefault("policy", "all")
        if not children_node.value:
            self.errors.append(children_node.error(f"{kind!r} needs at least one child"))
            return None
        children = [self._node(c, ctx) for c in children_node.value]
        if any(c is None for c in children):
            return None
        return NodeSpec(
            kind=canonical,
            name=display,
            children=children,
            options=options,
            scope=ctx.scope,
            file=key_node.file,
            line=key_node.line,
        )

    def _policy(self, node: YNode | None) -> str:
        if node is None:
            return "all"
        if node.value not in PARALLEL_POLICIES:
            self.errors.append(
                node.error(f"parallel policy must be 'all' or 'one', got {node.value!r}")
            )
            return "all"
        return node.value

    def _decorator(
        self, kind: str, key_node: YNode, value: YNode, ctx: _Ctx, display: str
    ) -> NodeSpec | None:
        opts = DECORATOR_OPTIONS[kind]
        if not value.is_map:
            example = ", ".join(f"{o.name}: ..." for o in opts)
            self.errors.append(
                value.error(
                    f"{kind!r} takes a mapping {{{example + ', ' if example else ''}child: ...}}"
                )
            )
            return None
        if not opts and "child" not in value.value and value.value:
            # a decorator without options takes its child directly: `inverter: {wait: {}}`
            options: dict[str, Any] = {}
            child_node = value
        else:
            self._unknown_keys(kind, value, ("child", "name", *(o.name for o in opts)))
            options = self._options(kind, key_node, value, opts, ctx)
            display = self._display_name(value.value.get("name"), display)
            child_node = value.value.get("child")
            if child_node is None:
                self.errors.append(key_node.error(f"{kind!r} needs 'child' (one node)"))
                return None
            one_of = NODE_KINDS[kind].exactly_one
            if one_of and sum(value.value.get(o) is not None for o in one_of) != 1:
                names = " or ".join(repr(o) for o in one_of)
                self.errors.append(key_node.error(f"{kind!r} needs exactly one of {names}"))
        child = self._node(child_node, ctx)
        if child is None:
            return None
        return NodeSpec(
            kind=kind,
            name=display,
            children=[child],
            options=options,
            scope=ctx.scope,
            file=key_node.file,
            line=key_node.line,
        )

    def _guard(self, key_node: YNode, value: YNode, ctx: _Ctx, display: str) -> NodeSpec | None:
        """``guard: {condition: NODE, child: NODE}``: the condition is made of conditions only
        (it must answer in the tick), ticked before the child every tick."""
        if not value.is_map:
            self.errors.append(value.error("'guard' takes a mapping {condition: ..., child: ...}"))
            return None
        self._unknown_keys("guard", value, ("condition", "child", "name"))
        display = self._display_name(value.value.get("name"), display)
        missing = [k for k in ("condition", "child") if value.value.get(k) is None]
        if missing:
            self.errors.append(
                key_node.error(
                    f"'guard' needs {' and '.join(repr(k) for k in missing)}: "
                    "guard: {condition: {holding: {}}, child: {...}}"
                )
            )
            return None
        condition = self._node(value.value["condition"], ctx)
        child = self._node(value.value["child"], ctx)
        if condition is None or child is None:
            return None
        not_conditions = [
            n for n in condition.walk() if n.kind in ("skill", "set", "call") and not (
                n.skill is not None and is_condition(n.skill.cls)
            )
        ]  # fmt: skip
        if not_conditions:
            what = not_conditions[0]
            kind = what.skill.name if what.skill is not None else what.kind
            self.errors.append(
                value.key_node("condition").error(
                    f"'guard' condition must be made of conditions ({', '.join(self._condition_names())}),"
                    f" which answer in one tick; got {kind!r}"
                )
            )
            return None
        return NodeSpec(
            kind="guard", name=display, children=[condition, child],
            scope=ctx.scope, file=key_node.file, line=key_node.line,
        )  # fmt: skip

    def _condition_names(self) -> list[str]:
        return sorted(n for n, e in self.skills.items() if is_condition(e.cls))

    def _set(self, key_node: YNode, value: YNode, ctx: _Ctx, display: str) -> NodeSpec | None:
        """``set: {key: KEY, value: V}``: V a literal, or ``"{other}"`` copied from there."""
        if not value.is_map:
            self.errors.append(value.error("'set' takes a mapping {key: KEY, value: ...}"))
            return None
        self._unknown_keys("set", value, ("key", "value", "name"))
        display = self._display_name(value.value.get("name"), display)
        key, val = value.value.get("key"), value.value.get("value")
        if key is None or val is None:
            missing = "'key'" if key is None else "'value'"
            self.errors.append(
                key_node.error(f"'set' needs {missing}: set: {{key: KEY, value: ...}}")
            )
            return None
        if not isinstance(key.value, str) or not KEY_PATTERN.match(key.value):
            self.errors.append(
                key.error(f"'set' key must be a plain name such as 'phase', got {key.value!r}")
            )
            return None
        val = self._subst(val, ctx)
        source = ref_key(val.value)
        if source is not None:
            ctx.read(source, val)
        else:
            ctx.known[key.value] = val.plain()  # a port reading it is type-checked against it
        ctx.writes.add(key.value)
        return NodeSpec(
            kind="set", name=display, options={"key": key.value, "value": val.plain()},
            scope=ctx.scope, file=key_node.file, line=key_node.line,
        )  # fmt: skip

    # --- skills -----------------------------------------------------------------------------
    def _skill(
        self, entry: SkillEntry, key_node: YNode, value: YNode, ctx: _Ctx, display: str
    ) -> NodeSpec | None:
        if value.value is None:
            value = YNode({}, value.file, value.line, value.col)
        if not value.is_map:
            self.errors.append(
                value.error(
                    f"parameters of skill {entry.name!r} must be a mapping (use {{}} for none)"
                )
            )
            return None
        display = self._display_name(value.value.get("name"), display)
        fields = {k: self._subst(n, ctx) for k, n in value.value.items() if k != "name"}
        raw = {k: n.plain() for k, n in fields.items()}
        ports = {  # a subtree's own parameters are checked at each call, bound
            k: key for k, key in _ports(entry.cls.Params, raw).items() if key not in ctx.unbound
        }
        checked = dict(raw)
        for alias, key in ports.items():  # type-checked against what the entry is known to hold
            if key in ctx.known:
                checked[alias] = ctx.known[key]
            else:
                del checked[alias]  # written while the tree runs: checked at the tick
        try:
            params = entry.cls.Params.model_validate(checked)
            params = params.model_copy(
                update=_by_name(entry.cls.Params, {k: raw[k] for k in ports})
            )
        except ValidationError as exc:
            if _only_deferred(exc, deferred=set(ports) - set(checked)):
                params = entry.cls.Params.model_construct(**_by_name(entry.cls.Params, raw))
            else:
                self._pydantic_errors(entry, key_node, value, fields, exc, ctx, ports)
                # what it would write still counts, so one bad parameter is not reported twice
                for name in entry.cls.output_fields:
                    info = entry.cls.Params.model_fields.get(name)
                    written = raw.get(info.alias or name) if info is not None else None
                    if isinstance(written, str) and KEY_PATTERN.match(written):
                        ctx.writes.add(written)
                return None
        except Exception as exc:  # a plugin's validator raising something else
            self.errors.append(key_node.error(f"skill {entry.name!r}: invalid parameters: {exc}"))
            return None
        try:
            inputs = entry.cls.input_keys(params)
            outputs = entry.cls.output_keys(params)
        except Exception as exc:
            self.errors.append(
                key_node.error(f"skill {entry.name!r}: cannot list its ports: {exc}")
            )
            return None
        for key in inputs:
            ctx.read(key, self._field_with(fields, f"{{{key}}}", key_node))
        for key in outputs:
            if not isinstance(key, str) or not KEY_PATTERN.match(key):
                where = self._field_with(fields, key, key_node)
                self.errors.append(
                    where.error(
                        f"skill {entry.name!r} writes {key!r}: an output key is a plain name such as 'receiver'"
                    )
                )
                continue
            ctx.writes.add(key)
        return NodeSpec(
            kind="skill",
            name=display,
            skill=entry,
            params=params,
            scope=ctx.scope,
            file=key_node.file,
            line=key_node.line,
        )

    def _output_writers(self, name: str) -> list[str]:
        """Skills with an output parameter spelled ``name`` in YAML (``select``'s ``as``)."""
        writers = []
        for skill, entry in sorted(self.skills.items()):
            fields = entry.cls.Params.model_fields
            outputs = getattr(entry.cls, "output_fields", ())
            if any((fields[f].alias or f) == name for f in outputs if f in fields):
                writers.append(skill)
        return writers

    @staticmethod
    def _field_with(fields: dict[str, YNode], value: Any, default: YNode) -> YNode:
        for node in fields.values():
            if node.value == value:
                return node
        return default

    def _pydantic_errors(
        self,
        entry: SkillEntry,
        key_node: YNode,
        mapping: YNode,
        fields: dict[str, YNode],
        exc: ValidationError,
        ctx: _Ctx,
        ports: dict[str, str] | None = None,
    ) -> None:
        model = entry.cls.Params
        names = [f.alias or n for n, f in model.model_fields.items()]
        grouped: dict[tuple[int, int, str], list[str]] = {}
        located: dict[tuple[int, int, str], YNode] = {}
        for err in exc.errors():
            loc = err.get("loc", ())
            field_name = str(loc[0]) if loc else ""
            etype = err.get("type", "")
            kind = "condition" if is_condition(entry.cls) else "skill"
            if etype == "extra_forbidden":
                node = mapping.key_node(field_name)
                writers = self._output_writers(field_name) if kind == "condition" else []
                if writers:  # a condition asked for what only a skill's output gives
                    msg = (
                        f"condition {entry.name!r} writes no blackboard entry: it answers "
                        f"SUCCESS or FAILURE in the tick it is ticked; {field_name!r} is an "
                        f"output of {', '.join(repr(w) for w in writers[:3])} (e.g. "
                        f"'{writers[0]}: {{..., {field_name}: KEY}}'), so name the object with "
                        f"that skill and check it with {entry.name!r} after"
                    )
                else:
                    msg = (
                        f"unknown parameter {field_name!r} for {kind} {entry.name!r}"
                        f"{suggest(field_name, names)} (parameters: {', '.join(names) or 'none'})"
                    )
            elif etype == "missing" and len(loc) == 1:
                node = key_node
                msg = f"missing required parameter {field_name!r} for {kind} {entry.name!r}"
            else:
                node = (
                    _follow(fields.get(field_name), loc[1:]) if field_name in fields else key_node
                )
                if self._is_unbound_ref(node, ctx):
                    continue  # a subtree parameter not known yet; checked at each call
                detail = err.get("msg", "invalid value")
                if (
                    etype == "string_pattern_mismatch"
                    and (err.get("ctx") or {}).get("pattern") == REF_PATTERN.pattern
                ):
                    detail = 'must be a blackboard reference such as "{receiver}"'
                where = f" parameter {field_name!r}" if field_name else ""
                got = _short(err.get("input"))
                key = (ports or {}).get(field_name)
                if key is not None:  # a port checked against the entry's initial value
                    got = f"{got}, the initial value of blackboard entry {key!r}"
                msg = f"{kind} {entry.name!r}{where}: {detail} (got {got})"
                value = err.get("input")
                inner = (
                    next(iter(value), None) if isinstance(value, dict) and len(value) == 1 else None
                )
                if inner in self.skills and is_condition(self.skills[inner].cls):
                    msg = (
                        f"{kind} {entry.name!r}{where}: {inner!r} is a condition, which answers "
                        f"SUCCESS or FAILURE and gives no value; the parameter takes a value or a "
                        f'blackboard reference such as "{{target}}" written by a skill\'s output '
                        f"('select: {{..., as: target}}'); to check {inner!r} first, put it "
                        f"before {entry.name!r} in a sequence"
                    )
            k = (node.line, node.col, node.file)
            located[k] = node
            grouped.setdefault(k, [])
            if msg not in grouped[k]:
                grouped[k].append(msg)
        for k, msgs in grouped.items():
            self.errors.append(located[k].error("; or ".join(msgs) if len(msgs) > 1 else msgs[0]))

    # --- subtrees ---------------------------------------------------------------------------
    def _subst(self, node: YNode, ctx: _Ctx) -> YNode:
        """``node`` with subtree parameters bound to literals substituted (deeply)."""
        if not ctx.subst:
            return node
        if isinstance(node.value, str):
            key = ref_key(node.value)
            return ctx.subst.get(key, node) if key is not None else node
        if node.is_map:
            return YNode(
                {k: self._subst(v, ctx) for k, v in node.value.items()},
                node.file,
                node.line,
                node.col,
                node.keys,
            )
        if node.is_list:
            return YNode([self._subst(v, ctx) for v in node.value], node.file, node.line, node.col)
        return node

    @staticmethod
    def _is_unbound_ref(node: YNode, ctx: _Ctx) -> bool:
        key = ref_key(node.value)
        return key is not None and key in ctx.unbound

    def _call(self, y: YNode, ctx: _Ctx) -> NodeSpec | None:
        self._unknown_keys("call", y, ("call", "with", "name"))
        call_node = y.value["call"]
        display_default = call_node.value if isinstance(call_node.value, str) else "call"
        display = self._display_name(y.value.get("name"), display_default)
        name = call_node.value
        if not isinstance(name, str):
            self.errors.append(call_node.error("'call' takes the name of a subtree"))
            return None
        sub = self.subtrees.get(name)
        if sub is None:
            known = sorted(self.subtrees)
            self.errors.append(
                call_node.error(
                    f"unknown subtree {name!r}{suggest(name, known)}"
                    f" (subtrees: {', '.join(known) or 'none'})"
                )
            )
            return None
        if name in ctx.stack:
            cycle = " -> ".join((*ctx.stack[ctx.stack.index(name) :], name))
            self.errors.append(call_node.error(f"subtree cycle: {cycle}"))
            return None
        with_node = y.value.get("with")
        bindings_in: dict[str, YNode] = {}
        if with_node is not None and with_node.value is not None:
            if not with_node.is_map:
                self.errors.append(with_node.error("'with' maps subtree parameters to values"))
                return None
            bindings_in = dict(with_node.value)
        ok = True
        for p in bindings_in:
            if p not in sub.params:
                ok = False
                self.errors.append(
                    with_node.key_node(p).error(
                        f"unknown parameter {p!r} for subtree {name!r}{suggest(p, sub.params)}"
                        f" (parameters: {', '.join(sub.params) or 'none'})"
                    )
                )
        for p in sub.params:
            if p not in bindings_in and p in sub.defaults:
                bindings_in[p] = sub.defaults[p]
            elif p not in bindings_in:
                ok = False
                self.errors.append(
                    y.key_node("call").error(
                        f"missing parameter {p!r} for subtree {name!r} (pass it with 'with:')"
                    )
                )
        index = ctx.calls.get(name, 0)
        ctx.calls[name] = index + 1
        child = _Ctx(
            scope=Scope(prefix=f"{ctx.scope.prefix}{name}[{index}]/"),
            params=set(sub.params),
            stack=(*ctx.stack, name),
            subtree=name,
        )
        remaps: list[tuple[str, str, str, YNode]] = []  # (param, caller key, full key, node)
        bindings: dict[str, Any] = {}
        for p, raw in bindings_in.items():
            if p not in sub.params:
                continue
            v = self._subst(raw, ctx)
            key = ref_key(v.value)
            if key is not None:
                remaps.append((p, key, ctx.scope.full_key(key), v))
                bindings[p] = v.value
                if key in ctx.unbound:
                    child.unbound.add(p)
                continue
            if not literal_matches(sub.params[p], v.value):
                ok = False
                if sub.params[p] == "object":
                    hint = f'pass a reference such as "{{{p}}}"'
                else:
                    hint = f"got {_short(v.value)}"
                self.errors.append(
                    v.error(
                        f"parameter {p!r} of subtree {name!r} must be {_TYPE_NAMES[sub.params[p]]}: {hint}"
                    )
                )
                continue
            child.subst[p] = v
            bindings[p] = v.plain()
        child.scope = Scope(
            prefix=child.scope.prefix, remap=tuple((p, full) for p, _, full, _ in remaps)
        )
        if sub.tree is None:
            return None
        body = self._node(sub.tree, child)
        self._check_reads(child)
        for p, key, _, v in remaps:
            if p in child.writes:
                ctx.writes.add(key)
            else:
                ctx.read(key, v)
        if body is None or not ok:
            return None
        return NodeSpec(
            kind="call",
            name=display,
            children=[body],
            subtree=name,
            bindings=bindings,
            scope=ctx.scope,
            file=call_node.file,
            line=call_node.line,
        )

    def _generic_subtree(self, sub: _SubtreeDef) -> None:
        """Check a subtree on its own, with its parameters unknown (catches unused ones' errors)."""
        if sub.tree is None:
            return
        ctx = _Ctx(
            scope=Scope(prefix=f"/{sub.name}/"),
            params=set(sub.params),
            unbound=set(sub.params),
            stack=(sub.name,),
            subtree=sub.name,
        )
        self._node(sub.tree, ctx)
        self._check_reads(ctx)

    def _check_reads(self, ctx: _Ctx) -> None:
        known = ctx.writes | ctx.params | ctx.readable
        for key, node, written_before in ctx.reads:
            if key in ctx.params or key in ctx.readable or written_before:
                continue
            if key in ctx.writes:
                self.errors.append(
                    node.error(
                        f"'{{{key}}}' is read before any node writes it: the nodes that write "
                        f"{key!r} come later in the tree (move the reader after them, or give "
                        f"{key!r} an initial value under 'blackboard:')"
                    )
                )
                continue
            if ctx.subtree is not None:
                where = (
                    f"in subtree {ctx.subtree!r}: a subtree sees only its parameters and the entries"
                    " it writes; pass it with 'with:' and declare it in 'params:'"
                )
            else:
                where = "write it with a skill output (such as 'select: {..., as: KEY}') or under 'blackboard:'"
            self.errors.append(
                node.error(
                    f"'{{{key}}}' is read but nothing writes {key!r}{suggest(key, known)} ({where})"
                )
            )


_TYPE_NAMES = {
    "str": "a string",
    "int": "an integer",
    "float": "a number",
    "bool": "true or false",
    "object": "an object reference",
    "any": "any value",
}


def _ports(model: type, raw: dict[str, Any]) -> dict[str, str]:
    """Parameters written ``"{key}"`` in fields that do not take the text itself (a number,
    a flag, a list): ``{yaml key: blackboard key}``. These are ports, bound at the tick."""
    refs = {k: ref_key(v) for k, v in raw.items() if ref_key(v) is not None}
    if not refs:
        return {}
    try:
        model.model_validate(raw)
        return {}
    except ValidationError as exc:
        failing = {str(e["loc"][0]) for e in exc.errors() if e.get("loc")}
    except Exception:  # a plugin's validator raising something else: no ports
        return {}
    return {k: key for k, key in refs.items() if k in failing}


def _by_name(model: type, values: dict[str, Any]) -> dict[str, Any]:
    """``values`` keyed by YAML key (an alias where the field has one) keyed by field name."""
    names = {(info.alias or n): n for n, info in model.model_fields.items()}
    return {names.get(k, k): v for k, v in values.items()}


def _only_deferred(exc: ValidationError, deferred: set[str]) -> bool:
    """Whether every error comes from ports whose values only the tick will know: a missing
    required port, or a check of the whole model made without them."""
    errors = exc.errors()

    def deferred_error(e: dict[str, Any]) -> bool:
        loc = e.get("loc") or ()
        if not loc:
            return bool(deferred)
        return e.get("type") == "missing" and str(loc[0]) in deferred

    return bool(errors) and all(deferred_error(e) for e in errors)


def _node_fields(y: YNode) -> set[str]:
    """Keys of a node mapping and of its parameter mapping (where a ``name`` may be)."""
    keys = set(y.value) if y.is_map else set()
    for k in list(keys):
        inner = y.value[k]
        if k != "call" and inner.is_map:
            keys |= set(inner.value)
    return keys


def _follow(node: YNode | None, loc: tuple[Any, ...]) -> YNode:
    """The deepest YAML node along a pydantic error location."""
    assert node is not None
    for part in loc:
        if node.is_map and isinstance(part, str) and part in node.value:
            node = node.value[part]
        elif node.is_list and isinstance(part, int) and 0 <= part < len(node.value):
            node = node.value[part]
        else:
            break
    return node


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
