"""agents.controllers, agents.linear_theory and owsc compare: the switched rule on prescribed motions (no
simulator), nu_opt from the flap-theory pieces, identical starts in one batch (CPU, tiny scene)."""

import json
import math
import warnings

import numpy as np
import pytest

from agents.compare import gains_pct, main as compare_main, parse_spec
from agents.controllers import SwitchedDamping
from owsc_env.action import DampingMap
from owsc_env.observation import ObservationLayout

TINY = "configs/tiny/single_flap.yaml"
PERIOD_S, DT = 0.8, 0.01


def controller(mean_time_s=PERIOD_S):
    layout = ObservationLayout(1, 3, PERIOD_S, 0.04, 0.5, False)
    dmap = DampingMap(0.1, 10.0, "log")
    return SwitchedDamping(0.5, 4.0, layout, dmap, DT, mean_time_s), layout, dmap


def observe(layout, angle, rate):
    obs = np.zeros((len(angle), layout.size), np.float32)
    obs[:, layout.names.index("angle_0")] = angle / layout.angle_scale_rad
    obs[:, layout.names.index("rate_0")] = rate / layout.rate_scale_rad_s
    return obs


def test_switched_damping_follows_the_sign_of_angle_times_rate():
    ctl, layout, dmap = controller(mean_time_s=1e-9)  # mean = the current angle's EMA with weight 1 ...
    ctl.blend = 0.0  # ... frozen at the first angle: the switch is about upright (theta_0 = 0)
    omega = 2 * math.pi / PERIOD_S
    t = np.arange(0, 2 * PERIOD_S, DT)
    angle, rate = 0.2 * np.sin(omega * t), 0.2 * omega * np.cos(omega * t)
    nu = [float(dmap.to_damping(ctl(observe(layout, angle[k:k + 1], rate[k:k + 1])))[0, 0]) for k in range(len(t))]
    out = angle * rate > 0
    assert np.allclose(np.array(nu)[out], 0.5, rtol=1e-5) and np.allclose(np.array(nu)[~out], 4.0, rtol=1e-5)
    assert 0.4 < out.mean() < 0.6  # half the cycle swinging out


def test_switched_damping_switches_about_a_lean():
    ctl, layout, dmap = controller()
    omega = 2 * math.pi / PERIOD_S
    t = np.arange(0, 6 * PERIOD_S, DT)
    lean = -0.3  # far beyond the amplitude: about upright the rule would see only theta < 0
    angle, rate = lean + 0.05 * np.sin(omega * t), 0.05 * omega * np.cos(omega * t)
    ctl(observe(layout, angle[:1], rate[:1]))  # the mean starts at the first angle
    nu = np.array([float(dmap.to_damping(ctl(observe(layout, angle[k:k + 1], rate[k:k + 1])))[0, 0])
                   for k in range(1, len(t))])
    late = t[1:] > 3 * PERIOD_S
    expected = np.where((angle[1:] - lean) * rate[1:] > 0, 0.5, 4.0)
    agree = np.isclose(nu[late], expected[late], rtol=1e-5).mean()
    assert agree > 0.9  # the EMA lags a little near the switching instants
    ctl.reset()
    assert ctl.mean_angle_rad is None


def test_switched_damping_batch_and_single_observation():
    ctl, layout, _ = controller()
    ctl(observe(layout, np.zeros(2), np.zeros(2)))  # the mean angle starts at 0 ...
    obs = observe(layout, np.array([0.1, 0.1]), np.array([1.0, -1.0]))
    batch = ctl(obs)  # ... so theta' > 0: out for the tank turning away, back for the other
    ctl.reset()
    assert batch.shape == (2, 1) and batch[0, 0] == np.float32(ctl.action_out) and batch[1, 0] == np.float32(ctl.action_back)
    assert ctl(obs[0]).shape == (1,)
    with pytest.raises(ValueError, match="nu_out"):
        SwitchedDamping(50.0, 1.0, layout, DampingMap(0.1, 10.0), DT, PERIOD_S)


def test_linear_optimum_from_the_flap_pieces():
    from solver import load_config
    from solver.bodies.flap_theory import hydrostatics, radiation_coefficients
    from solver.bodies.flaps import properties
    from solver.scene.build import resolve_wave_scene

    from agents.linear_theory import linear_optimum

    cfg, scene = resolve_wave_scene(load_config("configs/paper/wc4.yaml", ["flaps.count=1"]))
    omega = 2 * math.pi / scene.period_s
    rad = radiation_coefficients(cfg.flaps.hinge_height_m, cfg.tank.water_depth_m, omega)
    inertia = properties(cfg.flaps).inertia_hinge_kg_m2 + rad["added_inertia_kg_m2"]
    c = hydrostatics(cfg.flaps, cfg.tank.water_depth_m)["stiffness_n_m_rad"]
    expected = math.hypot(rad["radiation_damping_n_m_s"], omega * inertia - c / omega)
    lin = linear_optimum(cfg, scene)
    assert lin["optimal_damping_n_m_s"] == pytest.approx(expected, rel=1e-9)
    assert lin["capture_factor_at_optimum"] <= 0.5


def test_gains_and_specs():
    g = gains_pct({"a": 1.2, "b": 1.0})
    assert g["a"]["b"] == pytest.approx(20.0) and g["b"]["a"] == pytest.approx(-100 / 6)
    assert parse_spec("switched:1:2.5") == ("switched", (1.0, 2.5)) and parse_spec("best-constant")[0] == "best-constant"
    with pytest.raises(ValueError, match="no policy spec"):
        parse_spec("nonsense")


def test_compare_refuses_a_search_of_fewer_than_two_dampings(capsys):
    with pytest.raises(SystemExit) as info:
        compare_main([TINY, "--policy", "best-constant", "--count", "0", "--device", "cpu"])
    assert info.value.code == 2 and "argument --count: must be >= 2, got 0" in capsys.readouterr().err


def test_compare_identical_starts_in_one_batch(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rc = compare_main([TINY, "--agent-config", "configs/agents/tiny.yaml", "--policy", "constant:1",
                           "--policy", "switched:1:1", "--policy", "switched:0.3:3", "--phases", "1",
                           "--set", "run.block_steps=8", "--device", "cpu", "--cache-dir", str(tmp_path / "cache"),
                           "--out", str(tmp_path / "cmp")])
    assert rc == 0
    s = json.loads((tmp_path / "cmp" / "summary.json").read_text())
    p = {x["spec"]: x["mean_power_w"] for x in s["policies"]}
    assert p["constant:1"] > 0 and p["switched:1:1"] == p["constant:1"]  # same start, same damping: bit-equal
    assert p["switched:0.3:3"] != p["constant:1"]
    assert s["gains_pct"]["switched:1:1"]["constant:1"] == 0.0 and s["tanks"] == 3
    import importlib.util

    if importlib.util.find_spec("matplotlib") is not None:  # the charts are optional (the [plots] extra)
        assert (tmp_path / "cmp" / "energy.png").is_file() and (tmp_path / "cmp" / "controllers.png").is_file()


def test_control_headroom_against_the_conjugate_control_bound():
    """Complex-conjugate control (nu = B, reactance cancelled) absorbs X^2 / (8 B), which energy
    conservation puts at half the incident flux: B (from the pressure on the flap) and X (Haskind,
    from the radiated wave) come from different integrals, so this checks one against the other.
    The best constant damping's CF then lies below 0.5, and the headroom is their ratio."""
    from solver import load_config
    from solver.bodies.flap_theory import linear_response
    from solver.scene.build import resolve_wave_scene

    from agents.linear_theory import _component_pieces, control_headroom

    cfg, scene = resolve_wave_scene(load_config("configs/paper/wc4.yaml", ["flaps.count=1"]))
    c = _component_pieces(cfg, scene.height_m, scene.period_s)
    assert c["excitation"] ** 2 / (8 * c["b"]) / c["flux"] == pytest.approx(0.5, rel=1e-6)
    h = control_headroom(cfg, scene)
    direct = linear_response(cfg.flaps, cfg.tank.water_depth_m, scene.height_m, scene.period_s,
                             h["best_constant_damping_n_m_s"])
    assert h["capture_factor_best_constant"] == pytest.approx(direct["capture_factor"], rel=1e-12)
    assert h["capture_factor_best_constant"] <= 0.5
    # the grid's best is the analytic optimum to the grid's step (a flat top: the power to 1e-5)
    assert h["best_constant_damping_n_m_s"] == pytest.approx(direct["optimal_damping_n_m_s"], rel=5e-3)
    assert h["max_gain_any_controller_pct"] == pytest.approx(100 * (0.5 / h["capture_factor_best_constant"] - 1))
    # regular waves: the ideal passive damping is the constant optimum
    assert h["max_gain_ideal_passive_pct"] == pytest.approx(0.0, abs=1e-3)


def test_control_headroom_of_a_sea_orders_its_bounds():
    """In a JONSWAP sea a damping tuned per frequency beats every constant, and stays below 0.5."""
    from solver import load_config
    from solver.scene.build import resolve_wave_scene

    from agents.linear_theory import control_headroom

    cfg, scene = resolve_wave_scene(load_config("configs/paper/wc4.yaml", [
        "flaps.count=1", "waves.kind=jonswap", "waves.order=1", "waves.components=16", "waves.seed=1"]))
    h = control_headroom(cfg, scene)
    assert h["components"] == 16
    assert h["capture_factor_best_constant"] <= h["capture_factor_ideal_passive"] + 1e-12
    assert h["capture_factor_ideal_passive"] < 0.5
    sub, sub_scene = resolve_wave_scene(load_config("configs/paper/wc5.yaml", ["flaps.count=1"]))
    assert control_headroom(sub, sub_scene) is None  # submerged: no radiation model
