"""Scene sizing from the waves: tank length, dp, paddle stroke, gauges, validation of choices."""

import math

import pytest

from solver.flume import wave_theory as wt
from solver.config import ConfigError, load_config
from solver.scene.build import resolve_wave_scene


def test_paper_configs_are_sized_to_their_waves():
    for n in range(1, 7):
        cfg, sc = resolve_wave_scene(load_config(f"configs/paper/wc{n}.yaml"))
        assert sc.tank_length_m == pytest.approx(4.5 * sc.wavelength_m)  # 2 L + 1 L + 1.5 L damping
        assert cfg.tank.length_m == sc.tank_length_m
        assert cfg.sph.dp == pytest.approx(min(sc.height_m / 15, sc.depth_m / 10))
        assert sc.gauges_x_m[sc.structure_gauge] == pytest.approx(2 * sc.wavelength_m)
        assert all(x < sc.damping_start_x_m for x in sc.gauges_x_m)
        assert not sc.validity_warnings
        # Flap stroke from Biesel: H = (H/S) S with S/2 = d tan(theta).
        stroke = 2 * sc.depth_m * math.tan(sc.paddle_amplitudes[0])
        assert stroke * wt.flap_height_to_stroke(sc.kd) == pytest.approx(sc.height_m)


def test_wei_flume_keeps_its_length_and_warns():
    cfg, sc = resolve_wave_scene(load_config("configs/paper/wei2016.yaml"))
    assert sc.tank_length_m == 16.7
    assert any("Ursell" in w for w in sc.validity_warnings)


@pytest.mark.parametrize("paddle", ["piston", "flap"])
def test_second_order_paddle_signal(paddle):
    """Order 2 adds a 2 omega harmonic: the Schaffer (1996) stroke, as an angle for the flap."""
    from solver.flume.wavemaker import second_order_stroke

    cfg, sc = resolve_wave_scene(load_config("configs/paper/wc4.yaml", [f"waves.paddle={paddle}", "waves.order=2"]))
    assert len(sc.paddle_amplitudes) == 2 and sc.paddle_omegas_rad_s[1] == pytest.approx(2 * sc.paddle_omegas_rad_s[0])
    ref = second_order_stroke(sc.height_m, sc.period_s, sc.depth_m, paddle)
    scale = sc.depth_m if paddle == "flap" else 1.0  # flap: X0 = d tan(theta)
    assert sc.paddle_amplitudes[1] * scale == pytest.approx(abs(ref.xi2), rel=1e-12)
    assert "Schaffer" in sc.generation


def test_gauges_outside_the_tank_are_rejected():
    with pytest.raises(ConfigError) as info:
        resolve_wave_scene(load_config("configs/paper/wc1.yaml", ["waves.gauges_x_m=[1.0, 40.0]"]))
    assert info.value.field == "waves.gauges_x_m[1]"


def test_jonswap_paddle_signal_reproduces_the_sea():
    """Each component's paddle amplitude, through the linear transfer function, gives back its wave."""
    import numpy as np

    cfg, sc = resolve_wave_scene(load_config("configs/paper/wc4.yaml", ["waves.kind=jonswap", "waves.order=1", "waves.components=48",
                                                                        "waves.seed=3"]))
    assert len(sc.paddle_amplitudes) == 48 and "JONSWAP" in sc.generation
    a, w, ph = wt.jonswap_components(sc.height_m, sc.period_s, 3.3, 48, 3)
    kd = wt.wavenumber(2 * np.pi / w, sc.depth_m) * sc.depth_m
    heights = 2 * sc.depth_m * np.tan(sc.paddle_amplitudes) * wt.flap_height_to_stroke(kd)
    np.testing.assert_allclose(heights, 2 * a, rtol=1e-9)
    np.testing.assert_allclose(sc.paddle_phases_rad, ph)
    with pytest.raises(ConfigError) as info:
        resolve_wave_scene(load_config("configs/paper/wc4.yaml", ["waves.kind=jonswap", "waves.paddle=piston",
                                                                  "waves.order=2"]))
    assert info.value.field == "waves.order"


def test_jonswap_paddle_runs_on_the_cpu():
    """Smoke run: a 64-component flap signal drives the paddle particles (no divergence, motion follows)."""
    from solver.core.simulator import Simulator
    from solver.scene.build import build_scene

    cfg = load_config(None, ["case=waves", "waves.kind=jonswap", "tank.water_depth_m=0.2", "waves.height_m=0.03",
                             "waves.period_s=0.8", "waves.order=1", "waves.ramp_periods=0", "sph.dp=0.025",
                             "waves.structure_distance_wavelengths=1.0", "run.duration_s=0.3"])
    sim = Simulator(build_scene(cfg), "cpu")
    assert sim.control.amp.shape[1] == 64
    rest = sim.particles()["pos"].copy()
    moving = sim.particles()["kind"] == 2
    sim.advance_to(0.3)
    sc = sim.scene.wave
    import numpy as np

    theta = sum(a * np.sin(w * 0.3 + p) for a, w, p in zip(sc.paddle_amplitudes, sc.paddle_omegas_rad_s, sc.paddle_phases_rad))
    top = np.argmax(np.where(moving, rest[:, 1], -1))
    dx = sim.particles()["pos"][top, 0] - rest[top, 0]
    # Rotation about the bed hinge: x' = x cos(theta) + z sin(theta).
    assert dx == pytest.approx(rest[top, 0] * (np.cos(theta) - 1) + rest[top, 1] * np.sin(theta), abs=1e-5)


def test_jonswap_scene_is_written_as_plain_numbers_with_the_sea_flux():
    """The resolved config of a sea dumps as YAML (no numpy scalars), and its incident flux is the
    components' sum: with Hm0 = 4 sqrt(m0), about half that of a regular wave of height Hm0 at Tp."""
    import math

    import numpy as np
    import yaml

    cfg, sc = resolve_wave_scene(load_config("configs/paper/wc4.yaml", ["waves.kind=jonswap", "waves.order=1", "waves.seed=1"]))
    yaml.safe_dump(cfg.to_dict())
    assert all(type(v) is float for v in sc.paddle_amplitudes + sc.paddle_omegas_rad_s + sc.paddle_phases_rad)
    a, w, _ = wt.jonswap_components(sc.height_m, sc.period_s, 3.3, 64, 1)
    summed = np.sum(0.5 * 1000.0 * 9.81 * a**2 * wt.group_velocity(2 * math.pi / w, sc.depth_m))
    assert sc.energy_flux_w_m == pytest.approx(summed, rel=1e-12)
    regular = float(wt.energy_flux(sc.height_m, sc.period_s, sc.depth_m))
    assert 0.4 < sc.energy_flux_w_m / regular < 0.6
