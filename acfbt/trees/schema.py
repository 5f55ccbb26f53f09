"""A JSON Schema of the tree format for editors, and the skill listing."""

from __future__ import annotations

import copy
from typing import Any

from acfbt.skills.condition import conditions as condition_entries
from acfbt.skills.registry import skills
from acfbt.trees.loader import TOP_KEYS
from acfbt.trees.nodes import (
    ALIASES,
    COMPOSITE_OPTIONS,
    COMPOSITES,
    DECORATOR_OPTIONS,
    PARAM_TYPES,
    Option,
)
from acfbt.trees.spec import MotionSpec

NODE = {"$ref": "#/$defs/node"}
REF = {
    "type": "string",
    "pattern": "^\\{[A-Za-z_][A-Za-z0-9_]*\\}$",
    "description": "a blackboard entry: '{key}'",
}
"""A ``"{key}"`` reference, which any skill parameter or decorator option may be."""


def _or_ref(prop: dict[str, Any]) -> dict[str, Any]:
    """``prop`` or a blackboard reference in its place."""
    return {"anyOf": [prop, REF]}


_JSON_TYPES = {bool: "boolean", int: "integer", float: "number", str: "string"}


def skill_rows(conditions: bool = False) -> list[dict[str, Any]]:
    """Every registered skill (or, with ``conditions``, every condition): name, summary,
    source and its parameters' JSON Schema."""
    rows = []
    for name, entry in (condition_entries() if conditions else skills()).items():
        summary = entry.cls.summary or (entry.cls.__doc__ or "").strip().split("\n")[0]
        rows.append(
            {
                "name": name,
                "summary": summary,
                "source": entry.source,
                "params": entry.cls.Params.model_json_schema(by_alias=True),
            }
        )
    return rows


def _option(opt: Option) -> dict[str, Any]:
    out: dict[str, Any] = {"type": _JSON_TYPES[opt.kind], "description": opt.doc}
    if opt.minimum is not None:
        out["exclusiveMinimum" if opt.exclusive else "minimum"] = opt.minimum
    if opt.default is not None:
        out["default"] = opt.default
    return _or_ref(out)


def _one_key(
    key: str, value: dict[str, Any], extra: dict[str, Any] | None = None
) -> dict[str, Any]:
    props = {key: value, "name": {"type": "string"}, **(extra or {})}
    return {"type": "object", "properties": props, "required": [key], "additionalProperties": False}


def _rehome(schema: dict[str, Any], prefix: str, defs: dict[str, Any]) -> dict[str, Any]:
    """Move a pydantic schema's ``$defs`` into ``defs`` under ``prefix`` and fix its refs."""
    schema = copy.deepcopy(schema)
    local = schema.pop("$defs", {})

    def fix(obj: Any) -> Any:
        if isinstance(obj, dict):
            return {
                k: (
                    f"#/$defs/{prefix}{v.split('/')[-1]}"
                    if k == "$ref" and isinstance(v, str) and v.startswith("#/$defs/")
                    else fix(v)
                )
                for k, v in obj.items()
            }
        if isinstance(obj, list):
            return [fix(v) for v in obj]
        return obj

    for name, sub in local.items():
        defs[prefix + name] = fix(sub)
    return fix(schema)


def tree_schema() -> dict[str, Any]:
    """The JSON Schema of a tree file."""
    defs: dict[str, Any] = {}
    variants: list[dict[str, Any]] = []
    children = {"type": "array", "items": NODE, "minItems": 1}
    for kind in COMPOSITES:
        opts = {o.name: _option(o) for o in COMPOSITE_OPTIONS[ALIASES.get(kind, kind)]}
        if kind == "parallel":
            opts["policy"] = {"enum": ["all", "one"], "default": "all"}
        form = {
            "type": "object",
            "properties": {"children": children, "name": {"type": "string"}, **opts},
            "required": ["children"],
            "additionalProperties": False,
        }
        defs[f"node_{kind}"] = _one_key(kind, {"oneOf": [children, form]})
        variants.append({"$ref": f"#/$defs/node_{kind}"})
    for kind, options in DECORATOR_OPTIONS.items():
        form = {
            "type": "object",
            "properties": {
                "child": NODE,
                "name": {"type": "string"},
                **{o.name: _option(o) for o in options},
            },
            "required": ["child", *(o.name for o in options if o.required)],
            "additionalProperties": False,
        }
        # a decorator without options also takes its child directly: `inverter: {wait: {}}`
        defs[f"node_{kind}"] = _one_key(kind, form if options else {"oneOf": [form, NODE]})
        variants.append({"$ref": f"#/$defs/node_{kind}"})
    defs["node_set"] = _one_key(
        "set",
        {
            "type": "object",
            "properties": {"key": {"type": "string"}, "value": {}, "name": {"type": "string"}},
            "required": ["key", "value"],
            "additionalProperties": False,
        },
    )
    variants.append({"$ref": "#/$defs/node_set"})
    defs["node_guard"] = _one_key(
        "guard",
        {
            "type": "object",
            "properties": {"condition": NODE, "child": NODE, "name": {"type": "string"}},
            "required": ["condition", "child"],
            "additionalProperties": False,
        },
    )
    variants.append({"$ref": "#/$defs/node_guard"})
    defs["node_call"] = _one_key(
        "call", {"type": "string", "description": "a subtree name"}, {"with": {"type": "object"}}
    )
    variants.append({"$ref": "#/$defs/node_call"})
    for row in skill_rows() + skill_rows(conditions=True):
        params = _rehome(row["params"], f"{row['name']}.", defs)
        props = params.setdefault("properties", {})
        for key in list(props):
            props[key] = _or_ref(props[key])
        props["name"] = {
            "type": "string",
            "description": "display name",
        }
        defs[f"skill_{row['name']}"] = _one_key(row["name"], {"anyOf": [params, {"type": "null"}]})
        variants.append({"$ref": f"#/$defs/skill_{row['name']}"})
    defs["node"] = {"oneOf": variants}
    ref_or_obj = {"type": "string"}
    top = {
        "name": {"type": "string"},
        "description": {"type": "string"},
        "task": {
            "oneOf": [
                ref_or_obj,
                {"type": "object", "properties": {"id": {"type": "string"}}, "required": ["id"]},
            ]
        },
        "perception": {
            "oneOf": [
                ref_or_obj,
                {
                    "type": "object",
                    "properties": {"name": {"type": "string"}},
                    "required": ["name"],
                },
            ]
        },
        "motion": {
            "type": "object",
            "properties": {
                key: {
                    "type": "number",
                    "exclusiveMinimum": 0,
                    "maximum": 1,
                    "description": f"fraction of the Panda's datasheet joint "
                    f"{key.removesuffix('_scaling')} limits the tree's motions are timed within",
                }
                for key in MotionSpec.__dataclass_fields__
                if key.endswith("_scaling")
            }
            | {
                "ik_restarts": {
                    "type": "integer",
                    "minimum": 1,
                    "description": "the most random restarts one IK query takes (its round "
                    "and its retry together); left out: each skill's own rounds",
                }
            },
            "additionalProperties": False,
        },
        "tree": NODE,
        "include": {"oneOf": [{"type": "string"}, {"type": "array", "items": {"type": "string"}}]},
        "blackboard": {"type": "object"},
        "subtrees": {
            "type": "object",
            "additionalProperties": {
                "type": "object",
                "properties": {
                    "params": {
                        "type": "object",
                        "additionalProperties": {
                            "anyOf": [
                                {"enum": list(PARAM_TYPES)},
                                {
                                    "type": "object",
                                    "properties": {
                                        "type": {"enum": list(PARAM_TYPES)},
                                        "default": {},
                                    },
                                    "required": ["type"],
                                    "additionalProperties": False,
                                },
                            ]
                        },
                    },
                    "tree": NODE,
                    "description": {"type": "string"},
                },
                "required": ["tree"],
                "additionalProperties": False,
            },
        },
    }
    assert set(top) == set(TOP_KEYS)
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "acfbt behaviour tree",
        "type": "object",
        "properties": top,
        "additionalProperties": False,
        "$defs": defs,
    }
