"""Bad input to owsc train, train-many, search and compare: exit 2 with ``owsc <cmd>: error: ...`` naming the
field or option, checked before the env is built (the builders are replaced by ones that fail the test),
and no file left behind that would refuse the corrected command."""

import copy
import math
import warnings

import pytest
import yaml

pytest.importorskip("torch")
pytest.importorskip("stable_baselines3")

from agents import agent_config, compare, env_args, search, train, train_many  # noqa: E402

TINY = "configs/tiny/single_flap.yaml"
TINY_AGENT = "configs/agents/tiny.yaml"


@pytest.fixture
def no_env(monkeypatch):
    """Building an env fails the test: a bad input must be refused before."""

    def built(*a, **k):
        raise AssertionError("the env was built before the bad input was refused")

    monkeypatch.setattr(train, "make_env", built)
    monkeypatch.setattr(env_args, "make_vector_env", built)
    monkeypatch.setattr(train_many, "_train_task", built)


def refused(main, argv, capsys, prog):
    with pytest.raises(SystemExit) as info:
        main(argv)
    err = capsys.readouterr().err
    assert info.value.code == 2, err
    assert f"owsc {prog}: error: " in err and "Traceback" not in err
    return err


def agent_file(tmp_path, change, name="agent.yaml"):
    """The tiny agent config with ``change(section)`` applied, written to tmp_path."""
    doc = yaml.safe_load(open(TINY_AGENT))
    section = copy.deepcopy(doc)
    change(section[agent_config.ENV_ID])
    path = tmp_path / name
    path.write_text(yaml.safe_dump(section))
    return str(path)


BROKEN_YAML = "owsc_env/OWSC-v0:\n  env: {nu_min: [1\n"


# 1. broken YAML as --agent-config
@pytest.mark.parametrize("prog, main, extra", [("search", search.main, []), ("train", train.main, ["--algo", "ppo"]),
                                               ("train-many", train_many.main, ["--algo", "ppo"]),
                                               ("compare", compare.main, ["--policy", "constant:1"])])
def test_broken_agent_config_yaml_names_the_file(tmp_path, capsys, no_env, prog, main, extra):
    bad = tmp_path / "broken.yaml"
    bad.write_text(BROKEN_YAML)
    out = tmp_path / "out"
    err = refused(main, [TINY, *extra, "--agent-config", str(bad), "--device", "cpu", "--out", str(out)], capsys, prog)
    assert "argument --agent-config" in err and str(bad) in err and "not valid YAML at line" in err
    assert not out.exists()


# 2. hyperparameter mistakes of owsc train, refused before the env and the run folder
@pytest.mark.parametrize("change, key", [
    (lambda s: s["ppo"].update(learnig_rate=1e-3), "ppo.learnig_rate: unknown key (did you mean 'learning_rate'?)"),
    (lambda s: s["ppo"]["policy_kwargs"].update(activation_fn="sigmoid"), "ppo.policy_kwargs.activation_fn: must be one of"),
    (lambda s: s["ppo"].update(learning_rate="fast"), "ppo.learning_rate: must be a finite number > 0, got 'fast'"),
    (lambda s: s["ppo"].update(learning_rate=float("nan")), "ppo.learning_rate: must be a finite number > 0, got nan"),
    (lambda s: s["ppo"].update(policy="FooPolicy"), "ppo.policy: must be MlpPolicy"),
    (lambda s: s.update(ppo=[1, 2]), "ppo must be a mapping"),
    (lambda s: s["ppo"].update(n_steps=8.5), "ppo.n_steps: must be an integer >= 1"),
    (lambda s: s["ppo"].update(seed=3), "ppo.seed: is set by owsc train --seed"),
    (lambda s: s["ppo"]["policy_kwargs"].update(net_arc=[8]), "ppo.policy_kwargs.net_arc: unknown key"),
    (lambda s: s["ppo"].update(normalize={"clip_obs": "x"}), "ppo.normalize.clip_obs: must be a finite number"),
    (lambda s: s.update(n_envs=0), "OWSC-v0.n_envs: must be an integer >= 1"),
    (lambda s: s["env"].update(warm_phases="two"), "env.warm_phases: must be an integer >= 1"),
])
def test_train_hyperparameter_mistakes_name_file_and_key(tmp_path, capsys, no_env, change, key):
    path = agent_file(tmp_path, change)
    out = tmp_path / "run"
    err = refused(train.main, [TINY, "--algo", "ppo", "--agent-config", path, "--device", "cpu", "--out", str(out)],
                  capsys, "train")
    assert f"argument --agent-config: agent config {path}: " in err and key in err
    assert not out.exists()


def test_sac_section_checked_against_sac(tmp_path, capsys, no_env):
    path = agent_file(tmp_path, lambda s: s["sac"].update(train_freq=[1, "steps"]))
    err = refused(train.main, [TINY, "--algo", "sac", "--agent-config", path, "--out", str(tmp_path / "r")], capsys, "train")
    assert "sac.train_freq: must be an integer >= 1 or a [N" in err
    # what SAC takes and PPO does not
    assert agent_config.hyperparam_problem("sac", "ent_coef", "auto") is None
    assert "ent_coef" in agent_config.hyperparam_problem("ppo", "ent_coef", "auto")
    assert "write it with a dot" in agent_config.hyperparam_problem("ppo", "learning_rate", "3e-4")
    for algo in ("ppo", "sac"):  # the shipped configs pass
        for f in ("configs/agents/owsc.yaml", TINY_AGENT):
            agent_config.load(f, algo)


@pytest.mark.parametrize("device", ["xyz", "", "meta"])
def test_train_bad_torch_device(tmp_path, capsys, no_env, device):
    out = tmp_path / "run"
    err = refused(train.main, [TINY, "--algo", "ppo", "--agent-config", TINY_AGENT, "--torch-device", device,
                               "--out", str(out)], capsys, "train")
    assert "argument --torch-device" in err and not out.exists()


def test_train_refuses_a_used_out_before_the_env(tmp_path, capsys, no_env):
    out = tmp_path / "run"
    out.mkdir()
    (out / "x").write_text("")
    err = refused(train.main, [TINY, "--algo", "ppo", "--agent-config", TINY_AGENT, "--out", str(out)], capsys, "train")
    assert "argument --out" in err and "not empty" in err


def test_train_that_fails_to_start_leaves_no_run_folder(tmp_path, monkeypatch):
    """A model SB3 refuses (the check bypassed here) takes its run folder back: the same --out then works."""
    monkeypatch.setattr(agent_config, "check_hyperparams", lambda *a, **k: None)
    path = agent_file(tmp_path, lambda s: s["ppo"].update(learnig_rate=1e-3))
    out = tmp_path / "runs" / "run"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(TypeError):
            train.main([TINY, "--algo", "ppo", "--agent-config", path, "--set", "run.block_steps=8", "--device", "cpu",
                        "--no-progress", "--cache-dir", str(tmp_path / "cache"), "--out", str(out)])
    assert not out.exists() and not (tmp_path / "runs").exists()


# 3. owsc train-many
@pytest.mark.parametrize("argv, text", [(["--num-envs", "0"], "argument --num-envs: must be >= 1, got 0"),
                                        (["--timesteps", "0"], "argument --timesteps: must be >= 1, got 0"),
                                        (["--param", "learning_rate=fast,nan"], "argument --param: learning_rate=fast: "),
                                        (["--param", "learning_rate=0.001,.nan"], "argument --param: learning_rate=.nan: "),
                                        (["--param", "seed=1,2"], "argument --param: 'seed'"),
                                        (["--torch-device", "xyz"], "argument --torch-device"),
                                        (["--seeds", "-1"], "argument --seeds")])
def test_train_many_bad_values(tmp_path, capsys, no_env, argv, text):
    out = tmp_path / "many"
    err = refused(train_many.main, [TINY, "--algo", "ppo", "--agent-config", TINY_AGENT, "--out", str(out), *argv],
                  capsys, "train-many")
    assert text in err and not out.exists()


def test_train_many_missing_config_writes_nothing(tmp_path, capsys, no_env):
    out = tmp_path / "many"
    err = refused(train_many.main, [str(tmp_path / "nope.yaml"), "--algo", "ppo", "--agent-config", TINY_AGENT,
                                    "--out", str(out)], capsys, "train-many")
    assert "nope.yaml" in err and "not found" in err and not out.exists()


def test_train_many_passes_explicit_counts_on(tmp_path, monkeypatch, capsys):
    """--num-envs and --timesteps reach every run as given (``is not None``, not truthiness)."""
    seen = []
    monkeypatch.setattr(train_many, "_train_task", lambda run, fresh, resume: seen.append(fresh) or 1)
    monkeypatch.setattr(train_many, "_row", lambda *a: {"run": a[1]})
    monkeypatch.setattr("solver.running.output.write_table", lambda *a, **k: None)
    train_many.main([TINY, "--algo", "ppo", "--agent-config", TINY_AGENT, "--num-envs", "1", "--timesteps", "5",
                     "--out", str(tmp_path / "many")])
    assert seen and seen[0][seen[0].index("--num-envs") + 1] == "1" and seen[0][seen[0].index("--timesteps") + 1] == "5"


# 4. owsc search
@pytest.mark.parametrize("argv, text", [
    (["--controller", "switched", "--centre", "-5"], "argument --centre: must be a finite damping > 0"),
    (["--controller", "switched", "--centre", "nan"], "argument --centre: must be a finite damping > 0"),
    (["--centre", "inf"], "argument --centre: must be a finite damping > 0"),
    (["--controller", "switched", "--centre", "0.001", "--agent-config", TINY_AGENT],
     "argument --centre: 0.001 x --factors spans"),
    (["--warm-phases", "0"], "argument --warm-phases: must be an integer >= 1, got 0"),
    (["--phases", "99"], "argument --phases: 99 out of range"),
    (["--nu-min", "5", "--nu-max", "2"], "argument --nu-max"),
    (["--episode-s", "nan"], "argument --episode-s"),
])
def test_search_bad_arguments(tmp_path, capsys, no_env, argv, text):
    out = tmp_path / "s"
    err = refused(search.main, [TINY, "--device", "cpu", "--out", str(out), *argv], capsys, "search")
    assert text in err
    assert not out.exists()  # no search_args.json to refuse the corrected command


def test_search_refuses_other_arguments_before_the_env(tmp_path, capsys, no_env):
    out = tmp_path / "s"
    out.mkdir()
    (out / search.ARGS).write_text('{"count": 3}')
    err = refused(search.main, [TINY, "--device", "cpu", "--out", str(out)], capsys, "search")
    assert "holds a stopped search with other arguments" in err


# 5. owsc compare
@pytest.mark.parametrize("argv, text", [
    (["--policy", "best-switched", "--factors", "0"], "argument --factors: must be finite and > 0"),
    (["--policy", "constant:nan"], "argument --policy: 'constant:nan': NU must be a finite damping >= 0"),
    (["--policy", "constant:-1"], "argument --policy: 'constant:-1': NU must be a finite damping >= 0"),
    (["--policy", "constant:inf"], "argument --policy: 'constant:inf': NU must be a finite damping >= 0"),
    (["--policy", "switched:1:nan"], "argument --policy: 'switched:1:nan': NU_BACK must be a finite damping"),
    (["--policy", "constant:abc"], "argument --policy: 'constant:abc': NU must be a damping"),
    (["--policy", "constant:500"], "argument --policy: 'constant:500': NU = 500 lies outside the env's damping range"),
    (["--policy", "switched:0.01:1", "--agent-config", TINY_AGENT], "'switched:0.01:1': NU_OUT = 0.01 lies outside"),
    (["--policy", "constant:1", "--phases", "2", "--agent-config", TINY_AGENT], "argument --phases: 2 out of range"),
    (["--policy", "best-switched", "--centre", "-1"], "argument --centre"),
])
def test_compare_bad_arguments(tmp_path, capsys, no_env, argv, text):
    out = tmp_path / "c"
    err = refused(compare.main, [TINY, "--device", "cpu", "--out", str(out), *argv], capsys, "compare")
    assert text in err and not out.exists()


def test_parse_spec_names_the_spec():
    assert compare.parse_spec("constant:0.5") == ("constant", 0.5)
    for bad in ("constant:nan", "constant:-1", "constant:inf", "switched:1:nan", "constant:", "switched:1"):
        with pytest.raises(ValueError, match=repr(bad).replace("'", ".")):
            compare.parse_spec(bad)
    assert search.centre_problem(1.0, [0.5, 2.0], 0.1, 10.0) is None
    assert search.centre_problem(math.nan, [1.0]) is not None


def test_compare_names_a_policy_run_folder_that_holds_no_model(tmp_path, capsys):
    run = tmp_path / "unfinished"
    run.mkdir()
    (run / "config.yaml").write_text("env: {config: configs/tiny/single_flap.yaml, overrides: [], args: {}}\n"
                                     "agent: {algo: ppo}\n")
    out = tmp_path / "cmp"
    err = refused(compare.main, [TINY, "--device", "cpu", "--out", str(out), "--policy", str(run)], capsys, "compare")
    assert "argument --policy: " in err and "holds no model model.zip" in err and not out.exists()


@pytest.mark.parametrize("env_key, value, words", [
    ("warmup_s", 0, "warmup_s must be finite and > 0 s"),
    ("nu_min", 0.0, "nu_min must be finite and > 0 for a log map"),
    ("nu_max", 0.1, "nu_max must be finite and > nu_min"),
])
def test_agent_config_env_values_the_env_would_refuse_are_named_before_any_folder(tmp_path, env_key, value, words):
    """The env section is checked by the env's own rules (owsc_env.tanks.check_arguments), so train-many writes
    no --out for a warm-up of 0, a log map from 0 or a range that is empty."""
    path = agent_file(tmp_path, lambda s: s["env"].update({env_key: value}))
    with pytest.raises(ValueError, match=words):
        agent_config.load(path, "ppo")


def test_agent_config_counts_written_as_whole_floats_are_read_as_integers(tmp_path):
    path = agent_file(tmp_path, lambda s: s.update(n_timesteps=100.0, n_envs=2.0))  # !!float 1e2, as the zoo writes
    cfg = agent_config.load(path, "ppo")
    assert cfg["n_timesteps"] == 100 and isinstance(cfg["n_timesteps"], int) and cfg["n_envs"] == 2
