"""``acfbt eval`` through typer's CliRunner with fake trees and fake workers."""

from __future__ import annotations

import json
import shutil

import pytest
import typer

import acfbt.run.suite as suite
from acfbt.run import cli as eval_cli
from acfbt.seeds import REPORT_SEED

from ..trees.helpers import write
from .trialfns import PROVIDER_FN, TRIAL_FN, invocations

FAKES = ["--trial-fn", TRIAL_FN, "--provider-fn", PROVIDER_FN]


@pytest.fixture
def app():
    app = typer.Typer(no_args_is_help=True, add_completion=False)
    eval_cli.register(app)
    app.command("noop")(lambda: None)  # keep "eval" a subcommand
    return app


def test_json_shape_and_results_file(app, runner, fixtures, tmp_path, calls):
    out = tmp_path / "results.jsonl"
    args = ["eval", str(fixtures / "scoping.yaml"), str(fixtures / "retry.yaml"), "--trials", "3"]
    args += ["--seed", "5", "--workers", "2", "--out", str(out), "--json", *FAKES]
    res = runner.invoke(app, args)
    assert res.exit_code == 0, res.output + res.stderr
    data = json.loads(res.stdout)  # stdout holds the JSON only
    assert set(data) == {"rows", "perception", "seed"}
    assert data["seed"] == 5 and data["perception"] is None
    assert [r["name"] for r in data["rows"]] == ["scoping", "retry_demo"]
    row = data["rows"][0]
    assert set(row) == {
        "name", "tree", "trials", "successes", "rate", "ci95", "failures", "paper_rate",
        "mean_sim_time", "mean_wall_time", "median_wall_time", "p95_wall_time", "crashes",
    }  # fmt: skip
    # seeds 5, 6, 7: the fake evaluator fails seed 6 (a multiple of 3)
    assert (row["trials"], row["successes"]) == (3, 2)
    assert row["rate"] == pytest.approx(2 / 3)
    assert 0 <= row["ci95"][0] < row["rate"] < row["ci95"][1] <= 1
    assert row["failures"] == {"evaluator: fake verdict": 1}
    assert row["paper_rate"] is None and row["mean_sim_time"] > 0
    assert row["tree"] == str((fixtures / "scoping.yaml").resolve())
    lines = [json.loads(x) for x in out.read_text().splitlines()]
    assert len(lines) == 6 and {x["seed"] for x in lines} == {5, 6, 7}

    # again without --resume: refused; with it: nothing is run
    res = runner.invoke(app, args)
    assert res.exit_code == 2 and "--resume" in res.stderr
    res = runner.invoke(app, [*args, "--resume"])
    assert res.exit_code == 0, res.stderr
    assert json.loads(res.stdout) == {**data, "rows": [
        {**r, "mean_wall_time": pytest.approx(r["mean_wall_time"])} for r in data["rows"]
    ]}  # fmt: skip
    assert len(invocations(calls)) == 6


def test_paper_suite(app, runner, fixtures, tmp_path, calls, monkeypatch):
    lib = tmp_path / "library"
    lib.mkdir()
    for _, file, _, _ in suite.PAPER_SUITE:
        shutil.copy(fixtures / "scoping.yaml", lib / file)
    monkeypatch.setattr(suite, "library_dir", lambda: lib)
    res = runner.invoke(
        app,
        ["eval", "--suite", "paper", "--trials", "2", "--perception", "acfnet", "--json", *FAKES],
    )
    assert res.exit_code == 0, res.stderr
    data = json.loads(res.stdout)
    assert data["perception"] == "acfnet"
    names = [r["name"] for r in data["rows"]]
    assert names == ["Grasp Mug", "Grasp Bottle", "Grasp Spoon", "Pour", "Stir", "Drink serve"]
    rates = [r["paper_rate"] for r in data["rows"]]
    assert rates == pytest.approx([0.6265, 0.7099, 0.6381, 0.7846, 0.7143, 0.3706])
    # the suite runs on the report seeds unless --seed says otherwise: 100000 and 100001,
    # which the fake evaluator both passes (it fails multiples of 3)
    assert data["seed"] == REPORT_SEED == 100000
    assert all(r["trials"] == 2 and r["successes"] == 2 for r in data["rows"])
    assert len(invocations(calls)) == 12
    res = runner.invoke(
        app, ["eval", "--suite", "paper", "--trials", "2", "--seed", "0", "--json", *FAKES]
    )
    data = json.loads(res.stdout)  # --seed overrides: seeds 0 (failed) and 1
    assert data["seed"] == 0
    assert all(r["trials"] == 2 and r["successes"] == 1 for r in data["rows"])

    res = runner.invoke(app, ["eval", "--suite", "paper", "--trials", "1", *FAKES])
    assert res.exit_code == 0, res.stderr
    assert "Grasp Mug" in res.stdout and "62.65" in res.stdout  # the rich table

    (lib / "stir.yaml").unlink()
    res = runner.invoke(app, ["eval", "--suite", "paper", *FAKES])
    assert res.exit_code == 2 and "stir.yaml is missing" in res.stderr


@pytest.mark.parametrize(
    "args,message",
    [
        (["missing.yaml"], "no such tree file"),
        (["BAD"], "bad.yaml:4:3: unknown node 'sequnce'"),
        (["GOOD", "--trials", "0"], "--trials must be >= 1"),
        (["GOOD", "--backend", "slurm"], "unknown backend 'slurm'"),
        (["GOOD", "--workers", "0"], "--workers must be >= 1"),
        (["--suite", "nope"], "unknown suite 'nope'"),
        ([], "nothing to evaluate"),
        (["GOOD", "--resume"], "--resume needs --out"),
    ],
)
def test_bad_input_exit_2(app, runner, fixtures, tmp_path, args, message):
    bad = write(tmp_path, "name: bad\ntask: Fake-v1\ntree:\n  sequnce: []\n", "bad.yaml")
    good = str(fixtures / "scoping.yaml")
    args = [{"BAD": str(bad), "GOOD": good}.get(a, a) for a in args]
    res = runner.invoke(app, ["eval", *args, *FAKES])
    assert res.exit_code == 2, res.output
    assert message in res.stderr
    assert "Traceback" not in res.stderr + res.stdout


def test_the_html_report_links_each_failed_trial_to_its_run_report_and_video(
    app, runner, fixtures, tmp_path, calls
):
    page = tmp_path / "out" / "eval.html"
    videos = tmp_path / "out" / "failures"
    args = ["eval", str(fixtures / "drink_serve.yaml"), "--trials", "4", "--seed", "5", *FAKES]
    args += ["--report", str(page), "--videos-of-failures", str(videos)]
    res = runner.invoke(app, args)
    assert res.exit_code == 0, res.output + res.stderr
    html = page.read_text()
    assert "drink_serve" in html and "Wilson 95 %" in html
    # seed 6 fails (the fake evaluator fails multiples of 3): its video, trace and run report
    # are kept beside each other and linked from its row; the successes' are not kept
    kept = sorted(p.name for p in videos.iterdir())
    assert kept == [
        "drink_serve_seed6.html", "drink_serve_seed6.mp4", "drink_serve_seed6.mp4.json",
        "drink_serve_seed6.trace.jsonl",
    ]  # fmt: skip
    assert 'href="failures/drink_serve_seed6.html"' in html
    assert 'href="failures/drink_serve_seed6.mp4"' in html
    assert html.count("<td class='ok'>success</td>") == 3
    assert "evaluator: fake verdict" in html  # the failure chart's reason
    run_page = (videos / "drink_serve_seed6.html").read_text()
    assert '"src":"drink_serve_seed6.mp4"' in run_page
