"""Time integration: time-step criteria, symplectic predictor/corrector, Verlet, body motion, checks.

Each tank keeps its own clock on the device (``clock[tank] = [t, dt, t_end, dt_prev]``, float64) and its
own time step from its own criteria, so a tank's trajectory does not depend on the other tanks of
its batch. A block of steps can be captured in one CUDA graph: each step's dt is clamped to reach
the tank's ``t_end`` exactly; a tank that has reached it (or has failed) has dt = 0, and every
kernel leaves a tank with dt = 0 untouched.
"""

import warp as wp

from ..constants import (CLOCK_DT, CLOCK_DT_PREV, CLOCK_T, CLOCK_T_END, FAIL_COUNT, KIND_EXCLUDED, KIND_FLUID, KIND_HINGED, KIND_MOVING,
                         MOTION_FLAP, MOTION_PISTON)
from .common import (FAIL_DENSITY, FAIL_DT, FAIL_EXCLUDED, FAIL_NONFINITE, FAIL_WALL, REDUCE_SLOTS, SphParams, damping_factor,
                     eos_values, report_failure, settling_factor)


@wp.kernel
def reduce_time_step_slots(red_acc: wp.array(dtype=float), red_visc: wp.array(dtype=float),
                           red_vel: wp.array(dtype=float), tank_max: wp.array(dtype=float, ndim=2)):
    """One thread per slot: the maxima of each tank's REDUCE_SLOTS slots into tank_max[tank] (zeroed by
    compute_time_step), clearing the slots for the next force pass. Max is exact: the order does not matter."""
    s = wp.tid()
    w = s / REDUCE_SLOTS
    wp.atomic_max(tank_max, w, 0, red_acc[s])
    wp.atomic_max(tank_max, w, 1, red_visc[s])
    wp.atomic_max(tank_max, w, 2, red_vel[s])
    red_acc[s] = 0.0
    red_visc[s] = 0.0
    red_vel[s] = 0.0


@wp.kernel
def compute_time_step(p: SphParams, tank_max: wp.array(dtype=float, ndim=2), clock: wp.array(dtype=wp.float64, ndim=2),
                      fail_info: wp.array(dtype=wp.int32, ndim=2),
                      fail_vals: wp.array(dtype=wp.float64, ndim=2), pid: wp.array(dtype=wp.int32)):
    """Per tank, DualSPHysics criteria: dt = CFL min(sqrt(h/|a|max), h / (max(c0, 10 |v|max) + h max|v.r/(r^2+eta^2)|)),
    from the maxima reduce_time_step_slots left in tank_max (zeroed here for the next step)."""
    w = wp.tid()
    acc_max = tank_max[w, 0]
    visc_max = tank_max[w, 1]
    vel_max = tank_max[w, 2]
    tank_max[w, 0] = 0.0
    tank_max[w, 1] = 0.0
    tank_max[w, 2] = 0.0
    dt_f = float(1.0e30)
    if acc_max > 0.0:
        dt_f = wp.sqrt(p.h / acc_max)
    dt_cv = p.h / (wp.max(p.c0, 10.0 * vel_max) + p.h * visc_max)
    dt = wp.float64(p.cfl * wp.min(dt_f, dt_cv))
    remaining = clock[w, CLOCK_T_END] - clock[w, CLOCK_T]
    if remaining <= wp.float64(0.0) or fail_info[w, FAIL_COUNT] > 0:
        dt = wp.float64(0.0)
    else:
        # A non-finite reduction (NaN forces) or a collapsed step is a failure, not a tiny step.
        if not (dt >= wp.float64(p.dt_min)):
            report_failure(FAIL_DT, -1, float(dt), wp.vec2d(), w, fail_info, fail_vals, pid, clock)
            dt = wp.float64(0.0)
        # Avoid leaving a sliver of a step before t_end.
        elif dt >= remaining or remaining - dt < wp.float64(0.05) * dt:
            dt = wp.min(remaining, wp.float64(1.05) * dt)
    if clock[w, CLOCK_DT] > wp.float64(0.0):  # an idle tank (dt = 0) keeps its last real step
        clock[w, CLOCK_DT_PREV] = clock[w, CLOCK_DT]
    clock[w, CLOCK_DT] = dt


@wp.kernel
def advance_clock(clock: wp.array(dtype=wp.float64, ndim=2), steps: wp.array(dtype=wp.int32)):
    """One thread per tank: t += dt (landing exactly on t_end), steps counts the steps with dt > 0."""
    w = wp.tid()
    dt = clock[w, CLOCK_DT]
    if dt > wp.float64(0.0):
        remaining = clock[w, CLOCK_T_END] - clock[w, CLOCK_T]
        if dt >= remaining:
            clock[w, CLOCK_T] = clock[w, CLOCK_T_END]
        else:
            clock[w, CLOCK_T] = clock[w, CLOCK_T] + dt
        steps[w] = steps[w] + 1


@wp.kernel
def count_running(clock: wp.array(dtype=wp.float64, ndim=2), fail_info: wp.array(dtype=wp.int32, ndim=2),
                  n_tanks: int, block: wp.array(dtype=wp.int32), block_steps: int, batch_steps: wp.array(dtype=wp.int32),
                  count_step: int, running: wp.array(dtype=wp.int32)):
    """running[0] = 1 while a healthy tank is short of its t_end and the block has steps left.

    With count_step = 1 it first counts the step just taken (block and batch counters).
    """
    if count_step != 0:
        block[0] = block[0] + 1
        batch_steps[0] = batch_steps[0] + 1
    any_left = int(0)
    for w in range(n_tanks):
        if fail_info[w, FAIL_COUNT] == 0 and clock[w, CLOCK_T] < clock[w, CLOCK_T_END]:
            any_left = 1
    if block[0] >= block_steps:
        any_left = 0
    running[0] = any_left


@wp.func
def smooth_ramp(t: float, ramp_s: float) -> float:
    if ramp_s <= 0.0:
        return 1.0
    if t >= ramp_s:
        return 1.0
    x = t / ramp_s
    return 0.5 * (1.0 - wp.cos(wp.pi * x))


@wp.kernel
def prescribed_body_motion(clock: wp.array(dtype=wp.float64, ndim=2), bodies_per_tank: int, time_fraction: float,
                           motion_kind: wp.array(dtype=wp.int32), amp: wp.array(dtype=float, ndim=2),
                           omega: wp.array(dtype=float, ndim=2), phase: wp.array(dtype=float, ndim=2),
                           ramp_s: wp.array(dtype=float), body_disp: wp.array(dtype=wp.vec2d),
                           body_angle: wp.array(dtype=wp.float64), body_lin_vel: wp.array(dtype=wp.vec2),
                           body_omega: wp.array(dtype=float)):
    """Pose of each prescribed body at t + time_fraction * dt: signal = ramp(t) sum_k a_k sin(w_k t + phi_k).

    motion_kind 1 = translation along x (piston), 2 = rotation about the pivot (flap, positive
    angle tips the top towards +x).
    """
    b = wp.tid()
    w = b / bodies_per_tank
    if clock[w, CLOCK_DT] == wp.float64(0.0):
        return
    t64 = clock[w, CLOCK_T] + wp.float64(time_fraction) * clock[w, CLOCK_DT]
    t = float(t64)
    s = float(0.0)
    ds = float(0.0)
    for k in range(amp.shape[1]):
        s += amp[b, k] * wp.sin(omega[b, k] * t + phase[b, k])
        ds += amp[b, k] * omega[b, k] * wp.cos(omega[b, k] * t + phase[b, k])
    r = smooth_ramp(t, ramp_s[b])
    dr = float(0.0)
    if ramp_s[b] > 0.0 and t < ramp_s[b]:
        dr = 0.5 * wp.pi / ramp_s[b] * wp.sin(wp.pi * t / ramp_s[b])
    value = r * s
    rate = r * ds + dr * s
    if motion_kind[b] == MOTION_PISTON:
        body_disp[b] = wp.vec2d(wp.float64(value), wp.float64(0.0))
        body_lin_vel[b] = wp.vec2(rate, 0.0)
        body_angle[b] = wp.float64(0.0)
        body_omega[b] = 0.0
    elif motion_kind[b] == MOTION_FLAP:
        body_disp[b] = wp.vec2d(wp.float64(0.0), wp.float64(0.0))
        body_lin_vel[b] = wp.vec2(0.0, 0.0)
        body_angle[b] = wp.float64(value)
        body_omega[b] = rate


@wp.func
def body_point(ref: wp.vec2d, pivot: wp.vec2d, disp: wp.vec2d, angle: wp.float64) -> wp.vec2d:
    """Where a body point with rest position ref is when the body is at (disp, angle)."""
    rx = ref[0] - pivot[0]
    rz = ref[1] - pivot[1]
    ca = wp.cos(angle)
    sa = wp.sin(angle)
    return wp.vec2d(pivot[0] + disp[0] + rx * ca + rz * sa, pivot[1] + disp[1] - rx * sa + rz * ca)


@wp.func
def body_point_velocity(x: wp.vec2d, pivot: wp.vec2d, disp: wp.vec2d, lin_vel: wp.vec2, omega: float) -> wp.vec2:
    rx = float(x[0] - pivot[0] - disp[0])
    rz = float(x[1] - pivot[1] - disp[1])
    return lin_vel + wp.vec2(omega * rz, -omega * rx)


@wp.struct
class BodyPoses:
    """Each body's pose and rate, and which body each particle belongs to: what moves a boundary particle."""

    body_of: wp.array(dtype=wp.int32)  # per particle id (-1: none)
    ref_pos: wp.array(dtype=wp.vec2d)  # per particle id: position in the body frame (angle 0)
    pivot: wp.array(dtype=wp.vec2d)  # per body
    disp: wp.array(dtype=wp.vec2d)
    angle: wp.array(dtype=wp.float64)
    lin_vel: wp.array(dtype=wp.vec2)
    omega: wp.array(dtype=float)


@wp.func
def move_boundary(i: int, pid: wp.array(dtype=wp.int32), bodies: BodyPoses, pos: wp.array(dtype=wp.vec2d),
                  vel: wp.array(dtype=wp.vec2)):
    q = pid[i]
    b = bodies.body_of[q]
    x = body_point(bodies.ref_pos[q], bodies.pivot[b], bodies.disp[b], bodies.angle[b])
    pos[i] = x
    vel[i] = body_point_velocity(x, bodies.pivot[b], bodies.disp[b], bodies.lin_vel[b], bodies.omega[b])


# What check_fluid found: the particle is healthy, or to be excluded (checks.max_excluded_fraction).
FLUID_OK = wp.constant(0)
FLUID_EXCLUDE = wp.constant(1)


@wp.func
def check_fluid(i: int, x: wp.vec2d, v: wp.vec2, r: float, p: SphParams, bounds: wp.vec4d, w: int,
                excluded: wp.array(dtype=wp.int32), fail_info: wp.array(dtype=wp.int32, ndim=2),
                fail_vals: wp.array(dtype=wp.float64, ndim=2), pid: wp.array(dtype=wp.int32),
                clock: wp.array(dtype=wp.float64, ndim=2)) -> int:
    """Non-finite values, density outside its band, fluid behind a wall face, fluid above the walls
    (bounds = xmin, xmax, zmin, the grid's top). Where exclusion is on (p.excluded_max >= 0) a particle
    out of its density band or above the walls is to be excluded (FLUID_EXCLUDE) instead of failing the
    tank, and counted in ``excluded[tank]``; the one past the cap also fails the tank (FAIL_EXCLUDED, value
    = the cap). A particle above the walls with exclusion off fails in the next sort (outside the grid)."""
    finite = wp.isfinite(x[0]) and wp.isfinite(x[1]) and wp.isfinite(v[0]) and wp.isfinite(v[1]) and wp.isfinite(r)
    outcome = FLUID_OK
    if not finite:
        report_failure(FAIL_NONFINITE, i, r, x, w, fail_info, fail_vals, pid, clock)
    elif r < p.rho_min or r > p.rho_max:
        if p.excluded_max >= 0:
            outcome = FLUID_EXCLUDE
        else:
            report_failure(FAIL_DENSITY, i, r, x, w, fail_info, fail_vals, pid, clock)
    elif x[0] < bounds[0] or x[0] > bounds[1] or x[1] < bounds[2]:
        report_failure(FAIL_WALL, i, r, x, w, fail_info, fail_vals, pid, clock)
    elif x[1] >= bounds[3] and p.excluded_max >= 0:
        outcome = FLUID_EXCLUDE
    if outcome == FLUID_EXCLUDE:
        if wp.atomic_add(excluded, w, 1) >= p.excluded_max:
            report_failure(FAIL_EXCLUDED, i, float(p.excluded_max), x, w, fail_info, fail_vals, pid, clock)
    return outcome


@wp.func
def shifting_displacement(dx: wp.vec2, i: int, v: wp.vec2, dt: float, grad_c: wp.array(dtype=wp.vec2),
                          div_r: wp.array(dtype=float), p: SphParams) -> wp.vec2:
    """Particle shifting (Lind et al. 2012 form): dx + A h |v| dt grad C, away from the free surface
    (div r below the threshold) and only where shifting is on."""
    if p.shift_enabled != 0 and div_r[i] >= p.shift_fs_threshold:
        return dx + grad_c[i] * (p.shift_coef * p.h * wp.length(v) * dt)
    return dx


@wp.kernel
def symplectic_predictor(p: SphParams, clock: wp.array(dtype=wp.float64, ndim=2), kind: wp.array(dtype=wp.int32),
                         pid: wp.array(dtype=wp.int32), world: wp.array(dtype=wp.int32), bodies: BodyPoses,
                         drho_dt: wp.array(dtype=float), accel: wp.array(dtype=wp.vec2), mass: wp.array(dtype=float),
                         pos: wp.array(dtype=wp.vec2d), vel: wp.array(dtype=wp.vec2), rho: wp.array(dtype=float),
                         pos0: wp.array(dtype=wp.vec2d), vel0: wp.array(dtype=wp.vec2), rho0: wp.array(dtype=float),
                         eos: wp.array(dtype=wp.vec4)):
    """Half step: keeps the start-of-step values in *0 arrays, moves to t + dt/2 and writes the
    mid-step EOS values the corrector's force pass reads."""
    i = wp.tid()
    dt = float(clock[world[pid[i]], CLOCK_DT])
    if dt == 0.0:
        return
    half = dt * 0.5
    x = pos[i]
    v = vel[i]
    r = rho[i]
    pos0[i] = x
    vel0[i] = v
    rho0[i] = r
    k = kind[i]
    r_half = float(0.0)
    if k == KIND_FLUID:
        r_half = r + half * drho_dt[i]
        vel[i] = v + half * accel[i]
        pos[i] = wp.vec2d(x[0] + wp.float64(half * v[0]), x[1] + wp.float64(half * v[1]))
    else:
        r_half = wp.max(r + half * drho_dt[i], p.rho0)
        if k == KIND_MOVING or k == KIND_HINGED:
            move_boundary(i, pid, bodies, pos, vel)
    rho[i] = r_half
    eos_values(i, r_half, mass[i], p, eos)


@wp.kernel
def symplectic_corrector(p: SphParams, clock: wp.array(dtype=wp.float64, ndim=2), kind: wp.array(dtype=wp.int32),
                         pid: wp.array(dtype=wp.int32), world: wp.array(dtype=wp.int32),
                         bounds: wp.array(dtype=wp.vec4d), damping: wp.array(dtype=wp.vec2d),
                         bodies: BodyPoses,
                         drho_dt: wp.array(dtype=float), accel: wp.array(dtype=wp.vec2),
                         grad_c: wp.array(dtype=wp.vec2), div_r: wp.array(dtype=float),
                         pos: wp.array(dtype=wp.vec2d), vel: wp.array(dtype=wp.vec2), rho: wp.array(dtype=float),
                         pos0: wp.array(dtype=wp.vec2d), vel0: wp.array(dtype=wp.vec2), rho0: wp.array(dtype=float),
                         mass: wp.array(dtype=float),
                         o_pos: wp.array(dtype=wp.vec2d), o_vel: wp.array(dtype=wp.vec2), o_rho: wp.array(dtype=float),
                         o_pid: wp.array(dtype=wp.int32), o_kind: wp.array(dtype=wp.int32), o_mass: wp.array(dtype=float),
                         excluded: wp.array(dtype=wp.int32), fail_info: wp.array(dtype=wp.int32, ndim=2),
                         fail_vals: wp.array(dtype=wp.float64, ndim=2)):
    """Full step from the start-of-step values with the mid-step rates; shifting; health checks.

    Reads the predictor's buffer and writes the step's result, slot for slot, into the State's
    buffer (o_*), which so takes the order of this step's sort: no second sort, no copy back.
    A tank with dt = 0 is copied unchanged.
    """
    i = wp.tid()
    q = pid[i]
    w = world[q]
    k = kind[i]
    o_pid[i] = q
    o_kind[i] = k
    o_mass[i] = mass[i]
    dt = float(clock[w, CLOCK_DT])
    if dt == 0.0:
        o_pos[i] = pos[i]
        o_vel[i] = vel[i]
        o_rho[i] = rho[i]
        return
    rho_half = rho[i]
    eps = -drho_dt[i] / rho_half * dt
    r = rho0[i] * (2.0 - eps) / (2.0 + eps)
    if k == KIND_FLUID:
        v0 = vel0[i]
        x0 = pos0[i]
        zone = damping[w]
        v = (v0 + accel[i] * dt) * (settling_factor(clock[w, CLOCK_T], dt, p) * damping_factor(x0, dt, zone, p))
        dx = (v + v0) * (0.5 * dt)
        dx = shifting_displacement(dx, i, v, dt, grad_c, div_r, p)
        x = wp.vec2d(x0[0] + wp.float64(dx[0]), x0[1] + wp.float64(dx[1]))
        o_pos[i] = x
        o_vel[i] = v
        o_rho[i] = r
        if check_fluid(i, x, v, r, p, bounds[w], w, excluded, fail_info, fail_vals, pid, clock) == FLUID_EXCLUDE:
            # Frozen where the step started (inside the grid), at rest and at rho0, out of every sum.
            o_kind[i] = KIND_EXCLUDED
            o_pos[i] = x0
            o_vel[i] = wp.vec2(0.0, 0.0)
            o_rho[i] = p.rho0
    else:
        o_rho[i] = wp.max(r, p.rho0)
        if k == KIND_MOVING or k == KIND_HINGED:
            move_boundary(i, pid, bodies, o_pos, o_vel)
        else:
            o_pos[i] = pos[i]
            o_vel[i] = vel[i]


@wp.kernel
def verlet_update(p: SphParams, clock: wp.array(dtype=wp.float64, ndim=2), steps: wp.array(dtype=wp.int32),
                  kind: wp.array(dtype=wp.int32), pid: wp.array(dtype=wp.int32), world: wp.array(dtype=wp.int32),
                  bounds: wp.array(dtype=wp.vec4d), damping: wp.array(dtype=wp.vec2d), bodies: BodyPoses,
                  drho_dt: wp.array(dtype=float), accel: wp.array(dtype=wp.vec2),
                  grad_c: wp.array(dtype=wp.vec2), div_r: wp.array(dtype=float),
                  pos: wp.array(dtype=wp.vec2d), vel: wp.array(dtype=wp.vec2), rho: wp.array(dtype=float),
                  vel_prev: wp.array(dtype=wp.vec2), rho_prev: wp.array(dtype=float), excluded: wp.array(dtype=wp.int32),
                  fail_info: wp.array(dtype=wp.int32, ndim=2), fail_vals: wp.array(dtype=wp.float64, ndim=2)):
    """Verlet (DualSPHysics form): leapfrog from n-1 over the two steps' span (2 dt when they are equal), an
    Euler step every verlet_euler_every. The span is the two actual steps: a step shortened to land on an
    output time and the one after it would otherwise leap over a time they do not cover."""
    i = wp.tid()
    w = world[pid[i]]
    dt = float(clock[w, CLOCK_DT])
    if dt == 0.0:
        return
    dt_prev = float(clock[w, CLOCK_DT_PREV])
    span = dt + dt_prev
    if dt_prev <= 0.0:  # the first step (or a checkpoint that kept no previous step)
        span = 2.0 * dt
    euler = (steps[w] % p.verlet_euler_every) == 0
    k = kind[i]
    v = vel[i]
    r = rho[i]
    r_new = rho_prev[i] + span * drho_dt[i]
    if euler:
        r_new = r + dt * drho_dt[i]
    if k == KIND_FLUID:
        a = accel[i]
        v_new = vel_prev[i] + a * span
        if euler:
            v_new = v + a * dt
        v_new = v_new * (settling_factor(clock[w, CLOCK_T], dt, p) * damping_factor(pos[i], dt, damping[w], p))
        rho_prev[i] = r
        vel_prev[i] = v
        vel[i] = v_new
        x = pos[i]
        dx = v * dt + a * (0.5 * dt * dt)
        dx = shifting_displacement(dx, i, v, dt, grad_c, div_r, p)
        xn = wp.vec2d(x[0] + wp.float64(dx[0]), x[1] + wp.float64(dx[1]))
        pos[i] = xn
        rho[i] = r_new
        if check_fluid(i, xn, v_new, r_new, p, bounds[w], w, excluded, fail_info, fail_vals, pid, clock) == FLUID_EXCLUDE:
            kind[i] = KIND_EXCLUDED  # frozen where the step started, as in symplectic_corrector
            pos[i] = x
            vel[i] = wp.vec2(0.0, 0.0)
            vel_prev[i] = wp.vec2(0.0, 0.0)
            rho[i] = p.rho0
            rho_prev[i] = p.rho0
    else:
        rho_prev[i] = r
        rho[i] = wp.max(r_new, p.rho0)
        if k == KIND_MOVING or k == KIND_HINGED:
            move_boundary(i, pid, bodies, pos, vel)
