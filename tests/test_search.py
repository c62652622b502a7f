"""owsc search (agents/search.py) on the tiny scene (CPU): the constant candidates in one batch, the best
of them, and a search stopped by SIGTERM resumed to the same search.json."""

import json
import math
import signal

import numpy as np
import pytest

from agents import search
from helpers import sigterm_when

TINY = "configs/tiny/single_flap.yaml"


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("owsc_cache")


def argv(out, cache, *extra):
    return [TINY, "--agent-config", "configs/agents/tiny.yaml", "--count", "3", "--phases", "0", "--episode-s", "0.2",
            "--set", "run.block_steps=8", "--device", "cpu", "--cache-dir", str(cache), "--out", str(out), *extra]


@pytest.fixture(scope="module")
def whole(tmp_path_factory, cache):
    """search.json of the uninterrupted search."""
    out = tmp_path_factory.mktemp("search") / "whole"
    assert search.main(argv(out, cache)) == 0
    assert not (out / "checkpoint.npz").exists()  # removed with the result
    return json.loads((out / "search.json").read_text())


def test_candidates_span_the_range_and_the_best_is_the_most_power(whole):
    rows = whole["candidates"]
    assert [r["damping"] for r in rows] == pytest.approx(np.geomspace(0.1, 10.0, 3).tolist())
    assert whole["tanks"] == 3 and whole["phases"] == [0]
    for r in rows:
        assert not r["diverged"] and math.isfinite(r["mean_power_w"]) and r["mean_power_w"] > 0
        assert r["capture_factor"] == pytest.approx(r["mean_power_w"] / whole["incident_energy_flux_w_m"])
    assert whole["best"] == max(rows, key=lambda r: r["mean_power_w"])


def test_stopped_search_resumes_to_the_same_result(tmp_path, cache, whole, capsys):
    """SIGTERM after the first checkpoint (every control interval): exit 143, a checkpoint and no result;
    the same command resumes and writes the uninterrupted search's candidates, bit for bit on the CPU.
    Other arguments for the stopped folder are refused, naming search_args.json."""
    out = tmp_path / "stopped"
    args = argv(out, cache, "--checkpoint-every-s", "0")
    code, err = sigterm_when("search", args, (out / "checkpoint.npz").exists)
    assert code == 128 + signal.SIGTERM, err
    assert "owsc search: stopped by SIGTERM" in err and "resume: owsc search" in err
    assert (out / "checkpoint.npz").is_file() and not (out / "search.json").exists()
    with pytest.raises(SystemExit) as info:
        search.main(argv(out, cache, "--count", "4"))
    assert info.value.code == 2 and "search_args.json" in capsys.readouterr().err
    assert search.main(args) == 0
    assert "resuming the batch from" in capsys.readouterr().err
    got = json.loads((out / "search.json").read_text())
    assert got["candidates"] == whole["candidates"] and got["best"] == whole["best"]
    assert not (out / "checkpoint.npz").exists()


@pytest.mark.parametrize("value", ["nan", "-1"])
def test_bad_checkpoint_interval_exits_2_naming_it(value, capsys):
    with pytest.raises(SystemExit) as info:
        search.main([TINY, "--checkpoint-every-s", value, "--device", "cpu"])
    assert info.value.code == 2 and "argument --checkpoint-every-s: must be finite and >= 0" in capsys.readouterr().err
