"""Where the scheme breaks, the break is detected; the default settings survive the same scenes."""

import numpy as np
import pytest

from solver.core.constants import KIND_EXCLUDED, KIND_FLUID
from solver.errors import SimulationDiverged
from solver.core.simulator import Simulator
from solver.scene.build import build_scene
from helpers import TINY, dam_break, hydrostatic
from solver.config import load_config
from solver.core.constants import CLOCK_DT, CLOCK_DT_PREV

SHORT_DAM = ["sph.dp=0.01", "run.duration_s=0.2", "run.output_interval_s=0.02"]


def _run(cfg, t_end):
    sim = Simulator(build_scene(cfg), "cpu")
    sim.advance_to(t_end)
    return sim


def test_cfl_beyond_the_maps_limit_is_detected():
    """The knob map's break (benchmarks/RESULTS.md, "CFL"): the dam break diverges at CFL 1.0 (0.079 s at
    dp 0.005 m, 0.097 s at this dp 0.01 m), in the density band, and the run names the cause and the place."""
    with pytest.raises(SimulationDiverged) as info:
        _run(dam_break(*SHORT_DAM, "sph.cfl=1.0"), 0.2)
    err = info.value
    assert 0 < err.time_s < 0.2 and err.step > 0
    assert "density" in err.reason  # says what went wrong, and where:
    assert err.particle >= 0 and err.position_m is not None


@pytest.mark.parametrize("cfl", [0.2, 0.8])  # the default, and the largest step the map ran through
def test_cfl_within_the_maps_limit_survives_the_same_scene(cfl):
    sim = _run(dam_break(*SHORT_DAM, f"sph.cfl={cfl}"), 0.2)
    assert sim.time_s == pytest.approx(0.2)


def test_too_low_speed_of_sound_is_detected():
    # c0 = 2 sqrt(g H) is below the flow speed of the collapse: density errors pass 10 %.
    with pytest.raises(SimulationDiverged) as info:
        _run(dam_break(*SHORT_DAM, "sph.coef_sound=2"), 0.2)
    assert "density" in info.value.reason


def test_density_diffusion_off_lets_pressure_noise_grow():
    """Without delta-SPH the still-water pressure field is noisy; with it, within 2 % (test_hydrostatic)."""
    from solver.cases.validation import Hydrostatic

    def pressure_error(sim, cfg):
        return Hydrostatic(sim.scene).sample(sim.time_s, sim)["pressure_error_max"]

    cfg_off = hydrostatic("sph.density_diffusion=none", "settling.duration_s=0.0", "run.duration_s=1.5")
    cfg_on = hydrostatic("settling.duration_s=0.0", "run.duration_s=1.5")
    off = pressure_error(_run(cfg_off, 1.5), cfg_off)
    on = pressure_error(_run(cfg_on, 1.5), cfg_on)
    assert off > 0.02 > on and off > 2.5 * on, (off, on)  # 2 %: the hydrostatic tolerance


def test_dam_break_without_density_diffusion_fails_at_the_fronts_foot():
    """A failure the knob map found (benchmarks/RESULTS.md, the dam break over the knobs): with delta = 0 the
    density leaves its band at the bed, at the surge front's foot, while the column collapses (0.21 s at
    x = 0.36 m on this code at dp 0.005 m; 0.266 s at x = 0.42 m when the map ran), inside the 0.3 s the
    default settings run through (tests/test_dam_break.py). The run names the cause and the place."""
    with pytest.raises(SimulationDiverged) as info:
        _run(dam_break("sph.delta=0", "run.duration_s=0.3"), 0.3)
    err = info.value
    assert "density" in err.reason and 0.15 < err.time_s < 0.3
    assert err.position_m[0] < 0.8 and err.position_m[1] < 0.05  # on the bed behind the front, not at the far wall


@pytest.mark.parametrize("excluded_fraction", [0.0, 0.001])  # 0.001 of 800 fluid particles allows none: off
def test_the_far_wall_impact_leaves_the_default_density_band(excluded_fraction):
    """Past the dam break's 0.3 s window the surge hits the far wall (x = 1 m) and, with the default settings,
    the impact takes the density out of the default band of 10 % (0.37 s at dp 0.01 m, 893.5 kg/m3 at the
    wall's foot; 0.36 s and +10.3 % at dp 0.005 m; delta 0 at dp 0.01 m ends there too, at 0.38 s): the run
    stops there, naming the cause and the place; so it does where checks.max_excluded_fraction is too small to
    allow one particle."""
    with pytest.raises(SimulationDiverged) as info:
        _run(dam_break("sph.dp=0.01", "run.duration_s=0.6", f"checks.max_excluded_fraction={excluded_fraction}"), 0.6)
    err = info.value
    assert "density" in err.reason and 0.3 < err.time_s < 0.45
    assert err.position_m[0] > 0.9  # at the far wall, where the surge hits


def test_a_wider_density_band_runs_through_the_far_wall_impact():
    """The same impact within a band of 20 % (DualSPHysics' RhopOut default is 30 %), the walls raised to
    1.2 m for the run-up: the dam break runs on to 0.6 s, so the default band's stop is the band's, not a
    blow-up."""
    sim = _run(dam_break("sph.dp=0.01", "run.duration_s=0.6", "checks.max_density_deviation=0.2", "tank.height_m=1.2"),
               0.6)
    assert sim.time_s == pytest.approx(0.6)


def test_particle_leaving_the_domain_is_detected():
    # Walls barely above the column: the splash at the far wall leaves over the top.
    cfg = dam_break("sph.dp=0.01", "tank.length_m=0.4", "tank.height_m=0.42", "run.duration_s=0.6")
    with pytest.raises(SimulationDiverged) as info:
        _run(cfg, 0.6)
    assert "left the domain" in info.value.reason


def test_fluid_inside_a_wall_is_detected():
    """The failure of extrapolated walls on the WC4 flap case (benchmarks/RESULTS.md, "The flap with
    extrapolated walls and the wave scheme"): a fluid particle pushed through the paddle-bed corner, one dp
    under the bed's face at t = 4.07 s. No CPU-sized scene reproduces it (the tiny flap scene runs 8 s with
    those walls), so the wall check is tested on its own: the still tank's corner particle, moved 1.5 dp
    into the bed, stops the run at its first step with the cause, the particle and the place."""
    scene = build_scene(hydrostatic())
    layout, dp = scene.layout, scene.config.sph.dp
    fluid = np.flatnonzero(layout.kind == KIND_FLUID)
    corner = fluid[np.argmin(layout.pos[fluid, 1] + 1e-3 * layout.pos[fluid, 0])]  # lowest row, first column
    layout.pos[corner, 1] = -1.5 * dp
    with pytest.raises(SimulationDiverged) as info:
        Simulator(scene, "cpu").advance_to(0.01)
    err = info.value
    assert "through a wall" in err.reason
    assert err.particle == corner and err.position_m[1] < -dp


def test_verlet_leaps_over_the_steps_it_took():
    """Verlet's leapfrog v(n+1) = v(n-1) + (dt(n-1) + dt(n)) a(n) spans the two steps actually taken. When it
    leapt 2 dt, the step shortened to land on each output time (every 0.02 s here) and the one after it
    leapt over time they did not cover: the tiny flap scene advanced output by output stopped at 0.33 s
    (density band) while the same run advanced in one call went on. Now both run to 1 s, and the clock
    keeps the step before the last."""
    cfg = load_config(TINY, ["sph.integrator=verlet", "run.duration_s=1"])
    sim = Simulator(build_scene(cfg), "cpu")
    interval = sim.model.config.run.output_interval_s
    for k in range(1, int(round(1.0 / interval)) + 1):
        sim.advance_to(min(1.0, k * interval))
        if k == 1:
            clock = sim.state.clock.numpy()[0]
            assert 0 < clock[CLOCK_DT_PREV] and 0 < clock[CLOCK_DT] <= 1.2 * clock[CLOCK_DT_PREV]
    assert sim.time_s == pytest.approx(1.0)


def test_a_checkpoint_of_the_three_column_clock_loads():
    """A state saved before the clock kept dt_prev (its rows [t, dt, t_end]) loads with dt_prev = 0, so its
    next Verlet step leaps over 2 dt as it did then."""
    sim = _run(hydrostatic(), 0.01)
    snap = sim.save_state()
    snap["state.clock"] = snap["state.clock"][:, :3]
    sim.load_state(snap)
    clock = sim.state.clock.numpy()
    assert clock.shape[1] == 4 and clock[0, CLOCK_DT_PREV] == 0 and clock[0, 0] == pytest.approx(0.01)


# ---------------------------------------------------------------- exclusion (checks.max_excluded_fraction)
def test_excluded_particles_are_frozen_counted_and_cost_a_failing_scheme_its_mass():
    """With exclusion on, a particle out of its density band is frozen (kind KIND_EXCLUDED, at rest, where its
    step started) instead of stopping the run. The dam break without density diffusion, which stops at
    the far-wall impact with exclusion off (test above), then runs to 0.6 s having excluded 22 of its 800
    fluid particles (2.75 %, on this CPU): exclusion hides a failing scheme, which is why its cap
    (checks.max_excluded_fraction) belongs a small fraction of a tank, and why the count is reported."""
    sim = Simulator(build_scene(dam_break("sph.dp=0.01", "sph.delta=0", "run.duration_s=0.6",
                                          "checks.max_excluded_fraction=0.05")), "cpu")
    sim.advance_to(0.5)
    before = sim.particles()
    sim.advance_to(0.6)
    after = sim.particles()
    excluded = after["kind"] == KIND_EXCLUDED
    assert 5 <= sim.excluded_particles()[0] == excluded.sum() <= 40
    was = before["kind"] == KIND_EXCLUDED
    assert was.sum() >= 5 and np.array_equal(before["pos"][was], after["pos"][was])  # frozen
    assert np.all(after["vel"][excluded] == 0) and np.all(after["rho"][excluded] == sim.model.params.rho0)
    assert np.all(np.isfinite(after["pos"])) and np.all(np.isfinite(after["rho"]))


def test_exclusion_cap_stops_the_run_and_says_so():
    """The splash over walls barely above the column (test_particle_leaving_the_domain_is_detected): with 5 %
    of the fluid allowed, particles above the walls are excluded until the 41st (of 800) stops the run at
    0.32 s, naming the cap."""
    cfg = dam_break("sph.dp=0.01", "tank.length_m=0.4", "tank.height_m=0.42", "run.duration_s=0.6",
                    "checks.max_excluded_fraction=0.05")
    with pytest.raises(SimulationDiverged) as info:
        _run(cfg, 0.6)
    err = info.value
    assert "checks.max_excluded_fraction" in err.reason and err.value == 40 and 0.25 < err.time_s < 0.45


def test_exclusion_on_changes_nothing_until_a_particle_is_excluded():
    """A run in which no particle leaves its band is bit for bit the same with exclusion on and off, so the
    cases run before it stand."""
    runs = [_run(dam_break(*SHORT_DAM, f"checks.max_excluded_fraction={f}"), 0.2) for f in (0.0, 0.01)]
    assert runs[1].excluded_particles()[0] == 0
    for name in ("pos", "vel", "rho"):
        assert np.array_equal(runs[0].particles()[name], runs[1].particles()[name]), name


def test_an_excluded_particle_is_seen_by_no_one():
    """An excluded particle in the middle of still water changes nothing around it: the other particles end
    bit for bit as with the same particle parked in the air above the water."""
    def run(park_above: bool):
        scene = build_scene(hydrostatic("settling.duration_s=0.0"))
        lay = scene.layout
        fluid = np.flatnonzero(lay.kind == KIND_FLUID)
        middle = fluid[np.argmin(np.abs(lay.pos[fluid, 0] - lay.pos[fluid, 0].mean())
                                 + np.abs(lay.pos[fluid, 1] - lay.pos[fluid, 1].mean()))]
        lay.kind[middle] = KIND_EXCLUDED
        if park_above:
            lay.pos[middle, 1] = scene.config.tank.height_m - scene.config.sph.dp
        start = lay.pos[middle].copy()
        sim = Simulator(scene, "cpu")
        sim.advance_to(0.05)
        return middle, start, sim.particles()

    k, start, inside = run(False)
    _, _, parked = run(True)
    others = np.arange(len(inside["pos"])) != k
    assert np.array_equal(inside["pos"][k], start)  # frozen where it was
    for name in ("pos", "vel", "rho"):
        assert np.array_equal(inside[name][others], parked[name][others]), name
