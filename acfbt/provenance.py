"""Where a measurement came from: the code's commit and the machine it ran on.

Every evaluation record carries both, so a results page built from records can say at which
commit and on which CPU its rows were measured, and a page that mixes commits shows it.
"""

from __future__ import annotations

import functools
import os
import platform
import subprocess
from pathlib import Path


def _git(root: Path, *args: str) -> str:
    return subprocess.run(
        ["git", "-C", str(root), *args], capture_output=True, text=True, timeout=10, check=True
    ).stdout.strip()


@functools.cache
def commit() -> str | None:
    """The git commit of the acfbt source tree (``"<sha>-dirty"`` with uncommitted changes
    to tracked files), or None outside a git checkout of acfbt itself."""
    root = Path(__file__).resolve().parent.parent
    try:
        if Path(_git(root, "rev-parse", "--show-toplevel")).resolve() != root:
            return None  # installed inside another repository's tree: not its commit
        sha = _git(root, "rev-parse", "HEAD")
        dirty = _git(root, "status", "--porcelain", "--untracked-files=no", "--", "acfbt")
    except (OSError, subprocess.SubprocessError):
        return None
    return f"{sha}-dirty" if dirty else sha or None


def cpu_model() -> str:
    """The CPU's model name (``/proc/cpuinfo``), else what ``platform`` knows."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown"


@functools.cache
def machine() -> dict[str, object]:
    """``{"cores", "cpu", "system"}`` of this machine."""
    return {
        "cores": os.cpu_count() or 1,
        "cpu": cpu_model(),
        "system": f"{platform.system()} {platform.release()}",
    }
