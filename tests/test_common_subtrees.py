"""``acfbt/trees/library/common.yaml``: the recovery subtrees the library trees call,
includable from anywhere as ``acfbt:common.yaml``; subtree parameters with defaults."""

from __future__ import annotations

import pytest

from acfbt.core.located import TreeValidationError
from acfbt.skills.builtin.arm import PlaceParams
from acfbt.skills.builtin.pour import PourParams
from acfbt.trees.loader import LIBRARY_DIR, load_tree, validate_file

ROBUST = ("robust_grasp", "robust_lift", "robust_pour", "robust_place", "robust_release")


def _calls(node) -> list:
    out = [node] if node.kind == "call" else []
    for child in node.children:
        out += _calls(child)
    return out


def _leaves(node, skill: str) -> list:
    return [n for n in node.walk() if n.kind == "skill" and n.skill.name == skill]


def test_common_defines_the_robust_subtrees(tmp_path):
    assert validate_file(LIBRARY_DIR / "common.yaml") == []
    tree = tmp_path / "t.yaml"
    calls = "".join(
        f"    - call: {name}\n{with_}"
        for name, with_ in [
            ("robust_grasp", '      with: {object: "{x}"}\n'),
            ("robust_lift", ""),
            ("robust_pour", '      with: {receiver: "{x}"}\n'),
            ("robust_place", ""),
            ("robust_release", ""),
        ]
    )
    tree.write_text(
        "include: [acfbt:common.yaml]\nblackboard: {x: null}\ntree:\n  sequence:\n" + calls
    )
    assert {c.subtree for c in _calls(load_tree(tree).root)} == set(ROBUST)


def test_robust_pour_chains_the_strategies_in_todays_order():
    tree = LIBRARY_DIR / "pour.yaml"
    pour = next(c for c in _calls(load_tree(tree).root) if c.subtree == "robust_pour")
    tries = [(p.params.heights, p.params.planners) for p in _leaves(pour, "pour")]
    assert tries == [
        ([0.15], ["line", "joint_line"]),
        ([0.15], ["upright_rrt"]),
        ([0.19, 0.22], ["line", "joint_line"]),
    ]


@pytest.mark.parametrize(
    "name", sorted(p.stem for p in LIBRARY_DIR.glob("*.yaml") if p.stem != "common")
)
def test_library_trees_recover_through_the_common_subtrees(name):
    root = load_tree(LIBRARY_DIR / f"{name}.yaml").root
    called = {c.subtree for c in _calls(root)}
    assert "robust_grasp" in called
    # no bare retry of detect + grasp or bare lift/pour left outside common.yaml's subtrees
    for kind in ("grasp", "lift", "pour"):
        for leaf in _leaves(root, kind):
            assert "/robust_" in leaf.scope.prefix, (name, kind, leaf.scope.prefix)


def test_a_default_fills_an_omitted_parameter_and_a_given_one_wins(tmp_path):
    tree = tmp_path / "t.yaml"
    tree.write_text(
        "include: [acfbt:common.yaml]\n"
        "tree:\n"
        "  sequence:\n"
        "    - call: robust_lift\n"
        "    - call: robust_lift\n"
        "      with: {height: 0.1}\n"
    )
    heights = [leaf.params.height for leaf in _leaves(load_tree(tree).root, "lift")]
    assert heights == [0.15, 0.1]


@pytest.mark.parametrize(
    "params, error",
    [
        ("{a: {type: float, default: fast}}", "3:40: default of parameter 'a' must be a number"),
        ("{a: {typ: float}}", "3:18: unknown key 'typ' in parameter 'a'; did you mean 'type'?"),
        ('{a: {type: float, default: "{b}"}}', "3:40: default of parameter 'a' must be a number"),
    ],
)
def test_bad_parameter_defaults_are_located_errors(tmp_path, params, error):
    tree = tmp_path / "t.yaml"
    tree.write_text(
        f"subtrees:\n  s:\n    params: {params}\n    tree:\n      wait: {{}}\ntree:\n  call: s\n"
    )
    with pytest.raises(TreeValidationError) as info:
        load_tree(tree)
    assert f"t.yaml:{error}" in str(info.value)


def test_a_library_include_may_not_leave_the_library(tmp_path):
    tree = tmp_path / "t.yaml"
    tree.write_text("include: [acfbt:../loader.py, acfbt:nothing.yaml]\ntree:\n  wait: {}\n")
    with pytest.raises(TreeValidationError) as info:
        load_tree(tree)
    message = str(info.value)
    assert "include path '../loader.py' leaves the tree library" in message
    assert "included file 'acfbt:nothing.yaml' not found" in message


@pytest.mark.parametrize(
    "subtree, params_class", [("robust_pour", PourParams), ("robust_place", PlaceParams)]
)
def test_robust_subtrees_defaults_are_their_skills_own(subtree, params_class):
    """robust_pour and robust_place pass their parameters to every pour or place they try;
    left out, they are the skill's defaults (one place to change them: both, kept equal
    here)."""
    import yaml

    params = yaml.safe_load((LIBRARY_DIR / "common.yaml").read_text())["subtrees"][subtree]
    defaults = {k: v["default"] for k, v in params["params"].items() if isinstance(v, dict)}
    assert defaults == {k: params_class.model_fields[k].default for k in defaults}


def test_only_the_ycb_trees_take_their_bottles_narrowest_first():
    """Every library tree's grasps keep the order by cost (``order: cost``) but the YCB
    trees' bottle and pourer grasps (scenario "an oval bottle taken across its diagonal")."""
    narrowest = {}
    for path in sorted(LIBRARY_DIR.glob("*.yaml")):
        if path.name == "common.yaml":
            continue
        grasps = _leaves(load_tree(path).root, "grasp")
        assert grasps, path.name
        narrowest[path.name] = sorted(
            {str(g.params.order) for g in grasps if g.params.order != "cost"}
        )
    assert {k: v for k, v in narrowest.items() if v} == {
        name: ["narrowest"]
        for name in ("ycb_drink_serve.yaml", "ycb_grasp_bottle.yaml", "ycb_pour.yaml")
    }


def test_the_drink_serves_pours_carry_the_pourer_off_with_no_lift():
    """The drink serve's pours end above the receiver: their places lift nothing first;
    its spoon's place lifts the place's own height (left out of ``robust_place``)."""
    serve = load_tree(LIBRARY_DIR / "drink_serve.yaml").root
    by_scope = {leaf.scope.prefix: leaf.params.lift for leaf in _leaves(serve, "place")}
    assert {lift for prefix, lift in by_scope.items() if "/pour_into" in prefix} == {0.0}
    assert {lift for prefix, lift in by_scope.items() if "/pour_into" not in prefix} == {
        PlaceParams.model_fields["lift"].default
    }
