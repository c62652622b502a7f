"""Constants bundle and the small SPH formulas shared by all kernels (Wendland C2, Cole EOS).

Positions are float64 (``wp.vec2d``) so that slow motion far from the origin is not lost to
rounding; every pairwise quantity is formed as a float64 difference and then held in float32.
"""

import warp as wp

from ..constants import (CLOCK_T, EOS_GAMMA, EOS_GAMMA_F, FAIL_CODE, FAIL_COUNT, FAIL_PARTICLE, FAIL_TIME, FAIL_VALUE, FAIL_X,
                         FAIL_Z)

# Density-diffusion variants (config names map to these in solver.model).
DDT_NONE = wp.constant(0)
DDT_RENORMALIZED = wp.constant(1)
DDT_FOURTAKAS = wp.constant(2)
DDT_MOLTENI = wp.constant(3)

# Failure codes written by the checks (0 = healthy).
FAIL_NONFINITE = wp.constant(1)
FAIL_DENSITY = wp.constant(2)
FAIL_DOMAIN = wp.constant(3)
FAIL_WALL = wp.constant(4)
FAIL_DT = wp.constant(5)
FAIL_EXCLUDED = wp.constant(6)

# Slots per tank that spread the atomic max reductions of the time-step criteria (each tank has its own).
REDUCE_SLOTS = 256


@wp.struct
class SphParams:
    """Scene-wide constants, passed to every kernel as one argument (SI units)."""

    h: float  # smoothing length (m)
    inv_h: float  # 1 / h (1/m)
    support2: float  # (2h)^2, squared kernel support (m^2)
    rho0: float  # reference density (kg/m^3)
    eos_b: float  # Cole EOS stiffness B = c0^2 rho0 / gamma (Pa)
    c0: float  # reference speed of sound (m/s)
    kernel_norm: float  # Wendland C2 2D normalisation 7 / (4 pi h^2) (1/m^2)
    grad_factor: float  # -5 * kernel_norm / h^2: grad W = r_ij * grad_factor * (1 - q/2)^3
    alpha_visc: float  # Monaghan artificial viscosity alpha
    alpha_visc_bound: float  # alpha between fluid and boundary particles (alpha times sph.visco_bound_factor)
    walls_extrapolated: int  # 1: fixed walls take their pressure from the fluid (sph.boundary_density = extrapolated)
    eta2: float  # 0.01 h^2 (m^2)
    ddt_kind: int
    ddt_coef: float  # delta * h * c0 (m^2/s)
    ddt_gz: float  # rho0 g / B (1/m): hydrostatic density difference of the Fourtakas term
    gravity: wp.vec2  # (m/s^2)
    shift_enabled: int
    shift_coef: float  # A of dr = A h |v| dt grad C
    shift_fs_threshold: float  # div(r) below this = free surface, no shifting
    cfl: float
    rho_min: float  # fluid density band for the divergence check (kg/m^3)
    rho_max: float
    excluded_max: int  # fluid particles a tank may exclude (checks.max_excluded_fraction); -1: exclusion off
    dt_min: float  # a step below this has collapsed (s)
    inv_cell: float  # 1 / cell size (1/m); cell size = 2h / cell_reach
    cell_reach: int  # cells searched on each side of a particle's own (run.cells_per_support)
    ncx: int  # cells per row of one tank's grid
    ncz: int  # rows of one tank's grid
    ncells: int  # ncx * ncz, cells per tank
    verlet_euler_every: int
    damping_rate: float  # velocity relaxation rate at the far end of a damping zone (1/s)
    settle_until: float  # velocity damping acts while t < settle_until (s)
    settle_rate: float  # 1 / relaxation time (1/s)


@wp.func
def wendland_grad_factor(r2: float, p: SphParams) -> float:
    """F such that grad_i W_ij = r_ij * F (zero outside the support 2h)."""
    if r2 >= p.support2:
        return 0.0
    s = 1.0 - 0.5 * wp.sqrt(r2) * p.inv_h
    return p.grad_factor * s * s * s


@wp.func
def wendland_w(r2: float, p: SphParams) -> float:
    q = wp.sqrt(r2) / p.h
    if q >= 2.0:
        return 0.0
    s = 1.0 - 0.5 * q
    return p.kernel_norm * s * s * s * s * (2.0 * q + 1.0)


# The EOS below expands (rho/rho0)^gamma and the sound speed's (rho/rho0)^((gamma-1)/2) into multiplications.
assert EOS_GAMMA == 7, "eos_pressure and sound_speed are written out for gamma = 7"


@wp.func
def eos_pressure(rho: float, p: SphParams) -> float:
    """Cole equation of state with gamma = EOS_GAMMA = 7 (Pa)."""
    x = rho / p.rho0
    x2 = x * x
    x4 = x2 * x2
    return p.eos_b * (x4 * x2 * x - 1.0)


@wp.func
def eos_density(press: float, p: SphParams) -> float:
    """The density of a pressure (Pa) by the inverse Cole EOS, rho0 (1 + p / B)^(1 / gamma) (kg/m^3)."""
    return p.rho0 * wp.pow(wp.max(1.0 + press / p.eos_b, 0.0), 1.0 / EOS_GAMMA_F)


@wp.func
def sound_speed(rho: float, p: SphParams) -> float:
    """c = c0 (rho/rho0)^((gamma-1)/2) for gamma = EOS_GAMMA = 7 (m/s)."""
    x = rho / p.rho0
    return p.c0 * x * x * x


# The per-slot EOS record the neighbour passes read in one load: (p / rho^2, c, V = m / rho, rho).
EOS_PRESS, EOS_SOUND, EOS_VOLUME, EOS_RHO = wp.constant(0), wp.constant(1), wp.constant(2), wp.constant(3)


@wp.func
def eos_values(i: int, rho: float, mass: float, p: SphParams, eos: wp.array(dtype=wp.vec4)):
    """Slot i's EOS record (p / rho^2 in Pa m^6/kg^2, speed of sound m/s, volume m^2 per m, density
    kg/m^3), so the neighbour passes need not redo the EOS per pair and read a neighbour in one load."""
    eos[i] = wp.vec4(eos_pressure(rho, p) / (rho * rho), sound_speed(rho, p), mass / rho, rho)


@wp.func
def settling_factor(t: wp.float64, dt: float, p: SphParams) -> float:
    """Velocity multiplier of the initial damped settling phase (implicit relaxation)."""
    if float(t) < p.settle_until:
        return 1.0 / (1.0 + dt * p.settle_rate)
    return 1.0


@wp.func
def damping_factor(x: wp.vec2d, dt: float, zone: wp.vec2d, p: SphParams) -> float:
    """Velocity multiplier in the damping zone: relaxation rate growing quadratically into the zone."""
    if zone[1] <= wp.float64(0.0) or x[0] <= zone[0]:
        return 1.0
    s = wp.min(float((x[0] - zone[0]) / zone[1]), 1.0)
    return 1.0 / (1.0 + dt * p.damping_rate * s * s)


@wp.func
def rel_pos(a: wp.vec2d, b: wp.vec2d) -> wp.vec2:
    """a - b formed in float64, returned in float32."""
    return wp.vec2(wp.float32(a[0] - b[0]), wp.float32(a[1] - b[1]))


@wp.func
def report_failure(code: int, slot: int, value: float, pos: wp.vec2d, tank: int,
                   fail_info: wp.array(dtype=wp.int32, ndim=2), fail_vals: wp.array(dtype=wp.float64, ndim=2),
                   pid: wp.array(dtype=wp.int32), clock: wp.array(dtype=wp.float64, ndim=2)):
    """Records the first failure seen in ``tank`` (slot < 0: no particle); a failed tank takes no more steps."""
    old = wp.atomic_add(fail_info, tank, FAIL_COUNT, 1)
    if old == 0:
        fail_info[tank, FAIL_CODE] = code
        if slot >= 0:
            fail_info[tank, FAIL_PARTICLE] = pid[slot]
        else:
            fail_info[tank, FAIL_PARTICLE] = -1
        fail_vals[tank, FAIL_X] = pos[0]
        fail_vals[tank, FAIL_Z] = pos[1]
        fail_vals[tank, FAIL_VALUE] = wp.float64(value)
        fail_vals[tank, FAIL_TIME] = clock[tank, CLOCK_T]
