"""Bad input as a new user would try it (docs/bad_input.md): each is refused with exit 2 and an error
naming the field that was set, or runs with a warning printed once and kept in summary.json; a run
that fails to start leaves no folder behind. All build-only or a few steps of the tiny scene."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from solver.config import ConfigError, load_config
from solver.running.runner import check_scene
from solver.scene.build import resolve_wave_scene

ROOT = Path(__file__).resolve().parents[1]
TINY = str(ROOT / "configs/tiny/single_flap.yaml")
FREE_DECAY = str(ROOT / "configs/validation/free_decay.yaml")


def _owsc(*args, cwd):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}  # this checkout's solver, from any folder
    return subprocess.run([sys.executable, "-m", "solver.cli", *args], capture_output=True, text=True,
                          timeout=600, cwd=cwd, env=env)


def _field_of(path, *overrides):
    with pytest.raises(ConfigError) as info:
        check_scene(load_config(path, list(overrides)))
    return info.value


# ------------------------------------------------------------------ flaps that overlap (item 2)

@pytest.mark.parametrize("path, overrides", [
    (TINY, ["flaps.count=2", "flaps.x_m=[0.93, 0.96]"]),  # waves case
    (TINY, ["flaps.count=2", "flaps.x_m=[0.93, 0.93]"]),  # the same x
    (FREE_DECAY, ["flaps.count=2", "flaps.x_m=[4.0, 4.05]", "pto.damping=0"]),  # no waves: placed by x_m alone
])
def test_overlapping_flaps_are_refused_with_the_minimum_spacing(path, overrides):
    err = _field_of(path, *overrides)
    assert err.field == "flaps.x_m" and "minimum spacing" in str(err)
    minimum = 0.06 + 2 * 0.02 if path == TINY else 0.0875 + 2 * 0.005  # footprint + 2 dp of water
    assert f"{minimum:.3f} m" in str(err)


def test_flaps_one_minimum_spacing_apart_are_accepted_and_spacing_wavelengths_is_named():
    check_scene(load_config(TINY, ["flaps.count=2", "flaps.x_m=[0.94, 1.04]"]))
    err = _field_of(TINY, "flaps.count=2", "flaps.spacing_wavelengths=0.05")
    assert err.field == "flaps.spacing_wavelengths"


def test_the_scene_builder_refuses_overlapping_flaps_too():
    from solver.scene.tank import build_tank

    with pytest.raises(ConfigError, match="minimum spacing"):
        build_tank(load_config(FREE_DECAY, ["flaps.count=2", "flaps.x_m=[4.0, 4.0]", "pto.damping=0"]))


# ------------------------------------------------------------------ errors name the field given (items 4, 5)

@pytest.mark.parametrize("overrides, field", [
    (["waves.sizing=fixed", "tank.length_m=3", "flaps.x_m=[3.5]"], "flaps.x_m[0]"),  # beyond the far wall
    (["waves.sizing=fixed", "tank.length_m=2", "flaps.x_m=[2.5]"], "flaps.x_m[0]"),
    (["flaps.x_m=[-1]"], "flaps.x_m[0]"),  # was waves.sizing
    (["flaps.x_m=[0.05]"], "flaps.x_m[0]"),  # in the paddle's stroke
    (["flaps.x_m=[0.3]"], "flaps.x_m[0]"),  # the gauges placed 0.75 L ahead of it would be behind the paddle
    (["sph.dp=1e9"], "sph.dp"),  # was tank.length_m
    (["tank.water_depth_m=0.05"], "tank.water_depth_m"),  # the depth is what was changed
    (["run.duration_s=0.01"], "run.duration_s"),  # shorter than the file's output interval: the duration was set
    (["waves.period_s=0.01"], "waves.period_s"),  # a 0.16 mm wavelength
    (["case=hydrostatic"], "flaps.x_m"),  # flaps that only a waves case can place
    (["waves.sizing=fixed", "tank.length_m=2"], "tank.length_m"),  # no room for the structure and damping zone
])
def test_config_problems_of_the_scene_name_the_field_that_was_set(overrides, field):
    err = _field_of(TINY, *overrides)
    assert err.field == field, str(err)
    assert f"'{field}'" in str(err)


def test_config_problems_exit_2_with_the_field_and_leave_no_folder(tmp_path):
    """Scene errors used to escape as tracebacks with exit 1 (the diverged code), after making the folder."""
    for args, field in [(["--set", "waves.sizing=fixed", "--set", "tank.length_m=3", "--set", "flaps.x_m=[3.5]"], "flaps.x_m[0]"),
                        (["--set", "case=hydrostatic"], "flaps.x_m"),
                        (["--set", "waves.period_s=0.01"], "waves.period_s"),
                        (["--set", "flaps.count=2", "--set", "flaps.x_m=[0.93,0.96]"], "flaps.x_m")]:
        r = _owsc("run", TINY, "--device", "cpu", *args, cwd=tmp_path)
        assert r.returncode == 2, r.stderr
        assert f"config field '{field}'" in r.stderr
        assert "Traceback" not in r.stderr and "RuntimeWarning" not in r.stderr  # no overflow warnings either
        assert not (tmp_path / "runs").exists()  # the default runs/<name>/<stamp> is never made


# ------------------------------------------------------------------ warnings at the terminal (items 6, 7)

def test_scene_warnings_are_printed_once_and_kept_in_the_summary(tmp_path):
    out = tmp_path / "run"
    r = _owsc("run", TINY, "--device", "cpu", "--no-progress", "--out", str(out), "--set", "waves.height_m=0.17",
              "--set", "sph.dp=0.05", "--set", "run.duration_s=0.02", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    for text in ("wave breaks by depth: H/d = 0.850 > 0.78", "wave breaks by steepness",
                 "sph.dp = 0.05 m would put fewer than waves.min_depth_over_dp = 10 particle rows"):
        assert r.stderr.count(text) == 1, r.stderr
        assert any(text in w for w in summary["warnings"])
    assert summary["dp_m"] == pytest.approx(0.02)


def test_a_wave_height_of_1_5_dp_is_warned():
    _, scene = resolve_wave_scene(load_config(TINY, ["waves.height_m=0.03"]))
    assert any("H/dp = 1.5 < 2" in w for w in scene.validity_warnings)
    _, scene = resolve_wave_scene(load_config(TINY))  # the smoke scene's H/dp 2 is not
    assert not any("H/dp" in w for w in scene.validity_warnings)


def test_a_flap_in_the_damping_zone_is_refused_and_one_reaching_into_it_warned():
    fixed = ["waves.sizing=fixed", "tank.length_m=3"]  # damping zone from 1.668 m
    err = _field_of(TINY, *fixed, "flaps.x_m=[2.5]")
    assert err.field == "flaps.x_m[0]" and "damping zone" in str(err)
    warnings = check_scene(load_config(TINY, fixed + ["flaps.x_m=[1.65]"]))
    assert any("flap 0 at x = 1.650 m reaches into the damping zone" in w for w in warnings)


def test_a_far_flap_that_grows_the_sized_tank_is_warned():
    _, scene = resolve_wave_scene(load_config(TINY, ["flaps.x_m=[50]"]))
    assert scene.tank_length_m > 50
    assert any("sizes the tank at 52.2 m, 16.8 x" in w for w in scene.validity_warnings)
    _, scene = resolve_wave_scene(load_config(TINY))
    assert not any("sizes the tank" in w for w in scene.validity_warnings)


def test_a_cfl_beyond_the_checked_range_is_warned():
    """Up to CFL 0.6 the standing wave keeps its period and loss; at 0.8 its loss doubles and at 1.0 it
    diverges; the WC4 flap keeps its power at 0.4 and diverges at 0.6 (benchmarks/RESULTS.md, "CFL"), and
    with extrapolated walls keeps it at 0.2 and diverges at 0.4.
    Beyond the checked range a run is allowed, with a warning naming the field."""
    standing = str(ROOT / "configs/validation/standing_wave.yaml")
    assert not any("sph.cfl" in w for w in check_scene(load_config(standing, ["sph.cfl=0.6"])))
    assert any("sph.cfl = 0.8 is above 0.6" in w for w in check_scene(load_config(standing, ["sph.cfl=0.8"])))
    assert not any("sph.cfl" in w for w in check_scene(load_config(TINY, ["sph.cfl=0.4"])))
    assert any("sph.cfl = 0.6 is above 0.4" in w for w in check_scene(load_config(TINY, ["sph.cfl=0.6"])))
    # with extrapolated walls the flap diverges at 0.4 (H100 knob map), so the checked range ends at 0.2
    ex = ["sph.boundary_density=extrapolated", "paddle.hinge_seal=true"]
    assert not any("sph.cfl" in w for w in check_scene(load_config(TINY, ex + ["sph.cfl=0.2"])))
    assert any("sph.cfl = 0.4 is above 0.2" in w and "extrapolated" in w
               for w in check_scene(load_config(TINY, ex + ["sph.cfl=0.4"])))


def test_verlet_without_artificial_viscosity_is_warned():
    """The flap knob map with the paper configs' wave scheme (benchmarks/RESULTS.md, "The knob map with
    the wave scheme"): Verlet with alpha 0 and coef_h 1.6 diverges at 0.5-0.8 s on the WC4 flap at H/dp 15,
    DBC or extrapolated walls (with Verlet's step before the fix of test_stability's
    test_verlet_leaps_over_the_steps_it_took), so such a config is warned before it runs."""
    scheme = ["sph.alpha_visc=0", "sph.coef_h=1.6", "sph.integrator=verlet"]
    assert any("sph.integrator = verlet with sph.alpha_visc = 0" in w for w in check_scene(load_config(TINY, scheme)))
    assert not any("sph.alpha_visc = 0" in w for w in check_scene(load_config(TINY, scheme + ["sph.alpha_visc=0.003"])))
    assert not any("verlet" in w for w in check_scene(load_config(TINY, scheme[:2])))
    # with flaps, Verlet is warned of its noisy torque (the tiny flap's mean power 4-36x symplectic's)
    assert any("torque is noisy" in w for w in check_scene(load_config(TINY, ["sph.integrator=verlet"])))


# ------------------------------------------------------------------ no empty run folder (item 8)

def test_a_run_that_fails_to_start_leaves_no_folder(tmp_path, monkeypatch):
    from solver import cli
    from solver.core.simulator import Simulator

    def broken(self, *args, **kwargs):
        raise RuntimeError("device lost")

    monkeypatch.setattr(Simulator, "__init__", broken)
    monkeypatch.chdir(tmp_path)
    hydro = str(ROOT / "configs/validation/hydrostatic.yaml")
    with pytest.raises(RuntimeError, match="device lost"):
        cli.main(["run", hydro, "--device", "cpu"])
    assert not (tmp_path / "runs").exists()  # not runs/hydrostatic/<stamp>, nor the folders above it
    with pytest.raises(RuntimeError):
        cli.main(["run", hydro, "--device", "cpu", "--out", str(tmp_path / "a" / "b")])
    assert not (tmp_path / "a").exists()
    mine = tmp_path / "mine"
    mine.mkdir()
    with pytest.raises(RuntimeError):
        cli.main(["run", hydro, "--device", "cpu", "--out", str(mine)])
    assert mine.is_dir() and not list(mine.iterdir())  # the user's empty folder stays, empty


# ------------------------------------------------------------------ smaller (item 10)

def test_an_empty_config_file_is_refused(tmp_path):
    for text in ("", "# nothing yet\n", "{}\n"):
        (tmp_path / "empty.yaml").write_text(text)
        with pytest.raises(ConfigError, match="empty") as info:
            load_config(tmp_path / "empty.yaml")
        assert info.value.field.endswith("empty.yaml")


def test_out_naming_a_file_says_so(tmp_path):
    (tmp_path / "notes.txt").write_text("x")
    r = _owsc("run", TINY, "--device", "cpu", "--out", str(tmp_path / "notes.txt"), cwd=tmp_path)
    assert r.returncode == 2 and "is a file" in r.stderr and "not empty" not in r.stderr


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o027, 0o640)])
def test_output_files_follow_the_umask(tmp_path, umask, mode):
    from solver.running import output
    old = os.umask(umask)
    try:
        output.write_text(tmp_path / "a.txt", "x")
        output.write_json(tmp_path / "b.json", {})
    finally:
        os.umask(old)
    assert (tmp_path / "a.txt").stat().st_mode & 0o777 == mode
    assert (tmp_path / "b.json").stat().st_mode & 0o777 == mode


def test_a_batch_too_large_for_32_bit_ids_names_run_tanks():
    from solver.core.simulator import Simulator
    from solver.scene.build import build_scene

    with pytest.raises(ConfigError, match=r"run.tanks.*32-bit particle ids"):
        Simulator(build_scene(load_config(TINY, ["run.tanks=2000000"])), device="cpu")


def test_a_spacing_too_fine_for_32_bit_ids_names_sph_dp():
    from solver.core.simulator import Simulator
    from solver.scene.build import build_scene

    with pytest.raises(ConfigError, match=r"sph.dp.*32-bit particle ids"):
        Simulator(build_scene(load_config(str(ROOT / "configs/validation/dam_break.yaml"), ["sph.dp=1e-5"])), device="cpu")
