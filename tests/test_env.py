"""OWSCEnv on the tiny single-flap scene (CPU): API checks, determinism, warm starts, reward, failures."""

import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import owsc_env
from owsc_env import warm_start
from solver.errors import ConfigError
from helpers import ENV_FAST, TINY



@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("owsc_cache")


def make(cache, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the clean-window warning: tested on its own below
        return gym.make("owsc_env/OWSC-v0", config=TINY, cache_dir=cache, **{**ENV_FAST, **kw})


def test_import_registers_without_warp():
    code = ("import sys, gymnasium, owsc_env; assert 'owsc_env/OWSC-v0' in gymnasium.registry; "
            "bad = [m for m in ('warp', 'torch', 'stable_baselines3', 'solver.core.simulator') if m in sys.modules]; "
            "assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_gymnasium_check_env_without_warnings(cache):
    env = make(cache, render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)


def test_sb3_check_env_without_warnings(cache):
    sb3_checker = pytest.importorskip("stable_baselines3.common.env_checker")
    env = make(cache)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sb3_checker.check_env(env.unwrapped, warn=True)


def test_same_seed_same_trajectory_bit_for_bit(cache):
    runs = []
    for _ in range(2):
        env = make(cache)
        obs, _ = env.reset(seed=11)
        rows = [obs]
        for a in (-0.5, 0.9, 0.2):
            obs, reward, *_ = env.step(np.array([a], np.float32))
            rows.append(np.append(obs, reward))
        runs.append(rows)
    for a, b in zip(*runs):
        np.testing.assert_array_equal(a, b)


def test_seed_picks_the_warm_phase(cache):
    env = make(cache, warm_phases=2)
    phases = {env.reset(seed=s)[1]["warm_phase"] for s in range(12)}
    assert phases == {0, 1}
    t = [env.reset(seed=s)[1]["time_s"] for s in range(12)]
    np.testing.assert_allclose(sorted(set(t)), 0.2 + np.array([0.0, 0.4]))  # warmup_s + k T / K, T = 0.8 s


def test_reset_from_cache_equals_simulated_state(cache):
    """The restored tank is the state a fresh simulator reaches through the same stops (bit for bit),
    whether the snapshots come from memory or from the npz on disk."""
    from solver import load_config
    from solver.core.simulator import Simulator
    from solver.scene.build import build_scene

    env = make(cache).unwrapped
    warm_start._MEMORY.clear()
    from_disk = make(cache).unwrapped
    assert from_disk.tanks.warm is not env.tanks.warm
    for e in (env, from_disk):
        seed = next(s for s in range(50) if e.reset(seed=s)[1]["warm_phase"] == 1)
        e.reset(seed=seed)
    sim = Simulator(build_scene(load_config(TINY, ENV_FAST["overrides"])), device="cpu")
    for t in env.tanks.warm.times_s:
        sim.advance_to(float(t))
    ref = sim.particles()
    for e in (env, from_disk):
        got = e.sim.particles()
        for k in ("pos", "vel", "rho", "kind"):
            np.testing.assert_array_equal(got[k], ref[k])
        for k, v in sim.flap_state().items():
            np.testing.assert_array_equal(e.sim.flap_state()[k], v)


def test_cache_file_is_written_whole(tmp_path):
    """A warm start made here lands in its cache folder as one npz, no temporary left (the in-memory copy is
    cleared first: a test that ran before in this worker may have made the same scene's warm start elsewhere)."""
    warm_start._MEMORY.clear()
    cache = tmp_path / "cache"
    env = make(cache).unwrapped
    files = sorted(p.name for p in cache.iterdir())
    assert f"{env.tanks.warm.key}.npz" in files
    assert not [f for f in files if f.endswith(".tmp")]


def test_cache_key_follows_the_scene(cache):
    from solver import load_config
    cfg = load_config(TINY)
    key = warm_start.cache_key(cfg, "cpu", 2, 0.2)
    assert key == warm_start.cache_key(load_config(TINY, ["run.tanks=3"]), "cpu", 2, 0.2)
    others = {warm_start.cache_key(load_config(TINY, ["pto.damping=2"]), "cpu", 2, 0.2),
              warm_start.cache_key(cfg, "cuda", 2, 0.2), warm_start.cache_key(cfg, "cpu", 3, 0.2),
              warm_start.cache_key(cfg, "cpu", 2, 0.3)}
    assert key not in others and len(others) == 4


def test_rewards_sum_to_the_energy_counter(cache):
    env = make(cache, episode_s=0.1).unwrapped
    env.reset(seed=3)
    e0 = env.sim.flap_state()["energy_j"].sum()
    rewards, truncated = [], False
    while not truncated:
        _, r, terminated, truncated, info = env.step(np.array([0.3], np.float32))
        assert not terminated
        rewards.append(r)
        np.testing.assert_allclose(info["power_w"] * 0.025, info["energy_j"], rtol=1e-12)
    e1 = env.sim.flap_state()["energy_j"].sum()
    assert len(rewards) == 4 and e1 > e0
    scale = env.tanks.scene.energy_flux_w_m * 0.025
    assert abs(sum(rewards) - (e1 - e0) / scale) <= 1e-9 * abs((e1 - e0) / scale)
    assert info["episode_time_s"] == pytest.approx(0.1, abs=1e-12)


def test_damping_in_force_and_clipping(cache):
    env = make(cache).unwrapped
    obs, info = env.reset(seed=0)
    assert info["damping"] == pytest.approx([0.5])  # the config's pto.damping ran the warm-up
    assert obs[env.observation_names.index("damping_action_0")] == pytest.approx(float(env.damping_map.to_action(0.5)))
    _, _, _, _, info = env.step(np.array([7.0]))
    assert info["damping"] == pytest.approx([10.0])  # clipped to a = 1 -> nu_max
    assert env.sim.flap_state()["pto_damping"][0, 0] == pytest.approx(10.0)
    obs, _, _, _, info = env.step(np.array([0.0]))
    assert info["damping"] == pytest.approx([1.0])  # log map: a = 0 -> sqrt(0.1 * 10)
    assert obs[env.observation_names.index("damping_action_0")] == 0.0


def test_physical_damping_wrapper(cache):
    env = owsc_env.PhysicalDamping(make(cache))
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([2.5], np.float32))
    assert info["damping"] == pytest.approx([2.5], rel=1e-6)
    with pytest.raises(ValueError, match="damping"):
        env.step(np.array([np.nan]))


def test_linear_map_and_wave_phase_observation(cache):
    env = make(cache, damping_map="linear", wave_phase_obs=True).unwrapped
    obs, info = env.reset(seed=0)
    assert env.observation_names[-2:] == ["wave_phase_sin", "wave_phase_cos"]
    sc = env.tanks.scene
    phase = sc.paddle_omegas_rad_s[0] * info["time_s"] + sc.paddle_phases_rad[0]
    np.testing.assert_allclose(obs[-2:], [np.sin(phase), np.cos(phase)], atol=1e-6)
    _, _, _, _, info = env.step(np.array([0.0]))
    assert info["damping"] == pytest.approx([5.05])


def test_divergence_truncates_with_finite_observation(cache):
    env = make(cache).unwrapped
    obs0, _ = env.reset(seed=0)
    snap = env.sim.save_tank(0).to_numpy()
    snap["particles.vel"][np.nonzero(snap["particles.kind"] == 0)[0][10]] = np.nan  # as a blown-up step would leave
    env.sim.restore_tank(0, env.sim.tank_snapshot_from_numpy(snap))
    obs, reward, terminated, truncated, info = env.step(np.array([0.0]))
    assert truncated and not terminated and reward == 0.0
    assert info["diverged"] and info["divergence"].startswith("simulation diverged")
    assert np.all(np.isfinite(obs)) and np.array_equal(obs, obs0)
    assert np.all(np.isfinite(info["power_w"])) and np.all(np.isfinite(info["energy_j"]))
    obs, info = env.reset(seed=0)  # a reset brings the tank back
    assert np.array_equal(obs, obs0)
    _, _, _, truncated, info = env.step(np.array([0.0]))
    assert not truncated and not info["diverged"]


@pytest.mark.parametrize("spoiled", [3, 40])  # the cap: 1 % of the tiny tank's fluid, 15 particles
def test_excluded_particles_are_counted_and_the_cap_truncates(cache, spoiled):
    """With checks.max_excluded_fraction, fluid particles pushed out of their density band (as a slam would
    leave them) are excluded and counted in info; more than the cap ends the episode as a divergence that names
    the cap, with finite observations either way. Excluded particles are drawn magenta."""
    env = make(cache, overrides=ENV_FAST["overrides"] + ["checks.max_excluded_fraction=0.01"],
               render_mode="rgb_array").unwrapped
    env.reset(seed=0)
    cap = env.sim.model.params.excluded_max
    assert cap == 15
    snap = env.sim.save_tank(0).to_numpy()
    fluid = np.nonzero(snap["particles.kind"] == 0)[0]
    snap["particles.rho"][fluid[100:100 + spoiled]] = 1.3 * env.sim.model.params.rho0
    env.sim.restore_tank(0, env.sim.tank_snapshot_from_numpy(snap))
    obs, reward, terminated, truncated, info = env.step(np.array([0.0]))
    assert info["excluded_particles"] == spoiled and np.all(np.isfinite(obs))
    if spoiled <= cap:
        assert not info["diverged"] and np.isfinite(reward)
        assert (200, 0, 200) in {tuple(c) for c in env.render().reshape(-1, 3)}
    else:
        assert truncated and info["diverged"] and "checks.max_excluded_fraction" in info["divergence"] and reward == 0.0


def test_render_marks_flap_and_gauges(cache):
    env = make(cache, render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    colours = {tuple(c) for c in frame.reshape(-1, 3)}
    assert (220, 40, 40) in colours and (230, 180, 0) in colours


def test_clean_window_warning(cache):
    env = make(cache).unwrapped
    sc = env.tanks.scene
    assert env.clean_window_s == pytest.approx(max(0.0, 3 * sc.flaps_x_m[0] / sc.group_velocity_m_s - 0.2))
    with pytest.warns(UserWarning, match="clean window"):
        gym.make("owsc_env/OWSC-v0", config=TINY, cache_dir=cache, **{**ENV_FAST, "episode_s": env.clean_window_s + 0.7})


@pytest.mark.parametrize("kw, match", [
    (dict(control_interval_s=0.0), "control_interval_s"),
    (dict(control_interval_s=-0.1), "control_interval_s"),
    (dict(control_interval_s=0.2, episode_s=0.1), "control_interval_s"),
    (dict(episode_s=float("nan")), "episode_s"),
    (dict(damping_map="cubic"), "damping_map"),
    (dict(nu_min=0.0), "nu_min"),
    (dict(nu_max=0.05), "nu_max"),
    (dict(warm_phases=0), "warm_phases"),
    (dict(warm_phases=float("nan")), "warm_phases must be an integer"),
    (dict(control_interval_s="abc"), "control_interval_s must be a number, got 'abc'"),
    (dict(episode_s=None), "episode_s must be a number, got None"),
    (dict(nu_min="abc"), "nu_min must be a number"),
    (dict(angle_scale_rad="x"), "angle_scale_rad must be a number"),
    (dict(overrides="pto.damping=1"), "overrides must be a list of 'KEY=VALUE' strings"),
])
def test_bad_arguments_name_the_argument(cache, kw, match):
    with pytest.raises(ValueError, match=match):
        make(cache, **kw)


def test_bad_render_mode(cache):
    with pytest.raises(ValueError, match="render_mode"):
        owsc_env.OWSCEnv(TINY, cache_dir=cache, render_mode="human", **ENV_FAST)


def test_config_errors_name_the_field(cache):
    with pytest.raises(ValueError, match="config"):
        gym.make("owsc_env/OWSC-v0", config="configs/validation/dam_break.yaml", cache_dir=cache, **ENV_FAST)
    with pytest.raises(ConfigError, match="sph.bogus"):
        make(cache, overrides=["run.block_steps=8", "sph.bogus=1"])


def test_bad_actions_name_the_action(cache):
    env = make(cache).unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action must be finite"):
        env.step(np.array([np.nan]))
    with pytest.raises(ValueError, match=r"action must be finite"):
        env.step(np.array([np.inf]))
    with pytest.raises(ValueError, match=r"shape \(1,\)"):
        env.step(np.array([0.1, 0.2]))
