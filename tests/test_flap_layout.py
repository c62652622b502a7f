"""Flap particle layout: shapes, symmetric lattice, fluid cleared around a flap that starts turned."""

import math

import numpy as np
import pytest

from solver.bodies import flap_theory, flaps
from solver.config import FlapsConfig, load_config
from solver.core.constants import KIND_FLUID, KIND_HINGED, KIND_WALL
from solver.scene.tank import build_tank

BASE = ["case=free_decay", "tank.length_m=1.6", "tank.height_m=0.4", "tank.water_depth_m=0.2", "sph.dp=0.01",
        "flaps.count=1", "flaps.x_m=[0.8]", "flaps.hinge_height_m=0.05", "flaps.length_m=0.14", "flaps.thickness_m=0.06",
        "flaps.inertia_hinge_kg_m2=0.004", "flaps.inertia_centre_kg_m2=0.0015", "run.duration_s=0.1"]


@pytest.mark.parametrize("shape", flaps.FLAP_SHAPES_ORDER)
def test_section_particles_fill_the_area_symmetrically(shape):
    f = FlapsConfig(count=1, shape=shape, hinge_seal=False)
    dp = 0.0025
    base, moving = flaps.flap_particles(f, 5.0, 0.0, dp, 0.6)
    assert len(moving) * dp**2 == pytest.approx(flaps.section_area(shape, f), rel=0.04)
    assert np.mean(moving[:, 0]) == pytest.approx(5.0, abs=1e-9)  # symmetric about the hinge line
    assert moving[:, 1].min() >= f.hinge_height_m and base[:, 1].max() < f.hinge_height_m


def _uncovered_near_hinge(seal: bool, theta: float, dp: float = 0.0025) -> int:
    """Points of the disc round the hinge (radius R/2 - dp) more than dp from every flap or base particle
    once the moving part is turned by theta: holes in which fluid could be caught."""
    f = FlapsConfig(count=1, shape="rectangular", hinge_seal=seal)
    hinge = np.array([5.0, f.hinge_height_m])
    base, moving = flaps.flap_particles(f, hinge[0], 0.0, dp, 0.6)
    turned = flaps.from_body_frame(moving - hinge, hinge, theta)  # top towards +x
    solid = np.concatenate([base, turned])
    g = np.linspace(-f.thickness_m / 2, f.thickness_m / 2, 41)
    X, Z = np.meshgrid(g, g)
    probe = hinge + np.column_stack([X.ravel(), Z.ravel()])
    probe = probe[np.hypot(*(probe - hinge).T) <= f.thickness_m / 2 - dp]
    d = np.min(np.linalg.norm(probe[:, None, :] - solid[None, :, :], axis=2), axis=1)
    return int((d > dp).sum())


@pytest.mark.parametrize("theta", [-0.45, -0.2, 0.3])
def test_hinge_seal_leaves_no_gap_round_the_hinge(theta):
    assert _uncovered_near_hinge(seal=True, theta=theta) == 0
    assert _uncovered_near_hinge(seal=False, theta=theta) >= 10  # the wedge above the base that traps fluid


def test_hinge_seal_only_for_the_rectangle():
    for shape in flaps.FLAP_SHAPES_ORDER:
        f = FlapsConfig(count=1, shape=shape)
        assert flaps.hinge_seal_radius_m(f) == (f.thickness_m / 2 if shape == "rectangular" else 0.0)
        base, moving = flaps.flap_particles(f, 5.0, 0.0, 0.0025, 0.6)
        plain = flaps.flap_particles(FlapsConfig(count=1, shape=shape, hinge_seal=False), 5.0, 0.0, 0.0025, 0.6)
        assert len(base) + len(moving) == len(plain[0]) + len(plain[1])  # the seal moves points, adds none


def test_table3_masses_give_one_material_density():
    dens = []
    for shape in flaps.FLAP_SHAPES_ORDER:
        p = flaps.properties(FlapsConfig(count=1, shape=shape))
        dens.append(p.mass_kg / p.section_area_m2)
    assert max(dens) / min(dens) < 1.08  # 118-126 kg/m^3: the reading of Table 3 in docs/flaps.md


def test_turned_start_keeps_the_body_frame_and_clears_the_fluid():
    lay = build_tank(load_config(None, BASE + ["flaps.initial_angle_rad=0.2"]))
    upright = build_tank(load_config(None, BASE))
    hinged = lay.kind == KIND_HINGED
    assert np.array_equal(lay.pos[hinged], upright.pos[upright.kind == KIND_HINGED])  # body frame unchanged
    pivot = np.array(lay.bodies[0].pivot_m)
    r0, r1 = lay.pos[hinged] - pivot, lay.start_pos[hinged] - pivot
    turned = np.angle(np.exp(1j * (np.arctan2(r0[:, 1], r0[:, 0]) - np.arctan2(r1[:, 1], r1[:, 0]))))  # in (-pi, pi]
    far = np.linalg.norm(r0, axis=1) > 0.02
    assert np.allclose(turned[far], 0.2, atol=1e-9)  # top tipped towards +x by 0.2 rad
    fluid = lay.start_pos[lay.kind == KIND_FLUID]
    d = np.min(np.linalg.norm(fluid[:, None, :] - lay.start_pos[hinged][None, :, :], axis=2), axis=1)
    assert d.min() > 0.5 * 0.01
    assert (lay.kind == KIND_WALL).sum() == (upright.kind == KIND_WALL).sum()
    assert math.isclose(lay.water_depth_m, upright.water_depth_m)


def test_light_flap_chatter_warning():
    from solver.scene.build import resolve_wave_scene

    _, tiny = resolve_wave_scene(load_config("configs/tiny/single_flap.yaml"))
    assert any("chatter number 0.58" in w for w in tiny.validity_warnings)  # chattered with nu = 0 on the CPU
    _, paper = resolve_wave_scene(load_config("configs/paper/wc4.yaml", ["flaps.count=1"]))
    assert not any("chatter" in w for w in paper.validity_warnings)  # 0.24 at H/dp 15


def test_thin_flap_radiation_matches_biesel_and_energy():
    """Bed-hinged thin flap: the radiated wave per unit angle is Biesel's flap transfer function
    (published H/S values), and the radiation damping carries exactly the radiated energy flux."""
    from solver.flume import wave_theory as wt
    d = 0.5
    for kd in (0.5, 1.0, 2.0):
        omega = math.sqrt(9.81 * kd / d * math.tanh(kd))
        r = flap_theory.radiation_coefficients(0.0, d, omega)
        # Stroke at the still-water level S = 2 d theta; wave height H = 2 a.
        assert r["wave_amplitude_per_rad_m"] == pytest.approx(float(wt.flap_height_to_stroke(kd)) * d, rel=1e-6)
        T = 2 * math.pi / omega
        cg = float(wt.group_velocity(T, d))
        flux_both_sides = 2 * 0.5 * 1000 * 9.81 * r["wave_amplitude_per_rad_m"] ** 2 * cg  # per unit angle^2
        assert 0.5 * r["radiation_damping_n_m_s"] * omega**2 == pytest.approx(flux_both_sides, rel=1e-6)
        assert r["added_inertia_kg_m2"] > 0


def test_tiny_flap_is_overdamped_by_radiation():
    # The tiny scene's flap (top at 95 % of the depth) radiates so strongly that linear theory
    # makes it overdamped: on the CPU it creeps back without crossing zero (docs/flaps.md).
    est = flap_theory.free_decay_estimate(load_config("configs/tiny/single_flap.yaml").flaps, 0.2)
    assert est["overdamped"] and est["damping_ratio"] > 1


def test_creep_time_constant_solves_its_own_equation():
    f = FlapsConfig(count=1, shape="rectangular")
    est = flap_theory.free_decay_estimate(f, 0.448)
    sigma = 1.0 / est["creep_time_constant_s"]
    rad = flap_theory.radiation_coefficients(f.hinge_height_m, 0.448, sigma)
    m = est["inertia_hinge_kg_m2"] + rad["added_inertia_kg_m2"]
    residual = m * sigma**2 - rad["radiation_damping_n_m_s"] * sigma + est["stiffness_n_m_rad"]
    assert abs(residual) < 1e-6 * est["stiffness_n_m_rad"]
    # Slower than the slow root with the coefficients at the undamped frequency (0.45 s here).
    m0, b0, c = est["inertia_hinge_kg_m2"] + est["added_inertia_kg_m2"], est["radiation_damping_n_m_s"], est["stiffness_n_m_rad"]
    slow0 = (b0 - math.sqrt(b0 * b0 - 4 * m0 * c)) / (2 * m0)
    assert est["creep_time_constant_s"] > 1.0 / slow0
    assert 0.5 < est["creep_time_constant_s"] < 0.6  # 0.56 s; the dp 0.005 m SPH run: 0.77 s


def test_linear_response_is_bounded_by_half_the_flux_and_reaches_it_at_resonance():
    """Haskind excitation of a symmetric thin flap: CF <= 0.5 for every damping, CF = 0.5 exactly at
    resonance with nu = B (the 2D bound for a body radiating both ways), and P = nu omega^2 theta^2 / 2."""
    import dataclasses

    cfg = load_config("configs/paper/wc4.yaml", ["flaps.count=1"])
    f, d, H, T = cfg.flaps, cfg.tank.water_depth_m, cfg.waves.height_m, cfg.waves.period_s
    for nu in (0.5, 5, 20, 40, 200):
        r = flap_theory.linear_response(f, d, H, T, nu)
        assert 0 < r["capture_factor"] <= 0.5
        omega = 2 * math.pi / T
        assert r["mean_power_w"] == pytest.approx(0.5 * nu * omega**2 * r["theta_amplitude_rad"] ** 2, rel=1e-12)
    ref = flap_theory.linear_response(f, d, H, T, 20)
    assert ref["capture_factor_at_optimal_damping"] >= ref["capture_factor"]
    # Tune the flap's inertia to resonance at this period: the optimum is then nu = B and CF = 1/2.
    i_res = ref["stiffness_n_m_rad"] / (2 * math.pi / T) ** 2 - ref["added_inertia_kg_m2"]
    # (mass kept, so the stiffness C stays the same)
    tuned = dataclasses.replace(f, inertia_hinge_kg_m2=i_res, inertia_centre_kg_m2=0.0, mass_kg=flaps.properties(f).mass_kg)
    b = ref["radiation_damping_n_m_s"]
    res = flap_theory.linear_response(tuned, d, H, T, b)
    assert res["capture_factor"] == pytest.approx(0.5, rel=1e-9)
    assert res["optimal_damping_n_m_s"] == pytest.approx(b, rel=1e-9)
    # A submerged flap is outside the thin-flap model.
    assert flap_theory.linear_response(f, 0.538, H, T, 20) is None
