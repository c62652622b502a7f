"""benchmarks/period_table.py on synthetic run folders: periods aligned to the run's end, the change
between two runs, and a clear error for a missing flap."""

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from solver.studies import period_table as pt

TINY = Path("configs/tiny/single_flap.yaml")  # T = 0.8 s, duration 2.0 s


def fake_run(folder: Path, amp: float, nu: float = 0.5) -> Path:
    folder.mkdir(parents=True)
    shutil.copy(TINY, folder / "config.yaml")
    w = 2 * math.pi / 0.8
    t = np.arange(0, 2.0 + 1e-9, 0.02)
    theta = amp * np.sin(w * t)
    energy = nu * amp**2 * w**2 * (t / 2 - np.sin(2 * w * t) / (4 * w))  # integral of nu Omega^2
    lines = ["t_s,theta_0_rad,energy_0_j"] + [f"{a:.6f},{b:.9e},{c:.9e}" for a, b, c in zip(t, theta, energy)]
    (folder / "timeseries.csv").write_text("\n".join(lines) + "\n")
    return folder


def test_table_compares_two_runs_period_by_period(tmp_path, capsys):
    a, b = fake_run(tmp_path / "coarse", 0.10), fake_run(tmp_path / "fine", 0.11)
    assert pt.main([str(a), str(b), "--csv", str(tmp_path / "periods.csv")]) == 0
    out = capsys.readouterr().out
    assert "P 0.40 s" in out and "P 1.20 s" in out and "P 0.00 s" not in out  # periods end at 2.0 s
    last = out.strip().splitlines()[-1]
    assert last.startswith("| fine against coarse |")
    assert last.count("+21.0 %") == 2 and last.count("+10.0 %") == 2  # power ~ amp^2, amplitude ~ amp
    power = 0.5 * 0.5 * 0.10**2 * (2 * math.pi / 0.8) ** 2
    assert f"{power:.2f}" in out
    assert len((tmp_path / "periods.csv").read_text().splitlines()) == 1 + 2 * 2


def test_finished_run_gets_the_detrended_window_amplitude(tmp_path, capsys):
    # A summary without the detrended key (written before it): the fit is made from the time series;
    # a mean drifting 0.01 rad per period leaks into the plain fit but not into this one.
    run = fake_run(tmp_path / "leaning", 0.10)
    lines = (run / "timeseries.csv").read_text().splitlines()
    rows = [line.split(",") for line in lines[1:]]
    drifted = [f"{r[0]},{float(r[1]) - 0.01 * float(r[0]) / 0.8:.9e},{r[2]}" for r in rows]
    (run / "timeseries.csv").write_text("\n".join([lines[0], *drifted]) + "\n")
    (run / "summary.json").write_text(json.dumps({"theta_amplitude_rad": [0.0987], "power_window_s": [0.4, 2.0]}))
    assert pt.main([str(run)]) == 0
    assert "theta amplitude 0.0987 rad, detrended 0.1000 rad" in capsys.readouterr().out


def test_missing_flap_column_is_named(tmp_path, capsys):
    run = fake_run(tmp_path / "one", 0.1)
    with pytest.raises(SystemExit) as exc:
        pt.main([str(run), "--flap", "1"])
    assert exc.value.code == 2
    assert "theta_1_rad" in capsys.readouterr().err


def test_spread_of_finished_runs(tmp_path, capsys):
    # Three finished runs of one config: the last line gives the mean and full range of the window values.
    runs = []
    for name, power, amp in (("a", 9.0, 0.10), ("b", 10.0, 0.11), ("c", 11.0, 0.12)):
        run = fake_run(tmp_path / name, amp)
        (run / "summary.json").write_text(json.dumps({"theta_amplitude_rad": [amp], "theta_amplitude_detrended_rad": [amp],
                                                      "mean_power_w": [power], "power_window_s": [0.4, 2.0]}))
        runs.append(str(run))
    assert pt.main(runs) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith("spread over 3 finished runs")
    assert "P_e mean 10.00 W/m, range 9.00-11.00 (20.0 % of the mean)" in last
    assert "detrended theta mean 0.1100 rad, range 0.1000-0.1200 (18.2 % of the mean)" in last
