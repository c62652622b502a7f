"""owsc train on the tiny tank (CPU, seconds): run folder, resume continuing the step count, and a saved
model evaluated twice with one seed giving the same energy."""

import json
import warnings

import pytest
import yaml

pytest.importorskip("torch")
pytest.importorskip("stable_baselines3")

from agents.evaluate import main as evaluate_main  # noqa: E402
from agents.train import main as train_main  # noqa: E402

TINY = "configs/tiny/single_flap.yaml"


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    root = tmp_path_factory.mktemp("train")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rc = train_main([TINY, "--algo", "ppo", "--agent-config", "configs/agents/tiny.yaml", "--timesteps", "32",
                         "--set", "run.block_steps=8", "--device", "cpu", "--no-progress", "--seed", "1",
                         "--cache-dir", str(root / "cache"), "--out", str(root / "run")])
    assert rc == 0
    return root / "run"


def test_train_writes_the_run_folder(run, capsys):
    names = {p.name for p in run.iterdir()}
    assert {"model.zip", "config.yaml", "vecnormalize.pkl", "progress.csv", "summary.json", "checkpoints"} <= names
    assert any(n.endswith(".monitor.csv") for n in names)
    assert {p.name for p in (run / "checkpoints").iterdir()} >= {"model_16_steps.zip", "model_vecnormalize_16_steps.pkl"}
    cfg = yaml.safe_load((run / "config.yaml").read_text())
    assert cfg["agent"]["algo"] == "ppo" and cfg["agent"]["hyperparams"]["n_steps"] == 8
    assert cfg["env"]["args"]["control_interval_s"] == 0.01 and cfg["scene"]["run"]["tanks"] == 2
    assert json.loads((run / "summary.json").read_text())["num_timesteps"] == 32


def test_resume_continues_the_step_count(run):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert train_main(["--resume", str(run), "--timesteps", "48", "--device", "cpu", "--no-progress"]) == 0
    summary = json.loads((run / "summary.json").read_text())
    assert summary["num_timesteps"] == 48 and summary["steps_this_command"] == 16
    assert (run / "progress_from_32.csv").is_file()
    assert len(yaml.safe_load((run / "config.yaml").read_text())["commands"]) == 2


def test_resume_refuses_flags_its_run_folder_fixes(run, capsys):
    before = (run / "config.yaml").read_text()
    for extra in (["--algo", "sac"], ["--set", "pto.damping=2"], ["--seed", "3"], [TINY]):
        with pytest.raises(SystemExit) as info:
            train_main(["--resume", str(run), *extra, "--device", "cpu", "--no-progress"])
        assert info.value.code == 2
        err = capsys.readouterr().err
        assert "cannot change a run being resumed" in err and (extra[0] if extra[0] != TINY else "CONFIG") in err
    assert (run / "config.yaml").read_text() == before  # nothing recorded, nothing trained


def test_saved_model_evaluates_reproducibly(run, tmp_path):
    energies = []
    for k in range(2):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            assert evaluate_main([TINY, "--policy", str(run), "--episodes", "2", "--seed", "5", "--device", "cpu",
                                  "--out", str(tmp_path / f"e{k}")]) == 0
        s = json.loads((tmp_path / f"e{k}" / "summary.json").read_text())
        energies.append([e["energy_j"] for e in s["episodes"]])
        assert s["env"]["control_interval_s"] == 0.01  # the model's env, not evaluate's defaults
    assert energies[0] == energies[1] and energies[0][0][0] > 0


def test_train_many_runs_the_product_once_and_skips_finished_runs(tmp_path, capsys):
    """owsc train-many: seeds x parameter values as owsc train runs, one table; run again, nothing is redone."""
    import pyarrow.parquet as pq

    from agents.train_many import main as many_main

    argv = [TINY, "--algo", "ppo", "--agent-config", "configs/agents/tiny.yaml", "--timesteps", "32", "--seeds", "0", "1",
            "--param", "gamma=0.9,0.99", "--set", "run.block_steps=8", "--device", "cpu",
            "--cache-dir", str(tmp_path / "cache"), "--out", str(tmp_path / "many")]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert many_main(argv) == 0
        rows = pq.read_table(tmp_path / "many" / "runs.parquet").to_pylist()
        assert sorted(r["run"] for r in rows) == ["ppo_seed0_gamma-0.9", "ppo_seed0_gamma-0.99", "ppo_seed1_gamma-0.9",
                                                   "ppo_seed1_gamma-0.99"]
        assert all(r["finished"] and r["num_timesteps"] == 32 and r["exit_code"] == 0 for r in rows)
        cfg = (tmp_path / "many" / "runs" / "ppo_seed1_gamma-0.99" / "config.yaml").read_text()
        assert "gamma: 0.99" in cfg and "seed: 1" in cfg
        capsys.readouterr()
        assert many_main(argv) == 0
        assert "4 finished before, 0 to train" in capsys.readouterr().err
        assert pq.read_table(tmp_path / "many" / "runs.parquet").to_pylist() == rows


@pytest.mark.parametrize("argv, name", [(["--param", "no_such_key=1,2"], "--param"), (["--param", "gamma"], "--param"),
                                        (["--seeds", "1", "1"], "--seeds"), (["--address", "auto"], "--address")])
def test_train_many_bad_input_names_the_argument(tmp_path, argv, name, capsys):
    from agents.train_many import main as many_main

    with pytest.raises(SystemExit) as exc:
        many_main([TINY, "--algo", "ppo", "--agent-config", "configs/agents/tiny.yaml", "--out", str(tmp_path / "x"), *argv])
    assert exc.value.code == 2 and name in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
