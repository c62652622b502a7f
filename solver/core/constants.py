"""The numbers the whole solver agrees on, defined once: particle kinds, body motion kinds, the slots of
the per-tank clock and failure record, the equation of state's exponent, h from dp and c0.

Plain Python values (no Warp import): the kernels read them as compile-time constants, and the
host-side layout code (``solver.scene.tank``), the cases and the env use the same names.
"""

from __future__ import annotations

import math

# Particle kinds (State.particles.kind, int32).
KIND_FLUID = 0
KIND_WALL = 1  # fixed DBC boundary
KIND_MOVING = 2  # DBC boundary with prescribed body motion (paddle)
KIND_HINGED = 3  # DBC boundary of a hinged body moved by the fluid (flap): the force pass sums its load
KIND_EXCLUDED = 4  # a fluid particle taken out of the flow (checks.max_excluded_fraction): frozen, seen by no one

# Body motion kinds (Control.motion_kind, int32 per body).
MOTION_PISTON = 1  # prescribed translation along x
MOTION_FLAP = 2  # prescribed rotation about the pivot (flap paddle)
MOTION_HINGED = 3  # dynamic: turned about its hinge by the fluid, its weight and the PTO

# Entries of each tank's row of the device clock, State.clock[tank] = [t, dt, t_end, dt_prev] (float64, s):
# dt_prev is the tank's last step before this one (0 before its first), which Verlet's leapfrog spans.
CLOCK_T, CLOCK_DT, CLOCK_T_END, CLOCK_DT_PREV = 0, 1, 2, 3
CLOCK_COLUMNS = 4
# Entries of each tank's row of the failure record: Workspace.fail_info[tank] = [count, code, particle id, -]
# and Workspace.fail_vals[tank] = [x, z, value, t].
FAIL_COUNT, FAIL_CODE, FAIL_PARTICLE = 0, 1, 2
FAIL_X, FAIL_Z, FAIL_VALUE, FAIL_TIME = 0, 1, 2, 3

# Cole equation of state p = B ((rho / rho0)^gamma - 1), B = c0^2 rho0 / gamma. The kernels
# (kernels/common.py) expand the power for gamma = 7 into multiplications.
EOS_GAMMA = 7
EOS_GAMMA_F = 7.0  # the same, as the float the kernels divide by

# The largest sph.cfl the scheme's answers were checked at (benchmarks/RESULTS.md, "CFL"), above which a
# run is allowed with a warning: the standing wave and the dam break keep their answers to 0.6 (at 0.8
# the standing wave's loss doubles, at 1.0 both diverge); the WC4 flap keeps its power at 0.4 (+0.8 %)
# and diverges at 0.6, at the flap's top.
CFL_CHECKED_MAX = 0.6
CFL_CHECKED_MAX_FLAPS = 0.4
# With extrapolated walls (sph.boundary_density = extrapolated) the WC4 flap with the wave scheme keeps
# its answers at 0.2 and diverges at 0.4, at the flap's face (DBC walls: -0.9 % at 0.4), H100 knob map.
CFL_CHECKED_MAX_FLAPS_EXTRAPOLATED = 0.2

# Smoothing length h = coef_h sqrt(2) dp; the kernel support (and the cell size) is 2h.
H_PER_COEF_DP = math.sqrt(2.0)


def smoothing_length(dp_m: float, coef_h: float) -> float:
    """h (m) of a particle spacing dp (m): coef_h sqrt(2) dp."""
    return coef_h * H_PER_COEF_DP * dp_m


def sound_speed_m_s(coef_sound: float, gravity_m_s2: float, depth_m: float) -> float:
    """Reference speed of sound c0 = coef_sound sqrt(g d) (m/s)."""
    return coef_sound * math.sqrt(gravity_m_s2 * depth_m)


def kernel_support(dp_m: float, coef_h: float) -> float:
    """2h (m): the Wendland kernel's support and the cell size."""
    return 2.0 * smoothing_length(dp_m, coef_h)


def eos_stiffness_pa(c0_m_s: float, rho0_kg_m3: float) -> float:
    """B = c0^2 rho0 / gamma of the Cole EOS (Pa)."""
    return c0_m_s * c0_m_s * rho0_kg_m3 / EOS_GAMMA
