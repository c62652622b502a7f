"""agents/: the constant-damping policy, owsc evaluate, the SB3 VecEnv adapter and a PPO smoke test (CPU, tiny scene)."""

import csv
import json
import warnings

import gymnasium as gym
import numpy as np
import pytest

import owsc_env
from agents.evaluate import main as evaluate_main
from agents.policies import ConstantDamping
from helpers import ENV_FAST, TINY



@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("owsc_cache")


def quiet(make, *args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the clean-window warning (tests/test_env.py)
        return make(*args, **kw)


def test_constant_damping_drives_both_envs(cache):
    env = quiet(gym.make, "owsc_env/OWSC-v0", config=TINY, cache_dir=cache, **ENV_FAST)
    policy = ConstantDamping(2.0, env)
    obs, _ = env.reset(seed=0)
    _, _, _, _, info = env.step(policy(obs))
    assert info["damping"] == pytest.approx([2.0], rel=1e-6)
    venv = quiet(owsc_env.OWSCVectorEnv, TINY, num_envs=1, cache_dir=cache, **ENV_FAST)
    obs, _ = venv.reset(seed=0)
    assert ConstantDamping(2.0, venv)(obs).shape == (1, 1)
    with pytest.raises(ValueError, match="range"):
        ConstantDamping(50.0, env)


def run_evaluate(tmp_path, cache, *extra):
    return evaluate_main([TINY, "--policy", "constant", "--damping", "0.5", "--episode-s", "0.1",
                          "--control-interval-s", "0.025", "--warm-phases", "2", "--warmup-s", "0.2", "--set", "run.block_steps=8",
                          "--device", "cpu", "--cache-dir", str(cache), "--out", str(tmp_path / "eval"), *extra])


def test_evaluate_writes_timeseries_and_summary(tmp_path, cache, capsys):
    assert run_evaluate(tmp_path, cache, "--episodes", "2") == 0
    out = tmp_path / "eval"
    with open(out / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    summary = json.loads((out / "summary.json").read_text())
    assert len(rows) == 8 and {r["episode"] for r in rows} == {"0", "1"}
    assert {"t_s", "action_0", "damping_0", "angle_0_rad", "rate_0_rad_s", "power_0_w", "reward"} <= set(rows[0])
    assert all(float(r["damping_0"]) == pytest.approx(0.5, rel=1e-6) for r in rows)
    for ep in summary["episodes"]:
        ep_rows = [r for r in rows if int(r["episode"]) == ep["episode"]]
        assert ep["steps"] == 4 and not ep["diverged"]
        energy = sum(float(r["power_0_w"]) * 0.025 for r in ep_rows)
        assert ep["energy_j"][0] == pytest.approx(energy, rel=1e-9)
        assert ep["capture_factor_episode"] == pytest.approx(
            sum(float(r["reward"]) for r in ep_rows) / 4, rel=1e-12)
        # 0.1 s holds no whole 0.8 s period: no power over whole periods (null, not NaN), and a warning says so
        assert ep["capture_factor"] is None and ep["mean_power_w"] is None and ep["power_window_s"] == []
    assert summary["mean_power_w"] is None and summary["capture_factor"] is None
    json.loads((out / "summary.json").read_text(), parse_constant=lambda c: pytest.fail(f"{c} in summary.json"))
    assert summary["config"]["flaps"]["count"] == 1 and summary["env"]["episode_s"] == 0.1
    captured = capsys.readouterr()
    assert "P_mean" in captured.out and "nan" not in captured.out
    assert "holds no whole wave period (0.8 s)" in captured.err and any("no whole wave period" in w for w in summary["warnings"])


def test_evaluate_power_over_whole_periods(tmp_path, cache):
    assert evaluate_main([TINY, "--damping", "0.5", "--episode-s", "0.8", "--control-interval-s", "0.1",
                          "--warm-phases", "2", "--warmup-s", "0.2", "--set", "run.block_steps=8", "--device", "cpu",
                          "--cache-dir", str(cache), "--out", str(tmp_path / "eval")]) == 0
    summary = json.loads((tmp_path / "eval" / "summary.json").read_text())
    ep = summary["episodes"][0]
    assert ep["power_window_s"] == pytest.approx([0.0, 0.8])  # one whole period, from the warm start
    with open(tmp_path / "eval" / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    assert ep["mean_power_w"][0] == pytest.approx(float(rows[-1]["energy_0_j"]) / 0.8, rel=1e-9)
    assert ep["capture_factor"] == pytest.approx(ep["mean_power_w"][0] / summary["incident_energy_flux_w_m"])


@pytest.mark.parametrize("argv, name", [
    (["--damping", "nan"], "--damping"),
    (["--damping", "-1"], "--damping"),
    (["--damping", "1", "--episode-s", "0"], "--episode-s"),
    (["--damping", "1", "--control-interval-s", "2", "--episode-s", "1"], "--control-interval-s"),
    (["--damping", "1", "--episodes", "0"], "--episodes"),
    (["--damping", "1", "--warmup-s", "-2"], "--warmup-s"),
    (["--damping", "1", "--policy", "ppo"], "--policy"),
    (["--damping", "1", "--set", "sph.bogus=1"], "sph.bogus"),
])
def test_evaluate_bad_input_exits_2_naming_the_argument(argv, name, capsys):
    with pytest.raises(SystemExit) as e:
        evaluate_main([TINY, "--device", "cpu", *argv])
    assert e.value.code == 2 and name in capsys.readouterr().err


def test_evaluate_policy_folder_that_holds_no_model_is_named(tmp_path, capsys):
    """A folder that is not an owsc train run, and a run folder whose model was never written: exit 2 naming
    --policy and the file missing (not SB3's guess at PATH.zip.zip), before any env is built."""
    (tmp_path / "not_a_run").mkdir()
    run = tmp_path / "unfinished"
    run.mkdir()
    (run / "config.yaml").write_text("env: {config: configs/tiny/single_flap.yaml, overrides: [], args: {}}\n"
                                     "agent: {algo: ppo}\n")
    for folder, expected in ((tmp_path / "not_a_run", "is not an owsc train run folder"),
                             (run, "the run folder holds no model model.zip")):
        with pytest.raises(SystemExit) as e:
            evaluate_main([TINY, "--device", "cpu", "--policy", str(folder)])
        err = capsys.readouterr().err
        assert e.value.code == 2 and "argument --policy: " in err and expected in err and ".zip.zip" not in err, err


def test_evaluate_refuses_a_used_out_folder(tmp_path, cache, capsys):
    (tmp_path / "eval").mkdir()
    (tmp_path / "eval" / "old.txt").write_text("x")
    with pytest.raises(SystemExit) as e:
        run_evaluate(tmp_path, cache)
    assert e.value.code == 2 and "--out" in capsys.readouterr().err


def _outputs(folder):
    """What an evaluation wrote, less its wall times."""
    summary = json.loads((folder / "summary.json").read_text())
    for ep in summary["episodes"]:
        ep.pop("wall_time_s")
    return (folder / "timeseries.csv").read_text(), summary


def test_stopped_evaluation_resumes_to_the_same_outputs(tmp_path, cache):
    """SIGTERM in an evaluation's second episode: exit 143 with the first episode kept; the same command
    runs the other two and writes what an uninterrupted evaluation writes (bit for bit on the CPU, but
    the wall times)."""
    from helpers import sigterm_when

    args = [TINY, "--damping", "0.5", "--episode-s", "0.4", "--control-interval-s", "0.025", "--warm-phases", "2",
            "--warmup-s", "0.2", "--set", "run.block_steps=8", "--device", "cpu", "--cache-dir", str(cache),
            "--episodes", "3"]
    assert evaluate_main(args + ["--out", str(tmp_path / "whole")]) == 0
    stopped = tmp_path / "stopped"
    code, err = sigterm_when("evaluate", args + ["--out", str(stopped)],
                             lambda: (stopped / "episodes" / "000000.json").exists())
    assert code == 143, err
    assert "stopped by SIGTERM" in err and "resume: owsc evaluate" in err
    assert not (stopped / "summary.json").exists() and (stopped / "episodes" / "000000.json").is_file()
    assert not (stopped / "episodes" / "000002.json").exists()
    assert evaluate_main(args + ["--out", str(stopped)]) == 0
    assert _outputs(stopped) == _outputs(tmp_path / "whole")
    assert not (stopped / "episodes").exists()  # the summary holds them now


def test_evaluate_resume_refuses_other_arguments(tmp_path, cache, capsys):
    assert run_evaluate(tmp_path, cache) == 0
    (tmp_path / "eval" / "summary.json").unlink()  # as a stopped evaluation leaves it
    with pytest.raises(SystemExit) as e:
        evaluate_main([TINY, "--damping", "0.7", "--episode-s", "0.1", "--control-interval-s", "0.025",
                       "--warm-phases", "2", "--warmup-s", "0.2", "--set", "run.block_steps=8", "--device", "cpu",
                       "--cache-dir", str(cache), "--out", str(tmp_path / "eval")])
    err = capsys.readouterr().err
    assert e.value.code == 2 and "--out" in err and "evaluate_args.json" in err


def test_evaluate_config_without_flaps_exits_2(capsys, tmp_path):
    with pytest.raises(SystemExit) as e:
        evaluate_main(["configs/validation/dam_break.yaml", "--damping", "1", "--device", "cpu",
                       "--out", str(tmp_path / "x")])
    assert e.value.code == 2 and "config" in capsys.readouterr().err


def sb3_vec(cache, num_envs, **kw):
    from agents.sb3_vec_env import OWSCSB3VecEnv

    return OWSCSB3VecEnv(quiet(owsc_env.OWSCVectorEnv, TINY, num_envs=num_envs, cache_dir=cache, **{**ENV_FAST, **kw}))


def test_sb3_adapter_same_step_reset(cache):
    pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.vec_env import VecCheckNan

    vec = VecCheckNan(sb3_vec(cache, 1), raise_exception=True)
    vec.seed(3)
    obs = vec.reset()
    assert obs.shape == (1,) + vec.observation_space.shape
    for k in range(3):
        obs, rewards, dones, infos = vec.step(np.zeros((1, 1), np.float32))
        assert rewards.dtype == np.float32 and dones[0] == (k == 2)
    info = infos[0]
    assert info["TimeLimit.truncated"] and info["episode_time_s"] == pytest.approx(0.075, abs=1e-12)
    assert info["terminal_observation"].shape == obs[0].shape
    assert not np.array_equal(info["terminal_observation"], obs[0])
    assert vec.venv.reset_infos[0]["warm_phase"] in (0, 1)
    assert vec.get_attr("num_envs") == [1]


def test_ppo_learns_a_few_steps(cache):
    pytest.importorskip("torch")
    pytest.importorskip("stable_baselines3")
    from stable_baselines3 import PPO

    vec = sb3_vec(cache, 1, control_interval_s=0.01, episode_s=0.1)  # short steps: 64 of them in seconds
    model = PPO("MlpPolicy", vec, n_steps=32, batch_size=32, n_epochs=1, seed=0, device="cpu")
    model.learn(64)
    assert model.num_timesteps >= 64


def test_ppo_on_a_batch_of_tanks(cache):
    pytest.importorskip("torch")
    pytest.importorskip("stable_baselines3")
    from stable_baselines3 import PPO

    vec = sb3_vec(cache, 2, control_interval_s=0.01, episode_s=0.1)
    model = PPO("MlpPolicy", vec, n_steps=32, batch_size=32, n_epochs=1, seed=0, device="cpu")
    model.learn(64)
    assert model.num_timesteps >= 64
