#!/usr/bin/env python3
"""The README's two screenshots, taken in headless Chromium (Playwright, the system browser):

    python scripts/readme-screenshots.py RUN_REPORT.html EVAL_REPORT.html [--at SECONDS]

The run report is scrubbed to ``--at`` simulated seconds (default: the middle of the
episode) before its screenshot; both are written to docs/img/.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

from playwright.sync_api import sync_playwright

ROOT = Path(__file__).resolve().parents[1]


def main(run_page: Path, eval_page: Path, at: float | None) -> None:
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    out = ROOT / "docs" / "img"
    out.mkdir(parents=True, exist_ok=True)
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=exe, args=["--no-sandbox"])
        page = browser.new_page(viewport={"width": 1400, "height": 1000})
        page.goto(run_page.resolve().as_uri())
        page.wait_for_function("window.acfbtReport !== undefined")
        page.wait_for_function(
            "!document.querySelector('video') || document.querySelector('video').readyState >= 2"
        )
        t = (
            at
            if at is not None
            else page.evaluate(
                "(() => { const s = window.acfbtReport.states; return s[s.length - 1].t / 2; })()"
            )
        )
        page.evaluate(f"window.acfbtReport.seekTime({t})")
        page.wait_for_timeout(800)  # the video frame at that time
        page.screenshot(path=str(out / "run-report.png"))
        page = browser.new_page(viewport={"width": 1400, "height": 900})
        page.goto(eval_page.resolve().as_uri())
        page.screenshot(path=str(out / "eval-report.png"))
        browser.close()
    print(f"wrote {out / 'run-report.png'} and {out / 'eval-report.png'}")


if __name__ == "__main__":
    args = sys.argv[1:]
    when = None
    if "--at" in args:
        i = args.index("--at")
        when = float(args[i + 1])
        del args[i : i + 2]
    if len(args) != 2:
        sys.exit(__doc__)
    main(Path(args[0]), Path(args[1]), when)
