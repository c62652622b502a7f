"""The flap API the env will sit on: dampings per flap changed between intervals, state save/restore."""

import numpy as np
import pytest

from solver.config import load_config
from solver.core.simulator import Simulator
from solver.scene.build import build_scene

TINY = ["run.duration_s=1.0", "run.tanks=2"]


@pytest.fixture(scope="module")
def sim():
    return Simulator(build_scene(load_config("configs/tiny/single_flap.yaml", TINY)), device="cpu")


def test_dampings_per_tank_and_restore_reproduce_the_run(sim):
    assert sim.n_flaps == 1
    sim.advance_to(0.6)
    snap = sim.save_state()
    sim.set_pto_damping([[0.5], [1e4]])  # tank 0 keeps its damping, tank 1 is all but locked
    sim.advance_to(0.9)
    first = sim.flap_state()
    assert first["pto_damping"].tolist() == [[0.5], [1e4]]
    # Locked flap: its rate collapses; the free one keeps moving; energies stay finite and grow.
    assert abs(first["omega_rad_s"][1, 0]) < 0.05 * abs(first["omega_rad_s"][0, 0]) + 1e-4
    assert np.all(np.isfinite(first["energy_j"]))
    sim.load_state(snap)
    assert sim.flap_state()["pto_damping"].tolist() == [[0.5], [0.5]]  # restored with the state
    sim.set_pto_damping([[0.5], [1e4]])
    sim.advance_to(0.9)
    again = sim.flap_state()
    for key in ("angle_rad", "omega_rad_s", "energy_j"):
        np.testing.assert_allclose(again[key], first[key], rtol=1e-5, atol=1e-9)


def test_bad_damping_is_refused(sim):
    with pytest.raises(ValueError, match="PTO damping"):
        sim.set_pto_damping(-1.0)
    with pytest.raises(ValueError, match="PTO damping"):
        sim.set_pto_damping(float("nan"))


def test_wave_gauges_read_every_tank(sim):
    from solver.flume.gauges import WaveGauges

    fresh = Simulator(build_scene(load_config("configs/tiny/single_flap.yaml", TINY)), device="cpu")
    x0 = fresh.config.tank.x0_m
    gauges = WaveGauges(fresh, [x0 + 0.3, x0 + 0.6])
    still = gauges.read()
    assert still["surface_m"].shape == (2, 2) and np.allclose(still["volume_m"], 0.0)
    assert np.all(np.abs(still["surface_m"]) < 0.02)  # within a spacing of the still-water level
    fresh.advance_to(0.6)
    moved = gauges.read()
    assert np.max(np.abs(moved["volume_m"])) > 1e-4  # the paddle's first wave has arrived
    np.testing.assert_allclose(moved["volume_m"][0], moved["volume_m"][1], atol=1e-6)  # identical tanks
