"""OWSCVectorEnv on the tiny single-flap scene (CPU): Gymnasium vector API, same-step autoreset,
per-tank independence and failure isolation."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import owsc_env
from helpers import ENV_FAST, TINY



@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("owsc_cache")


def make(cache, num_envs, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the clean-window warning (tests/test_env.py)
        return owsc_env.OWSCVectorEnv(TINY, num_envs=num_envs, cache_dir=cache, **{**ENV_FAST, **kw})


def check_vector_api(envs, steps: int, seed: int = 5):
    """Spaces batched from the single ones, reset/step types and shapes, observations inside the space."""
    n = envs.num_envs
    assert envs.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    assert envs.action_space == gym.vector.utils.batch_space(envs.single_action_space, n)
    assert envs.observation_space == gym.vector.utils.batch_space(envs.single_observation_space, n)
    obs, infos = envs.reset(seed=seed)
    assert obs.dtype == np.float32 and obs in envs.observation_space and isinstance(infos, dict)
    envs.action_space.seed(seed)
    for _ in range(steps):
        obs, rew, term, trunc, infos = envs.step(envs.action_space.sample())
        assert obs in envs.observation_space
        assert rew.shape == term.shape == trunc.shape == (n,)
        assert rew.dtype == np.float64 and term.dtype == trunc.dtype == np.bool_
        assert np.all(np.isfinite(rew))
    return infos


def test_vector_api_one_tank(cache):
    check_vector_api(make(cache, 1), 2)


def test_make_vec_uses_the_vector_entry_point(cache):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        envs = gym.make_vec("owsc_env/OWSC-v0", num_envs=1, config=TINY, cache_dir=cache, **ENV_FAST)
    assert isinstance(envs.unwrapped, owsc_env.OWSCVectorEnv) and envs.num_envs == 1


def test_same_step_autoreset_puts_the_final_step_in_infos(cache):
    envs = make(cache, 1)
    obs0, info0 = envs.reset(seed=2)
    for k in range(3):  # episode_s / control_interval_s = 3 steps
        obs, rew, term, trunc, infos = envs.step(np.zeros((1, 1), np.float32))
        assert not term[0] and trunc[0] == (k == 2)
    assert infos["_final_obs"][0] and infos["_final_info"][0]
    final = infos["final_info"]
    assert final["episode_time_s"][0] == pytest.approx(0.075, abs=1e-12)
    assert final["diverged"][0] == np.False_
    assert not np.array_equal(infos["final_obs"][0], obs[0])
    # The returned observation and top-level info are the new episode's first (a warm-start time).
    assert infos["time_s"][0] in envs.tanks.warm.times_s and infos["warm_phase"][0] in (0, 1)
    assert envs.tanks.episode_time_s()[0] == 0.0


def test_bad_actions_name_the_actions(cache):
    envs = make(cache, 1)
    envs.reset(seed=0)
    with pytest.raises(ValueError, match=r"actions must have shape \(1, 1\)"):
        envs.step(np.zeros(1))
    with pytest.raises(ValueError, match="actions must be finite"):
        envs.step(np.full((1, 1), np.nan))
    with pytest.raises(ValueError, match="num_envs"):
        make(cache, 0)
    with pytest.raises(ValueError, match="num_envs must be a number, got 'four'"):
        make(cache, "four")


def test_vector_api_four_tanks_and_own_phases(cache):
    envs = make(cache, 4, warm_phases=4)
    check_vector_api(envs, 4)
    phases = [envs.reset(seed=s)[1]["warm_phase"] for s in range(6)]
    assert any(len(set(p)) > 1 for p in phases)  # tanks draw their phases independently


def test_tank_in_a_batch_equals_the_tank_alone(cache):
    """Tank 2 of four (each with its own phase and damping) follows the one-tank env bit for bit."""
    envs = make(cache, 4)
    envs.reset(seed=9)
    phase2 = int(envs.tanks.reset_tanks([2], [1])[0]["warm_phase"])
    alone = make(cache, 1)
    alone.reset(seed=0)
    alone.tanks.reset_tanks([0], [phase2])
    rng = np.random.default_rng(1)
    for _ in range(2):
        a = rng.uniform(-1, 1, (4, 1)).astype(np.float32)
        obs, rew, _, _, _ = envs.step(a)
        obs1, rew1, _, _, _ = alone.step(a[2:3])
        np.testing.assert_array_equal(obs[2], obs1[0])
        assert rew[2] == rew1[0]
    np.testing.assert_array_equal(envs.tanks.episode_time_s()[2], alone.tanks.episode_time_s()[0])


def corrupt(sim, tank: int):
    """Puts a NaN velocity into one fluid particle of ``tank``: the state a blown-up step leaves."""
    snap = sim.save_tank(tank).to_numpy()
    snap["particles.vel"][np.nonzero(snap["particles.kind"] == 0)[0][7]] = np.nan  # a fluid particle
    sim.restore_tank(tank, sim.tank_snapshot_from_numpy(snap))


def test_one_diverging_tank_leaves_the_others_bit_equal(cache):
    actions = np.array([[0.3], [-0.4], [0.8], [0.0]], np.float32)
    runs = []
    for broken in (False, True):
        envs = make(cache, 4, episode_s=1.0)
        envs.reset(seed=4)
        if broken:
            corrupt(envs.sim, 1)
        steps = [envs.step(actions) for _ in range(2)]
        runs.append((steps, envs.sim.particles()))
    (clean, parts_clean), (broken, parts_broken) = runs
    obs, rew, term, trunc, infos = broken[0]
    assert trunc[1] and not trunc[[0, 2, 3]].any() and rew[1] == 0.0
    assert infos["final_info"]["diverged"][1] and infos["final_info"]["divergence"][1].startswith("simulation diverged")
    assert np.all(np.isfinite(infos["final_obs"][1])) and np.all(np.isfinite(obs))
    for (o_c, r_c, *_), (o_b, r_b, *_) in zip(clean, broken):
        np.testing.assert_array_equal(o_c[[0, 2, 3]], o_b[[0, 2, 3]])
        np.testing.assert_array_equal(r_c[[0, 2, 3]], r_b[[0, 2, 3]])
    others = np.isin(parts_clean["tank"], [0, 2, 3])
    for k in ("pos", "vel", "rho"):
        np.testing.assert_array_equal(parts_clean[k][others], parts_broken[k][others])


def test_reset_can_choose_each_tanks_warm_phase(cache):
    env = make(cache, 2)
    obs, info = env.reset(options={"warm_phase": [1, 0]})
    assert info["warm_phase"].tolist() == [1, 0]
    again, _ = env.reset(seed=3, options={"warm_phase": [1, 0]})
    np.testing.assert_array_equal(obs, again)  # a chosen start is the same start whatever the seed
    with pytest.raises(ValueError, match=r"options\['warm_phase'\] must be integers in \[0, 1\]"):
        env.reset(options={"warm_phase": [0, 5]})


def test_batch_state_round_trip_and_refuses_another_batch(cache):
    """TankBatch.state_dict after a step, loaded back, repeats the next two steps bit for bit (CPU); the
    state of a one-tank batch is refused by a two-tank one, naming the entry."""
    env = make(cache, 2, episode_s=0.2)  # no autoreset in the three steps (its draw is the env's, not the batch's)
    env.reset(options={"warm_phase": [0, 1]})
    act = np.array([[-0.5], [0.5]], np.float32)
    env.step(act)
    saved = env.tanks.state_dict()
    first = [env.step(act)[:2] for _ in range(2)]
    env.tanks.load_state_dict(saved)
    again = [env.step(act)[:2] for _ in range(2)]
    for (o1, r1), (o2, r2) in zip(first, again):
        np.testing.assert_array_equal(o1, o2)
        np.testing.assert_array_equal(r1, r2)
    one = make(cache, 1)
    one.reset()
    with pytest.raises(ValueError, match=r"tanks\.start_time_s has shape \(1,\), this batch expects \(2,\)"):
        env.tanks.load_state_dict(one.tanks.state_dict())


def test_the_rollout_keeps_a_tanks_excluded_count_at_its_divergence(cache):
    """agents.rollout.run_batch: tank 0, pushed past the exclusion cap (15 of the tiny tank's fluid at 1 %) in its
    second interval, diverges with its 40 particles counted; the env resets it, and its record keeps that
    count, not the fresh start's 0. Tank 1 excludes nothing."""
    from agents.rollout import run_batch

    envs = make(cache, 2, episode_s=0.1, overrides=ENV_FAST["overrides"] + ["checks.max_excluded_fraction=0.01"])
    calls = []

    def policy(obs):
        calls.append(1)
        if len(calls) == 2:  # before the second step: a slam's worth of densities out of the band in tank 0
            snap = envs.sim.save_tank(0).to_numpy()
            fluid = np.nonzero(snap["particles.kind"] == 0)[0]
            snap["particles.rho"][fluid[100:140]] = 1.3 * envs.sim.model.params.rho0
            envs.sim.restore_tank(0, envs.sim.tank_snapshot_from_numpy(snap))
        return np.zeros((2, 1), np.float32)

    ep = run_batch(envs, policy, [0, 1])
    assert len(calls) == 4 and list(ep.diverged) == [True, False]
    assert list(ep.excluded_particles) == [40, 0] and "checks.max_excluded_fraction" in ep.divergence[0]
    assert envs.sim.excluded_particles()[0] == 0  # the tank itself was reset
