"""The Ray backends on a local two-worker Ray cluster (CPU): a worker killed mid-run is retried and
reported; owsc sweep's table holds every case exactly once and owsc evaluate every episode, each equal
to the local backend's."""

import csv
import json

import os

import pyarrow.parquet as pq
import pytest

ray = pytest.importorskip("ray", reason="the Ray backend is an extra: pip install -e '.[ray]'")

from agents import sweep  # noqa: E402
from agents.evaluate import main as evaluate_main  # noqa: E402
from agents.ray_tasks import CRASH_ONCE_ENV  # noqa: E402
from helpers import TINY  # noqa: E402

GRID = "configs/tiny/grid.yaml"


@pytest.fixture
def cluster(tmp_path):
    marker = tmp_path / "crashed"
    os.environ[CRASH_ONCE_ENV] = str(marker)  # before ray.init: the workers inherit it
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, logging_level="ERROR")
    try:
        yield marker
    finally:
        ray.shutdown()
        os.environ.pop(CRASH_ONCE_ENV, None)


def table(out):
    return {r["case"]: r for r in pq.read_table(out / "results.parquet").to_pylist()}


def test_killed_worker_is_retried_and_every_row_lands_once(tmp_path, cluster, capsys):
    cache = tmp_path / "cache"
    common = [GRID, "--device", "cpu", "--max-tanks", "1", "--cache-dir", str(cache), "--no-progress"]
    assert sweep.main(common + ["--backend", "ray", "--out", str(tmp_path / "ray")]) == 0
    err = capsys.readouterr().err
    assert cluster.exists() and "retry 1 of 2" in err and "worker was lost" in err  # one worker died, and it says so
    got = table(tmp_path / "ray")
    assert sorted(got) == ["dual_damping-0.5", "dual_damping-2", "single_damping-0.5", "single_damping-2"]
    assert all(not r["diverged"] for r in got.values())
    # the same batches here, one after another: the same numbers, bit for bit (CPU)
    assert sweep.main(common + ["--out", str(tmp_path / "local")]) == 0
    local = table(tmp_path / "local")
    for name, r in got.items():
        assert r["power_total_w"] == local[name]["power_total_w"] and r["angle_amplitude_0_rad"] == local[name]["angle_amplitude_0_rad"]


def test_address_needs_the_ray_backend(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        sweep.main([GRID, "--device", "cpu", "--address", "auto", "--out", str(tmp_path / "x")])
    assert exc.value.code == 2 and "--address" in capsys.readouterr().err


def test_evaluate_episodes_on_ray_match_the_local_backend(tmp_path, cluster, capsys):
    cache = tmp_path / "cache"
    common = [TINY, "--policy", "constant", "--damping", "0.5", "--episode-s", "0.1", "--control-interval-s", "0.025",
              "--warm-phases", "2", "--warmup-s", "0.2", "--set", "run.block_steps=8", "--device", "cpu",
              "--cache-dir", str(cache), "--episodes", "3", "--seed", "4"]
    assert evaluate_main(common + ["--backend", "ray", "--out", str(tmp_path / "ray")]) == 0
    err = capsys.readouterr().err
    assert cluster.exists() and "retry 1 of 2 for episode" in err  # one worker died, and it says so
    assert evaluate_main(common + ["--out", str(tmp_path / "local")]) == 0

    def read(name):
        with open(tmp_path / name / "timeseries.csv") as f:
            rows = list(csv.DictReader(f))
        return rows, json.loads((tmp_path / name / "summary.json").read_text())

    (ray_rows, ray_sum), (local_rows, local_sum) = read("ray"), read("local")
    assert ray_rows == local_rows and len(ray_rows) == 12  # every step of every episode, once, in order, bit for bit
    assert [e["energy_j"] for e in ray_sum["episodes"]] == [e["energy_j"] for e in local_sum["episodes"]]
    assert [e["warm_phase"] for e in ray_sum["episodes"]] == [e["warm_phase"] for e in local_sum["episodes"]]
    assert ray_sum["backend"] == "ray" and local_sum["backend"] == "local"


def test_evaluation_stopped_here_resumes_on_ray(tmp_path, cluster):
    """An evaluation stopped by SIGTERM in its second episode (local backend) and resumed with --backend ray
    runs only the episodes left, and writes what an uninterrupted local evaluation writes."""
    from helpers import sigterm_when

    common = [TINY, "--damping", "0.5", "--episode-s", "0.2", "--control-interval-s", "0.025", "--warm-phases", "2",
              "--warmup-s", "0.2", "--set", "run.block_steps=8", "--device", "cpu", "--cache-dir", str(tmp_path / "cache"),
              "--episodes", "2"]
    assert evaluate_main(common + ["--out", str(tmp_path / "local")]) == 0
    part = tmp_path / "part"
    code, err = sigterm_when("evaluate", common + ["--out", str(part)], lambda: (part / "episodes" / "000000.json").exists())
    assert code == 143 and not (part / "episodes" / "000001.json").exists(), err
    assert evaluate_main(common + ["--backend", "ray", "--out", str(part)]) == 0
    assert (part / "timeseries.csv").read_text() == (tmp_path / "local" / "timeseries.csv").read_text()
    got, want = (json.loads((f / "summary.json").read_text())["episodes"] for f in (part, tmp_path / "local"))
    assert [e["energy_j"] for e in got] == [e["energy_j"] for e in want]


def test_evaluate_address_needs_the_ray_backend(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        evaluate_main([TINY, "--damping", "0.5", "--device", "cpu", "--address", "auto", "--out", str(tmp_path / "x")])
    assert exc.value.code == 2 and "--address" in capsys.readouterr().err


def test_train_many_on_ray_retries_a_lost_run_and_tables_every_run(tmp_path, cluster, capsys):
    import warnings

    from agents.train_many import main as many_main

    argv = [TINY, "--algo", "ppo", "--agent-config", "configs/agents/tiny.yaml", "--timesteps", "32", "--seeds", "0", "1",
            "--set", "run.block_steps=8", "--device", "cpu", "--cache-dir", str(tmp_path / "cache"),
            "--backend", "ray", "--out", str(tmp_path / "many")]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert many_main(argv) == 0
    assert cluster.exists() and "retry 1 of 2 for run" in capsys.readouterr().err
    rows = pq.read_table(tmp_path / "many" / "runs.parquet").to_pylist()
    assert sorted(r["run"] for r in rows) == ["ppo_seed0", "ppo_seed1"]
    assert all(r["finished"] and r["num_timesteps"] == 32 and r["exit_code"] == 0 for r in rows)
