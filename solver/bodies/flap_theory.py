"""Linear theory of one flap (numpy): hydrostatic stiffness, radiation (added inertia and damping) in a
channel, free-decay estimate, the response to a regular wave (the reference beside SPH), and the
chatter number of a light flap on the SPH lattice.

rho and g are the config defaults (``solver.config.RHO0_KG_M3``, ``GRAVITY_M_S2``): the theory is the
reference for the paper's water, whatever a run's ``sph`` section says.
"""

from __future__ import annotations

import math

import numpy as np

from ..config import GRAVITY_M_S2, RHO0_KG_M3, FlapsConfig
from ..core.constants import smoothing_length
from ..flume.wave_theory import energy_flux, group_velocity, wavenumber
from ..flume.wavemaker import depth_quadrature, evanescent_wavenumbers
from .flaps import footprint_half_width, inside_section, properties


def hydrostatics(f: FlapsConfig, depth_m: float, dp_sample: float = 1e-3) -> dict:
    """Submerged section area, its centroid height above the hinge and the small-angle restoring
    stiffness C = rho g A_sub s_b - m g s_cg (N m/rad per m, rho = RHO0_KG_M3, g = GRAVITY_M_S2) of an upright flap."""
    props = properties(f)
    L, hb = f.length_m, f.hinge_height_m
    w = footprint_half_width(f)
    xs = np.arange(-w, w, dp_sample) + dp_sample / 2
    ss = np.arange(0, L, dp_sample) + dp_sample / 2
    X, S = np.meshgrid(xs, ss, indexing="ij")
    wet = inside_section(f.shape, f, X, S) & (S + hb <= depth_m)
    area = wet.sum() * dp_sample**2
    s_b = float(S[wet].mean()) if area > 0 else 0.0
    rho, g = RHO0_KG_M3, GRAVITY_M_S2
    stiffness = rho * g * area * s_b - props.mass_kg * g * props.centre_of_mass_m[1]
    return {"submerged_area_m2": float(area), "buoyancy_centre_m": s_b, "stiffness_n_m_rad": float(stiffness),
            "submerged_length_m": float(min(L, max(depth_m - hb, 0.0)))}


def radiation_coefficients(hinge_height_m: float, depth_m: float, omega: float, local_modes: int = 200,
                           rho: float = RHO0_KG_M3, g: float = GRAVITY_M_S2) -> dict:
    """Added inertia A and radiation damping B (per m, both sides) of a thin flap rotating about a hinge.

    Linear potential flow in a channel of depth d: the flap is the plane x = 0 from the hinge to the
    free surface, moving as X = theta (z - z_h), the base below the hinge fixed; each side radiates
    phi = sum_j c_j cosh(k_j (z + d)) e^{-i k_j x} (progressive k_0, evanescent k_j = -i kappa_j, as
    the wavemaker problem). With F_j = int f C_j dz and N_j = int C_j^2 dz:
    A = 2 rho sum_{j>=1} F_j^2 / (kappa_j N_j), B = 2 rho omega F_0^2 / (k_0 N_0); the radiated wave
    amplitude per side is a = omega^2 theta F_0 cosh(k_0 d) / (g k_0 N_0).
    """
    h = depth_m
    k0 = float(wavenumber(2 * math.pi / omega, h, g))
    kap = evanescent_wavenumbers(omega, h, local_modes, g)
    nq = max(400, 8 * (local_modes + 1))
    zb = hinge_height_m
    s, ws = depth_quadrature(zb, h, nq)  # s = z + d from the hinge to the surface
    f = s - zb  # horizontal displacement per unit angle
    F0 = float(np.sum(f * np.cosh(k0 * s) * ws))
    N0 = (math.sinh(2 * k0 * h) + 2 * k0 * h) / (4 * k0)
    Fj = np.cos(np.outer(kap, s)) @ (f * ws)
    Nj = (np.sin(2 * kap * h) / (2 * kap) + h) / 2
    added = 2 * rho * float(np.sum(Fj**2 / (kap * Nj)))
    damping = 2 * rho * omega * F0**2 / (k0 * N0)
    amp_per_rad = omega**2 * abs(F0) * math.cosh(k0 * h) / (g * k0 * N0)
    return {"added_inertia_kg_m2": added, "radiation_damping_n_m_s": damping, "wave_amplitude_per_rad_m": amp_per_rad,
            "wavenumber_rad_m": k0}


def surface_piercing(f: FlapsConfig, depth_m: float) -> bool:
    """True where the flap reaches the surface or comes within 6 % of the depth of it (the thin-flap
    radiation model's range)."""
    return f.hinge_height_m + f.length_m >= 0.94 * depth_m


def free_decay_estimate(f: FlapsConfig, depth_m: float) -> dict:
    """Natural period T = 2 pi sqrt((I_h + I_a) / C) of small free oscillations.

    Added inertia I_a of a flat plate of the submerged length l_w rotating about one end in an
    unbounded fluid: translation (pi rho a^2 at the centre, moving at Omega a) plus rotation
    (pi rho a^4 / 8), a = l_w / 2: I_a = 9/8 pi rho a^4 (Newman 1977, Marine Hydrodynamics, 4.13).
    The bed, the free surface and the section's thickness change it: a rough estimate, to be
    compared within a wide band (the tests and RESULTS.md state it).
    """
    hs = hydrostatics(f, depth_m)
    a = hs["submerged_length_m"] / 2
    i_a = 9 / 8 * math.pi * RHO0_KG_M3 * a**4
    i_h = properties(f).inertia_hinge_kg_m2
    c = hs["stiffness_n_m_rad"]
    period = 2 * math.pi * math.sqrt((i_h + i_a) / c) if c > 0 else None  # None: no restoring moment
    out = {**hs, "added_inertia_kg_m2": i_a, "inertia_hinge_kg_m2": i_h, "natural_period_s": period,
           "source": "I_a = 9/8 pi rho (l_w/2)^4, flat plate about one end (Newman 1977); C from buoyancy and weight"}
    if c > 0 and surface_piercing(f, depth_m):
        omega = 2 * math.pi / period
        for _ in range(100):
            rad = radiation_coefficients(f.hinge_height_m, depth_m, omega)
            new = math.sqrt(c / (i_h + rad["added_inertia_kg_m2"]))
            if abs(new - omega) < 1e-10 * omega:
                break
            omega = 0.5 * (omega + new)
        zeta = rad["radiation_damping_n_m_s"] / (2 * omega * (i_h + rad["added_inertia_kg_m2"]))
        out.update({"natural_period_s": 2 * math.pi / omega if zeta < 1 else None,  # None: overdamped
                    "undamped_period_s": 2 * math.pi / omega, "overdamped": bool(zeta >= 1),
                    "added_inertia_kg_m2": rad["added_inertia_kg_m2"],
                    "radiation_damping_n_m_s": rad["radiation_damping_n_m_s"], "damping_ratio": zeta,
                    "flat_plate_added_inertia_kg_m2": i_a, "flat_plate_natural_period_s": period,
                    "source": "thin flap from the hinge to the surface, linear potential flow with 200 evanescent "
                              "modes, radiating both ways (added inertia and damping at the natural frequency); "
                              "C from buoyancy and weight"})
        if zeta >= 1:
            m0, b0 = i_h + rad["added_inertia_kg_m2"], rad["radiation_damping_n_m_s"]
            out.update(creep_estimate(f, depth_m, c, i_h, (b0 - math.sqrt(b0 * b0 - 4 * m0 * c)) / (2 * m0)))
    return out


def creep_estimate(f: FlapsConfig, depth_m: float, stiffness: float, inertia_hinge: float,
                   sigma_start: float) -> dict:
    """Decay rate of an overdamped flap's creep back to upright (a heuristic, not an exact solution).

    The slow root sigma of (I_h + A) s^2 - B s + C = 0 (s = sigma, theta ~ e^{-sigma t}) with A and B
    of ``radiation_coefficients`` taken at the creep's own rate, omega = sigma, iterated to a fixed
    point. The exact problem needs the radiation coefficients at a complex frequency; at the undamped
    frequency instead (the other fields) the creep comes out faster still. ``sigma_start`` (1/s):
    the first guess, e.g. that slow root.
    """
    sigma = sigma_start
    for _ in range(50):  # A and B change slowly at these rates: a few direct iterations converge
        rad = radiation_coefficients(f.hinge_height_m, depth_m, sigma)
        m, b = inertia_hinge + rad["added_inertia_kg_m2"], rad["radiation_damping_n_m_s"]
        disc = b * b - 4 * m * stiffness
        if disc <= 0:
            return {}  # not overdamped at its own rate: no creep
        new = (b - math.sqrt(disc)) / (2 * m)
        done = abs(new - sigma) < 1e-9 * sigma
        sigma = new
        if done:
            break
    return {"creep_time_constant_s": 1.0 / sigma, "creep_added_inertia_kg_m2": rad["added_inertia_kg_m2"],
            "creep_radiation_damping_n_m_s": b}


CHATTER_LIMIT = 0.5  # measured: 0.58 chattered (nu = 0), 0.41 did not (docs/flaps.md)


def chatter_number(f: FlapsConfig, dp_m: float, coef_h: float, cfl: float, rho0: float = RHO0_KG_M3) -> float:
    """chi = CFL sqrt(rho l^3 h / (3 I_h)): the fluid's acoustic stiffness on the flap, rho c0^2 l^3 / (3 h),
    against its inertia, times the time step CFL h / c0. Large chi: a light flap may chatter undamped."""
    h = smoothing_length(dp_m, coef_h)
    return cfl * math.sqrt(rho0 * f.length_m**3 * h / (3 * properties(f).inertia_hinge_kg_m2))


def linear_response(f: FlapsConfig, depth_m: float, height_m: float, period_s: float, pto_damping: float) -> dict | None:
    """Linear potential-flow response of one isolated flap to a regular wave: the reference beside SPH.

    Equation of motion (per m of width) -omega^2 (I_h + A) + i omega (B + nu) + C acting on theta = X,
    with A and B from :func:`radiation_coefficients`, C from :func:`hydrostatics`, and the excitation
    moment from Haskind's relation for a thin flap radiating equally both ways,
    |X| = 2 rho g c_g a a_r / omega (a = H/2, a_r = radiated amplitude per rad), which makes the
    absorbed power P = nu omega^2 theta^2 / 2 at most half the incident flux (CF <= 0.5).
    No viscosity, no nonlinearity: SPH should come out at or below it. None where the flap is
    submerged (the radiation model needs the flap to reach the surface).
    """
    if not surface_piercing(f, depth_m):
        return None
    rho, g = RHO0_KG_M3, GRAVITY_M_S2
    omega = 2 * math.pi / period_s
    rad = radiation_coefficients(f.hinge_height_m, depth_m, omega)
    added, b_rad = rad["added_inertia_kg_m2"], rad["radiation_damping_n_m_s"]
    i_h = properties(f).inertia_hinge_kg_m2
    c = hydrostatics(f, depth_m)["stiffness_n_m_rad"]
    cg = float(group_velocity(period_s, depth_m))
    excitation = 2 * rho * g * cg * (height_m / 2) * rad["wave_amplitude_per_rad_m"] / omega
    reactance = c - omega**2 * (i_h + added)  # N m/rad: zero at resonance
    theta = excitation / math.hypot(reactance, omega * (b_rad + pto_damping))
    power = 0.5 * pto_damping * omega**2 * theta**2
    flux = float(energy_flux(height_m, period_s, depth_m))
    optimal = math.hypot(reactance / omega, b_rad)  # the nu that maximises P for this wave
    theta_opt = excitation / math.hypot(reactance, omega * (b_rad + optimal))
    return {"theta_amplitude_rad": theta, "mean_power_w": power, "capture_factor": power / flux,
            "excitation_moment_n_m": excitation, "added_inertia_kg_m2": added, "radiation_damping_n_m_s": b_rad,
            "stiffness_n_m_rad": c, "optimal_damping_n_m_s": optimal,
            "capture_factor_at_optimal_damping": 0.5 * optimal * omega**2 * theta_opt**2 / flux,
            "source": "linear potential flow, thin flap from the hinge to the surface (200 evanescent modes), "
                      "Haskind excitation; no viscous or nonlinear losses"}


def isolated_flap_reference(f: FlapsConfig, scene, dampings) -> list | None:
    """:func:`linear_response` of each flap as if it were alone in the scene's target wave, at its damping
    ``dampings[i]`` (summary fields only); None for a submerged flap."""
    refs = [linear_response(f, scene.depth_m, scene.height_m, scene.period_s, float(nu)) for nu in dampings]
    if any(r is None for r in refs):
        return None
    return [{k: r[k] for k in ("theta_amplitude_rad", "mean_power_w", "capture_factor", "source")} for r in refs]
