"""The HTML run report: written from a trace (and its video), self-contained, and working in
a real browser (headless Chromium driven by Playwright): it loads without console errors,
scrubbing to a failure shows that node red with its reason, the blackboard panel shows
the value written at that tick, and the video's currentTime follows the scrubber."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import pytest

from acfbt.errors import UserError
from acfbt.skills.testing import FakeEpisode
from acfbt.trees.executor import run_tree
from acfbt.trees.loader import load_tree
from acfbt.trees.run_report import write_run_report
from acfbt.trees.video import VideoRecorder, timing_path

from .helpers import write

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")

RECOVERING = """\
name: recovering
task: Fake-v1
tree:
  sequence:
    - select: {category: cup, as: cup}
    - selector:
        - sequence:
            - set: {key: phase, value: trying}
            - fail: {times: 1}
        - sequence:  # takes a tick more: the failure's tick shows the entry before
            - grasp: {object: "{cup}"}
            - set: {key: phase, value: recovered}
    - lift: {}
"""


GOAL = [
    {"predicate": "lifted", "ok": True, "text": "lifted: cup lifted 0.150 m >= 0.10 m ok"},
    {"predicate": "upright", "ok": False, "text": "upright: cup tilted 31 deg > 10 no"},
]


def _run(tmp_path: Path, text: str = RECOVERING, video: bool = False):
    tree = write(tmp_path, text, "recovering.yaml")
    spec = load_tree(tree)
    trace = tmp_path / "run.trace.jsonl"
    episode = FakeEpisode(False, GOAL[1]["text"], camera=video, goal=GOAL)
    writer = VideoRecorder(tmp_path / "run.mp4", episode, every=1) if video else None
    run_tree(spec, episode, 30.0, trace=trace, on_tick=writer.on_tick if writer else None)
    if writer is not None:
        writer.close()
    return spec, trace


def test_the_report_is_one_self_contained_file_with_every_node_drawn(tmp_path):
    spec, trace = _run(tmp_path)
    page = write_run_report(spec, trace, tmp_path / "out" / "run.html")
    html = page.read_text()
    data = json.loads(
        re.search(r'<script id="data" type="application/json">(.*?)</script>', html, re.S).group(1)
    )
    assert data["paths"][0] == "recovering" and len(data["paths"]) == len(data["ids"])
    for path, ident in data["ids"].items():
        assert f'id="{ident}"' in html, path  # the SVG element the script colours
    assert data["end"]["status"] == "SUCCESS"
    # nothing is fetched from the network: no external script, style, image or font
    assert not re.search(r'(src|href)\s*=\s*"(https?:)?//', html)


def test_a_video_is_referenced_beside_the_page_with_its_frame_timing(tmp_path):
    spec, trace = _run(tmp_path, video=True)
    timing = json.loads(timing_path(tmp_path / "run.mp4").read_text())
    assert len(timing["sim_time"]) >= 2 and timing["fps"] > 0
    page = write_run_report(spec, trace, tmp_path / "run.html", video=tmp_path / "run.mp4")
    data = json.loads(
        re.search(r'type="application/json">(.*?)</script>', page.read_text(), re.S).group(1)
    )
    assert data["video"]["src"] == "run.mp4" and data["video"]["sim_time"] == timing["sim_time"]


def test_a_trace_of_another_tree_is_refused(tmp_path, fixtures):
    _, trace = _run(tmp_path)
    with pytest.raises(UserError, match="is a trace of another tree"):
        write_run_report(load_tree(fixtures / "guard.yaml"), trace, tmp_path / "x.html")


@pytest.mark.skipif(CHROMIUM is None, reason="Chromium is installed by make setup's system step")
def test_the_report_in_a_real_browser(tmp_path):
    from playwright.sync_api import sync_playwright

    spec, trace = _run(tmp_path, video=True)
    page_path = write_run_report(spec, trace, tmp_path / "run.html", video=tmp_path / "run.mp4")
    records = [json.loads(line) for line in trace.read_text().splitlines()]
    # the tick at which the first try failed (its branch is reset to INVALID afterwards)
    failed = next(
        i
        for i, r in enumerate(r for r in records if r.get("event") != "end")
        if any(n["path"].endswith("/fail") and n["status"] == "FAILURE" for n in r["nodes"])
    )
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        page = browser.new_page()
        errors: list[str] = []
        page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(page_path.as_uri())
        page.wait_for_function("window.acfbtReport !== undefined")
        assert errors == []
        # the verdict and each goal predicate's value, failing ones marked
        assert page.locator("#verdict").text_content() == "tree SUCCESS, task failure"
        lines = page.locator("#goal li")
        assert lines.all_text_contents() == [g["text"] for g in GOAL]
        assert [lines.nth(i).get_attribute("class") for i in range(2)] == ["ok", "bad"]
        # at the end the failed node is reset, but still drawn red with its reason
        fail_id = json.loads(page.locator("#data").text_content())["ids"][
            "recovering/selector/sequence[0]/fail"
        ]
        node = page.locator(f"#{fail_id}")
        assert node.get_attribute("data-status") == "FAILURE"
        assert "failed run 1" in node.get_attribute("data-message")
        fill = page.eval_on_selector(
            f"#{fail_id} polygon, #{fail_id} path", "e => e.getAttribute('fill')"
        )
        assert fill == "#f08a8a"
        # scrub to the failure: the blackboard shows the value written at that tick
        page.evaluate(f"window.acfbtReport.select({failed})")
        assert node.get_attribute("data-status") == "FAILURE"
        board = page.locator("#board").text_content()
        assert '"trying"' in board and "recovered" not in board
        # and the video follows the scrubber
        page.wait_for_function("document.querySelector('video').readyState >= 1")
        expected = page.evaluate(
            f"window.acfbtReport.videoTime(window.acfbtReport.states[{failed}].t)"
        )
        page.wait_for_function(
            f"Math.abs(document.querySelector('video').currentTime - {expected}) < 0.06"
        )
        assert errors == []
        browser.close()
