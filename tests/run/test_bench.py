"""The evaluation benchmark runs (with fake trials) and skips without its tree."""

from __future__ import annotations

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
