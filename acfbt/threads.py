"""numpy's BLAS on one thread in every acfbt process.

acfbt's arrays are small (poses, joint vectors, point clouds of a few thousand points), so a
second OpenBLAS thread does no useful work: between calls it spins in ``sched_yield``. In a
drink-serving episode (the demo's, ``make demo``) that thread burnt 44 s of CPU, 36 s of it in the
kernel, beside a 61 s episode: a core that rendering, torch and a second evaluation worker
then lack. One thread took the episode's CPU time from 118 s to 74 s.
"""

from __future__ import annotations

import os

BLAS_THREADS = "OPENBLAS_NUM_THREADS"


def single_threaded_blas() -> None:
    """Ask for one BLAS thread (read when numpy loads, so call this first; a value the user
    set in the environment is kept, and processes started from here inherit it)."""
    os.environ.setdefault(BLAS_THREADS, "1")
