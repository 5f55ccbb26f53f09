"""The tree commands through typer's CliRunner, with a fake episode factory."""

from __future__ import annotations

import json
import shutil

import pytest
import typer

import acfbt.trees.cli as tree_cli

from .fakes import FakeEpisode
from .helpers import write


@pytest.fixture
def app():
    app = typer.Typer(no_args_is_help=True, add_completion=False)
    tree_cli.register(app)
    return app


@pytest.fixture
def episodes(monkeypatch):
    made: list[FakeEpisode] = []
    verdict = {"success": True}

    def factory(task, perception, seed):
        ep = FakeEpisode(success=verdict["success"], camera=True)
        ep.args = (task, perception, seed)
        made.append(ep)
        return ep

    monkeypatch.setattr(tree_cli, "EPISODE_FACTORY", factory)
    return made, verdict


def test_run_json(app, runner, episodes, fixtures, tmp_path):
    made, _ = episodes
    trace = tmp_path / "trace.jsonl"
    res = runner.invoke(
        app,
        ["run", str(fixtures / "drink_serve.yaml"), "--json", "--seed", "7", "--trace", str(trace)],
    )
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout)
    assert set(out) == {
        "tree",
        "task",
        "seed",
        "status",
        "task_success",
        "reason",
        "sim_time",
        "wall_time",
        "ticks",
        "startup_s",
        "goal",
    }
    # start-up: this test process's age when the tree started, beside the episode's wall time
    assert out["startup_s"] > 0
    assert out["tree"] == "drink_serve" and out["task"] == "ACF-DrinkServe-v1" and out["seed"] == 7
    assert out["status"] == "SUCCESS" and out["task_success"] is True and out["ticks"] == 8
    task, perception, seed = made[0].args
    assert (task.id, perception.name, seed) == ("ACF-DrinkServe-v1", "oracle", 7)
    assert made[0].closed
    assert trace.read_text().count("\n") >= 3


def test_run_task_failure_exit_1(app, runner, episodes, fixtures):
    _, verdict = episodes
    verdict["success"] = False
    res = runner.invoke(app, ["run", str(fixtures / "drink_serve.yaml"), "--perception", "acfnet"])
    assert res.exit_code == 1
    assert "tree SUCCESS, task failure" in res.stdout
    assert episodes[0][0].args[1].name == "acfnet"


def test_run_invalid_exit_2(app, runner, episodes, tmp_path):
    path = write(tmp_path, "task: X\ntree: {grap: {}}\n")
    res = runner.invoke(app, ["run", str(path)])
    assert res.exit_code == 2
    assert res.stderr.strip() == f"{path}:2:8: unknown node 'grap'; did you mean 'grasp'?"
    assert episodes[0] == []  # nothing was started


def test_run_without_task_exit_2(app, runner, episodes, tmp_path):
    res = runner.invoke(app, ["run", str(write(tmp_path, "tree: {detect: {}}\n"))])
    assert res.exit_code == 2 and "no 'task:'" in res.stderr


def test_run_video(app, runner, episodes, fixtures, tmp_path):
    video = tmp_path / "run.mp4"
    res = runner.invoke(
        app, ["run", str(fixtures / "timeout.yaml"), "--video", str(video), "--json"]
    )
    assert res.exit_code == 0, res.output
    assert video.exists() and video.stat().st_size > 0


def test_validate(app, runner, fixtures, tmp_path):
    bad = write(tmp_path, "tree:\n  sequence: [detect: {}, plac: {}]\n")
    res = runner.invoke(app, ["validate", str(fixtures / "drink_serve.yaml"), str(bad)])
    assert res.exit_code == 2
    assert res.stdout.strip() == f"OK {fixtures / 'drink_serve.yaml'}"
    assert res.stderr.strip() == f"{bad}:2:26: unknown node 'plac'; did you mean 'place'?"
    ok = runner.invoke(app, ["validate", str(fixtures / "retry.yaml")])
    assert ok.exit_code == 0


def test_validate_missing_file(app, runner, tmp_path):
    res = runner.invoke(app, ["validate", str(tmp_path / "nope.yaml")])
    assert res.exit_code == 2 and ":1:1: cannot read file" in res.stderr


def test_render_dot_and_trace(app, runner, episodes, fixtures, tmp_path):
    trace = tmp_path / "t.jsonl"
    runner.invoke(app, ["run", str(fixtures / "timeout.yaml"), "--trace", str(trace)])
    res = runner.invoke(app, ["render", str(fixtures / "timeout.yaml"), "--trace", str(trace)])
    assert res.exit_code == 0
    assert res.stdout.startswith('digraph "timeout_demo"')
    assert (
        "#f08a8a" in res.stdout and "#8fd18f" in res.stdout
    )  # the timeout failed, the tree succeeded
    out = tmp_path / "tree.dot"
    assert (
        runner.invoke(app, ["render", str(fixtures / "drink_serve.yaml"), "-o", str(out)]).exit_code
        == 0
    )
    assert out.read_text().startswith("digraph")


@pytest.mark.skipif(shutil.which("dot") is None, reason="graphviz not installed")
def test_render_svg(app, runner, fixtures, tmp_path):
    out = tmp_path / "tree.svg"
    res = runner.invoke(app, ["render", str(fixtures / "drink_serve.yaml"), "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert "<svg" in out.read_text()


def test_render_ascii(app, runner, fixtures):
    res = runner.invoke(app, ["render", str(fixtures / "drink_serve.yaml"), "--ascii"])
    assert res.exit_code == 0
    assert "drink_serve" in res.stdout and "pour_into" in res.stdout


def test_render_bad_suffix(app, runner, fixtures, tmp_path):
    res = runner.invoke(
        app, ["render", str(fixtures / "retry.yaml"), "-o", str(tmp_path / "x.txt")]
    )
    assert res.exit_code == 2


def test_schema(app, runner):
    res = runner.invoke(app, ["schema"])
    assert res.exit_code == 0
    schema = json.loads(res.stdout)
    defs = schema["$defs"]
    assert {"node_sequence", "node_retry", "node_call", "skill_grasp", "skill_select"} <= set(defs)
    assert set(schema["properties"]) >= {"tree", "subtrees", "include", "blackboard", "task"}
    refs = _refs(schema)
    assert all(r.removeprefix("#/$defs/") in defs for r in refs)


def _refs(obj):
    if isinstance(obj, dict):
        for k, v in obj.items():
            if k == "$ref":
                yield v
            else:
                yield from _refs(v)
    elif isinstance(obj, list):
        for v in obj:
            yield from _refs(v)


def test_skills(app, runner):
    res = runner.invoke(app, ["skills", "--json"])
    assert res.exit_code == 0
    rows = json.loads(res.stdout)
    skills = [r["name"] for r in rows if r["kind"] == "skill"]
    conditions = [r["name"] for r in rows if r["kind"] == "condition"]
    assert skills == sorted(skills) and "grasp" in skills
    assert conditions == sorted(conditions) and "holding" in conditions
    grasp = next(r for r in rows if r["name"] == "grasp")
    assert set(grasp) == {"kind", "name", "summary", "source", "params"}
    assert grasp["source"] == "tests" and "object" in grasp["params"]["properties"]
    table = runner.invoke(app, ["skills"])
    assert table.exit_code == 0 and "grasp" in table.stdout
    # the conditions are listed apart, after the skills
    assert table.stdout.index("conditions") > table.stdout.index("grasp")
    assert table.stdout.index("holding") > table.stdout.index("conditions")


def test_main_exit_codes(monkeypatch, episodes, fixtures, tmp_path, capsys):
    import acfbt.cli as top

    app = typer.Typer(no_args_is_help=True, add_completion=False)
    monkeypatch.setattr(top, "app", app)
    monkeypatch.setattr(top, "_register_subcommands", lambda argv=None: tree_cli.register(app))

    def main(*args):
        monkeypatch.setattr("sys.argv", ["acfbt", *args])
        with pytest.raises(SystemExit) as info:
            top.main()
        return info.value.code

    assert main("run", str(fixtures / "drink_serve.yaml"), "--json") == 0
    episodes[1]["success"] = False
    assert main("run", str(fixtures / "drink_serve.yaml"), "--json") == 1
    bad = write(tmp_path, "tree: {grap: {}}\n")
    assert main("validate", str(bad)) == 2
    assert main("run", "--no-such-option") == 2
    err = capsys.readouterr().err
    assert f"{bad}:1:8: unknown node 'grap'" in err and "Traceback" not in err


def test_acfs_are_drawn_where_they_project():
    import numpy as np

    from acfbt.core.acf import ACF, ObjectACFs
    from acfbt.trees.video import draw_acfs

    frame = np.zeros((120, 160, 3), np.uint8)
    k = np.array([[100.0, 0, 80], [0, 100.0, 60], [0, 0, 1]])
    cam2world = np.eye(4)  # camera at the origin looking along +z
    mug = ObjectACFs("m", "mug", {"container": ACF("container", [0.0, 0.0, 1.0], [1, 0, 0])})
    out = draw_acfs(frame, [mug], k, cam2world)
    assert out[60, 80].any()  # the keypoint projects to the principal point
    assert out[60, 84].any()  # the axis goes toward +u (6 cm at 1 m = 6 px)
    assert not out[10, 10].any() and not frame.any()


RECOVERING = """\
name: recovering
task: Fake-v1
tree:
  sequence:
    - selector:
        - fail: {times: 5}
        - detect: {}
    - select: {category: bowl, as: target}
"""


def _run_traced(app, runner, tmp_path, text: str, name: str):
    tree = write(tmp_path, text, f"{name}.yaml")
    trace = tmp_path / f"{name}.jsonl"
    res = runner.invoke(app, ["run", str(tree), "--trace", str(trace)])
    assert res.exit_code == 0, res.output
    return tree, trace


def _dot_line(dot: str, name: str) -> str:
    return next(line for line in dot.splitlines() if f'label="{name}' in line)


def test_render_trace_keeps_a_reset_failure_red_with_its_reason(app, runner, episodes, tmp_path):
    tree, trace = _run_traced(app, runner, tmp_path, RECOVERING, "recovering")
    failed = "recovering/selector/fail"
    records = [json.loads(line) for line in trace.read_text().splitlines()]
    assert any(
        n["path"] == failed and n["status"] == "FAILURE" for r in records for n in r["nodes"]
    )
    # py_trees resets a stopped branch to INVALID (a halt, a composite stopping its
    # children): the trace's last word on the failed node is then INVALID
    reset = {"tick": records[-1]["tick"] + 1, "sim_time": records[-1]["sim_time"], "event": "halt",
             "nodes": [{"path": failed, "status": "INVALID", "feedback": ""}], "blackboard": {}}  # fmt: skip
    with trace.open("a") as f:
        f.write(json.dumps(reset) + "\n")
    res = runner.invoke(app, ["render", str(tree), "--trace", str(trace)])
    assert res.exit_code == 0, res.output
    node = _dot_line(res.stdout, "fail")
    assert 'fillcolor="#f08a8a"' in node and "✗ " in node  # red, with its reason
    assert 'fillcolor="#8fd18f"' in _dot_line(res.stdout, "detect")
    assert "cluster_legend" in res.stdout and "legend: green SUCCESS, red FAILURE" in res.stderr
    res = runner.invoke(app, ["render", str(tree), "--trace", str(trace), "--ascii"])
    assert res.exit_code == 0, res.output
    lines = res.stdout.splitlines()
    assert any(line.strip().startswith("fail [FAILURE]: ") for line in lines), res.stdout
    assert any(line.strip().startswith("detect [SUCCESS]") for line in lines)
    assert lines[-1].startswith("legend: [STATUS]")


def test_render_refuses_a_trace_of_another_tree(app, runner, episodes, tmp_path, fixtures):
    _, trace = _run_traced(app, runner, tmp_path, RECOVERING, "recovering")
    res = runner.invoke(app, ["render", str(fixtures / "retry.yaml"), "--trace", str(trace)])
    assert res.exit_code == 2
    assert "is a trace of another tree" in res.stderr
    assert "'recovering'" in res.stderr and "'retry_demo'" in res.stderr


def test_validate_json_reports_errors_as_json(app, runner, tmp_path, fixtures):
    bad = write(tmp_path, "name: b\ntree:\n  sequence:\n    - grap: {}\n", "bad.yaml")
    res = runner.invoke(app, ["validate", str(bad), str(fixtures / "retry.yaml"), "--json"])
    assert res.exit_code == 2
    data = json.loads(res.stdout)
    assert data["files"] == [str(bad), str(fixtures / "retry.yaml")]
    (err,) = data["errors"]
    assert (err["file"], err["line"], err["col"]) == (str(bad), 4, 7)
    assert err["message"].startswith("unknown node 'grap'")
    ok = runner.invoke(app, ["validate", str(fixtures / "retry.yaml"), "--json"])
    assert ok.exit_code == 0 and json.loads(ok.stdout)["errors"] == []


def test_run_writes_a_report_and_report_run_rebuilds_it(app, runner, episodes, fixtures, tmp_path):
    report = tmp_path / "out" / "run.html"
    video = tmp_path / "out" / "run.mp4"
    res = runner.invoke(
        app,
        ["run", str(fixtures / "timeout.yaml"), "--report", str(report), "--video", str(video)],
    )
    assert res.exit_code == 0, res.output
    assert f"report: {report}" in res.stdout
    trace = report.with_suffix(".trace.jsonl")  # beside the report unless --trace says
    assert report.exists() and trace.exists()
    assert '"src":"run.mp4"' in report.read_text()
    again = tmp_path / "again.html"
    res = runner.invoke(app, ["report-run", str(trace), "-o", str(again), "--video", str(video)])
    assert res.exit_code == 0, res.output  # the tree comes from the trace's start record
    assert '"src":"out/run.mp4"' in again.read_text()


def test_report_mistakes_are_user_errors(app, runner, episodes, fixtures, tmp_path):
    res = runner.invoke(
        app, ["run", str(fixtures / "timeout.yaml"), "--report", str(tmp_path / "r.txt")]
    )
    assert res.exit_code == 2 and "end it in .html" in res.output
    trace = tmp_path / "t.jsonl"
    trace.write_text(
        '{"tick": 0, "sim_time": 0.0, "event": "start", "nodes": [], "blackboard": {}}\n'
    )
    res = runner.invoke(app, ["report-run", str(trace), "-o", str(tmp_path / "r.html")])
    assert res.exit_code == 2 and "does not name its tree file" in res.output


def test_video_options_are_checked(app, runner, episodes, fixtures, tmp_path):
    tree = str(fixtures / "timeout.yaml")
    res = runner.invoke(
        app, ["run", tree, "--video", str(tmp_path / "v.mp4"), "--video-size", "big"]
    )
    assert res.exit_code == 2 and "--video-size must be WIDTHxHEIGHT" in res.output
    res = runner.invoke(app, ["run", tree, "--video", str(tmp_path / "v.mp4"), "--video-fps", "0"])
    assert res.exit_code == 2 and "--video-fps must be > 0" in res.output
    video = tmp_path / "small.mp4"
    res = runner.invoke(app, ["run", tree, "--video", str(video), "--video-size", "64x48"])
    assert res.exit_code == 0, res.output
    import imageio.v2 as imageio

    frame = imageio.get_reader(str(video)).get_data(0)
    assert frame.shape[:2] == (48, 64)
