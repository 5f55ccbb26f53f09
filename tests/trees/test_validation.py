"""Each class of validation error, at its exact line and column."""

from __future__ import annotations

import pytest

from acfbt.core.located import TreeValidationError
from acfbt.trees.loader import load_tree, validate_file

from .helpers import errors, write

CASES = {
    "yaml_syntax": (
        """\
        tree:
          sequence:
            - detect: {
            - place: {}
        """,
        [
            "4:5: YAML syntax error: expected the node content, but found '-' (while parsing a flow node)"
        ],
    ),
    "duplicate_key": (
        """\
        tree: {detect: {}}
        tree: {place: {}}
        """,
        ["2:1: duplicate key 'tree' (first at line 1)"],
    ),
    "not_a_mapping": (
        "- detect\n",
        ["1:1: a tree file must be a mapping with keys such as 'tree:'"],
    ),
    "unknown_top_key": (
        """\
        perceptoin: oracle
        tree: {detect: {}}
        """,
        ["1:1: unknown top-level key 'perceptoin'; did you mean 'perception'?"],
    ),
    "missing_tree": ("name: x\n", ["1:1: missing 'tree:' (the root node of the tree)"]),
    "unknown_node": (
        """\
        tree:
          sequence:
            - grap: {object: "{x}"}
        """,
        ["3:7: unknown node 'grap'; did you mean 'grasp'?"],
    ),
    "two_type_keys": (
        """\
        tree:
          sequence:
            - {detect: {}, place: {}}
        """,
        [
            "3:7: a node has exactly one type key, got 'detect', 'place'; a node is a mapping with"
            " one key, its type (such as 'sequence: [...]' or 'detect: {}')"
        ],
    ),
    "wrong_param_type": (
        """\
        blackboard: {bowl: null}
        tree:
          stir: {in: "{bowl}", strokes: zero}
        """,
        [
            "3:33: skill 'stir' parameter 'strokes': Input should be a valid integer, unable to"
            " parse string as an integer (got 'zero')"
        ],
    ),
    "param_range": (
        """\
        tree:
          lift: {height: 2}
        """,
        [
            "2:18: skill 'lift' parameter 'height': Input should be less than or equal to 0.5 (got 2)"
        ],
    ),
    "missing_param": (
        """\
        tree:
          sequence:
            - select: {category: bowl}
        """,
        ["3:7: missing required parameter 'as' for skill 'select'"],
    ),
    "unknown_param": (
        """\
        tree:
          select: {category: bowl, as: b, colour: red}
        """,
        ["2:35: unknown parameter 'colour' for skill 'select' (parameters: category, as)"],
    ),
    "unknown_param_suggestion": (
        """\
        tree:
          select: {categry: bowl, as: b}
        """,
        [
            "2:3: missing required parameter 'category' for skill 'select'",
            "2:12: unknown parameter 'categry' for skill 'select'; did you mean 'category'?"
            " (parameters: category, as)",
        ],
    ),
    "ref_required": (
        """\
        tree:
          grasp: {object: spoon}
        """,
        [
            "2:19: skill 'grasp' parameter 'object': must be a blackboard reference such as"
            " \"{receiver}\" (got 'spoon')"
        ],
    ),
    "unwritten_read": (
        """\
        tree:
          sequence:
            - select: {category: bowl, as: receiver}
            - pour: {into: "{reciever}"}
        """,
        [
            "4:20: '{reciever}' is read but nothing writes 'reciever'; did you mean 'receiver'?"
            " (write it with a skill output (such as 'select: {..., as: KEY}') or under 'blackboard:')"
        ],
    ),
    "unknown_subtree": (
        """\
        tree:
          call: pour_int
        subtrees:
          pour_into: {tree: {detect: {}}}
        """,
        ["2:9: unknown subtree 'pour_int'; did you mean 'pour_into'? (subtrees: pour_into)"],
    ),
    "subtree_cycle": (
        """\
        tree: {call: a}
        subtrees:
          a: {tree: {call: b}}
          b: {tree: {sequence: [detect: {}, call: a]}}
        """,
        ["3:20: subtree cycle: b -> a -> b", "4:43: subtree cycle: a -> b -> a"],
    ),
    "subtree_param_type": (
        """\
        tree:
          call: sub
          with: {category: 5}
        subtrees:
          sub:
            params: {category: str}
            tree: {select: {category: "{category}", as: x}}
        """,
        ["3:20: parameter 'category' of subtree 'sub' must be a string: got 5"],
    ),
    "subtree_object_literal": (
        """\
        tree:
          call: sub
          with: {target: mug}
        subtrees:
          sub:
            params: {target: object}
            tree: {grasp: {object: "{target}"}}
        """,
        [
            "3:18: parameter 'target' of subtree 'sub' must be an object reference:"
            ' pass a reference such as "{target}"'
        ],
    ),
    "subtree_missing_and_unknown_param": (
        """\
        tree:
          call: sub
          with: {categry: mug}
        subtrees:
          sub:
            params: {category: str}
            tree: {select: {category: "{category}", as: x}}
        """,
        [
            "2:3: missing parameter 'category' for subtree 'sub' (pass it with 'with:')",
            "3:10: unknown parameter 'categry' for subtree 'sub'; did you mean 'category'?"
            " (parameters: category)",
        ],
    ),
    "subtree_literal_fails_skill_params": (
        """\
        tree:
          call: sub
          with: {h: 3.0}
        subtrees:
          sub:
            params: {h: float}
            tree: {lift: {height: "{h}"}}
        """,
        [
            "3:13: skill 'lift' parameter 'height': Input should be less than or equal to 0.5 (got 3.0)"
        ],
    ),
    "subtree_scope": (
        """\
        tree:
          sequence:
            - select: {category: bowl, as: receiver}
            - call: sub
        subtrees:
          sub:
            tree: {pour: {into: "{receiver}"}}
        """,
        [
            "7:25: '{receiver}' is read but nothing writes 'receiver' (in subtree 'sub': a subtree"
            " sees only its parameters and the entries it writes; pass it with 'with:' and declare"
            " it in 'params:')"
        ],
    ),
    "decorator_option": (
        """\
        tree:
          retry: {times: 0, child: {detect: {}}}
        """,
        ["2:18: retry: 'times' must be >= 1, got 0"],
    ),
    "decorator_missing_option_and_typo": (
        """\
        tree:
          timeout: {secs: 3, child: {detect: {}}}
        """,
        [
            "2:3: 'timeout' needs exactly one of 'seconds' or 'wall_seconds'",
            "2:13: unknown option 'secs' for 'timeout'; did you mean 'seconds'?",
        ],
    ),
    "parallel_policy": (
        """\
        tree:
          parallel: {policy: any, children: [detect: {}]}
        """,
        ["2:22: parallel policy must be 'all' or 'one', got 'any'"],
    ),
    "bad_name": (
        """\
        tree:
          sequence: {name: "a/b", children: [detect: {}]}
        """,
        ["2:20: 'name' must not contain '/' (it separates node paths)"],
    ),
    "guard_without_condition": (
        """\
        tree:
          guard: {child: {wait: {}}}
        """,
        ["2:3: 'guard' needs 'condition': guard: {condition: {holding: {}}, child: {...}}"],
    ),
    "guard_with_a_skill_as_condition": (
        """\
        tree:
          guard: {condition: {detect: {}}, child: {wait: {}}}
        """,
        [
            "2:11: 'guard' condition must be made of conditions (check, gripper_open, holding,"
            " near, upright, visible), which answer in one tick; got 'detect'"
        ],
    ),
    "timeout_with_both_clocks": (
        """\
        tree:
          timeout: {seconds: 3, wall_seconds: 1, child: {detect: {}}}
        """,
        ["2:3: 'timeout' needs exactly one of 'seconds' or 'wall_seconds'"],
    ),
    "check_with_two_comparisons": (
        """\
        blackboard: {n: 1}
        tree:
          check: {key: n, less: 3, greater: 0}
        """,
        [
            "3:3: condition 'check': Value error, give exactly one of 'equals', 'less', 'greater',"
            " 'exists' (got {'key': 'n', 'less': 3, 'greater': 0})"
        ],
    ),
    "decorator_port_of_the_wrong_type": (
        """\
        blackboard: {attempts: "three"}
        tree:
          retry: {times: "{attempts}", child: {detect: {}}}
        """,
        [
            "3:18: retry: 'times' must be an integer, got 'three', the initial value of"
            " blackboard entry 'attempts'"
        ],
    ),
    "decorator_port_nothing_writes": (
        """\
        tree:
          timeout: {seconds: "{patience}", child: {detect: {}}}
        """,
        [
            "2:22: '{patience}' is read but nothing writes 'patience' (write it with a skill"
            " output (such as 'select: {..., as: KEY}') or under 'blackboard:')"
        ],
    ),
    "condition_given_a_skill_output": (
        """\
        tree:
          sequence: [visible: {category: mug, as: target}]
        """,
        [
            "2:39: condition 'visible' writes no blackboard entry: it answers SUCCESS or"
            " FAILURE in the tick it is ticked; 'as' is an output of 'select' (e.g. 'select:"
            " {..., as: KEY}'), so name the object with that skill and check it with 'visible'"
            " after"
        ],
    ),
    "condition_where_a_value_is_expected": (
        """\
        tree:
          grasp: {object: {holding: {}}}
        """,
        [
            "2:19: skill 'grasp' parameter 'object': 'holding' is a condition, which answers"
            " SUCCESS or FAILURE and gives no value; the parameter takes a value or a blackboard"
            " reference such as \"{target}\" written by a skill's output ('select: {..., as:"
            " target}'); to check 'holding' first, put it before 'grasp' in a sequence"
        ],
    ),
    "visible_with_neither": (
        """\
        tree:
          visible: {}
        """,
        [
            "2:3: condition 'visible': Value error, give exactly one of 'category' or 'object' (got {})"
        ],
    ),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_error_located(tmp_path, case):
    text, expected = CASES[case]
    assert errors(tmp_path, text) == expected


def test_every_error_at_once(tmp_path):
    text = """\
    tree:
      sequence:
        - grap: {}
        - lift: {height: -1}
        - select: {category: bowl}
    """
    got = errors(tmp_path, text)
    assert [g.split(":")[0] for g in got] == ["3", "4", "5"]


def test_load_tree_raises_with_all_errors(tmp_path):
    path = write(tmp_path, "tree:\n  sequence: [grap: {}, plac: {}]\n")
    with pytest.raises(TreeValidationError) as info:
        load_tree(path)
    assert info.value.exit_code == 2
    assert len(info.value.errors) == 2
    assert str(info.value).startswith(f"{path}:2:")


def test_include(tmp_path):
    write(tmp_path, "subtrees:\n  sub: {tree: {detect: {}}}\n", "lib/common.yaml")
    path = write(tmp_path, "include: [lib/common.yaml]\ntree: {call: sub}\n")
    assert validate_file(path) == []
    assert load_tree(path).subtrees == ("sub",)


def test_include_errors(tmp_path):
    write(tmp_path, "include: [../a.yaml]\nsubtrees:\n  s: {tree: {grap: {}}}\n", "lib/b.yaml")
    write(tmp_path, "include: [lib/b.yaml]\n", "a.yaml")
    text = """\
    include:
      - /etc/passwd
      - ../outside.yaml
      - missing.yaml
      - lib/b.yaml
    tree: {detect: {}}
    """
    main = write(tmp_path, text)
    got = [f"{e.line}:{e.col}: {e.message}" for e in validate_file(main) if e.file == str(main)]
    assert got == [
        "2:5: include path '/etc/passwd' must be relative",
        "3:5: include path '../outside.yaml' leaves the folder of the including file",
        "4:5: included file 'missing.yaml' not found",
    ]
    # errors inside an included file are reported at that file's positions
    all_errors = validate_file(main)
    assert [str(e) for e in all_errors if e.file != str(main)] == [
        f"{tmp_path / 'lib' / 'b.yaml'}:1:11: include path '../a.yaml' leaves the folder of the including file",
        f"{tmp_path / 'lib' / 'b.yaml'}:3:14: unknown node 'grap'; did you mean 'grasp'?",
    ]


def test_include_cycle(tmp_path):
    write(tmp_path, "include: [b.yaml]\nsubtrees: {x: {tree: {detect: {}}}}\n", "a.yaml")
    write(tmp_path, "include: [a.yaml]\n", "b.yaml")
    got = [str(e) for e in validate_file(tmp_path / "a.yaml")]
    assert got == [f"{tmp_path / 'b.yaml'}:1:11: include cycle: a.yaml -> b.yaml -> a.yaml"]


def test_unknown_task_and_estimator(tmp_path, monkeypatch):
    import acfbt.trees.loader as loader

    monkeypatch.setattr(loader, "known_task_ids", lambda: {"ACF-DrinkServe-v1", "ACF-Pour-v1"})
    monkeypatch.setattr(loader, "known_estimators", lambda: {"oracle", "acfnet"})
    text = """\
    task: {id: ACF-DrinkServ-v1, clutter: 3}
    perception: {name: acfnt}
    tree: {detect: {}}
    """
    assert errors(tmp_path, text) == [
        "1:12: unknown task 'ACF-DrinkServ-v1'; did you mean 'ACF-DrinkServe-v1'?",
        "1:39: unknown clutter level 3 (levels: uncluttered, cluttered)",
        "2:20: unknown estimator 'acfnt'; did you mean 'acfnet'?",
    ]


def test_missing_registries_skip_checks(tmp_path):
    # conftest makes both registries unavailable: no task / estimator check then
    text = "task: Whatever-v1\nperception: whatever\ntree: {detect: {}}\n"
    assert errors(tmp_path, text) == []


def test_lazy_names_missing_module():
    from acfbt.trees.loader import _lazy_names

    assert _lazy_names("acfbt.no_such_module_here", "task_ids") is None


def test_sketch_is_valid(fixtures):
    spec = load_tree(fixtures / "drink_serve.yaml")
    assert spec.name == "drink_serve"
    assert spec.task is not None and spec.task.id == "ACF-DrinkServe-v1"
    assert spec.perception.name == "oracle"
    kinds = [n.kind for n in spec.root.walk()]
    assert kinds.count("call") == 2 and kinds.count("retry") == 2
    # the literal `with:` value is substituted into the subtree at build time
    selects = [n.params.category for n in spec.root.walk() if n.skill and n.skill.name == "select"]
    assert selects == ["bowl", "mug", "bottle", "spoon"]


def test_library_file_without_tree(tmp_path):
    text = """\
    subtrees:
      pick:
        params: {target: object, h: float}
        tree:
          sequence:
            - grasp: {object: "{target}"}
            - lift: {height: "{h}"}
    """
    assert errors(tmp_path, text) == []


def test_an_oversized_file_is_refused_before_it_is_read(tmp_path, monkeypatch):
    from pathlib import Path

    big = tmp_path / "big.yaml"
    big.write_text("name: big\n# " + "x" * 5_000_000 + "\ntree: {wait: {}}\n")
    read = []
    real_read = Path.read_text
    monkeypatch.setattr(
        Path, "read_text", lambda self, *a, **k: read.append(self) or real_read(self, *a, **k)
    )
    (err,) = validate_file(big)
    assert (err.line, err.col) == (1, 1)
    assert "file too large: 5.0 MB (a tree file may be at most 1 MB" in err.message
    assert big not in read


def test_a_tree_nested_300_levels_deep_is_a_located_error(tmp_path):
    tree = "{wait: {}}"
    for _ in range(300):
        tree = "{inverter: {child: " + tree + "}}"
    deep = write(tmp_path, f"name: deep\ntree: {tree}\n")
    (err,) = validate_file(deep)
    assert err.line == 2 and "nested deeper than 200 levels" in err.message
    tree = "{wait: {}}"
    for _ in range(95):  # 190 levels: fine
        tree = "{inverter: {child: " + tree + "}}"
    assert validate_file(write(tmp_path, f"name: ok\ntree: {tree}\n", "ok.yaml")) == []


def test_the_schema_accepts_every_test_tree(fixtures):
    import jsonschema
    import yaml

    from acfbt.trees.schema import tree_schema

    validator = jsonschema.Draft202012Validator(tree_schema())
    for path in sorted(fixtures.glob("*.yaml")):
        errors = [e.message for e in validator.iter_errors(yaml.safe_load(path.read_text()))]
        assert not errors, (path.name, errors)


def test_a_decorator_without_options_takes_its_child_directly(tmp_path):
    direct = load_tree(write(tmp_path, "name: d\ntree: {inverter: {wait: {}}}\n"))
    nested = load_tree(
        write(tmp_path, "name: d\ntree: {inverter: {child: {wait: {}}}}\n", "n.yaml")
    )
    assert direct.root.kind == nested.root.kind == "inverter"
    assert [c.kind for c in direct.root.children] == [c.kind for c in nested.root.children]
    messages = [
        e.message
        for e in validate_file(write(tmp_path, "name: d\ntree: {retry: {wait: {}}}\n", "r.yaml"))
    ]
    assert "'retry' needs 'child' (one node)" in messages  # with options: under `child:`


def test_a_list_item_with_only_a_display_name_says_what_is_expected(tmp_path):
    (err,) = validate_file(write(tmp_path, "name: d\ntree:\n  sequence:\n    - name: x\n"))
    assert (err.line, err.col) == (4, 7)
    assert "'name' is only a display name" in err.message and "sequence, selector" in err.message


def test_a_broken_plugin_fails_only_the_trees_that_use_it(tmp_path):
    from acfbt.skills import registry

    # what loading a plugin whose import fails leaves (tests/test_registry.py makes one)
    registry.REGISTRY.broken["scoop"] = (
        "plugin skill 'scoop' from acfbt-scoop failed to load: ModuleNotFoundError: No module named 'x'"
    )
    assert errors(tmp_path, "tree: {detect: {}}\n") == []
    assert errors(tmp_path, "tree: {scoop: {from: '{bowl}'}}\n") == [
        "1:8: node 'scoop' comes from a plugin that is broken: plugin skill 'scoop' from"
        " acfbt-scoop failed to load: ModuleNotFoundError: No module named 'x'"
    ]


def test_an_unknown_node_says_how_a_plugin_would_provide_it(tmp_path):
    assert errors(tmp_path, "tree: {sweep_table: {}}\n") == [
        "1:8: unknown node 'sweep_table' (if a plugin provides it, install its package:"
        " 'acfbt skills' lists the skills and conditions installed)"
    ]


def test_an_acfnet_category_rule_is_checked_before_any_simulator(tmp_path):
    text = """\
    task: ACF-Pour-v1
    perception: {name: acfnet-general, categories: tall}
    tree: {detect: {}}
    """
    assert errors(tmp_path, text) == [
        "2:48: acfnet-general option 'categories' is 'tall'; expected one of: height, shape"
    ]
    ok = "task: ACF-Pour-v1\nperception: {name: acfnet, categories: shape}\ntree: {detect: {}}\n"
    assert errors(tmp_path, ok) == []


def test_an_acfnet_handle_rule_is_checked_before_any_simulator(tmp_path):
    text = """\
    task: ACF-Pour-v1
    perception: {name: acfnet, handles: guess}
    tree: {detect: {}}
    """
    assert errors(tmp_path, text) == [
        "2:37: acfnet option 'handles' is 'guess'; expected one of: network, depth"
    ]
    ok = "task: ACF-Pour-v1\nperception: {name: acfnet-general, handles: network}\ntree: {detect: {}}\n"
    assert errors(tmp_path, ok) == []


def test_an_acfnet_utensil_rule_is_checked_before_any_simulator(tmp_path):
    text = """\
    task: ACF-Stir-v1
    perception: {name: acfnet-general, utensils: blob}
    tree: {detect: {}}
    """
    assert errors(tmp_path, text) == [
        "2:46: acfnet-general option 'utensils' is 'blob'; expected one of: network, depth"
    ]
    ok = "task: ACF-Stir-v1\nperception: {name: acfnet, utensils: depth}\ntree: {detect: {}}\n"
    assert errors(tmp_path, ok) == []
