"""Seeding the planners' C++ random number generators, so the same episode seed plans the
same motions.

mplib 0.1.1 has no seed of its own: its IK restarts draw from pinocchio's
``randomConfiguration`` (Eigen's ``Random``, i.e. libc ``rand``) and RRTConnect samples
from OMPL's ``RNG``, whose instances are seeded from a process-wide seed generator (seeded
from the clock unless ``ompl::RNG::setSeed`` is called). Without this, a worker that has
run other episodes before plans differently from a fresh process, and seeded trials do
not repeat.
"""

from __future__ import annotations

import ctypes
from functools import lru_cache

OMPL_SET_SEED = "_ZN4ompl3RNG7setSeedEm"  # static void ompl::RNG::setSeed(std::uint_fast32_t)


@lru_cache(maxsize=1)
def _ompl() -> ctypes.CDLL:
    """The OMPL library mplib's extension loaded (found in this process's memory map)."""
    import mplib.pymp  # noqa: F401  (loads libompl)

    with open("/proc/self/maps") as maps:
        paths = {line.split()[-1] for line in maps if "libompl" in line}
    if not paths:
        raise RuntimeError("mplib is loaded but no libompl is mapped: cannot seed RRTConnect")
    return ctypes.CDLL(sorted(paths)[0])


def seed_planning(seed: int) -> None:
    """Seed IK restarts (libc ``rand``) and RRTConnect (OMPL) from ``seed``."""
    value = (int(seed) * 2654435761 + 1) % (2**31 - 1) or 1  # OMPL refuses 0
    ctypes.CDLL(None).srand(ctypes.c_uint(value))
    getattr(_ompl(), OMPL_SET_SEED)(ctypes.c_ulong(value))
