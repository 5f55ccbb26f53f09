"""Fuzzing the format sketch: any mutation validates cleanly or gives located errors."""

from __future__ import annotations

import copy
import re
from pathlib import Path

import typer
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

import acfbt.trees.cli as tree_cli

from .conftest import FIXTURES

SKETCH = yaml.safe_load((FIXTURES / "drink_serve.yaml").read_text())
LOCATED = re.compile(r"^.+:\d+:\d+: \S.*$")
REPLACEMENTS = st.one_of(
    st.none(),
    st.integers(-3, 3),
    st.floats(allow_nan=False, allow_infinity=False, width=16),
    st.booleans(),
    st.text("abcdegilmnoprstuvy{}_ ", max_size=8),
    st.just([]),
    st.just({}),
    st.just("{receiver}"),
    st.just({"detect": {}}),
)


def _paths(obj, prefix=()):
    yield prefix
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _paths(v, (*prefix, i))


ALL_PATHS = [p for p in _paths(SKETCH) if p]


def _mutate(doc, path, op, value, draw_name):
    *parent_path, last = path
    parent = doc
    for part in parent_path:
        parent = parent[part]
    if op == "delete":
        del parent[last]
    elif op == "replace":
        parent[last] = value
    elif op == "rename" and isinstance(parent, dict):
        parent[draw_name] = parent.pop(last)
    elif op == "rename" and isinstance(last, int):
        parent.insert(last, value)


MUTATION = st.tuples(
    st.sampled_from(ALL_PATHS),
    st.sampled_from(["delete", "replace", "rename"]),
    REPLACEMENTS,
    st.sampled_from(
        ["grap", "sequnce", "with", "name", "as", "call", "retry", "child", "tree", "x"]
    ),
)


@settings(
    max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(mutations=st.lists(MUTATION, min_size=1, max_size=3), raw_cut=st.integers(0, 4000))
def test_mutated_sketch_never_tracebacks(tmp_path_factory, mutations, raw_cut):
    doc = copy.deepcopy(SKETCH)
    for path, op, value, name in mutations:
        try:
            _mutate(doc, path, op, value, name)
        except (KeyError, IndexError, TypeError, AttributeError):
            pass  # the path no longer exists after an earlier mutation (or is now a scalar)
    text = yaml.safe_dump(doc, sort_keys=False)
    if raw_cut % 7 == 0:  # sometimes also break the YAML text itself
        text = text[: raw_cut % max(1, len(text))] + "{[\n"
    folder = Path(tmp_path_factory.mktemp("fuzz"))
    path = folder / "t.yaml"
    path.write_text(text)
    app = typer.Typer()
    tree_cli.register(app)
    res = CliRunner().invoke(app, ["validate", str(path)])
    assert res.exception is None or isinstance(res.exception, SystemExit), res.exception
    assert res.exit_code in (0, 2), res.output
    if res.exit_code == 2:
        lines = [line for line in res.stderr.splitlines() if line.strip()]
        assert lines and all(LOCATED.match(line) for line in lines), res.stderr
    else:
        assert res.stdout.startswith("OK ")
