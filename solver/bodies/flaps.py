"""OWSC flaps of the paper's Table 3: cross-section shapes, mass properties, particle layout (numpy).

Each flap is a fixed base (a column of width R from the bed to the hinge, wall particles) and a
moving part above the hinge (boundary particles of one hinged body). With ``hinge_seal`` the moving
part also owns the half-disc of the base below the hinge whose upper half lies inside the section
(radius R/2 for the rectangle): the body then always covers the whole disc round the hinge, so
turning it opens no wedge between its bottom face and the top of the base. Without the seal a
rectangular flap turned by theta lifts one bottom corner R/2 sin(theta) above the base; fluid flows
into that wedge and is squeezed when it closes (a density blow-up at the hinge once dp is fine enough
for particles to fit in, seen at H/dp 28.5 for WC4). Pressure on the disc acts through the hinge, so
the hinge torque leaves the seal's particles out (kernels/bodies.py). Shapes, in the x-z plane,
in flap coordinates (x across the flap from its centreline, s = height above the hinge, 0..l):

* rectangular: |x| <= R/2;
* cylindrical: the ellipse inscribed in R x l (a round-ended section);
* elliptical: the ellipse of horizontal axis D (``ellipse_axis_m``) and vertical axis l;
* diamond: the rhombus of diagonals R and l.

Table 3 gives two moments of inertia per shape (about the centre and about the hinge) and no mass.
With the centre of mass at s = l/2 the parallel-axis theorem gives m = (I_h - I_c) / (l/2)^2, and
the four pairs, taken in the table's order as rectangular, cylindrical, elliptical, diamond, then
give nearly one material density (mass over section area, per m of width: 126, 124, 118, 123
kg/m^3); the diamond's inertia is the smallest, as the paper's text says. That is our reading of
the table; each value can be overridden in ``flaps``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..config import FlapsConfig

FLAP_SHAPES_ORDER = ("rectangular", "cylindrical", "elliptical", "diamond")  # Table 3's order

# (I about the centre of mass, I about the hinge), kg m^2 per m of width, paper Table 3.
TABLE3_INERTIA = {
    "rectangular": (0.0456, 0.1276),
    "cylindrical": (0.0385, 0.1019),
    "elliptical": (0.0424, 0.1114),
    "diamond": (0.0236, 0.0638),
}


EDGE_TOLERANCE = 1e-7  # relative: keeps rounding from putting a lattice point inside on one side only


@dataclass
class FlapProperties:
    shape: str
    inertia_hinge_kg_m2: float  # per m of width
    mass_kg: float  # per m of width
    centre_of_mass_m: tuple[float, float]  # flap frame: (across, above the hinge)
    section_area_m2: float


def section_area(shape: str, f: FlapsConfig) -> float:
    R, L, D = f.thickness_m, f.length_m, f.ellipse_axis_m
    return {"rectangular": R * L, "cylindrical": math.pi * R * L / 4, "elliptical": math.pi * D * L / 4,
            "diamond": R * L / 2}[shape]


def inside_section(shape: str, f: FlapsConfig, x: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Mask of points (x across, s above the hinge, m) inside the moving part."""
    R, L, D = f.thickness_m, f.length_m, f.ellipse_axis_m
    u = (s - L / 2) / (L / 2)  # -1 at the hinge, +1 at the top
    one = 1 + EDGE_TOLERANCE  # lattice points on the outline count as inside, on both sides alike
    if shape == "rectangular":
        return (np.abs(x) / (R / 2) <= one) & (np.abs(u) <= one)
    if shape == "cylindrical":
        return (x / (R / 2)) ** 2 + u**2 <= one
    if shape == "elliptical":
        return (x / (D / 2)) ** 2 + u**2 <= one
    if shape == "diamond":
        return np.abs(x) / (R / 2) + np.abs(u) <= one
    raise ValueError(f"unknown flap shape {shape!r}")


def properties(f: FlapsConfig) -> FlapProperties:
    i_c, i_h = TABLE3_INERTIA[f.shape]
    if f.inertia_hinge_kg_m2 is not None:
        i_c, i_h = f.inertia_centre_kg_m2, f.inertia_hinge_kg_m2
    arm = f.length_m / 2
    mass = f.mass_kg if f.mass_kg is not None else (i_h - i_c) / arm**2
    return FlapProperties(f.shape, i_h, mass, (0.0, arm), section_area(f.shape, f))


def half_width(f: FlapsConfig) -> float:
    return (f.ellipse_axis_m if f.shape == "elliptical" else f.thickness_m) / 2


def footprint_half_width(f: FlapsConfig) -> float:
    """Half the width (m) the upright flap takes on the bed: its moving part or its base of width R."""
    return max(half_width(f), f.thickness_m / 2)


def to_body_frame(x: np.ndarray, pivot, angle: float) -> np.ndarray:
    """Body-frame offsets (across, above the pivot) of world points, for a body turned by angle."""
    rx, rz = x[:, 0] - pivot[0], x[:, 1] - pivot[1]
    ca, sa = math.cos(angle), math.sin(angle)
    return np.column_stack([rx * ca - rz * sa, rx * sa + rz * ca])


def from_body_frame(r: np.ndarray, pivot, angle: float) -> np.ndarray:
    """World positions of body-frame offsets r from the pivot, turned by angle (top towards +x)."""
    ca, sa = math.cos(angle), math.sin(angle)
    return np.column_stack([pivot[0] + r[:, 0] * ca + r[:, 1] * sa, pivot[1] - r[:, 0] * sa + r[:, 1] * ca])


def inside_moving_part(f: FlapsConfig, x: np.ndarray, s: np.ndarray, margin_m: float = 0.0) -> np.ndarray:
    """Mask of body-frame points (x across, s above the hinge, m) inside the moving part grown by a
    margin on every side: the section above the hinge and, with the hinge seal, the disc round it."""
    grown = dataclasses.replace(f, thickness_m=f.thickness_m + 2 * margin_m, length_m=f.length_m + 2 * margin_m,
                                ellipse_axis_m=f.ellipse_axis_m + 2 * margin_m)
    inside = inside_section(f.shape, grown, x, s + margin_m) & (s >= -margin_m)
    r_seal = hinge_seal_radius_m(f)
    if r_seal > 0:
        inside |= np.hypot(x, s) <= (r_seal + margin_m) * (1 + EDGE_TOLERANCE)
    return inside


def hinge_seal_radius_m(f: FlapsConfig) -> float:
    """Radius of the disc round the hinge that the moving part covers at every angle (0 = none).

    The largest half-disc above the hinge inside the section: R/2 for the rectangle (when it is at
    least that tall); the other shapes narrow to a point at the hinge and have none.
    """
    if not f.hinge_seal or f.shape != "rectangular":
        return 0.0
    return min(f.thickness_m / 2, f.length_m)


def flap_particles(f: FlapsConfig, hinge_x_m: float, x_lattice0: float, dp: float, top_m: float
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Lattice points (same lattice as the fluid: x0 + (i + 1/2) dp, (k + 1/2) dp) of one flap.

    Returns (base points, moving points). The base is the column |x - hinge_x| <= R/2 from the bed
    to the hinge; the moving part is the section above it and, with the hinge seal, the half-disc of
    the column below the hinge (``hinge_seal_radius_m``). ``top_m`` bounds the search in z.
    """
    w = footprint_half_width(f) + dp
    i_lo = int(math.floor((hinge_x_m - w - x_lattice0) / dp))
    i_hi = int(math.ceil((hinge_x_m + w - x_lattice0) / dp))
    xs = x_lattice0 + (np.arange(i_lo, i_hi + 1) + 0.5) * dp
    zs = (np.arange(int(math.ceil(top_m / dp))) + 0.5) * dp
    X, Z = np.meshgrid(xs, zs, indexing="ij")
    X, Z = X.ravel(), Z.ravel()
    hb = f.hinge_height_m
    moving = inside_moving_part(f, X - hinge_x_m, Z - hb)
    base = (np.abs(X - hinge_x_m) <= f.thickness_m / 2 * (1 + EDGE_TOLERANCE)) & (Z < hb) & ~moving
    return np.column_stack([X[base], Z[base]]), np.column_stack([X[moving], Z[moving]])


def hinge_positions_m(cfg, wave_scene) -> list[float]:
    """Hinge x of each flap from the paddle face (m), before snapping to the particle lattice."""
    if cfg.flaps.x_m is not None:
        return list(cfg.flaps.x_m)
    if wave_scene is None:
        raise ValueError("flaps without flaps.x_m need a waves case to place them (structure position)")
    return list(wave_scene.flaps_x_m)


def hydrostatics(f: FlapsConfig, depth_m: float, dp_sample: float = 1e-3) -> dict:
    """Submerged section area, its centroid height above the hinge and the small-angle restoring
    stiffness C = rho g A_sub s_b - m g s_cg (N m/rad per m, rho = 1000, g = 9.81) of an upright flap."""
    props = properties(f)
    L, hb = f.length_m, f.hinge_height_m
    w = footprint_half_width(f)
    xs = np.arange(-w, w, dp_sample) + dp_sample / 2
    ss = np.arange(0, L, dp_sample) + dp_sample / 2
    X, S = np.meshgrid(xs, ss, indexing="ij")
    wet = inside_section(f.shape, f, X, S) & (S + hb <= depth_m)
    area = wet.sum() * dp_sample**2
    s_b = float(S[wet].mean()) if area > 0 else 0.0
    rho, g = 1000.0, 9.81
    stiffness = rho * g * area * s_b - props.mass_kg * g * props.centre_of_mass_m[1]
    return {"submerged_area_m2": float(area), "buoyancy_centre_m": s_b, "stiffness_n_m_rad": float(stiffness),
            "submerged_length_m": float(min(L, max(depth_m - hb, 0.0)))}


def radiation_coefficients(hinge_height_m: float, depth_m: float, omega: float, local_modes: int = 200,
                           rho: float = 1000.0, g: float = 9.81) -> dict:
    """Added inertia A and radiation damping B (per m, both sides) of a thin flap rotating about a hinge.

    Linear potential flow in a channel of depth d: the flap is the plane x = 0 from the hinge to the
    free surface, moving as X = theta (z - z_h), the base below the hinge fixed; each side radiates
    phi = sum_j c_j cosh(k_j (z + d)) e^{-i k_j x} (progressive k_0, evanescent k_j = -i kappa_j, as
    the wavemaker problem). With F_j = int f C_j dz and N_j = int C_j^2 dz:
    A = 2 rho sum_{j>=1} F_j^2 / (kappa_j N_j), B = 2 rho omega F_0^2 / (k_0 N_0); the radiated wave
    amplitude per side is a = omega^2 theta F_0 cosh(k_0 d) / (g k_0 N_0).
    """
    from ..flume.wave_theory import wavenumber
    from ..flume.wavemaker import depth_quadrature, evanescent_wavenumbers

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
    i_a = 9 / 8 * math.pi * 1000.0 * a**4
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


def chatter_number(f: FlapsConfig, dp_m: float, coef_h: float, cfl: float, rho0: float = 1000.0) -> float:
    """chi = CFL sqrt(rho l^3 h / (3 I_h)): the fluid's acoustic stiffness on the flap, rho c0^2 l^3 / (3 h),
    against its inertia, times the time step CFL h / c0. Large chi: a light flap may chatter undamped."""
    h = coef_h * math.sqrt(2.0) * dp_m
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
    from ..flume.wave_theory import energy_flux, group_velocity

    rho, g = 1000.0, 9.81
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
