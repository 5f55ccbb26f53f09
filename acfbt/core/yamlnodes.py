"""A YAML loader that keeps positions: every value comes back as a ``YNode`` with its mark."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import yaml

from acfbt.core.located import TreeError


@dataclass(eq=False)
class YNode:
    """A YAML value with its file and 1-based position.

    ``value`` is a scalar, a ``list[YNode]`` or a ``dict[str, YNode]``; for mappings
    ``keys`` holds the key nodes (for errors about a key itself).
    """

    value: Any
    file: str
    line: int
    col: int
    keys: dict[str, YNode] = field(default_factory=dict)

    @property
    def is_map(self) -> bool:
        return isinstance(self.value, dict)

    @property
    def is_list(self) -> bool:
        return isinstance(self.value, list)

    def error(self, message: str) -> TreeError:
        return TreeError(self.file, self.line, self.col, message)

    def key_node(self, key: str) -> YNode:
        """The node of a mapping's key (its position), falling back to the mapping itself."""
        return self.keys.get(key, self)

    def plain(self) -> Any:
        """The value as plain Python data (marks dropped)."""
        if isinstance(self.value, dict):
            return {k: v.plain() for k, v in self.value.items()}
        if isinstance(self.value, list):
            return [v.plain() for v in self.value]
        return self.value


class YamlLoadError(Exception):
    """The text is not YAML this loader accepts; carries located errors."""

    def __init__(self, errors: list[TreeError]) -> None:
        self.errors = errors
        super().__init__("\n".join(map(str, errors)))


LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
"""libyaml's safe loader where PyYAML was built with it (parsing a library tree takes a
tenth of the time), else the pure-Python one; both keep the marks. A document libyaml
refuses is read again by the pure-Python loader, whose messages say what it found."""


def _mark(file: str, mark: yaml.Mark | None) -> tuple[int, int]:
    if mark is None:
        return 1, 1
    return mark.line + 1, mark.column + 1


MAX_DEPTH = 200
"""Deepest nesting of YAML mappings and lists a tree file may have (a behaviour tree 100
nodes deep); deeper is a located error before anything recursive reads the document."""


def check_depth(
    text: str, file: str, max_depth: int = MAX_DEPTH, loader_type: type = LOADER
) -> None:
    """``YamlLoadError`` at the first collection nested deeper than ``max_depth``. PyYAML's
        event parsers (libyaml's and the pure-Python one) are iterative, so this never exhausts
    the stack the composer would."""
    depth = 0
    for event in yaml.parse(text, Loader=loader_type):
        if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
            depth += 1
            if depth > max_depth:
                line, col = _mark(file, event.start_mark)
                raise YamlLoadError(
                    [TreeError(file, line, col, f"nested deeper than {max_depth} levels; "
                               "split the tree into subtrees (`subtrees:` and `call:`)")]
                )  # fmt: skip
        elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
            depth -= 1


def parse_yaml(text: str, file: str) -> YNode:
    """Parse one YAML document into ``YNode`` s; ``YamlLoadError`` on syntax errors,
    duplicate keys, non-string keys or nesting deeper than ``MAX_DEPTH``. An empty
    document is an empty mapping."""
    try:
        return _parse(text, file, LOADER)
    except YamlLoadError:
        if LOADER is yaml.SafeLoader:
            raise
        return _parse(text, file, yaml.SafeLoader)


def _parse(text: str, file: str, loader_type: type) -> YNode:
    loader = loader_type(text)
    try:
        check_depth(text, file, loader_type=loader_type)
        root = loader.get_single_node()
        if root is None:
            return YNode({}, file, 1, 1)
        errors: list[TreeError] = []
        node = _Converter(loader, file, errors).convert(root)
    except yaml.MarkedYAMLError as exc:
        line, col = _mark(file, exc.problem_mark or exc.context_mark)
        problem = exc.problem or "invalid YAML"
        context = f" ({exc.context})" if exc.context else ""
        raise YamlLoadError(
            [TreeError(file, line, col, f"YAML syntax error: {problem}{context}")]
        ) from None
    except yaml.YAMLError as exc:
        raise YamlLoadError([TreeError(file, 1, 1, f"YAML error: {exc}")]) from None
    finally:
        loader.dispose()
    if errors:
        raise YamlLoadError(errors)
    return node


MAX_NODES = 200_000
"""More YAML values than this (after alias expansion) is an error, not a hang."""


class _Converter:
    def __init__(self, loader: yaml.SafeLoader, file: str, errors: list[TreeError]) -> None:
        self.loader = loader
        self.file = file
        self.errors = errors
        self.count = 0
        self.active: set[int] = set()  # nodes being converted: a recursive alias is an error

    def convert(self, node: yaml.Node) -> YNode:
        line, col = _mark(self.file, node.start_mark)
        self.count += 1
        if self.count > MAX_NODES:
            raise YamlLoadError(
                [TreeError(self.file, line, col, f"document too large (over {MAX_NODES} values)")]
            )
        if id(node) in self.active:
            self.errors.append(TreeError(self.file, line, col, "recursive YAML alias"))
            return YNode(None, self.file, line, col)
        self.active.add(id(node))
        try:
            return self._convert(node, line, col)
        finally:
            self.active.discard(id(node))

    def _convert(self, node: yaml.Node, line: int, col: int) -> YNode:
        file, errors = self.file, self.errors
        if isinstance(node, yaml.MappingNode):
            self.loader.flatten_mapping(node)  # resolves "<<" merge keys
            values: dict[str, YNode] = {}
            keys: dict[str, YNode] = {}
            for key_node, value_node in node.value:
                key = self.convert(key_node)
                if not isinstance(key.value, str):
                    errors.append(key.error(f"mapping keys must be strings, got {key.value!r}"))
                    continue
                if key.value in values:
                    first = keys[key.value]
                    errors.append(
                        key.error(f"duplicate key {key.value!r} (first at line {first.line})")
                    )
                    continue
                keys[key.value] = key
                values[key.value] = self.convert(value_node)
            return YNode(values, file, line, col, keys)
        if isinstance(node, yaml.SequenceNode):
            return YNode([self.convert(n) for n in node.value], file, line, col)
        try:
            value = self.loader.construct_object(node, deep=True)
        except yaml.constructor.ConstructorError as exc:
            errors.append(TreeError(file, line, col, f"YAML error: {exc.problem}"))
            value = None
        return YNode(value, file, line, col)
