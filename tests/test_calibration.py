"""Wave calibration (solver.running.calibration): where it measures, how it iterates, its cache."""

import math

import pytest

from solver import load_config
from solver.running import calibration as cal
from solver.scene.build import resolve_wave_scene

TINY = "configs/tiny/single_flap.yaml"
LONG = ["run.duration_s=5.2"]  # the tiny scene's wave reaches its flap and settles by 4.3 s


def test_the_empty_tank_measures_where_the_flap_stands():
    for overrides in (["flaps.count=1"], ["flaps.count=2", "flaps.spacing_wavelengths=0.5"]):
        cfg = load_config(TINY, overrides + LONG)
        _, case_scene = resolve_wave_scene(cfg)
        empty = cal.empty_tank_config(cfg)
        _, scene = resolve_wave_scene(empty)
        assert empty.flaps.count == 0 and scene.tank_length_m == pytest.approx(case_scene.tank_length_m)
        assert scene.dp_m == pytest.approx(case_scene.dp_m)
        assert scene.gauges_x_m[scene.structure_gauge] == pytest.approx(case_scene.flaps_x_m[0], abs=1e-9)


def test_the_scale_multiplies_the_paddle_at_both_orders():
    base = resolve_wave_scene(load_config("configs/paper/wc4.yaml"))[1]
    scaled = resolve_wave_scene(load_config("configs/paper/wc4.yaml", ["waves.generation_height_scale=1.1"]))[1]
    # First order: the stroke d tan(theta) goes with H; second order with H^2.
    assert math.tan(scaled.paddle_amplitudes[0]) / math.tan(base.paddle_amplitudes[0]) == pytest.approx(1.1, rel=1e-9)
    assert scaled.paddle_amplitudes[1] / base.paddle_amplitudes[1] == pytest.approx(1.21, rel=1e-6)
    assert scaled.energy_flux_w_m == base.energy_flux_w_m  # the target wave, not the paddle's design


def test_secant_iteration_converges_on_a_nonlinear_flume():
    target = 0.04
    response = lambda s: 0.032 * s - 0.003 * s**2  # noqa: E731  (a flume that loses more of a higher wave)
    its = [{"scale": 1.0, "measured_height_m": response(1.0)}]
    for _ in range(3):
        s = cal.next_scale(its, target)
        its.append({"scale": s, "measured_height_m": response(s)})
    assert abs(its[-1]["measured_height_m"] / target - 1) < 1e-4
    # a slope of the wrong sign (noise) falls back on the ratio
    noisy = [{"scale": 1.0, "measured_height_m": 0.035}, {"scale": 1.1, "measured_height_m": 0.034}]
    assert cal.next_scale(noisy, target) == pytest.approx(1.1 * target / 0.034)


def test_calibrate_iterates_records_and_caches(tmp_path, monkeypatch):
    runs = []

    def fake_run_case(cfg, out_dir, device=None, **_):
        s = cfg.waves.generation_height_scale
        runs.append(s)
        return {"wave_height_structure_m": cfg.waves.height_m * 0.85 * s, "wall_time_s": 1.0, "device": "fake"}

    import solver.running.runner as runner
    monkeypatch.setattr(runner, "run_case", fake_run_case)
    cfg = load_config(TINY, LONG)
    result = cal.calibrate(cfg, "cpu", tmp_path, tolerance=0.01, log=lambda s: None)
    assert result.converged and result.factor == pytest.approx(1 / 0.85) and len(result.iterations) == 2
    assert result.iterations[0]["error"] == pytest.approx(-0.15)
    again = cal.calibrate(cfg, "cpu", tmp_path, tolerance=0.01, log=lambda s: None)
    assert again.cached and again.factor == result.factor and len(runs) == 2  # nothing rerun
    other = load_config(TINY, LONG + ["pto.damping=[3.0]", "flaps.shape=diamond"])  # no flap in the empty tank ...
    assert cal.calibrate(other, "cpu", tmp_path, tolerance=0.01, log=lambda s: None).cached
    cal.calibrate(load_config(TINY, LONG + ["waves.height_m=0.03"]), "cpu", tmp_path, tolerance=0.01, log=lambda s: None)
    assert len(runs) == 4  # ... another wave is calibrated afresh


def test_a_sibling_tanks_factor_is_the_first_guess_and_each_tank_is_still_measured(tmp_path, monkeypatch):
    """The dual layouts' empty tanks differ from the single's only behind the first flap: a layout whose
    sibling is calibrated starts from its factor and, landing within tolerance, takes one run, in its own tank."""
    runs = []

    def fake_run_case(cfg, out_dir, device=None, **_):
        s, length = cfg.waves.generation_height_scale, cfg.tank.length_m
        runs.append((s, length))
        return {"wave_height_structure_m": cfg.waves.height_m * 0.85 * s * (1 + 0.001 * length), "wall_time_s": 1.0,
                "device": "fake"}

    import solver.running.runner as runner
    monkeypatch.setattr(runner, "run_case", fake_run_case)
    quiet = dict(tolerance=0.02, log=lambda s: None)
    single = cal.calibrate(load_config(TINY, LONG + ["flaps.count=1"]), "cpu", tmp_path, **quiet)
    assert len(single.iterations) == 2 and single.iterations[0]["scale"] == 1.0
    dual_cfg = load_config(TINY, LONG + ["flaps.count=2", "flaps.spacing_wavelengths=0.5"])
    assert cal.empty_tank_config(dual_cfg).tank.length_m > runs[0][1]
    dual = cal.calibrate(dual_cfg, "cpu", tmp_path, **quiet)
    assert dual.key != single.key and not dual.cached
    assert len(dual.iterations) == 1 and dual.iterations[0]["scale"] == single.factor
    assert dual.iterations[0]["scale_from"] == single.key and dual.converged
    assert runs[-1] == (single.factor, cal.empty_tank_config(dual_cfg).tank.length_m)  # measured in its own tank
    # another wave has no sibling: it starts from 1
    other = cal.calibrate(load_config(TINY, LONG + ["waves.height_m=0.03"]), "cpu", tmp_path, **quiet)
    assert other.iterations[0]["scale"] == 1.0 and "scale_from" not in other.iterations[0]
    # a sibling that did not converge gives no guess
    stored = cal.result_path(single.key, tmp_path)
    stored.write_text(stored.read_text().replace('"converged": true', '"converged": false'))
    cal.result_path(dual.key, tmp_path).unlink()
    assert cal.calibrate(dual_cfg, "cpu", tmp_path, **quiet).iterations[0]["scale"] == 1.0


def test_calibration_runs_with_the_cases_speed_knobs_and_shares_its_cache_across_them(tmp_path, monkeypatch):
    seen = []

    def fake_run_case(cfg, out_dir, device=None, **_):
        seen.append((cfg.run.cpu_threads, cfg.run.block_steps))
        return {"wave_height_structure_m": cfg.waves.height_m, "wall_time_s": 1.0, "device": "fake"}

    import solver.running.runner as runner
    monkeypatch.setattr(runner, "run_case", fake_run_case)
    first = cal.calibrate(load_config(TINY, LONG + ["run.cpu_threads=1", "run.block_steps=8"]), "cpu", tmp_path,
                          log=lambda s: None)
    assert seen == [(1, 8)] and not first.cached  # the user's threads, not the default's every core
    again = cal.calibrate(load_config(TINY, LONG + ["run.cpu_threads=2"]), "cpu", tmp_path, log=lambda s: None)
    assert again.cached and again.key == first.key and len(seen) == 1


def test_calibration_stopped_after_a_run_continues_from_it(tmp_path, monkeypatch):
    """A calibration stopped in its second run (SIGTERM: RunStopped) keeps its first run; called again it
    runs only the second, and ends where an uninterrupted one does."""
    from solver.errors import RunStopped

    runs = []

    def fake_run_case(cfg, out_dir, device=None, **_):
        s = cfg.waves.generation_height_scale
        if len(runs) == 1 and not stopped:
            stopped.append(s)
            raise RunStopped(out_dir, 1.0, "SIGTERM")
        runs.append(s)
        return {"wave_height_structure_m": cfg.waves.height_m * 0.85 * s, "wall_time_s": 1.0, "device": "fake"}

    stopped = []
    import solver.running.runner as runner
    monkeypatch.setattr(runner, "run_case", fake_run_case)
    cfg = load_config(TINY, LONG)
    with pytest.raises(RunStopped):
        cal.calibrate(cfg, "cpu", tmp_path, tolerance=0.01, log=lambda s: None)
    assert runs == [1.0] and len(list((tmp_path / "calibration").glob("*.runs.json"))) == 1
    result = cal.calibrate(cfg, "cpu", tmp_path, tolerance=0.01, log=lambda s: None)
    assert runs == [1.0, pytest.approx(1 / 0.85)] and stopped == runs[1:]  # the stopped run, and only it, again
    assert result.converged and result.factor == pytest.approx(1 / 0.85) and len(result.iterations) == 2
    assert not list((tmp_path / "calibration").glob("*.runs.json"))  # gone with the result


def test_calibrate_refuses_a_record_too_short_and_reports_a_run_without_wave(tmp_path, monkeypatch):
    from solver.errors import ConfigError

    with pytest.raises(ConfigError) as info:  # 2 s: the wave has not settled at the structure
        cal.calibrate(load_config(TINY), "cpu", tmp_path, log=lambda s: None)
    assert info.value.field == "run.duration_s"
    import solver.running.runner as runner
    monkeypatch.setattr(runner, "run_case", lambda cfg, out, device=None, **_: {
        "analysis_note": "a gauge ran dry", "wall_time_s": 0.1})
    with pytest.raises(cal.CalibrationFailed, match="no wave measured"):
        cal.calibrate(load_config(TINY, LONG), "cpu", tmp_path, log=lambda s: None)


def test_one_calibration_run_on_the_tiny_flume(tmp_path):
    """A real run: the tiny flume (H/dp 2) loses 10-20 % of its height by the structure, and the
    factor the next run would use makes up for it."""
    result = cal.calibrate(load_config(TINY, LONG), "cpu", tmp_path, tolerance=0.02,
                           max_iterations=1, log=lambda s: None)
    (run,) = result.iterations
    assert -0.25 < run["error"] < -0.05 and not result.converged
    assert cal.next_scale(result.iterations, 0.04) == pytest.approx(0.04 / run["measured_height_m"])
