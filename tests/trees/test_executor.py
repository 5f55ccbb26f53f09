"""The executor: golden traces, blackboard scoping, the simulated-time timeout."""

from __future__ import annotations

import io
import json
import os

import pytest
from py_trees.blackboard import Blackboard

from acfbt.core.located import TreeValidationError
from acfbt.trees.executor import run_tree
from acfbt.trees.loader import load_tree
from acfbt.trees.spec import Scope
from acfbt.trees.trace import without_wall_time

from .conftest import HERE
from .fakes import FakeEpisode, Timed
from .helpers import write

GOLDEN = HERE / "golden"
UPDATE = os.environ.get("ACFBT_UPDATE_GOLDEN") == "1"


def _trace(spec, episode, max_sim_time=30.0) -> tuple[str, object]:
    """The trace without its wall times (the part that repeats), and the result."""
    buf = io.StringIO()
    result = run_tree(spec, episode, max_sim_time, trace=buf)
    lines = []
    for line in without_wall_time(buf.getvalue()).splitlines():
        rec = json.loads(line)
        if rec.get("event") == "start":  # names the tree file: this checkout's path
            assert rec.pop("tree") == spec.file
        lines.append(json.dumps(rec))
    for line in buf.getvalue().splitlines():  # every tick's line carries its wall time
        rec = json.loads(line)
        assert ("wall_ms" in rec) == ("event" not in rec), rec
    return "\n".join(lines) + "\n", result


@pytest.mark.parametrize(
    "name",
    [
        "drink_serve",
        "timeout",
        "retry",
        "scoping",
        "reactive_sequence",
        "reactive_fallback",
        "guard",
        "run_once",
        "delay",
        "retry_until_success",
    ],
)
def test_golden_trace(fixtures, name):
    spec = load_tree(fixtures / f"{name}.yaml")
    text, _ = _trace(spec, FakeEpisode())
    golden = GOLDEN / f"{name}.jsonl"
    if UPDATE:  # ACFBT_UPDATE_GOLDEN=1 rewrites the golden files
        golden.write_text(text, encoding="utf-8")
    assert text == golden.read_text(encoding="utf-8")
    # deterministic: a second run gives the same bytes
    again, _ = _trace(load_tree(fixtures / f"{name}.yaml"), FakeEpisode())
    assert again == text
    for line in text.splitlines():
        rec = json.loads(line)
        assert "\x1b" not in line and "tick" in rec and "sim_time" in rec


def test_outcome_and_verdict_differ(fixtures):
    spec = load_tree(fixtures / "drink_serve.yaml")
    result = run_tree(spec, FakeEpisode(success=False, reason="liquid spilled"), 30.0)
    assert result.status == "SUCCESS"
    assert result.task_success is False and result.reason == "liquid spilled"
    assert result.ticks == 8 and result.sim_time == pytest.approx(2.8)


def test_max_sim_time_stops_the_tree(tmp_path):
    spec = load_tree(write(tmp_path, "tree: {wait: {}}\n"))
    episode = FakeEpisode()
    result = run_tree(spec, episode, 1.0)
    assert result.status == "TIMEOUT"
    assert result.sim_time == pytest.approx(1.0)
    assert Timed.log == [("t", "INVALID")]  # halted at the end (the root is named after the tree)


def test_timeout_halts_running_skill(fixtures):
    spec = load_tree(fixtures / "timeout.yaml")
    text, result = _trace(spec, FakeEpisode())
    assert result.status == "SUCCESS"
    assert ("wait", "INVALID") in Timed.log
    records = [json.loads(line) for line in text.splitlines()]
    halted = [n for r in records for n in r.get("nodes", []) if n["path"].endswith("timeout/wait")]
    assert halted[-1]["status"] == "INVALID"
    timeout = [n for r in records for n in r.get("nodes", []) if n["path"].endswith("/timeout")]
    assert timeout[-1] == {
        "path": "timeout_demo/timeout",
        "status": "FAILURE",
        "feedback": "timed out after 0.5 s of simulated time",
    }


def test_idle_step_when_no_control_step(tmp_path):
    spec = load_tree(write(tmp_path, "tree: {repeat: {times: 3, child: {idle: {}}}}\n"))
    episode = FakeEpisode()
    result = run_tree(spec, episode, 10.0)
    assert result.status == "SUCCESS" and result.ticks == 3
    assert episode.idle_steps == 2  # not after the last, finishing tick


def test_subtree_scoping(fixtures):
    spec = load_tree(fixtures / "scoping.yaml")
    episode = FakeEpisode()
    result = run_tree(spec, episode, 30.0)
    assert result.status == "SUCCESS"
    storage = Blackboard.storage
    # each call writes its own `picked`; the remapped `target` is the caller's `receiver`
    assert str(storage["/pick[0]/picked"]) == "mug:mug_0"
    assert str(storage["/pick[1]/picked"]) == "bottle:bottle_0"
    assert "/picked" not in storage and "/target" not in storage
    assert storage["/pick[0]/category"] == "mug"
    calls = [n for n in spec.root.walk() if n.kind == "call"]
    assert [c.name for c in calls] == ["first", "second"]
    body_scope = calls[0].children[0].scope
    assert body_scope == Scope(prefix="/pick[0]/", remap=(("target", "/receiver"),))


def test_remapped_output_writes_callers_key(tmp_path):
    text = """\
    tree:
      sequence:
        - call: choose
          with: {out: "{chosen}"}
        - grasp: {object: "{chosen}"}
    subtrees:
      choose:
        params: {out: any}
        tree: {select: {category: cup, as: out}}
    """
    spec = load_tree(write(tmp_path, text))
    result = run_tree(spec, FakeEpisode(), 10.0)
    assert result.status == "SUCCESS"
    assert str(Blackboard.storage["/chosen"]) == "cup:cup_0"


def test_read_before_write_fails_the_run(tmp_path):
    # the writer comes first in the tree but its branch never runs: only the tick can tell
    text = """\
    tree:
      sequence:
        - selector:
            - idle: {}
            - select: {category: cup, as: later}
        - grasp: {object: "{later}"}
    """
    spec = load_tree(write(tmp_path, text))
    result = run_tree(spec, FakeEpisode(), 10.0)
    assert result.status == "FAILURE"
    assert "'later'" in result.error


def test_a_read_before_every_writer_in_tree_order_is_a_validation_error(tmp_path):
    text = """\
    tree:
      sequence:
        - grasp: {object: "{later}"}
        - select: {category: cup, as: later}
    """
    with pytest.raises(
        TreeValidationError, match=r"t.yaml:3:\d+: '\{later\}' is read before any node writes it"
    ):
        load_tree(write(tmp_path, text))


def test_trace_file(tmp_path, fixtures):
    spec = load_tree(fixtures / "retry.yaml")
    path = tmp_path / "out" / "trace.jsonl"
    run_tree(spec, FakeEpisode(), 30.0, trace=path)
    lines = path.read_text().splitlines()
    assert json.loads(lines[0])["event"] == "start"
    assert json.loads(lines[-1])["event"] == "end"


def _measuring_skill():
    from pydantic import Field

    from acfbt.skills.api import SkillParams
    from acfbt.skills.registry import register_skill

    class MeasureParams(SkillParams):
        height: float = Field(0.1, gt=0, le=0.5)

    @register_skill("measure", source="tests")
    class Measure(Timed):
        summary = "reports the height it was given"
        Params = MeasureParams

        def done(self):
            return self.succeed(f"height {self.params.height:g}")


def _feedback(text: str, path: str) -> list[str]:
    return [
        n["feedback"]
        for line in text.splitlines()
        for n in json.loads(line).get("nodes", ())
        if n["path"] == path and n["status"] in ("SUCCESS", "FAILURE")
    ]


def test_a_number_parameter_reads_its_port_at_the_tick(tmp_path):
    _measuring_skill()
    spec = load_tree(write(tmp_path, """\
        name: ported
        blackboard: {lift_height: 0.13}
        tree:
          sequence:
            - measure: {height: "{lift_height}"}
            - measure: {height: 0.2}
        """))  # fmt: skip
    text, result = _trace(spec, FakeEpisode())
    assert result.status == "SUCCESS"
    assert _feedback(text, "ported/measure[0]") == ["height 0.13"]
    assert _feedback(text, "ported/measure[1]") == ["height 0.2"]


def test_a_port_whose_value_has_the_wrong_type_fails_at_the_tick_with_its_place(tmp_path):
    _measuring_skill()
    path = write(tmp_path, """\
        name: ported
        tree:
          sequence:
            - select: {category: bowl, as: target}
            - measure: {height: "{target}"}
        """)  # fmt: skip
    spec = load_tree(path)  # what `target` holds is known only when select has run
    text, result = _trace(spec, FakeEpisode())
    assert result.status == "FAILURE"
    (why,) = _feedback(text, "ported/measure")
    assert why.startswith(f"{path}:5: parameter 'height' (from blackboard entry 'target'): ")
    assert "valid number" in why


def test_set_writes_the_blackboard_and_ports_read_it(tmp_path):
    _measuring_skill()
    spec = load_tree(write(tmp_path, """\
        name: setting
        blackboard: {h: 0.25}
        tree:
          sequence:
            - set: {key: phase, value: carrying}
            - set: {key: height, value: "{h}"}
            - measure: {height: "{height}"}
        """))  # fmt: skip
    text, result = _trace(spec, FakeEpisode())
    assert result.status == "SUCCESS"
    written = {}
    for line in text.splitlines():
        written.update(json.loads(line).get("blackboard") or {})
    assert written["/phase"] == "carrying" and written["/height"] == 0.25
    assert _feedback(text, "setting/measure") == ["height 0.25"]
    assert _feedback(text, "setting/set[0]") == ["phase = 'carrying'"]


def test_set_is_validated(tmp_path):
    from acfbt.trees.loader import validate_file

    path = write(tmp_path, """\
        name: bad
        tree:
          sequence:
            - set: {key: phase, value: 0.5}
            - set: {key: "{x}", value: 1}
            - measure: {height: "{phase}"}
        """)  # fmt: skip
    _measuring_skill()
    messages = [str(e) for e in validate_file(path)]
    assert any(":5:" in m and "'set' key must be a plain name" in m for m in messages), messages
    assert not any(":6:" in m for m in messages)  # 0.5 is a number: the port checks out


def test_a_reactive_sequence_halts_its_running_child_the_tick_its_condition_fails(fixtures):
    result = run_tree(load_tree(fixtures / "reactive_sequence.yaml"), FakeEpisode(), 30.0)
    assert result.status == "FAILURE" and result.ticks == 3
    assert ("wait", "INVALID") in Timed.log  # halted: a skill then holds the arm still


def test_a_memory_sequence_does_not_look_back(tmp_path, fixtures):
    # the same tree with a plain sequence: the check passed once and is not ticked again,
    # so the child runs on after the world changed, until the time is up
    text = (
        (fixtures / "reactive_sequence.yaml").read_text().replace("reactive_sequence:", "sequence:")
    )
    result = run_tree(load_tree(write(tmp_path, text)), FakeEpisode(), 2.0)
    assert result.status == "TIMEOUT"


def test_a_guard_fails_and_halts_its_child_when_its_condition_fails(fixtures):
    result = run_tree(load_tree(fixtures / "guard.yaml"), FakeEpisode(), 30.0)
    assert result.status == "FAILURE" and result.ticks == 2
    assert ("carrying", "INVALID") in Timed.log or ("wait", "INVALID") in Timed.log


def test_timeout_on_wall_seconds(tmp_path, monkeypatch):
    import acfbt.trees.nodes as nodes

    clock = iter(float(i) for i in range(1000))  # one wall second per reading
    monkeypatch.setattr(nodes, "wall_clock", lambda: next(clock))
    text = """\
    tree:
      selector:
        - timeout: {wall_seconds: 2.5, child: {wait: {}}}
        - detect: {}
    """
    result = run_tree(load_tree(write(tmp_path, text)), FakeEpisode(), 30.0)
    assert result.status == "SUCCESS" and ("wait", "INVALID") in Timed.log
    assert result.ticks <= 4  # fired on wall time, not after 30 simulated seconds


def test_decorator_options_read_their_ports_when_the_node_starts(tmp_path):
    text = """\
    blackboard: {attempts: 3, patience: 0.3}
    tree:
      sequence:
        - retry: {times: "{attempts}", child: {fail: {times: 2}}}
        - selector:
            - timeout: {seconds: "{patience}", child: {wait: {}}}
            - detect: {}
    """
    result = run_tree(load_tree(write(tmp_path, text)), FakeEpisode(), 30.0)
    assert result.status == "SUCCESS"  # 3 attempts read from the blackboard: the third holds
    assert result.sim_time == pytest.approx(
        0.7
    )  # 0.3 s of attempts, the wait timed out after 0.3 s
    # two attempts only: the retry gives up
    result = run_tree(
        load_tree(write(tmp_path, text.replace("attempts: 3", "attempts: 2"))), FakeEpisode(), 30.0
    )
    assert result.status == "FAILURE"


def test_a_decorator_port_written_as_the_tree_runs_is_checked_at_the_start(tmp_path):
    text = """\
    tree:
      sequence:
        - select: {category: cup, as: attempts}
        - retry: {times: "{attempts}", child: {detect: {}}}
    """
    result = run_tree(load_tree(write(tmp_path, text)), FakeEpisode(), 30.0)
    assert result.status == "FAILURE"
    assert result.error.endswith(
        "t.yaml:4: retry: 'times' must be an integer, got ObjectRef(object_id='cup_0', "
        "category='cup') (from blackboard entry 'attempts')"
    )
