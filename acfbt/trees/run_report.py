"""A run report: one self-contained HTML file showing what happened in an episode.

The tree is drawn as SVG (graphviz), each node coloured by its status at the selected
moment, a failure kept red (with its reason) after py_trees resets it; a timeline of the
episode in simulated time with a scrubber, play/pause, per-node bars (when each node ran
and how it ended) and markers for failures and retries; the blackboard and the world
model's objects at the selected tick; the video, kept in step with the scrubber; and the
verdict. No network access: scripts and styles are inline, the video is referenced by a
path relative to the page.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path
from typing import Any

from acfbt.errors import UserError
from acfbt.trees.render import check_trace_matches, to_dot, tree_paths
from acfbt.trees.spec import TreeSpec
from acfbt.trees.trace import read_trace
from acfbt.trees.video import timing_path


def tree_svg(spec: TreeSpec) -> tuple[str, dict[str, str]]:
    """The tree laid out by graphviz as SVG, and each node path's SVG element id."""
    ids: dict[str, str] = {}
    dot = to_dot(spec, node_ids=ids)
    exe = shutil.which("dot")
    if exe is None:
        raise UserError("graphviz 'dot' is not installed: it draws the report's tree")
    done = subprocess.run([exe, "-Tsvg"], input=dot.encode(), capture_output=True, check=False)
    if done.returncode != 0:
        raise UserError(f"dot failed: {done.stderr.decode(errors='replace').strip()}")
    svg = done.stdout.decode()
    svg = svg[svg.index("<svg") :]  # the XML prologue and doctype are not HTML
    return svg, ids


def report_data(
    spec: TreeSpec,
    records: list[dict[str, Any]],
    ids: dict[str, str],
    video: Path | None,
    page: Path,
) -> dict[str, Any]:
    """What the page's script shows: the records, the node paths in tree order, their SVG
    ``ids``, the verdict and the video's frame timing (its path relative to the page)."""
    end = next((r for r in reversed(records) if r.get("event") == "end"), None)
    data: dict[str, Any] = {
        "tree": spec.name,
        "task": spec.task.id if spec.task is not None else None,
        "paths": tree_paths(spec),
        "ids": ids,
        "records": [r for r in records if r.get("event") != "end"],
        "end": end,
        "video": None,
    }
    if video is not None:
        timing = timing_path(video)
        if not timing.exists():
            raise UserError(
                f"{video}: no frame timing beside it ({timing.name}); record it with acfbt run --video"
            )
        data["video"] = {
            "src": os.path.relpath(Path(video).resolve(), page.resolve().parent),
            **json.loads(timing.read_text(encoding="utf-8")),
        }
    return data


def write_run_report(spec: TreeSpec, trace: Path, out: Path, video: Path | None = None) -> Path:
    """Write the report of the run ``trace`` recorded (of tree ``spec``) to ``out``."""
    try:
        records = read_trace(str(trace))
    except (OSError, ValueError) as exc:
        raise UserError(f"{trace}: not a readable trace: {exc}") from None
    check_trace_matches(spec, records, str(trace))
    svg, ids = tree_svg(spec)
    data = report_data(spec, records, ids, video, out)
    blob = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    html = (
        PAGE.replace("__TITLE__", _escape(f"{spec.name}: run report"))
        .replace("__SVG__", svg)
        .replace("__DATA__", blob)
    )
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(html, encoding="utf-8")
    return out


def tree_of_trace(trace: Path) -> Path:
    """The tree file a trace's start record names."""
    try:
        first = read_trace(str(trace))[0]
    except (OSError, ValueError, IndexError) as exc:
        raise UserError(f"{trace}: not a readable trace: {exc}") from None
    tree = first.get("tree")
    if not tree:
        raise UserError(f"{trace}: the trace does not name its tree file; pass --tree TREE")
    return Path(tree)


def _escape(text: str) -> str:
    return re.sub(
        r"[&<>\"]",
        lambda m: {"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;"}[m.group()],
        text,
    )


PAGE = r"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>__TITLE__</title>
<style>
body{font:13px/1.4 Helvetica,Arial,sans-serif;margin:0;color:#222}
header{padding:8px 12px;background:#f4f4f4;border-bottom:1px solid #ddd}
#verdict.ok{color:#17692b}#verdict.bad{color:#b3261e}
#goal{margin:2px 0 0;padding-left:18px;font-size:13px}#goal li.ok{color:#17692b}#goal li.bad{color:#b3261e}
main{display:grid;grid-template-columns:minmax(0,3fr) minmax(0,2fr);gap:8px;padding:8px}
section{border:1px solid #ddd;border-radius:4px;padding:6px;overflow:auto}
h2{font-size:13px;margin:0 0 4px}
#tree{max-height:62vh}#tree svg{max-width:100%;height:auto}
#controls{display:flex;gap:8px;align-items:center;padding:6px 12px}
#scrub{flex:1}
#timeline{grid-column:1/3;max-height:34vh}
table{border-collapse:collapse;width:100%}td,th{border-bottom:1px solid #eee;padding:2px 4px;text-align:left;vertical-align:top}
.failed{color:#b3261e}
video{width:100%}
</style></head><body>
<header><b id="title"></b> &middot; <span id="verdict"></span><ul id="goal"></ul></header>
<div id="controls"><button id="play">play</button>
<input id="scrub" type="range" min="0" value="0" step="1">
<span id="clock"></span></div>
<main>
<section id="tree"><h2>tree</h2>__SVG__</section>
<section><h2>at this moment</h2><div id="video-box"></div>
<div id="node-info"></div><div id="active"></div><h2>blackboard</h2><table id="board"></table>
<h2>world model</h2><table id="world"></table></section>
<section id="timeline"><h2>timeline (simulated seconds)</h2><svg id="bars"></svg></section>
</main>
<script id="data" type="application/json">__DATA__</script>
<script>
"use strict";
const D = JSON.parse(document.getElementById("data").textContent);
const COLOURS = {SUCCESS: "#8fd18f", FAILURE: "#f08a8a", RUNNING: "#f5d76e", INVALID: "#dddddd"};
const R = D.records;
// the state after each record: status, feedback, the last status other than INVALID
const states = [];
{
  let status = {}, feedback = {}, ended = {}, board = {}, world = [];
  for (const r of R) {
    status = {...status}; feedback = {...feedback}; ended = {...ended}; board = {...board};
    for (const n of r.nodes || []) {
      status[n.path] = n.status; feedback[n.path] = n.feedback;
      if (n.status !== "INVALID") ended[n.path] = {status: n.status, feedback: n.feedback};
    }
    Object.assign(board, r.blackboard || {});
    if (r.world) world = r.world;
    states.push({tick: r.tick, t: r.sim_time, status, feedback, ended, board, world, wall_ms: r.wall_ms});
  }
}
const end = D.end || {};
document.getElementById("title").textContent = D.tree + (D.task ? " on " + D.task : "");
const verdict = document.getElementById("verdict");
verdict.textContent = "tree " + (end.status || "?") + ", task " + (end.task_success ? "success" : "failure");
verdict.className = end.task_success ? "ok" : "bad";
// each goal predicate's value, one line each (a trace without them shows the reason)
for (const g of end.goal || (end.reason ? [{text: end.reason, ok: !!end.task_success}] : [])) {
  const li = document.createElement("li");
  li.textContent = g.text;
  li.className = g.ok ? "ok" : "bad";
  document.getElementById("goal").appendChild(li);
}
const scrub = document.getElementById("scrub");
scrub.max = Math.max(0, states.length - 1);
const shapeOf = g => g ? g.querySelector("polygon, ellipse, path") : null;
const label = {};
for (const p of D.paths) {
  const g = document.getElementById(D.ids[p]);
  if (!g) continue;
  g.dataset.path = p;
  g.style.cursor = "pointer";
  const title = g.querySelector("title");
  label[p] = title;
}
// shown status: the current one; a node reset to INVALID keeps a failure (red) and shows
// a finished run faded
function shown(s, p) {
  const now = s.status[p];
  const last = s.ended[p];
  if (now && now !== "INVALID") return {status: now, message: s.feedback[p] || "", faded: false};
  if (last) return {status: last.status, message: last.feedback || "", faded: last.status !== "FAILURE"};
  return null;
}
function paint(i) {
  const s = states[i];
  if (!s) return;
  for (const p of D.paths) {
    const g = document.getElementById(D.ids[p]);
    const shape = shapeOf(g);
    if (!shape) continue;
    const v = shown(s, p);
    shape.setAttribute("fill", v ? COLOURS[v.status] : "#ffffff");
    shape.setAttribute("fill-opacity", v && v.faded ? "0.45" : "1");
    g.dataset.status = v ? v.status : "";
    g.dataset.message = v ? v.message : "";
    if (label[p]) label[p].textContent = p + (v ? " [" + v.status + "] " + v.message : " [not run]");
  }
  document.getElementById("clock").textContent = "t = " + s.t.toFixed(2) + " s, tick " + s.tick + (s.wall_ms !== undefined ? " (" + s.wall_ms.toFixed(1) + " ms)" : "");
  const rows = [];
  for (const p of D.paths) {
    const v = shown(s, p);
    if (v && !v.faded && (v.status === "RUNNING" || v.status === "FAILURE"))
      rows.push("<tr class='" + (v.status === "FAILURE" ? "failed" : "") + "'><td>" + esc(p) + "</td><td>" + v.status + "</td><td>" + esc(v.message) + "</td></tr>");
  }
  document.getElementById("active").innerHTML = "<table>" + rows.join("") + "</table>";
  document.getElementById("board").innerHTML = Object.entries(s.board).map(([k, v]) => "<tr><td>" + esc(k) + "</td><td>" + esc(JSON.stringify(v)) + "</td></tr>").join("");
  document.getElementById("world").innerHTML = "<tr><th>object</th><th>confidence</th><th>keypoints (m)</th></tr>" + s.world.map(o => "<tr><td>" + esc(o.id) + " (" + esc(o.category) + ")</td><td>" + o.confidence.toFixed(2) + "</td><td>" + Object.entries(o.parts).map(([part, a]) => esc(part) + " [" + a.keypoint.map(x => x.toFixed(3)).join(", ") + "]").join("<br>") + "</td></tr>").join("");
  cursor.setAttribute("x1", x(s.t)); cursor.setAttribute("x2", x(s.t));
}
function esc(t) { return String(t).replace(/[&<>"]/g, c => ({"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;"}[c])); }
// the timeline: a row per node, a bar per run (coloured by how it ended), markers for
// failures (red) and retries (a run that starts after a failure of the same node)
const bars = document.getElementById("bars");
const T = Math.max(1e-6, (end.sim_time || (R.length ? R[R.length - 1].sim_time : 1)));
const W = 900, ROW = 11, LEFT = 230;
const x = t => LEFT + (W - LEFT - 10) * t / T;
bars.setAttribute("width", W); bars.setAttribute("height", ROW * D.paths.length + 20);
const NS = "http://www.w3.org/2000/svg";
function el(name, attrs, parent) { const e = document.createElementNS(NS, name); for (const k in attrs) e.setAttribute(k, attrs[k]); (parent || bars).appendChild(e); return e; }
D.paths.forEach((p, row) => {
  const y = 10 + row * ROW;
  const name = el("text", {x: 2 + 8 * (p.split("/").length - 1), y: y + 8, "font-size": 9}); name.textContent = p.split("/").pop();
  let start = null, failed = false;
  for (const r of R) for (const n of r.nodes || []) {
    if (n.path !== p) continue;
    if (n.status === "RUNNING" && start === null) {
      start = r.sim_time;
      if (failed) el("circle", {cx: x(r.sim_time), cy: y + 4, r: 2.5, fill: "#7a4fd6", class: "retry"});
    } else if (n.status === "SUCCESS" || n.status === "FAILURE") {
      const s = start === null ? r.sim_time : start;
      el("rect", {x: x(s), y: y, width: Math.max(1.5, x(r.sim_time) - x(s)), height: ROW - 3, fill: COLOURS[n.status], class: "bar"});
      if (n.status === "FAILURE") el("path", {d: "M" + x(r.sim_time) + " " + y + " l3 8 l-6 0 z", fill: "#b3261e", class: "failure"});
      failed = n.status === "FAILURE"; start = null;
    } else if (n.status === "INVALID" && start !== null) {
      el("rect", {x: x(start), y: y, width: Math.max(1.5, x(r.sim_time) - x(start)), height: ROW - 3, fill: "#bbbbbb", class: "bar"});
      start = null;
    }
  }
});
const cursor = el("line", {y1: 0, y2: ROW * D.paths.length + 20, stroke: "#333", "stroke-width": 1});
bars.addEventListener("click", e => { const r = bars.getBoundingClientRect(); seekTime((e.clientX - r.left - LEFT) / (W - LEFT - 10) * T); });
// the video, in step: frame k is shown at k / fps seconds and was taken at sim_time[k]
const V = D.video;
let video = null;
if (V) {
  video = document.createElement("video");
  video.src = V.src; video.controls = true; video.muted = true; video.preload = "auto";
  document.getElementById("video-box").appendChild(video);
}
function videoTime(t) { if (!V || !V.sim_time.length) return 0; let k = 0; while (k + 1 < V.sim_time.length && V.sim_time[k + 1] <= t) k++; return k / V.fps; }
function simTimeOfVideo(v) { if (!V || !V.sim_time.length) return 0; const k = Math.min(V.sim_time.length - 1, Math.floor(v * V.fps + 1e-6)); return V.sim_time[k]; }
function indexAt(t) { let i = 0; while (i + 1 < states.length && states[i + 1].t <= t + 1e-9) i++; return i; }
let fromVideo = false;
function select(i) { scrub.value = i; paint(i); if (video && !fromVideo) { const vt = videoTime(states[i].t); if (Math.abs(video.currentTime - vt) > 0.05) video.currentTime = vt; } }
function seekTime(t) { select(indexAt(t)); }
scrub.addEventListener("input", () => select(+scrub.value));
if (video) video.addEventListener("timeupdate", () => { if (!video.seeking) { fromVideo = true; select(indexAt(simTimeOfVideo(video.currentTime))); fromVideo = false; } });
// play: simulated time at real speed (with the video when there is one)
let timer = null, playStart = 0, playFrom = 0;
document.getElementById("play").addEventListener("click", () => {
  const button = document.getElementById("play");
  if (timer) { clearInterval(timer); timer = null; button.textContent = "play"; if (video) video.pause(); return; }
  button.textContent = "pause";
  if (video) { video.play(); timer = setInterval(() => {}, 1000); return; }
  playStart = performance.now(); playFrom = states[+scrub.value] ? states[+scrub.value].t : 0;
  timer = setInterval(() => { const t = playFrom + (performance.now() - playStart) / 1000; seekTime(t); if (t >= T) { clearInterval(timer); timer = null; button.textContent = "play"; } }, 50);
});
document.getElementById("tree").addEventListener("click", e => {
  const g = e.target.closest("g.node");
  if (g && g.dataset.path) document.getElementById("node-info").textContent = g.dataset.path + ": " + (g.dataset.status || "not run") + (g.dataset.message ? ", " + g.dataset.message : "");
});
window.acfbtReport = {select, seekTime, states, indexAt, video: () => video, videoTime};
select(states.length ? states.length - 1 : 0);
</script></body></html>
"""
