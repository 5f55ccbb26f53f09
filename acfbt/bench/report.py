"""``acfbt bench report``: how fast a drink serve's run report opens in headless Chromium,
and how large it is with its video."""

from __future__ import annotations

import shutil
import tempfile
import time
from pathlib import Path
from typing import Any


def load_ms(page: Path, repeats: int = 3) -> list[float]:
    """Milliseconds from navigation to the report's script having run, in headless
    Chromium (Playwright driving the system browser), each of ``repeats`` fresh loads."""
    from playwright.sync_api import sync_playwright

    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        raise RuntimeError("Chromium is not installed (make setup's system step installs it)")
    out = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=exe, args=["--no-sandbox"])
        for _ in range(repeats):
            tab = browser.new_page()
            start = time.perf_counter()
            tab.goto(page.resolve().as_uri())
            tab.wait_for_function("window.acfbtReport !== undefined")
            out.append((time.perf_counter() - start) * 1000)
            tab.close()
        browser.close()
    return out


def bench_report(tree: str = "drink_serve", seed: int = 0) -> dict[str, Any]:
    """Run the library tree (oracle perception, a development seed) with a real-time video
    and its report, then open the report in headless Chromium."""
    from acfbt.bench.episode import LIBRARY
    from acfbt.run.episode_factory import EpisodePool
    from acfbt.trees.executor import run_tree
    from acfbt.trees.loader import load_tree
    from acfbt.trees.run_report import write_run_report
    from acfbt.trees.video import VideoRecorder

    spec = load_tree(LIBRARY / f"{tree}.yaml")
    pool = EpisodePool()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        try:
            episode = pool.get(spec.task, spec.perception, seed)
            writer = VideoRecorder(folder / "run.mp4", episode)
            trace = folder / "run.trace.jsonl"
            result = run_tree(spec, episode, 150.0, seed=seed, trace=trace, on_tick=writer.on_tick)
            writer.close()
        finally:
            pool.close()
        page = write_run_report(spec, trace, folder / "run.html", video=folder / "run.mp4")
        times = sorted(load_ms(page))
        return {
            f"{tree}_ticks": result.ticks,
            "report_load_ms_median": round(times[len(times) // 2], 1),
            "report_load_ms_max": round(times[-1], 1),
            "report_html_mb": round(page.stat().st_size / 1e6, 3),
            "report_video_mb": round((folder / "run.mp4").stat().st_size / 1e6, 3),
            "report_total_mb": round(
                (page.stat().st_size + (folder / "run.mp4").stat().st_size) / 1e6, 3
            ),
        }
