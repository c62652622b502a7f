"""owsc sweep --backend ray on a local two-worker Ray cluster (CPU): a worker killed mid-sweep is retried
and reported, and the table holds every case exactly once, equal to the local backend's."""

import os

import pyarrow.parquet as pq
import pytest

ray = pytest.importorskip("ray", reason="the Ray backend is an extra: pip install -e '.[ray]'")

from agents import sweep  # noqa: E402
from agents.sweep_ray import CRASH_ONCE_ENV  # noqa: E402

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
