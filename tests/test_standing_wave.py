"""The closed-tank standing wave (issue 23) against linear theory at two resolutions (CPU).

configs/validation/standing_wave.yaml: L = 0.5 m, d = 0.25 m, first mode (kd = pi/2), a = 5 mm, three
periods from the linear velocity field. Measured on this code (benchmarks/RESULTS.md, "Standing
wave"): period -4.9 % / -4.1 % and loss 15 % / 9 % a period at 20 / 30 particles over the depth,
against the 0.9 % / 0.6 % the artificial viscosity alone would take: the scheme dissipates an order
of magnitude more than its viscosity. The tolerances below hold that state (DBC walls, the default)
and fail if it gets worse or stops converging. Most of the period error is the DBC walls holding the
contact line (RESULTS.md, "The contact line"): the last test runs the wave with extrapolated walls.
"""

import math

import numpy as np
import pytest

from solver import load_config
from solver.cases.standing_wave import period_and_decay
from solver.flume.wave_theory import standing_wave
from solver.running.runner import run_case

CONFIG = "configs/validation/standing_wave.yaml"


def test_period_and_decay_of_a_damped_sine():
    t = np.linspace(0, 3, 3001)
    y = 0.004 * np.exp(-0.3 * t) * np.sin(2 * math.pi * t / 0.8 + 0.2)
    fit = period_and_decay(t, y)
    assert fit["period_s"] == pytest.approx(0.8, rel=1e-3) and fit["decay_rate_per_s"] == pytest.approx(0.3, rel=0.02)


def test_velocity_field_is_the_linear_mode():
    sw = standing_wave(0.5, 0.25, 1, 0.005)
    k, omega = sw["wavenumber_rad_m"], sw["omega_rad_s"]
    assert omega**2 == pytest.approx(9.81 * k * math.tanh(k * 0.25))
    # no flow through the walls or the bed; w at the surface is d eta / dt = a omega cos(k x)
    assert np.abs(sw["velocity"]([0.0, 0.5], [0.1, 0.2])[:, 0]).max() < 1e-12
    assert np.abs(sw["velocity"]([0.1, 0.3], [0.0, 0.0])[:, 1]).max() < 1e-12
    assert sw["velocity"](0.0, 0.25)[1] == pytest.approx(0.005 * omega)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = {}
    for depth_over_dp in (20, 30):
        folder = tmp_path_factory.mktemp(f"standing_{depth_over_dp}")
        out[depth_over_dp] = run_case(load_config(CONFIG, [f"sph.dp={0.25 / depth_over_dp!r}"]), folder, device="cpu")
    return out


def test_period_against_linear_theory_at_two_resolutions(runs):
    coarse, fine = runs[20], runs[30]
    for s in (coarse, fine):
        assert s["crossings"] >= 5
        assert abs(s["period_error"]) < 0.06  # today -4.9 % and -4.1 %
        assert 0.85 < s["first_peak_over_linear"] < 1.05
    assert abs(fine["period_error"]) < abs(coarse["period_error"])  # it converges towards theory


def test_decay_at_two_resolutions(runs):
    coarse, fine = runs[20], runs[30]
    assert fine["decay_per_period"] < coarse["decay_per_period"] < 0.2  # today 9 % and 15 % a period
    for s in (coarse, fine):  # more than the artificial viscosity alone: the excess issue 23 is about
        assert s["decay_per_period"] > s["decay_per_period_viscous_estimate"]


def test_verlet_keeps_the_standing_wave(tmp_path):
    """The knob map once found Verlet letting this wave's density out of its band at 0.72 s (d/dp 20):
    its leapfrog spanned 2 dt where the step before had been shortened to land on an output time. With
    the leap over the two steps it took (test_stability's test_verlet_leaps_over_the_steps_it_took) it
    runs the three periods like the symplectic scheme: period -5.06 % against -4.93 %, loss 15.3 % a
    period against 14.8 % (benchmarks/RESULTS.md, "Verlet on the CPU's knob maps after its step fix")."""
    s = run_case(load_config(CONFIG, ["sph.integrator=verlet"]), tmp_path / "verlet", device="cpu")
    assert s["integrator"] == "verlet" and not s["diverged"] and s["crossings"] >= 5
    assert abs(s["period_error"]) < 0.06  # the symplectic run's bound at this resolution
    assert s["decay_per_period_viscous_estimate"] < s["decay_per_period"] < 0.2


def test_extrapolated_walls_free_the_contact_line(tmp_path):
    """With DBC the wall particles' density, summed by continuity and held at rho0 or above, ratchets up
    where the surface passes them, and the contact line at each wall barely moves (its column rises
    and falls by less than half the wave: benchmarks/RESULTS.md, "The contact line"), which shortens
    the period. Wall pressure extrapolated from the fluid (sph.boundary_density = extrapolated) frees
    it: at d/dp 20 and a = 16 mm (1.3 dp) the period is 1.1 % short of linear theory against 4.5 % with
    DBC, and the loss 5.1 % a period against 9.2 %."""
    cfg = load_config(CONFIG, ["sph.boundary_density=extrapolated", "standing_wave.amplitude_m=0.016"])
    s = run_case(cfg, tmp_path / "extrapolated", device="cpu")
    assert s["crossings"] >= 5
    assert abs(s["period_error"]) < 0.02
    assert s["decay_per_period_viscous_estimate"] < s["decay_per_period"] < 0.07


def test_surface_band_left_unshifted_halves_the_loss(tmp_path):
    """What extrapolated walls leave of the loss is mostly particle shifting in the band just below the
    free surface (1.5 <= div r < 1.9; benchmarks/RESULTS.md, "Standing wave (issue 23), session 20"):
    over six periods at d/dp 20 and a = 16 mm the loss is 7.3 % a period with the default threshold
    1.5 and 3.5 % with sph.shifting.free_surface_threshold = 1.9, the period -1.5 % and -0.7 %. The
    bounds fail if the band's share comes back (halfway between the two measured losses)."""
    cfg = load_config(CONFIG, ["sph.boundary_density=extrapolated", "standing_wave.amplitude_m=0.016",
                               "sph.shifting.free_surface_threshold=1.9", "run.duration_s=5.2"])
    s = run_case(cfg, tmp_path / "unshifted_band", device="cpu")
    assert not s["diverged"] and s["crossings"] >= 11
    assert abs(s["period_error"]) < 0.01
    assert s["decay_per_period_viscous_estimate"] < s["decay_per_period"] < 0.055


def test_wider_kernel_meets_the_period_target(tmp_path):
    """With the band below the surface unshifted and extrapolated walls, what is left of the period error
    is the kernel's reach: at d/dp 20 (a = 16 mm, six periods) sph.coef_h = 1.6 (h = 2.26 dp, default 1.3)
    gives +0.07 % and a loss of 2.1 % a period, against -0.72 % and 3.5 % with 1.3 (benchmarks/RESULTS.md,
    "Standing wave (issue 23), session 22"). Issue 23's period target is 0.5 %; the loss bound sits halfway
    between the two measured losses."""
    cfg = load_config(CONFIG, ["sph.boundary_density=extrapolated", "standing_wave.amplitude_m=0.016",
                               "sph.shifting.free_surface_threshold=1.9", "sph.coef_h=1.6", "run.duration_s=5.2"])
    s = run_case(cfg, tmp_path / "wide_kernel", device="cpu")
    assert not s["diverged"] and s["crossings"] >= 11
    assert abs(s["period_error"]) < 0.005
    assert s["decay_per_period_viscous_estimate"] < s["decay_per_period"] < 0.028
