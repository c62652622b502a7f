"""The sweep's Richardson extrapolation and table on synthetic data (no simulation)."""

import json

import pytest

from solver.studies import speed_accuracy as sa


def test_richardson_recovers_limit_and_order_with_uneven_spacing():
    f = lambda h: 0.147 - 3.0 * h**1.7
    dps = [0.0147, 0.0098, 0.00735]
    f0, p = sa.richardson(dps, [f(h) for h in dps])
    assert f0 == pytest.approx(0.147, rel=1e-9) and p == pytest.approx(1.7, rel=1e-6)
    assert sa.richardson(dps[:2], [f(h) for h in dps[:2]]) is None
    assert sa.richardson(dps, [0.13, 0.14, 0.13]) is None  # not monotone: no estimate


def test_collect_marks_extrapolated_rows(tmp_path):
    for i, (hdp, h) in enumerate([(10, 0.13), (15, 0.137), (20, 0.14)]):
        d = tmp_path / f"sized_hdp{hdp}"
        d.mkdir()
        dp = 0.147 / hdp
        (d / "summary.json").write_text(json.dumps({
            "diverged": False, "particles": 1000 * (i + 1), "steps": 10, "wall_time_s": 10.0 * (i + 1), "device": "x",
            "wave_height_structure_m": h, "wave_height_error": h / 0.147 - 1,
            "wave_scene": {"height_m": 0.147, "dp_m": dp, "tank_length_m": 15.4}}))
    rows = sa.collect(tmp_path)
    est = [r for r in rows if r["estimated"]]
    assert len(rows) == 4 and len(est) == 1 and est[0]["wave_height_m"] > 0.14
    sa.write_table(tmp_path, rows)
    assert (tmp_path / "results.csv").read_text().count("\n") == 5


def test_series_stops_at_a_stopped_run_and_skips_finished_ones(tmp_path, monkeypatch, capsys):
    # A series under a time limit: finished runs are skipped, the run that got SIGTERM ends the series
    # (its checkpoint stays), and nothing after it starts.
    from solver.errors import RunStopped

    (tmp_path / "sized_hdp10").mkdir()
    (tmp_path / "sized_hdp10" / "summary.json").write_text("{}")
    started = []

    def fake_run_case(cfg, folder, device=None, resume=False):
        started.append(folder.name)
        raise RunStopped(folder, 12.3, "SIGTERM")

    monkeypatch.setattr(sa, "run_case", fake_run_case)
    sa.run_series(4, [10, 15, 20], ["sized"], "cpu", tmp_path, float("inf"), [])
    assert started == ["sized_hdp15"]
    assert "rerun the series to continue" in capsys.readouterr().out
