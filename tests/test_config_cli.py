"""Config validation names the field; the CLI writes its outputs safely and fails loudly."""

import json
import subprocess
import sys

import pytest

from solver.config import ConfigError, load_config, parse_override, reference_table


@pytest.mark.parametrize("override, field", [
    ("sph.dpp=0.01", "sph.dpp"),
    ("sph.dp=-0.01", "sph.dp"),
    ("sph.dp=abc", "sph.dp"),
    ("sph.integrator=euler", "sph.integrator"),
    ("run.tanks=1.5", "run.tanks"),
    ("tank.water_depth_m=0.8", "tank.water_depth_m"),  # deeper than the 0.6 m walls
    ("sph.shifting.enabled=3", "sph.shifting.enabled"),
    ("nosuchsection.x=1", "nosuchsection"),
])
def test_bad_values_name_their_field(override, field):
    with pytest.raises(ConfigError) as info:
        load_config("configs/validation/dam_break.yaml", [override])
    assert info.value.field == field
    assert field in str(info.value)


def test_overrides_parse_yaml_scalars_and_lists():
    cfg = load_config("configs/validation/dam_break.yaml", ["sph.dp=0.01", "run.duration_s=2", "sph.cfl=40e-3"])
    assert cfg.sph.dp == 0.01 and isinstance(cfg.run.duration_s, float) and cfg.run.duration_s == 2.0
    assert cfg.sph.cfl == pytest.approx(0.04)
    assert parse_override("a.b=[1, 2]") == ("a.b", [1, 2])
    with pytest.raises(ConfigError):
        parse_override("no_equals_sign")


def test_shipped_configs_load():
    for path in ("configs/validation/hydrostatic.yaml", "configs/validation/dam_break.yaml"):
        load_config(path)


def test_reference_table_lists_every_key():
    table = reference_table()
    for key in ("`sph.dp`", "`run.duration_s`", "`sph.shifting.coefficient`", "`checks.max_density_deviation`"):
        assert key in table
    with open("docs/config.md") as f:
        assert table in f.read(), "docs/config.md is out of date: regenerate with `owsc config-table`"


def _owsc(*args):
    return subprocess.run([sys.executable, "-m", "solver.cli", *args], capture_output=True, text=True, timeout=600)


def test_cli_run_writes_summary_and_refuses_to_overwrite(tmp_path):
    out = tmp_path / "run"
    r = _owsc("run", "configs/validation/dam_break.yaml", "--device", "cpu", "--out", str(out), "--no-progress",
              "--set", "sph.dp=0.02", "--set", "run.duration_s=0.05", "--set", "run.output_interval_s=0.01")
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    for key in ("particles", "fluid_particles", "steps", "sim_time_s", "wall_time_s", "compile_time_s",
                "particle_steps_per_s", "device", "diverged", "front_positions", "column_width_m"):
        assert key in s
    assert s["diverged"] is False and s["sim_time_s"] == pytest.approx(0.05) and s["steps"] > 0
    assert s["particles"] == s["fluid_particles"] + s["boundary_particles"]
    assert (out / "timeseries.csv").read_text().startswith("t_s,")
    assert not list(out.glob(".*.tmp"))  # no temporary files left behind
    again = _owsc("run", "configs/validation/dam_break.yaml", "--device", "cpu", "--out", str(out))
    assert again.returncode == 2 and "not empty" in again.stderr


def test_cli_diverged_run_exits_nonzero_with_summary(tmp_path):
    out = tmp_path / "bad"
    r = _owsc("run", "configs/validation/dam_break.yaml", "--device", "cpu", "--out", str(out), "--no-progress",
              "--set", "sph.dp=0.02", "--set", "sph.cfl=4", "--set", "run.duration_s=0.2")
    assert r.returncode == 1
    s = json.loads((out / "summary.json").read_text())
    assert s["diverged"] is True and s["divergence"]["reason"]
    assert "diverged" in r.stderr


def test_cli_bad_input_exits_2():
    r = _owsc("run", "configs/validation/dam_break.yaml", "--set", "sph.dp=-1")
    assert r.returncode == 2 and "sph.dp" in r.stderr
    r = _owsc("run", "does/not/exist.yaml")
    assert r.returncode == 2
    r = _owsc("bench", "--device", "cpu", "--sizes", "lots")
    assert r.returncode == 2 and "--sizes" in r.stderr


def test_killed_run_resumes_to_the_same_result(tmp_path):
    """A run interrupted after a checkpoint and resumed ends exactly where an uninterrupted one does."""
    from solver.running.runner import CHECKPOINT, _write_checkpoint, run_case
    from solver.core.simulator import Simulator
    from solver.scene.build import build_scene
    from solver.cases import CASES
    from solver.running import runner
    args = ["sph.dp=0.02", "run.duration_s=0.06", "run.output_interval_s=0.01", "run.progress=false"]
    whole = run_case(load_config("configs/validation/dam_break.yaml", args), tmp_path / "whole")

    # Interrupt after the 3rd sample: write the checkpoint the runner would have written, no summary.
    part = tmp_path / "part"
    part.mkdir()
    cfg = load_config("configs/validation/dam_break.yaml", args)
    sim = Simulator(build_scene(cfg), "cpu")
    case = CASES[cfg.case](sim.scene)
    import yaml
    (part / "config.yaml").write_text(yaml.safe_dump(sim.config.to_dict(), sort_keys=False))
    rows = [case.sample(0.0, sim)]
    times = runner.sample_times(sim.config, [])
    for t in times[:3]:
        sim.advance_to(t)
        rows.append(case.sample(t, sim))
    _write_checkpoint(part, sim, case, rows, 3)

    r = _owsc("run", "--resume", str(part), "--device", "cpu", "--no-progress")
    assert r.returncode == 0, r.stderr
    resumed = json.loads((part / "summary.json").read_text())
    assert resumed["resumed"] is True and not (part / CHECKPOINT).exists()
    assert resumed["steps"] == whole["steps"]
    assert resumed["front_positions"] == whole["front_positions"]
    again = _owsc("run", "--resume", str(part), "--device", "cpu")
    assert again.returncode == 2 and "finished" in again.stderr


def test_nested_stop_signals_share_what_they_received():
    """A run's StopSignals inside a sweep's: a signal the inner one takes reaches the outer one when the
    run ends (even one too late for the run to act on), and one the outer took first stops the inner run."""
    import os
    import signal

    from solver.running.runner import StopSignals

    before = signal.getsignal(signal.SIGTERM)
    with StopSignals() as outer:
        with StopSignals() as inner:
            os.kill(os.getpid(), signal.SIGTERM)
        assert inner.received == outer.received == "SIGTERM"
        with StopSignals() as later:
            assert later.received == "SIGTERM"
    assert signal.getsignal(signal.SIGTERM) is before
    with StopSignals() as alone:
        assert alone.received is None


def test_sigterm_stops_at_a_checkpoint_and_resume_loses_nothing(tmp_path, monkeypatch):
    """SIGTERM (a time limit's kill) mid-run: the runner checkpoints after the current sample and
    raises RunStopped; resuming ends exactly where an uninterrupted run does; `owsc run` exits 143."""
    import os
    import signal

    from solver.errors import RunStopped
    from solver.running.runner import CHECKPOINT, run_case
    from solver.core.simulator import Simulator

    args = ["sph.dp=0.02", "run.duration_s=0.06", "run.output_interval_s=0.01", "run.progress=false"]
    whole = run_case(load_config("configs/validation/dam_break.yaml", args), tmp_path / "whole", device="cpu")

    calls = {"n": 0}
    advance = Simulator.advance_to

    def advance_then_signal(self, t, **kw):
        advance(self, t, **kw)
        calls["n"] += 1
        if calls["n"] == 2:
            os.kill(os.getpid(), signal.SIGTERM)

    monkeypatch.setattr(Simulator, "advance_to", advance_then_signal)
    handler_before = signal.getsignal(signal.SIGTERM)
    part = tmp_path / "part"
    with pytest.raises(RunStopped, match="SIGTERM at t=0.02 s"):
        run_case(load_config("configs/validation/dam_break.yaml", args), part, device="cpu")
    assert (part / CHECKPOINT).is_file() and not (part / "summary.json").exists()
    assert signal.getsignal(signal.SIGTERM) is handler_before  # the run's handler is gone
    monkeypatch.setattr(Simulator, "advance_to", advance)
    resumed = run_case(load_config("configs/validation/dam_break.yaml", args), part, device="cpu", resume=True)
    assert resumed["steps"] == whole["steps"]
    assert resumed["front_positions"] == whole["front_positions"]

    # The CLI: a long run killed with SIGTERM leaves a checkpoint and reports 128 + 15.
    import time

    out = tmp_path / "cli"
    proc = subprocess.Popen([sys.executable, "-m", "solver.cli", "run", "configs/validation/dam_break.yaml", "--device", "cpu",
                             "--no-progress", "--out", str(out), "--set", "sph.dp=0.02", "--set", "run.duration_s=5",
                             "--set", "run.output_interval_s=0.01"], stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while not (out / "timeseries.csv").is_file() and time.time() < deadline and proc.poll() is None:
        time.sleep(0.2)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 143, err
    assert "checkpoint written" in err and (out / CHECKPOINT).is_file() and not (out / "summary.json").exists()
