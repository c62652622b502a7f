"""The tiny single-flap scene on the CPU: a hinged flap driven by waves, power bookkeeping and bounds.

configs/tiny/single_flap.yaml: d = 0.2 m, H = 0.04 m, T = 0.8 s, dp = 0.02 m (H/dp = 2: a smoke
scene, not an accuracy case), one 0.14 m flap with nu = 0.5 N m s/rad, 2 s simulated (~20 s).
"""

import csv

import numpy as np
import pytest

from solver.config import load_config
from solver.running.runner import run_case


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("tiny_flap")
    summary = run_case(load_config("configs/tiny/single_flap.yaml"), out, device="cpu")
    with open(out / "timeseries.csv") as fh:
        rows = list(csv.DictReader(fh))
    return summary, {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def test_flap_moves_and_run_is_healthy(tiny_run):
    s, ts = tiny_run
    assert not s["diverged"]
    assert 0.005 < s["theta_amplitude_rad"][0] < 0.5  # the waves rock the flap, within reason
    assert np.all(np.isfinite(ts["theta_0_rad"]))


def test_energy_counter_is_the_integral_of_nu_omega_squared(tiny_run):
    # The counter sums nu Omega^2 dt every step; the samples (every 0.02 s, T = 0.8 s) integrate it
    # by the trapezoid rule: they agree to the sampling error (stated: 3 %).
    s, ts = tiny_run
    integral = np.trapezoid(ts["power_0_w"], ts["t_s"])
    assert ts["energy_0_j"][-1] == pytest.approx(integral, rel=0.03)
    assert ts["energy_0_j"][-1] > 0


def test_absorbed_power_below_the_incident_flux(tiny_run):
    s, ts = tiny_run
    flux = s["incident_energy_flux_w_m"]
    assert ts["energy_0_j"][-1] < flux * ts["t_s"][-1]  # cannot absorb more than ever arrived
    assert 0 < s["capture_factor"] < 0.5  # single flap: 2D bound for a body radiating both ways
    assert s["capture_factor_per_flap"] == [pytest.approx(s["capture_factor"])]
    assert s["mean_power_total_w"] == pytest.approx(sum(s["mean_power_w"]))
    lin = s["linear_theory_isolated_flap"]  # the potential-flow reference beside it (surface-piercing flap)
    assert len(lin) == 1 and 0 < lin[0]["capture_factor"] <= 0.5


def test_dual_flaps_report_each_flap(tmp_path):
    # Two flaps 1 L apart (the paper's middle spacing): per-flap lists, totals, and a longer sized tank.
    cfg = load_config("configs/tiny/single_flap.yaml", ["flaps.count=2", "flaps.spacing_wavelengths=1.0",
                                                        "pto.damping=[0.5, 1.0]", "run.duration_s=1.8"])
    s = run_case(cfg, tmp_path, device="cpu")
    sc = s["wave_scene"]
    assert sc["flaps_x_m"][1] - sc["flaps_x_m"][0] == pytest.approx(sc["wavelength_m"])
    assert sc["tank_length_m"] == pytest.approx(4.5 * sc["wavelength_m"])  # 1 L + 1 L between + 1 L + 1.5 L
    assert len(s["mean_power_w"]) == 2 and len(s["theta_amplitude_rad"]) == 2
    assert s["mean_power_total_w"] == pytest.approx(sum(s["mean_power_w"]))
    assert s["capture_factor"] == pytest.approx(sum(s["capture_factor_per_flap"]))
    with open(tmp_path / "timeseries.csv") as fh:
        header = fh.readline().strip().split(",")
    assert {"theta_1_rad", "power_1_w", "energy_1_j"} <= set(header)
