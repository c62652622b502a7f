"""The caches of simulated results (calibrations, warm starts) are keyed by the solver's code too."""

from solver import load_config
from solver.core import fingerprint
from solver.running import calibration

TINY = "configs/tiny/single_flap.yaml"


def test_source_fingerprint_follows_every_byte_and_file(tmp_path):
    (tmp_path / "core").mkdir()
    (tmp_path / "core" / "a.py").write_text("x = 1\n")
    (tmp_path / "config.py").write_text("y = 2\n")
    parts = ("core", "config.py")
    first = fingerprint.source_fingerprint(tmp_path, parts)
    assert first == fingerprint.source_fingerprint(tmp_path, parts)
    (tmp_path / "core" / "a.py").write_text("x = 2\n")
    second = fingerprint.source_fingerprint(tmp_path, parts)
    (tmp_path / "core" / "b.py").write_text("")
    third = fingerprint.source_fingerprint(tmp_path, parts)
    assert len({first, second, third, fingerprint.source_fingerprint(tmp_path, parts, extra="warp 9")}) == 4


def test_the_installed_solver_has_a_fingerprint_of_its_physics():
    fp = fingerprint.physics_fingerprint()
    assert len(fp) == 16 and fp == fingerprint.physics_fingerprint()


def test_calibration_and_warm_start_keys_change_with_the_code(monkeypatch):
    from owsc_env import warm_start

    cfg = load_config(TINY, ["run.duration_s=8"])
    empty = calibration.empty_tank_config(cfg)
    before = calibration.cache_key(empty), warm_start.cache_key(cfg, "cpu", 2, 0.2)
    monkeypatch.setattr(calibration, "physics_fingerprint", lambda: "another scheme")
    monkeypatch.setattr(warm_start, "physics_fingerprint", lambda: "another scheme")
    after = calibration.cache_key(empty), warm_start.cache_key(cfg, "cpu", 2, 0.2)
    assert before[0] != after[0] and before[1] != after[1]
