"""The evaluation benchmark runs (with fake trials) and skips without its tree."""

from __future__ import annotations

import pytest

from acfbt.bench.eval import _spin, bench_eval_workers, cpu_scaling_reference

from .trialfns import PROVIDER_FN, TRIAL_FN


def test_bench_eval_workers_with_fakes(fixtures, calls):
    out = bench_eval_workers(
        4,
        tree=fixtures / "scoping.yaml",
        trial_fn=TRIAL_FN,
        provider_fn=PROVIDER_FN,
        reference_units=1,
    )
    assert out["trials"] == 4 and out["errors_1w"] == 0 and out["errors_2w"] == 0
    assert out["trials_per_min_1w"] > 0 and out["trials_per_min_2w"] > 0
    assert out["ratio_2w_over_1w"] > 0 and out["ratio_2w_over_1w_after_startup"] > 0
    assert out["reference_cpu_ratio_2p_over_1p"] > 0
    assert out["eval_ratio_over_reference"] == (
        out["ratio_2w_over_1w"] / out["reference_cpu_ratio_2p_over_1p"]
    )


def test_cpu_reference_does_a_fixed_amount_of_work_per_process():
    assert _spin(1) == _spin(1) == sum(i * i % 7 for i in range(1_000_000))
    out = cpu_scaling_reference((1, 2), units=1)
    assert out["units_per_s_1p"] > 0 and out["units_per_s_2p"] > 0
    assert out["ratio_2p_over_1p"] == out["units_per_s_2p"] / out["units_per_s_1p"]


def test_bench_eval_workers_skips_without_tree(tmp_path):
    assert "skipped" in bench_eval_workers(2, tree=tmp_path / "none.yaml")


def test_a_tick_is_charged_to_the_running_skill_and_its_phase():
    from acfbt.bench.phases import phase_of

    assert phase_of("drink_serve/pour_into[0]/pour", "tilt 130 deg to pour") == (
        "pour: tilt N deg to pour"
    )
    assert phase_of("t/grasp", "move to pre-grasp (mug handle yaw +20 tilt 0)") == (
        "grasp: move to pre-grasp"
    )
    assert phase_of("t/wait[2]", "") == "wait"


def test_bench_contact_runs_the_default_offset_first_and_divides_by_it(monkeypatch):
    import acfbt.bench.contact as contact

    asked = []

    def fake_episode(seeds, tree, perception, *, options, startup):
        asked.append((tuple(seeds), options, startup))
        fast = "particle_contact_offset" in options
        return {
            "successes": "5/5",
            "sim_time_mean_s": 60.0,
            "pour_ratio_mean": 0.95,
            "ik_solves_p50": 700,
            "wall_time_mean_s": 40.0 if fast else 50.0,
            "physics_wall_s": 20.0 if fast else 30.0,
            "floor_wall_s": 3.0,
            "floor_ratio": 13.3 if fast else 16.7,
        }

    monkeypatch.setattr(contact, "bench_episode", fake_episode)
    out = contact.bench_contact(offsets=(0.005,), seeds=(0, 1))
    assert asked == [((0, 1), {}, False), ((0, 1), {"particle_contact_offset": 0.005}, False)]
    default, small = out["offsets"]
    assert default["particle_contact_offset"] == 0.02 and default["physics_ratio"] == 1.0
    assert small["physics_ratio"] == round(20 / 30, 3) and small["wall_ratio"] == 0.8


def test_several_benchmarks_run_each_in_a_fresh_process(monkeypatch, capsys):
    import json
    import subprocess
    from types import SimpleNamespace

    import acfbt.bench as bench_module

    commands, real_run = [], subprocess.run

    def fake_run(command, **kwargs):
        if "bench" not in command:  # git, for the commit
            return real_run(command, **kwargs)
        commands.append(command)
        name = command[command.index("bench") + 1]
        if name == "tree":
            return SimpleNamespace(
                stdout="", stderr="Traceback\nRuntimeError: boom\n", returncode=1
            )
        return SimpleNamespace(stdout=json.dumps({name: {"figure": 1.5}}), stderr="", returncode=0)

    monkeypatch.setattr(subprocess, "run", fake_run)
    monkeypatch.setattr(bench_module, "run_benchmark", lambda name: pytest.fail("ran in-process"))
    bench_module.bench(["sim", "tree"], as_json=True)
    out = json.loads(capsys.readouterr().out)
    assert [c[-3:] for c in commands] == [["bench", "sim", "--json"], ["bench", "tree", "--json"]]
    assert out["sim"] == {"figure": 1.5}
    assert out["tree"] == {"error": "the benchmark's process failed: RuntimeError: boom"}
