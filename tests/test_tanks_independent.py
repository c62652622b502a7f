"""Tanks of a batch are independent (CPU, tiny flap scene): own clock, own time step, own failure, own reset.

Each comparison is bit for bit: on the CPU a tank's particles keep the same slot order and the same
floating-point operations whatever the other tanks of its batch do.
"""

import numpy as np
import pytest

from solver import load_config
from solver.core.simulator import Simulator
from solver.scene.build import build_scene

TINY = "configs/tiny/single_flap.yaml"
DAMPINGS = [0.2, 0.5, 1.0, 3.0]  # N m s/rad per m, one per tank: the tanks take different time steps


def make(tanks: int, block_steps: int = 8, extra: tuple = ()) -> Simulator:
    return Simulator(build_scene(load_config(TINY, [f"run.tanks={tanks}", f"run.block_steps={block_steps}", *extra])),
                     device="cpu")


def tank_state(sim: Simulator, tank: int) -> dict:
    """One tank's particles (original order, ids local) and flap state, as host arrays."""
    parts = sim.particles()
    own = parts["tank"] == tank
    out = {k: parts[k][own] for k in ("pos", "vel", "rho")}
    out.update({k: v[tank] for k, v in sim.flap_state().items()})
    out["t"] = sim.tank_times_s()[tank]
    out["steps"] = sim.tank_steps()[tank]
    return out


def assert_same(a: dict, b: dict):
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


@pytest.fixture(scope="module")
def batch_and_alone():
    batch = make(4)
    batch.set_pto_damping(np.array(DAMPINGS)[:, None])
    batch.advance_to(0.3)
    alone = make(1, block_steps=3)
    alone.set_pto_damping(DAMPINGS[2])
    alone.advance_to(0.3)
    return batch, alone


def test_a_tank_in_a_batch_of_four_equals_that_tank_alone(batch_and_alone):
    batch, alone = batch_and_alone
    assert_same(tank_state(batch, 2), tank_state(alone, 0))


def test_each_tank_takes_its_own_time_steps_and_the_batch_only_those_of_the_slowest(batch_and_alone):
    batch, _ = batch_and_alone
    assert np.all(batch.tank_times_s() == 0.3)
    # No wasted steps: the batch launched exactly as many steps as its slowest tank took.
    assert batch.batch_steps == batch.tank_steps().max()
    # Unclamped steps (no end time near): each tank's dt comes from its own flow.
    batch.advance_steps(1)
    dt = batch.state.clock.numpy()[:, 1]
    assert len(set(dt.tolist())) > 1, f"the dampings should give the tanks different time steps, got {dt}"


def test_the_torque_reported_does_not_depend_on_the_block_length():
    a, b = make(1, block_steps=1), make(1, block_steps=32)
    for sim in (a, b):
        sim.advance_to(0.05)
    assert a.steps == b.steps == a.batch_steps == b.batch_steps
    np.testing.assert_array_equal(a.flap_state()["torque_n_m"], b.flap_state()["torque_n_m"])


def test_tanks_can_run_to_different_end_times():
    sim = make(2)
    sim.advance_to([0.05, 0.12])
    np.testing.assert_array_equal(sim.tank_times_s(), [0.05, 0.12])
    alone = make(1)
    alone.advance_to(0.12)
    assert_same(tank_state(sim, 1), tank_state(alone, 0))


def test_a_restored_tank_continues_exactly_as_the_original_and_leaves_the_others_alone():
    src = make(1)
    src.advance_to(0.1)
    snap = src.tank_snapshot_from_numpy(src.save_tank(0).to_numpy())  # through the host, as a disk cache does
    assert snap.time_s == pytest.approx(0.1)
    src.advance_to(0.2)

    sim = make(3)
    sim.advance_to(0.05)
    before = [tank_state(sim, w) for w in (0, 2)]
    sim.restore_tank(1, snap)
    assert_same(tank_state(sim, 0), before[0])
    assert_same(tank_state(sim, 2), before[1])
    np.testing.assert_array_equal(sim.tank_times_s(), [0.05, 0.1, 0.05])
    sim.advance_to([0.1, 0.2, 0.1])
    assert_same(tank_state(sim, 1), tank_state(src, 0))
    untouched = make(3)
    untouched.advance_to(0.05)  # the same stops: a stop changes the step sequence (the last step lands on it)
    untouched.advance_to(0.1)
    assert_same(tank_state(sim, 0), tank_state(untouched, 0))


def test_one_diverging_tank_is_reported_and_the_others_run_on_unchanged():
    sim = make(4)
    sim.set_pto_damping(np.array(DAMPINGS)[:, None])
    broken = sim.save_tank(1).to_numpy()
    fluid = np.nonzero(broken["particles.kind"] == 0)[0][5]
    broken["particles.vel"][fluid] = np.nan
    sim.restore_tank(1, sim.tank_snapshot_from_numpy(broken))
    failed = sim.advance_to(0.3, raise_on_divergence=False)
    assert failed == [1]
    failure = sim.failures()[1]
    assert failure.tank == 1 and ("non-finite" in failure.reason or "left the domain" in failure.reason)
    reference = make(4)
    reference.set_pto_damping(np.array(DAMPINGS)[:, None])
    reference.advance_to(0.3)
    for w in (0, 2, 3):
        assert_same(tank_state(sim, w), tank_state(reference, w))
    with pytest.raises(Exception, match="tank 1"):
        sim.advance_to(0.35)  # raise_on_divergence=True: a failed tank is an error
    # Restoring the tank from a healthy snapshot clears its failure.
    sim.restore_tank(1, reference.save_tank(1))
    assert sim.failures() == {}


def test_advance_to_refuses_a_time_that_is_not_finite_or_runs_backwards():
    sim = make(2)
    sim.advance_to(0.02)
    for bad in (float("nan"), float("inf"), 0.01, -1.0):
        with pytest.raises(ValueError, match=r"t_end_s = .* clock"):
            sim.advance_to(bad)
    with pytest.raises(ValueError, match=r"shape \(tanks,\) = \(2,\)"):
        sim.advance_to([0.1, 0.2, 0.3])
    sim.advance_to(0.02)  # the clock's own time: nothing to do, no step
    assert sim.batch_steps == sim.steps


def test_set_pto_damping_refuses_values_the_control_array_cannot_hold_and_wrong_shapes():
    sim = make(2)
    for bad in (1e40, float("nan"), -1.0):
        with pytest.raises(ValueError, match=r"PTO damping of tank 0, flap 0 .* within \[0, 1e\+09\]"):
            sim.set_pto_damping(bad)
    with pytest.raises(ValueError, match=r"\(tanks, flaps\) = \(2, 1\); got shape \(3,\)"):
        sim.set_pto_damping([1, 2, 3])
    sim.set_pto_damping([[1.0], [2.0]])
    np.testing.assert_array_equal(sim.flap_state()["pto_damping"], [[1.0], [2.0]])


def test_restore_refuses_a_snapshot_of_another_scene():
    sim = make(1)
    other = Simulator(build_scene(load_config(TINY, ["sph.dp=0.015"])), device="cpu")
    with pytest.raises(ValueError, match="another scene"):
        sim.restore_tank(0, other.save_tank(0))
    with pytest.raises(ValueError, match=r"tank must be an integer in \[0, 1\)"):
        sim.save_tank(1)


IN_FORCE_PASS = ("sph.density_gradient=in_force_pass",)
EXTRAPOLATED_WALLS = ("sph.boundary_density=extrapolated",)


@pytest.mark.parametrize("extra", [IN_FORCE_PASS, EXTRAPOLATED_WALLS], ids=["gradient-in-force-pass", "extrapolated-walls"])
def test_with_the_scheme_options_a_tank_is_its_state_and_snapshot(extra):
    """sph.density_gradient = in_force_pass makes the last step's density gradient part of a tank's state;
    sph.boundary_density = extrapolated adds a neighbour pass over the wall particles. With either, a
    tank in a batch still equals that tank alone, and a tank restored from its snapshot (through the
    host) continues exactly as the original, which it would not if the snapshot lost the gradient."""
    batch = make(2, extra=extra)
    batch.set_pto_damping(np.array([[0.5], [3.0]]))
    batch.advance_to(0.1)
    alone = make(1, block_steps=3, extra=extra)
    alone.set_pto_damping(3.0)
    alone.advance_to(0.1)
    assert_same(tank_state(batch, 1), tank_state(alone, 0))

    snap = alone.tank_snapshot_from_numpy(alone.save_tank(0).to_numpy())
    alone.advance_to(0.15)
    other = make(1, extra=extra)
    other.restore_tank(0, snap)
    other.advance_to(0.15)
    assert_same(tank_state(other, 0), tank_state(alone, 0))


def test_the_gradient_in_the_force_pass_changes_the_flap_little():
    """The predictor's diffusion term on the previous step's gradient: over 0.3 s of the tiny scene the
    flap's absorbed energy moves by less than 1 % (measured +0.02 % in P over 1 s, benchmarks/RESULTS.md)."""
    runs = []
    for extra in ((), IN_FORCE_PASS):
        sim = make(1, extra=extra)
        sim.set_pto_damping(1.0)
        sim.advance_to(0.3)
        runs.append(sim.flap_state()["energy_j"][0, 0])
    assert runs[0] > 0 and abs(runs[1] / runs[0] - 1) < 0.01, runs
