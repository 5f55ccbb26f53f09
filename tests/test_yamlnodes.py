"""The positioned YAML loader: libyaml and the pure-Python loader read the same values at the
same positions, and a document libyaml refuses gets the pure-Python loader's message."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from acfbt.core import yamlnodes
from acfbt.core.yamlnodes import YamlLoadError, YNode, parse_yaml

ROOT = Path(__file__).resolve().parents[1]
FILES = sorted(
    [*(ROOT / "acfbt" / "trees" / "library").glob("*.yaml"), *(ROOT / "acfbt").rglob("acf.yaml")]
)


def positioned(node: YNode):
    """The node's values with every position, keys' included."""
    if node.is_map:
        return (
            node.line,
            node.col,
            {
                k: ((node.keys[k].line, node.keys[k].col), positioned(v))
                for k, v in node.value.items()
            },
        )
    if node.is_list:
        return node.line, node.col, [positioned(v) for v in node.value]
    return node.line, node.col, node.value


@pytest.mark.skipif(yamlnodes.LOADER is yaml.SafeLoader, reason="PyYAML built without libyaml")
def test_libyaml_reads_every_library_file_as_the_pure_loader_does(monkeypatch):
    assert len(FILES) > 20
    fast = [positioned(parse_yaml(p.read_text(), str(p))) for p in FILES]
    monkeypatch.setattr(yamlnodes, "LOADER", yaml.SafeLoader)
    slow = [positioned(parse_yaml(p.read_text(), str(p))) for p in FILES]
    assert fast == slow


def test_a_syntax_error_says_what_was_found():
    with pytest.raises(YamlLoadError) as caught:
        parse_yaml("tree:\n  sequence:\n    - detect: {\n    - place: {}\n", "t.yaml")
    (error,) = caught.value.errors
    assert (error.line, error.col) == (4, 5)
    assert "but found '-'" in error.message, error.message


def test_merge_keys_and_duplicate_keys():
    text = "base: &b {x: 1}\nitem:\n  <<: *b\n  y: 2\n"
    assert parse_yaml(text, "m.yaml").plain() == {"base": {"x": 1}, "item": {"x": 1, "y": 2}}
    with pytest.raises(YamlLoadError, match=r"duplicate key 'a' \(first at line 1\)"):
        parse_yaml("a: 1\na: 2\n", "d.yaml")
