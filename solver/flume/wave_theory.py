"""Regular-wave theory for the wave tank (numpy, SI units): dispersion, wavemaker transfer
functions, second-order piston generation, Stokes second-order surface, energy flux, validity.

References: Dean & Dalrymple (1991) for linear theory and the Biesel transfer functions; Madsen
(1971) for second-order piston generation; the paper's eq. (17) for the incident energy flux.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from ..config import GRAVITY_M_S2, RHO0_KG_M3


def wavenumber(period_s, depth_m, g: float = GRAVITY_M_S2):
    """k (rad/m) solving omega^2 = g k tanh(k d), by Newton iteration from the Fenton-McKee guess."""
    period_s = np.asarray(period_s, dtype=float)
    depth_m = np.asarray(depth_m, dtype=float)
    if np.any(period_s <= 0) or np.any(depth_m <= 0):
        raise ValueError("period and depth must be positive")
    omega = 2 * np.pi / period_s
    k0 = omega**2 / g
    k = k0 / np.tanh((k0 * depth_m) ** 0.75) ** (2 / 3)  # Fenton & McKee (1990), within 1.7 %
    for _ in range(50):
        t = np.tanh(k * depth_m)
        f = g * k * t - omega**2
        df = g * t + g * k * depth_m * (1 - t * t)
        step = f / df
        k = k - step
        if np.all(np.abs(step) < 1e-14 * k):
            break
    return k


def wavelength(period_s, depth_m, g: float = GRAVITY_M_S2):
    return 2 * np.pi / wavenumber(period_s, depth_m, g)


def celerity(period_s, depth_m, g: float = GRAVITY_M_S2):
    return wavelength(period_s, depth_m, g) / np.asarray(period_s, dtype=float)


def group_velocity(period_s, depth_m, g: float = GRAVITY_M_S2):
    k = wavenumber(period_s, depth_m, g)
    kd = k * np.asarray(depth_m, dtype=float)
    return celerity(period_s, depth_m, g) / 2 * (1 + 2 * kd / np.sinh(2 * kd))


def piston_height_to_stroke(kd):
    """Biesel: H / S of a piston paddle (S = full stroke)."""
    kd = np.asarray(kd, dtype=float)
    return 4 * np.sinh(kd) ** 2 / (np.sinh(2 * kd) + 2 * kd)


def flap_height_to_stroke(kd):
    """Biesel: H / S of a flap hinged at the bed (S = full stroke at the still-water level)."""
    kd = np.asarray(kd, dtype=float)
    return 4 * np.sinh(kd) / kd * (kd * np.sinh(kd) - np.cosh(kd) + 1) / (np.sinh(2 * kd) + 2 * kd)


def energy_flux(height_m, period_s, depth_m, rho: float = RHO0_KG_M3, g: float = GRAVITY_M_S2):
    """E_i C_g of the paper's eq. (17) (W per m of crest): rho g H^2 omega / (16 k) (1 + 2kd / sinh 2kd)."""
    k = wavenumber(period_s, depth_m, g)
    omega = 2 * np.pi / np.asarray(period_s, dtype=float)
    kd = k * np.asarray(depth_m, dtype=float)
    return rho * g * np.asarray(height_m, dtype=float) ** 2 * omega / (16 * k) * (1 + 2 * kd / np.sinh(2 * kd))


def stokes2_elevation(x_m, t_s, height_m, period_s, depth_m, g: float = GRAVITY_M_S2):
    """Stokes second-order free surface eta(x, t) (m) of a regular wave travelling towards +x."""
    k = wavenumber(period_s, depth_m, g)
    kd = k * depth_m
    theta = k * np.asarray(x_m, dtype=float) - 2 * np.pi / period_s * np.asarray(t_s, dtype=float)
    a2 = np.pi * height_m**2 / (8 * (2 * np.pi / k)) * np.cosh(kd) * (2 + np.cosh(2 * kd)) / np.sinh(kd) ** 3
    return height_m / 2 * np.cos(theta) + a2 * np.cos(2 * theta)


def madsen_piston_second_order(height_m, period_s, depth_m, g: float = GRAVITY_M_S2) -> tuple[float, float]:
    """Piston motion X(t) = S/2 sin(wt) + S2/2 sin(2wt) of Madsen (1971): returns (S, S2) in m.

    The second harmonic cancels the spurious free second-order wave of a sinusoidal paddle.
    """
    k = float(wavenumber(period_s, depth_m, g))
    kd = k * depth_m
    m1 = float(piston_height_to_stroke(kd))
    stroke = height_m / m1
    s2_half = height_m**2 / (32 * depth_m) * (3 * math.cosh(kd) / math.sinh(kd) ** 3 - 2 / m1)
    return stroke, 2 * s2_half


def stokes_wavelength(height_m, period_s, depth_m, g: float = GRAVITY_M_S2, closed_flume: bool = True) -> float:
    """Wavelength (m) with the amplitude dispersion of Stokes theory to O((ka)^2), Fenton (1985).

    c sqrt(k/g) = C0 + (ka)^2 C2 with C0 = sqrt(tanh kd), C2 = C0 (2 + 7 S^2) / (4 (1 - S)^2),
    S = sech 2kd, in the frame of zero Eulerian mean current. In a closed flume the wave's mass
    flux E/c returns as a current -g H^2 / (8 c d) that the wave rides on (``closed_flume``).
    Solved for k at the given period by fixed-point iteration.
    """
    omega = 2 * math.pi / period_s
    k = float(wavenumber(period_s, depth_m, g))
    a = height_m / 2
    for _ in range(100):
        kd = k * depth_m
        S = 1 / math.cosh(2 * kd)
        c0 = math.sqrt(math.tanh(kd))
        c = math.sqrt(g / k) * (c0 + (k * a) ** 2 * c0 * (2 + 7 * S**2) / (4 * (1 - S) ** 2))
        current = -g * height_m**2 / (8 * c * depth_m) if closed_flume else 0.0
        k_new = omega / (c + current)
        if abs(k_new - k) < 1e-13 * k:
            break
        k = 0.5 * (k + k_new)
    return 2 * math.pi / k


@dataclass
class WaveValidity:
    steepness: float  # H / L
    steepness_limit: float  # 0.142 tanh(kd) (Miche)
    relative_height: float  # H / d
    ursell: float  # H L^2 / d^3
    warnings: list[str]


URSELL_STOKES2_LIMIT = 26.0  # beyond this, second-order Stokes theory is not valid (Hedges 1995)


def check_validity(height_m, period_s, depth_m, g: float = GRAVITY_M_S2, warn: bool = True) -> WaveValidity:
    """Breaking by steepness (Miche) or depth (H/d > 0.78), and the Ursell number of Stokes theory."""
    k = float(wavenumber(period_s, depth_m, g))
    L = 2 * math.pi / k
    kd = k * depth_m
    steep, limit = height_m / L, 0.142 * math.tanh(kd)
    rel = height_m / depth_m
    ursell = height_m * L**2 / depth_m**3
    msgs = []
    if steep > limit:
        msgs.append(f"wave breaks by steepness: H/L = {steep:.4f} > 0.142 tanh(kd) = {limit:.4f}")
    if rel > 0.78:
        msgs.append(f"wave breaks by depth: H/d = {rel:.3f} > 0.78")
    if ursell > URSELL_STOKES2_LIMIT:
        msgs.append(f"Ursell number H L^2/d^3 = {ursell:.1f} > {URSELL_STOKES2_LIMIT:.0f}: "
                    "beyond second-order Stokes theory (cnoidal regime)")
    if warn:
        for m in msgs:
            warnings.warn(m, stacklevel=2)
    return WaveValidity(steep, limit, rel, ursell, msgs)


def jonswap_spectrum(f_hz, hs_m: float, tp_s: float, gamma: float = 3.3):
    """JONSWAP variance density S(f) (m^2/Hz), scaled numerically so that 4 sqrt(m0) = Hs."""
    f = np.asarray(f_hz, dtype=float)
    fp = 1.0 / tp_s

    def shape(ff):
        ff = np.asarray(ff, dtype=float)
        out = np.zeros_like(ff)
        pos = ff > 0
        x = ff[pos]
        sigma = np.where(x <= fp, 0.07, 0.09)
        peak = gamma ** np.exp(-((x - fp) ** 2) / (2 * sigma**2 * fp**2))
        out[pos] = x**-5 * np.exp(-1.25 * (fp / x) ** 4) * peak
        return out

    grid = np.linspace(0.05 * fp, 20 * fp, 40000)
    m0 = np.trapezoid(shape(grid), grid)
    return shape(f) * (hs_m / 4) ** 2 / m0


def jonswap_components(hs_m: float, tp_s: float, gamma: float, n: int, seed: int,
                       f_min_factor: float = 0.5, f_max_factor: float = 2.5):
    """Random-phase linear components of a JONSWAP sea: (amplitudes m, omegas rad/s, phases rad).

    Frequencies are equally spaced over [f_min, f_max] x fp with a_i = sqrt(2 S(f_i) df); phases are
    uniform on [0, 2 pi) from ``numpy.random.default_rng(seed)``, so a seed fixes the sea state.
    """
    fp = 1.0 / tp_s
    df = (f_max_factor - f_min_factor) * fp / n
    f = f_min_factor * fp + (np.arange(n) + 0.5) * df
    amps = np.sqrt(2 * jonswap_spectrum(f, hs_m, tp_s, gamma) * df)
    phases = np.random.default_rng(seed).uniform(0, 2 * np.pi, n)
    return amps, 2 * np.pi * f, phases



def standing_wave(length_m: float, depth_m: float, mode: int, amplitude_m: float, g: float = GRAVITY_M_S2) -> dict:
    """Linear standing wave of a closed tank [0, L] x [-d, 0]: eta = a cos(k x) sin(omega t), k = mode pi / L,
    omega^2 = g k tanh(k d), phi = a omega / (k sinh kd) cosh(k (z + d)) cos(k x) cos(omega t).
    Returns k (1/m), omega (rad/s), period (s) and ``velocity(x, z)`` at t = 0 (z from the bed, m/s):
    u = -a omega cosh(k z) / sinh(k d) sin(k x), w = a omega sinh(k z) / sinh(k d) cos(k x)."""
    k = mode * np.pi / length_m
    omega = float(np.sqrt(g * k * np.tanh(k * depth_m)))
    scale = amplitude_m * omega / np.sinh(k * depth_m)

    def velocity(x, z_bed):
        x, z_bed = np.asarray(x, float), np.asarray(z_bed, float)
        return np.stack([-scale * np.cosh(k * z_bed) * np.sin(k * x), scale * np.sinh(k * z_bed) * np.cos(k * x)], axis=-1)

    return {"wavenumber_rad_m": float(k), "omega_rad_s": omega, "period_s": 2 * np.pi / omega, "velocity": velocity}
