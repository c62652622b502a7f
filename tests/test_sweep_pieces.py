"""benchmarks/gpu_sweep_pieces.sh on the CPU (DEVICE=cpu): a call made before the last call's table was copied
into STORE resumes from the last call's folder on the machine and repeats none of its cases; a folder made
for another STORE is not resumed from; a fresh machine given the kernel cache an earlier call returned compiles
no Warp module."""

import csv
import os
import re
import subprocess
import sys
from pathlib import Path

GRID = "configs/tiny/grid.yaml"
OPTIONS = ["--only", "single_*", "--max-tanks", "1"]  # two batches of one single-flap tank


def user_kernel_cache() -> str:
    """The base folder of Warp's own kernel cache here (Warp adds its version), so that a call with it as
    KERNELS compiles nothing the tests have compiled already."""
    import warp as wp

    wp.init()
    return os.path.dirname(wp.config.kernel_cache_dir)


def piece(store: Path, out: Path, work: Path, budget_s: str = "0.5", **env_vars: str) -> subprocess.CompletedProcess:
    """One call of the script. Its default budget is shorter than a batch: a new sweep runs one batch and stops
    (exit 3) if cases are left, or exits 0 when that batch was the last. env_vars: KERNELS, KERNELS_IN."""
    env = {**os.environ, "DEVICE": "cpu", "OUT": str(out), "WORK": str(work), "KERNELS": user_kernel_cache(),
           "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}", **env_vars}
    return subprocess.run(["bash", "benchmarks/gpu_sweep_pieces.sh", str(store), GRID, budget_s, *OPTIONS],
                          env=env, capture_output=True, text=True, timeout=600)


def cases(out: Path) -> list[str]:
    return [r["case"] for r in csv.DictReader(open(out / "results.csv"))]


def module_loads(out: Path) -> tuple[int, int]:
    """sweep.log's last line: (modules compiled, modules loaded from the kernel cache)."""
    log = (out / "sweep.log").read_text()
    summary = re.search(r"^Warp modules: (\d+) compiled in [0-9.]+ s, (\d+) loaded from the kernel cache", log, re.M)
    assert summary, log
    return int(summary[1]), int(summary[2])


def test_a_call_on_a_warm_machine_resumes_from_its_own_folder(tmp_path):
    store, work = tmp_path / "store", tmp_path / "work"
    store.mkdir()
    first = piece(store, tmp_path / "out1", work)
    assert first.returncode == 3, first.stdout + first.stderr
    assert cases(tmp_path / "out1") == ["single_damping-0.5"]
    # STORE is left as it was (the first call's files not copied in): the second call resumes from WORK (with
    # a budget for the batch left: a resumed sweep knows its batches' cost from the first call's row)
    second = piece(store, tmp_path / "out2", work, budget_s="600")
    assert second.returncode == 0, second.stdout + second.stderr
    assert "resuming from" in second.stdout
    assert "2 cases (1 run now, 1 from the table), 0 diverged" in (tmp_path / "out2" / "sweep.log").read_text()
    assert cases(tmp_path / "out2") == ["single_damping-0.5", "single_damping-2"]
    # Warp's module loads are summed into one line (what the kernels' compilation cost the call), none left raw
    log = (tmp_path / "out2" / "sweep.log").read_text()
    assert sum(module_loads(tmp_path / "out2")) > 0 and not re.search("^Module", log, re.M), log
    assert "Kernel cache" not in log  # nor Warp's start-up banner, which OWSC_WARP_LOG=info brings
    # Another STORE (empty) on the same machine starts its own sweep: nothing of WORK's is taken. (Its call is
    # also given a KERNELS_IN that cannot be unpacked: that is named, and the call runs on with the cache it has.)
    other = tmp_path / "other_store"
    other.mkdir()
    third = piece(other, tmp_path / "out3", work, KERNELS_IN=str(tmp_path / "missing.tgz"))
    assert third.returncode == 3 and "resuming from" not in third.stdout, third.stdout + third.stderr
    assert "KERNELS_IN" in third.stderr and "could not be unpacked" in third.stderr
    assert cases(tmp_path / "out3") == ["single_damping-0.5"]


def test_a_fresh_machine_seeded_with_an_earlier_calls_kernel_cache_compiles_nothing(tmp_path):
    store = tmp_path / "store"
    store.mkdir()
    # A machine with an empty kernel cache compiles every module and returns its cache
    first = piece(store, tmp_path / "out1", tmp_path / "work1", KERNELS=str(tmp_path / "kernels1"))
    assert first.returncode == 3, first.stdout + first.stderr
    compiled, loaded = module_loads(tmp_path / "out1")
    assert compiled > 0 and loaded == 0
    kernels = tmp_path / "out1" / "warp_kernels.tgz"
    assert kernels.is_file()
    # Another fresh machine (its own empty cache and WORK) given that cache loads every module and compiles none,
    # so it returns no cache
    second = piece(store, tmp_path / "out2", tmp_path / "work2", KERNELS=str(tmp_path / "kernels2"),
                   KERNELS_IN=str(kernels))
    assert second.returncode == 3, second.stdout + second.stderr
    assert "seeded from" in second.stdout
    assert module_loads(tmp_path / "out2") == (0, compiled)
    assert not (tmp_path / "out2" / "warp_kernels.tgz").exists()
    assert cases(tmp_path / "out2") == cases(tmp_path / "out1") == ["single_damping-0.5"]
