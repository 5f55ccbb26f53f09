"""Drawing the library trees with the real skills: labels read as a tree author wrote them."""

from __future__ import annotations

from pathlib import Path

from acfbt.trees.loader import load_tree
from acfbt.trees.render import Shown, shown_statuses, to_dot

LIBRARY = Path(__file__).resolve().parents[1] / "acfbt" / "trees" / "library"


def test_labels_show_values_not_enum_reprs():
    dot = to_dot(load_tree(LIBRARY / "drink_serve.yaml"))
    assert "category: bowl" in dot and "part: stir" in dot
    assert "Category." not in dot and "PartClass." not in dot


def test_a_halted_run_keeps_what_each_node_last_did():
    records = [
        {"tick": 1, "nodes": [{"path": "t/a", "status": "FAILURE", "feedback": "no grasp"}]},
        {"tick": 2, "nodes": [{"path": "t/b", "status": "RUNNING", "feedback": "moving"}]},
        {"tick": 3, "event": "halt", "nodes": [
            {"path": "t/a", "status": "INVALID", "feedback": ""},
            {"path": "t/b", "status": "INVALID", "feedback": ""},
        ]},
    ]  # fmt: skip
    assert shown_statuses(records) == {
        "t/a": Shown("FAILURE", "no grasp"),
        "t/b": Shown("RUNNING", "moving"),
    }
