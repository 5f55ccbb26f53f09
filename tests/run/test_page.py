"""``acfbt report``: the results page is a function of the records it cites."""

from __future__ import annotations

import re
import shlex
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from acfbt.run.page import build_page

FIXTURES = Path(__file__).parent / "fixtures"
ROOT = Path(__file__).resolve().parents[2]
INPUTS = ["oracle.jsonl", "acfnet.jsonl", "novel_cluttered.json"]


@pytest.fixture
def app():
    import typer

    from acfbt.run.cli import register

    app = typer.Typer()
    register(app)
    return app


@pytest.fixture
def records(tmp_path, monkeypatch):
    for name in INPUTS:
        shutil.copy(FIXTURES / name, tmp_path / name)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _report(app, *args):
    return CliRunner().invoke(app, ["report", *args])


def test_page_is_rebuilt_exactly_from_the_fixture(app, records):
    """Two tables (oracle, acfnet), Wilson intervals, failure classes, a crash kept apart,
    the crash that --resume ran again counted once, the accuracy section, the chart."""
    args = [
        "oracle.jsonl",
        "acfnet.jsonl",
        "--accuracy",
        "novel_cluttered.json",
        "-o",
        "results.md",
    ]
    res = _report(app, *args)
    assert res.exit_code == 0, res.output
    page = (records / "results.md").read_text()
    assert page == (FIXTURES / "results.md").read_text()
    png = records / "results" / "success_rates.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # the torn last line of a killed run: located, the other records kept
    assert "acfnet.jsonl:5: ignoring a truncated last line" in res.stderr
    assert "| Grasp Mug | 3/4 | 75.0 % | 30.1-95.4 % |" in page  # the crash is no trial
    assert "| Pour | 2/2 |" in page and "| 0 |" in page  # its crash was run again
    assert "Crashed, not counted: crash: worker died (killed by signal 11 (SIGSEGV)) 1" in page
    again = _report(app, *args)
    assert again.exit_code == 0 and (records / "results.md").read_text() == page


def test_missing_and_malformed_inputs_are_located_and_the_page_still_written(app, records):
    lines = (records / "oracle.jsonl").read_text().splitlines()
    lines[1] = "{not json"
    (records / "oracle.jsonl").write_text("\n".join(lines) + "\n")
    res = _report(app, "oracle.jsonl", "gone.jsonl", "acfnet.jsonl", "-o", "out/page.md")
    assert res.exit_code == 2
    assert "oracle.jsonl:2: malformed result line" in res.stderr
    assert "gone.jsonl: no such results file" in res.stderr
    page = (records / "out" / "page.md").read_text()
    assert "| Grasp Mug | 2/3 |" in page  # oracle's other records kept
    assert "- `gone.jsonl`: missing" in page
    assert (records / "out" / "page" / "success_rates.png").is_file()
    res = _report(app, "oracle.jsonl", "--accuracy", "nope.json", "-o", "p.md")
    assert res.exit_code == 2 and "nope.json: no such accuracy file" in res.stderr
    named = '{"map": {}, "named": {"cluttered": {"mug": {"bowl": "two"}}}}'
    (records / "named.json").write_text(named)
    res = _report(app, "oracle.jsonl", "--accuracy", "named.json", "-o", "p.md")
    assert res.exit_code == 2
    assert (
        "named.json:1: not the output of `acfbt perception evaluate --json`: 'named'" in res.stderr
    )


def test_docs_results_is_what_acfbt_report_builds_from_its_records(monkeypatch):
    """The published page is regenerated from the records it cites, byte for byte."""
    page = (ROOT / "docs" / "results.md").read_text()
    m = re.search(r"```sh\n(acfbt report .*?)\n```", page)
    assert m, "docs/results.md names the acfbt report command that built it"
    argv = shlex.split(m.group(1))[2:]
    results, accuracy, bench, out, chart = [], [], [], None, None
    it = iter(argv)
    for a in it:
        if a == "--accuracy":
            accuracy.append(next(it))
        elif a == "--bench":
            bench.append(next(it))
        elif a in ("-o", "--out"):
            out = next(it)
        elif a == "--chart":
            chart = next(it)
        else:
            results.append(a)
    assert out == "docs/results.md"
    monkeypatch.chdir(ROOT)
    text, inputs = build_page(results, out, accuracy, chart, bench)
    assert not inputs.errors and not inputs.warnings
    assert text == page
    cited = {Path(p).name for p in results + accuracy + bench}
    kept = {
        p.name for p in (ROOT / "docs" / "results").iterdir() if p.suffix in (".jsonl", ".json")
    }
    assert kept == cited, "docs/results/ holds only the records the page cites"


def test_a_crash_never_hides_an_outcome_and_user_trees_keep_their_names(app, records):
    import json

    first = json.loads((records / "oracle.jsonl").read_text().splitlines()[0])  # a success
    crashed = dict(first, status="CRASH", task_success=False, failure_reason="crash: x")
    mine = dict(first, tree="/home/me/trees/grasp_mug.yaml", row="my grasp")
    (records / "later.jsonl").write_text(json.dumps(crashed) + "\n" + json.dumps(mine) + "\n")
    (records / "bad.json").write_text('{"map": {"container": "high"}}')
    res = _report(app, "oracle.jsonl", "later.jsonl", "--accuracy", "bad.json", "-o", "p.md")
    assert res.exit_code == 2
    assert "bad.json:1: not the output of `acfbt perception evaluate --json`" in res.stderr
    page = (records / "p.md").read_text()
    assert "| Grasp Mug | 3/4 |" in page  # the later crash did not replace the success
    assert (
        "| my grasp | 1/1 | 100.0 % |" in page
        and "| my grasp | 1/1 | 100.0 % | 20.7-100.0 % | 1.0 | 1.0 | 1.0 | 5.0 | - |" in page
    )


def test_the_page_shows_the_figures_of_a_benchmark_run(app, records):
    import json

    bench = {
        "machine": "box x86_64",
        "date": "2026-12-18",
        "commit": "0123456789abcdef0123456789abcdef01234567",
        "validate": {"tree": "drink_serve.yaml", "wall_s": 0.431, "rss_mb": 80.2},
        "episode": {"seeds": [0, 1], "sim_time_per_skill_s": {"pour": 30.5, "grasp": 7.25}},
    }
    (records / "bench.json").write_text(json.dumps(bench))
    (records / "broken.json").write_text('{"validate": {}}')
    res = _report(
        app, "oracle.jsonl", "--bench", "bench.json", "--bench", "broken.json", "-o", "p.md"
    )
    assert res.exit_code == 2
    assert "broken.json:1: not the output of `acfbt bench ... --json`" in res.stderr
    page = (records / "p.md").read_text()
    assert (
        "`acfbt bench validate episode --json > bench.json` on box x86_64, 2026-12-18, at"
        " `0123456`:" in page
    )
    assert "| wall_s | 0.431 |" in page and "| seeds | 0, 1 |" in page
    assert "| sim_time_per_skill_s | pour 30.5, grasp 7.25 |" in page
    assert "--bench bench.json" in page  # the command that rebuilds the page


def test_a_benchmark_curve_is_a_table_and_the_pour_curve_a_chart(app, records):
    import json

    point = {"tilt_speed": 0.12, "return_speed": 0.3, "flow_stop_s": 0.0, "successes": "9/10"}
    point |= {"ratio_mean": 0.97, "missed_mean": 1.5, "tilt_sim_s": 7.0}
    point |= {"hold_sim_s": 3.0, "return_sim_s": 2.5}
    faster = dict(point, tilt_speed=0.3, ratio_mean=0.9, tilt_sim_s=3.5)
    bench = {"machine": "box", "date": "2026-12-18", "commit": None}
    bench["pour"] = {"seeds": [0, 1], "curve": [point, faster]}
    (records / "bench.json").write_text(json.dumps(bench))
    res = _report(app, "oracle.jsonl", "--bench", "bench.json", "-o", "p.md")
    assert res.exit_code == 0, res.stderr
    page = (records / "p.md").read_text()
    assert "| tilt_speed | return_speed | flow_stop_s | successes | ratio_mean |" in page
    assert "| 0.3 | 0.3 | 0 | 9/10 | 0.9 | 1.5 | 3.5 | 3 | 2.5 |" in page
    assert "](p/pour_speed.png)" in page
    assert (records / "p" / "pour_speed.png").stat().st_size > 1000


@pytest.mark.parametrize(
    "recorded,shown",
    [
        ("/tmp/evalr/acfbt/trees/library/pour.yaml", "acfbt/trees/library/pour.yaml"),
        ("/tmp/ycbeval/examples/ycb/grasp_ycb_mug.yaml", "examples/ycb/grasp_ycb_mug.yaml"),
        ("/home/me/trees/mine.yaml", "/home/me/trees/mine.yaml"),
    ],
)
def test_a_tree_is_named_as_from_the_checkout_root(recorded, shown):
    from acfbt.run.results import shown_tree

    assert shown_tree(Path(recorded)) == shown


def test_ycb_rows_get_a_table_of_their_own_beside_the_paper_rows(app, records):
    """A record of a YCB library tree (``ycb_grasp_mug.yaml``) is the YCB table's Grasp Mug
    row, not the procedural table's."""
    import json

    lines = (records / "oracle.jsonl").read_text().splitlines()
    ycb = []
    for line in lines:
        r = json.loads(line)
        if Path(r["tree"]).name == "grasp_mug.yaml":
            r["tree"] = str(Path(r["tree"]).with_name("ycb_grasp_mug.yaml"))
            r["seed"] += 1000
            ycb.append(json.dumps(r))
    assert ycb
    (records / "ycb.jsonl").write_text("\n".join(ycb) + "\n")
    res = _report(app, "oracle.jsonl", "ycb.jsonl", "-o", "results.md")
    assert res.exit_code == 0, res.output
    page = (records / "results.md").read_text()
    procedural, _, with_ycb = page.partition("## Task success with YCB objects: oracle perception")
    assert with_ycb, page
    assert "| Grasp Mug |" in procedural and "| Grasp Mug |" in with_ycb.split("## ")[0]
    assert "YCB Grasp Mug" not in page.replace("![", "")
