"""The flap convergence sweep's collection, Richardson rows and table on synthetic summaries."""

import json
from pathlib import Path

import pytest

from solver.studies import flap_convergence as fc


def fake_run(folder: Path, dp: float, power: float, theta: float, detrended: float | None = None):
    folder.mkdir(parents=True)
    s = {"diverged": False, "particles": int(1 / dp**2), "steps": int(1 / dp), "wall_time_s": 1 / dp**2.5, "device": "test",
         "wave_scene": {"height_m": 0.147, "dp_m": dp, "tank_length_m": 15.4},
         "mean_power_total_w": power, "theta_amplitude_rad": [theta],
         "theta_amplitude_detrended_rad": [theta if detrended is None else detrended], "capture_factor": power / 100, "power_window_s": [10, 19]}
    (folder / "summary.json").write_text(json.dumps(s))


def test_collect_extrapolates_power_and_angle(tmp_path):
    for hdp in (10, 15, 20):
        dp = 0.147 / hdp
        fake_run(tmp_path / f"sized_hdp{hdp}", dp, 5.0 - 40 * dp**2, 0.2 - 3 * dp**2)
    rows = fc.collect(tmp_path)
    est = [r for r in rows if r["estimated"]]
    assert len(rows) == 4 and len(est) == 1
    assert est[0]["mean_power_total_w"] == pytest.approx(5.0, rel=1e-6)
    assert est[0]["theta_amplitude_rad"] == pytest.approx(0.2, rel=1e-6)
    assert est[0]["mean_power_total_w_order"] == pytest.approx(2.0, rel=1e-4)


def half_converged_series(folder: Path) -> None:
    # Power and plain amplitude converge; the detrended amplitude rises then falls.
    for hdp, wiggle in ((10, 0.0), (15, 0.01), (20, 0.0)):
        dp = 0.147 / hdp
        fake_run(folder / f"sized_hdp{hdp}", dp, 5.0 - 40 * dp**2, 0.2 - 3 * dp**2, 0.21 - 3 * dp**2 + wiggle)


def test_a_metric_without_a_monotone_triple_gets_no_estimate(tmp_path):
    # Its estimate is left empty while the others are still extrapolated.
    half_converged_series(tmp_path)
    est = [r for r in fc.collect(tmp_path) if r["estimated"]]
    assert len(est) == 1 and est[0]["theta_amplitude_detrended_rad"] is None
    assert est[0]["mean_power_total_w"] == pytest.approx(5.0, rel=1e-6)


def test_chart_is_drawn_with_an_empty_estimate(tmp_path):
    pytest.importorskip("matplotlib")  # the [plots] extra; CI installs the base package only
    half_converged_series(tmp_path)
    assert fc.main(["--out", str(tmp_path), "--plot-only"]) == 0
    assert (tmp_path / "flap_convergence.png").stat().st_size > 0
