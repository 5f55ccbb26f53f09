"""Failure reasons grouped into classes, so a results table can say *why* trials failed.

A trial's ``failure_reason`` is specific (``"stir/select[0]: no bowl in the world model (run
detect first?)"``); its class is what a reader compares across rows and commits
(``"perception: no bowl detected"``). The rules below are tried in order; a reason that none
matches keeps its skill's name and its first clause, numbers written as ``N``.
"""

from __future__ import annotations

import re

RULES: tuple[tuple[str, str], ...] = (
    (r"^crash:", "crash (worker died)"),
    (r"^error:", "error (exception in the code)"),
    (r"^timeout", "timeout"),
    (r"select(\[\d+\])?: no (\w+) in the world model", r"perception: no \2 detected"),
    (r"select(\[\d+\])?: no (\w+) affording (\w+) in", r"perception: no \2 with its \3 seen"),
    (r"select(\[\d+\])?: no (\w+) seen at most", r"perception: every \2 seen wider than allowed"),
    (
        r"select(\[\d+\])?: no (\w+) affording (\w+) seen at most",
        r"perception: every \2 with its \3 seen wider than allowed",
    ),
    (r"has no (\w+) part", r"perception: \1 part not seen"),
    (r"not detected|no object detected|nothing detected", "perception: not detected"),
    (r"closed on nothing", "grasp: closed on nothing"),
    (r"no reachable grasp", "grasp: no reachable candidate"),
    (r"no grasp held", "grasp: no candidate held"),
    (r"pourer slipped", "pour: pourer slipped"),
    (r"spoon slipped", "stir: spoon slipped"),
    (r"held object slipped", "place: object slipped"),
    (r"slipped", "lift: object slipped"),
    (r"no path to lift", "lift: no path"),
    (r"no reachable stirring pose", "stir: no reachable pose"),
    (r"(\w+)(\[\d+\])?: planner found no path (to )?([a-z ]*[a-z])", r"\1: no path (\4)"),
    (r"^evaluator:.*poured: .* no.*stirred: .* no", "pour and stir: below target"),
    (r"^evaluator:.*poured only", "pour: nothing poured"),
    (r"^evaluator:.*poured: \d+ of \d+ particles", "pour: ratio below target"),
    (r"^evaluator:.*head came no closer", "stir: scoop off the keypoint"),
    (r"^evaluator:.*stirred only", "stir: too little stirring"),
    # the reasons of records made before goals were predicates
    (r"^evaluator:.*received \d+ of \d+ particles.*;\s*stir", "pour and stir: below target"),
    (r"^evaluator:.*received \d+ of \d+ particles", "pour: ratio below target"),
    (r"^evaluator:.*scoop came no closer", "stir: scoop off the keypoint"),
    (r"^evaluator:.*not lifted", "grasp: object not lifted"),
    (r"^evaluator:.*dropped", "grasp: object dropped"),
)
"""(regular expression searched in the reason, class; ``\\N`` refers to its groups)."""

_NUMBER = re.compile(r"[-+]?\d+(\.\d+)?")
_COMPILED = tuple((re.compile(pattern), cls) for pattern, cls in RULES)


def failure_class(reason: str | None) -> str:
    """The class of one failure reason."""
    if not reason:
        return "unknown"
    for pattern, cls in _COMPILED:
        m = pattern.search(reason)
        if m:
            return m.expand(cls)
    where, sep, what = reason.partition(": ")
    skill = re.sub(r"\[\d+\]$", "", where.rsplit("/", 1)[-1]) if sep else "tree"
    clause = re.split(r"[;(]", what if sep else reason, maxsplit=1)[0].strip()
    return f"{skill}: {_NUMBER.sub('N', clause)}"
