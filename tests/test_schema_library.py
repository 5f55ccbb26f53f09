"""The JSON Schema ``acfbt schema`` prints accepts every library tree (and refuses a typo)."""

from __future__ import annotations

from pathlib import Path

import jsonschema
import pytest
import yaml

from acfbt.trees.schema import tree_schema

LIBRARY = Path(__file__).resolve().parents[1] / "acfbt" / "trees" / "library"


@pytest.fixture(scope="module")
def validator():
    return jsonschema.Draft202012Validator(tree_schema())


@pytest.mark.parametrize("path", sorted(LIBRARY.glob("*.yaml")), ids=lambda p: p.name)
def test_every_library_tree_is_valid_against_the_schema(validator, path):
    errors = [e.message for e in validator.iter_errors(yaml.safe_load(path.read_text()))]
    assert not errors, errors


def test_ports_and_direct_children_are_accepted_and_typos_refused(validator):
    ok = {
        "name": "t",
        "blackboard": {"lift_height": 0.13},
        "tree": {"sequence": [{"lift": {"height": "{lift_height}"}}, {"inverter": {"wait": {}}}]},
    }
    assert not list(validator.iter_errors(ok))
    assert list(validator.iter_errors({"name": "t", "tree": {"lift": {"heigth": 0.1}}}))
    assert list(validator.iter_errors({"name": "t", "tree": {"lift": {"height": "{not a key}"}}}))


def test_subtree_parameters_with_defaults_are_accepted_and_bad_ones_refused(validator):
    def tree(params):
        return {"tree": {"wait": {}}, "subtrees": {"s": {"params": params, "tree": {"wait": {}}}}}

    assert not list(
        validator.iter_errors(tree({"h": "float", "g": {"type": "float", "default": 1}}))
    )
    assert list(validator.iter_errors(tree({"h": {"typ": "float"}})))
    assert list(validator.iter_errors(tree({"h": {"type": "number"}})))
