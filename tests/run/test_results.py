"""The results file: append + fsync, torn last line tolerated, other damage located."""

from __future__ import annotations

import json

import pytest

from acfbt.errors import UserError
from acfbt.run.results import ResultsWriter, TrialRecord, read_results


def _rec(seed):
    return TrialRecord(
        row="r", tree="/t.yaml", seed=seed, perception="oracle", status="FAILURE",
        task_success=False, reason="dropped", failure_reason="t/lift: slipped", sim_time=1.5,
        wall_time=0.25, ticks=7,
    )  # fmt: skip


def test_round_trip_and_fields(tmp_path):
    path = tmp_path / "r.jsonl"
    with ResultsWriter(path) as w:
        w.append(_rec(0))
        w.append(_rec(1))
    lines = path.read_text().splitlines()
    assert len(lines) == 2
    assert set(json.loads(lines[0])) == {
        "row", "tree", "seed", "perception", "status", "task_success", "reason",
        "failure_reason", "sim_time", "wall_time", "ticks", "error",
    }  # fmt: skip
    assert read_results(path) == [_rec(0), _rec(1)]


def test_torn_last_line_is_ignored_with_a_warning(tmp_path):
    path = tmp_path / "r.jsonl"
    with ResultsWriter(path) as w:
        w.append(_rec(0))
    full = json.dumps(_rec(1).to_json())
    with path.open("a") as f:
        f.write(full[: len(full) // 2])  # a crash mid-write
    with pytest.warns(UserWarning, match=r"r.jsonl:2: ignoring a truncated last line"):
        assert [r.seed for r in read_results(path)] == [0]
    with ResultsWriter(path) as w:  # the torn tail is dropped before appending
        w.append(_rec(2))
    assert [r.seed for r in read_results(path)] == [0, 2]


def test_malformed_middle_line_names_file_and_line(tmp_path):
    path = tmp_path / "r.jsonl"
    good = json.dumps(_rec(0).to_json())
    path.write_text(f"{good}\nnot json\n{good}\n")
    with pytest.raises(UserError, match=r"r.jsonl:2: malformed result line"):
        read_results(path)
    path.write_text(f'{good}\n{{"seed": 1}}\n')
    with pytest.raises(UserError, match=r"r.jsonl:2: malformed result line: missing"):
        read_results(path)


def test_a_bad_last_line_that_no_interrupted_write_explains_is_an_error(tmp_path):
    """Only an undecodable line without its newline is a torn write (``ResultsWriter``
    repairs exactly that one); a complete bad last line must not vanish, or it would become
    a middle line after the next append."""
    path = tmp_path / "r.jsonl"
    good = json.dumps(_rec(0).to_json())
    path.write_text(f"{good}\nnot json\n")
    with pytest.raises(UserError, match=r"r.jsonl:2: malformed result line"):
        read_results(path)
    path.write_text(f'{good}\n{{"seed": 1}}')  # valid JSON, no newline: not torn, not a record
    with pytest.raises(UserError, match=r"r.jsonl:2: malformed result line: missing"):
        read_results(path)
