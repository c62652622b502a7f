"""Second-order generation of regular waves by a piston or a flap hinged at the bed (numpy, SI units).

A paddle moved with the first-order (Biesel) signal alone also radiates a *free* second harmonic
that travels at the celerity of frequency 2 omega, beside the bound (Stokes) second harmonic, and
the two beat along the tank. The second-order correction adds a 2 omega paddle motion that cancels
the free wave. This module computes it from the second-order boundary-value problem of Schaffer
(1996), including the evanescent (local) modes of the first-order field:

* first order: phi1 = Re(sum_j c_j cosh(k_j (z + h)) exp(i (omega t - k_j x))), the progressive
  mode k_0 and evanescent modes k_j = -i kappa_j, with c_j from the paddle condition
  phi1_x(0, z) = f(z) dX0/dt, f(z) = 1 (piston) or (z + h) / h (flap hinged at the bed);
* second order, frequency 2 omega: the free-surface forcing of the first-order field and the
  paddle condition expanded about x = 0, phi2_x = dX2/dt - X1 phi1_xx + dX1/dz phi1_z;
* after removing the bound wave (the progressive-progressive part, which is the Stokes wave),
  Green's identity with psi = cosh(k2 (z + h)) cos(k2 x) gives the free-wave amplitude A
  directly: i k2 N2 A = C2(0) / g * int F cos(k2 x) dx - int C2 U dz, so no field has to be
  solved. The 2 omega paddle amplitude is the one that makes A = 0.

With only the progressive mode kept (``local_modes=0``) the result is the far-field solution,
which for a piston is Madsen (1971) exactly; the tests check that, and that the full solution
converges with the number of local modes.

Convention: the target surface at the paddle is eta = H/2 cos(k x - omega t) + bound terms;
paddle displacement at the still-water level X0(t) = Re(xi1 e^{i w t} + xi2 e^{2 i w t}).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..config import GRAVITY_M_S2
from .wave_theory import wavenumber


def evanescent_wavenumbers(omega: float, depth_m: float, n: int, g: float = GRAVITY_M_S2) -> np.ndarray:
    """kappa_j (1/m), j = 1..n, roots of omega^2 = -g kappa tan(kappa h), one in each ((j - 1/2) pi/h, j pi/h)."""
    h = depth_m
    out = np.empty(n)
    for j in range(1, n + 1):
        lo, hi = (j - 0.5) * math.pi / h, j * math.pi / h
        a, b = lo + 1e-12 / h, hi - 1e-12 / h  # f(a) -> +inf side excluded; f is monotone on (lo, hi)
        f = lambda kap: omega**2 + g * kap * math.tan(kap * h)  # noqa: E731
        for _ in range(200):  # bisection: robust, and n is small
            m = 0.5 * (a + b)
            if f(m) > 0:
                b = m
            else:
                a = m
            if b - a < 1e-15 * hi:
                break
        out[j - 1] = 0.5 * (a + b)
    return out


@functools.lru_cache(maxsize=16)
def _gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    # leggauss solves an n x n eigenproblem (0.35 s at n = 1608); the radiation fixed points call it
    # dozens of times with the same n.
    x, w = np.polynomial.legendre.leggauss(n)
    x.flags.writeable = w.flags.writeable = False
    return x, w


def depth_quadrature(s_lo: float, s_hi: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights over s = z + d in [s_lo, s_hi] (m)."""
    x, w = _gauss_legendre(n)
    return s_lo + 0.5 * (s_hi - s_lo) * (x + 1), 0.5 * (s_hi - s_lo) * w


@dataclass
class SecondOrderStroke:
    """Paddle displacement at the still-water level, X0(t) = Re(xi1 e^{i w t} + xi2 e^{2 i w t}) (m)."""
    xi1: complex
    xi2: complex
    free_wave_amplitude_uncorrected_m: float  # |free 2 omega wave| a first-order-only paddle would make

    def sine_series(self) -> tuple[list[float], list[float]]:
        """(amplitudes m, phases rad) so that X0(t) = sum a_n sin(n w t + phase_n)."""
        amps = [abs(self.xi1), abs(self.xi2)]
        phases = [math.atan2(self.xi1.imag, self.xi1.real) + math.pi / 2,
                  math.atan2(self.xi2.imag, self.xi2.real) + math.pi / 2]
        return amps, phases


def second_order_stroke(height_m: float, period_s: float, depth_m: float, paddle: str,
                        local_modes: int = 200, projection: str = "mode", g: float = GRAVITY_M_S2,
                        quadrature_points: int | None = None) -> SecondOrderStroke:
    """First- and second-order paddle motion for a regular wave of height H (see the module docstring).

    ``projection="mode"`` measures the free wave by projecting the paddle flux on the 2 omega
    progressive mode (the full theory); ``"flux"`` matches the depth-integrated flux instead, the
    long-wave approximation behind Madsen (1971), kept so the tests can recover his formula.
    """
    if paddle not in ("piston", "flap"):
        raise ValueError(f"paddle must be 'piston' or 'flap', not {paddle!r}")
    if projection not in ("mode", "flux"):
        raise ValueError(f"projection must be 'mode' or 'flux', not {projection!r}")
    if projection == "flux" and local_modes:
        raise ValueError("the flux projection is the far-field approximation: use local_modes=0")
    h = float(depth_m)
    omega = 2 * math.pi / period_s
    k = float(wavenumber(period_s, h, g))
    k2 = float(wavenumber(period_s / 2, h, g))
    kj = np.concatenate([[k + 0j], -1j * evanescent_wavenumbers(omega, h, local_modes, g)])

    # Gauss-Legendre over the depth, fine enough to resolve the highest local mode.
    nq = quadrature_points or max(400, 8 * (local_modes + 1))
    s, ws = depth_quadrature(0.0, h, nq)  # s = z + h in [0, h]
    if paddle == "piston":
        f, df = np.ones_like(s), np.zeros_like(s)
    else:
        f, df = s / h, np.full_like(s, 1 / h)

    C = np.cosh(np.outer(kj, s))  # (modes, nq)
    S = np.sinh(np.outer(kj, s))
    norm = C**2 @ ws
    # First order: eta = H/2 e^{-ikx} far from the paddle fixes c_0, hence xi1, hence every c_j.
    c0 = 1j * g * height_m / (2 * omega * math.cosh(k * h))
    proj_f = C @ (f * ws)
    xi1 = -c0 * k * norm[0] / (omega * proj_f[0])
    c = -omega * xi1 * proj_f / (kj * norm)

    # Free-surface forcing at 2 omega: F = -i w (phi_x^2 + phi_z^2) + i w/(2g) phi (g phi_zz - w^2 phi_z).
    C0, S0 = np.cosh(kj * h), np.sinh(kj * h)
    phi, phi_x, phi_z, phi_zz = c * C0, -1j * kj * c * C0, c * kj * S0, c * kj**2 * C0
    F = (-1j * omega * (np.outer(phi_x, phi_x) + np.outer(phi_z, phi_z))
         + 1j * omega / (2 * g) * np.outer(phi, g * phi_zz - omega**2 * phi_z))
    q = kj[:, None] + kj[None, :]
    # Bound wave from the progressive pair: B cosh(2k(z+h)) e^{-2ikx} solves the forced surface condition.
    B = F[0, 0] / (2 * g * k * math.sinh(2 * k * h) - 4 * omega**2 * math.cosh(2 * k * h))
    F[0, 0] = 0.0
    q[0, 0] = 1.0  # unused (F[0, 0] = 0); avoids 0/0
    I_F = np.sum(F * (-1j * q) / (q**2 - k2**2))  # int_0^inf F(x) cos(k2 x) dx, term by term

    # Paddle condition at 2 omega without xi2: -1/2 f xi1 phi1_xx + 1/2 f' xi1 phi1_z - phi_b,x.
    phi1_xx = (-(kj**2) * c) @ C
    phi1_z = (c * kj) @ S
    U0 = (-0.5 * f * xi1 * phi1_xx + 0.5 * df * xi1 * phi1_z
          + 2j * k * B * np.cosh(2 * k * s))
    C2 = np.cosh(k2 * s) if projection == "mode" else np.ones_like(s)
    N2 = float(np.cosh(k2 * s) * C2 @ ws)
    rhs = math.cosh(k2 * h) / g * I_F - np.sum(C2 * U0 * ws)
    A_uncorrected = rhs / (1j * k2 * N2)
    xi2 = rhs / (2j * omega * np.sum(C2 * f * ws))
    eta_free = abs(2j * omega / g * A_uncorrected * math.cosh(k2 * h))  # |eta| = |-(i 2w/g) phi(z=0)|
    return SecondOrderStroke(complex(xi1), complex(xi2), float(eta_free))
