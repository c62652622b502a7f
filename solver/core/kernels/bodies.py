"""Hinged rigid bodies (OWSC flaps): fluid torque about the hinge and the hinge equation of motion.

I_h dOmega/dt = tau_fluid + tau_gravity - nu_pto Omega, one rotational degree of freedom per body,
angle positive when the top tips towards +x. The PTO term is taken implicitly (backward Euler in
Omega), so any damping, however large, only slows the flap: Omega = (I Omega0 + dt tau) / (I + nu dt).
The absorbed energy adds the PTO torque times the rotation of each step, nu Omega1 (Omega0 + Omega1)/2 dt.
"""

import warp as wp

from ..constants import CLOCK_DT, KIND_HINGED, MOTION_HINGED
from .common import SphParams

STAGE_PREDICT, STAGE_CORRECT, STAGE_EULER = 0, 1, 2


@wp.kernel
def hinge_torque_terms(kind: wp.array(dtype=wp.int32), pid: wp.array(dtype=wp.int32), body_of: wp.array(dtype=wp.int32),
                       pos: wp.array(dtype=wp.vec2d), accel: wp.array(dtype=wp.vec2), mass: wp.array(dtype=float),
                       ref_pos: wp.array(dtype=wp.vec2d), body_pivot: wp.array(dtype=wp.vec2d),
                       terms: wp.array(dtype=float)):
    """terms[particle id] = (r x m a) about the hinge, in the angle's sense (r_z F_x - r_x F_z), N m per m.

    Written by particle id, not summed here: :func:`body_fluid_torque` adds them in a fixed order, so
    the torque (and every later step) is the same bit for bit from run to run, on a GPU too.
    Particles below the hinge in the body frame are the hinge seal (solver.bodies.flaps): a disc round the
    hinge inside the base, on which pressure acts through the hinge. The kernel's forces on them are
    not radial (they come from fluid beside the base, within the kernel's reach), so their term stays 0.
    """
    i = wp.tid()
    if kind[i] != KIND_HINGED:
        return
    q = pid[i]
    piv = body_pivot[body_of[q]]
    if ref_pos[q][1] < piv[1]:
        return
    x = pos[i]
    rx = float(x[0] - piv[0])
    rz = float(x[1] - piv[1])
    f = accel[i] * mass[i]
    terms[q] = rz * f[0] - rx * f[1]


@wp.func
def body_fluid_torque(b: int, body_particles: wp.array(dtype=wp.vec2i), terms: wp.array(dtype=float)) -> float:
    """The fluid torque on body b: its particles' terms summed in id order (float64 accumulation)."""
    r = body_particles[b]
    s = wp.float64(0.0)
    for q in range(r[0], r[1]):
        s += wp.float64(terms[q])
    return float(s)


@wp.func
def gravity_torque(angle: float, mass: float, cg: wp.vec2, p: SphParams) -> float:
    """Torque of the body's weight about the hinge; cg is (across, above the hinge) in the body frame."""
    ca = wp.cos(angle)
    sa = wp.sin(angle)
    rx = cg[0] * ca + cg[1] * sa
    rz = -cg[0] * sa + cg[1] * ca
    return mass * (rz * p.gravity[0] - rx * p.gravity[1])


@wp.kernel
def hinge_update(p: SphParams, clock: wp.array(dtype=wp.float64, ndim=2), bodies_per_tank: int, stage: int,
                 motion_kind: wp.array(dtype=wp.int32),
                 inertia: wp.array(dtype=float), body_mass: wp.array(dtype=float), cg: wp.array(dtype=wp.vec2),
                 angle_limit: wp.array(dtype=float), pto_damping: wp.array(dtype=float),
                 body_particles: wp.array(dtype=wp.vec2i), terms: wp.array(dtype=float), body_angle: wp.array(dtype=wp.float64),
                 body_omega: wp.array(dtype=float), angle0: wp.array(dtype=wp.float64),
                 omega0: wp.array(dtype=float), fluid_torque: wp.array(dtype=float),
                 energy: wp.array(dtype=wp.float64)):
    """Symplectic predictor (stage 0: to t + dt/2), corrector (stage 1: to t + dt), or one Euler step (2),
    under the fluid torque summed from ``terms`` (:func:`hinge_torque_terms`) and gravity.

    A tank with dt = 0 (arrived at its end time, or failed) is left as it is: its fluid torque stays
    the one of its last real step.
    """
    b = wp.tid()
    if motion_kind[b] != MOTION_HINGED:
        return
    dt = float(clock[b / bodies_per_tank, CLOCK_DT])
    if dt == 0.0:
        return
    I = inertia[b]
    nu = pto_damping[b]
    if stage == STAGE_PREDICT or stage == STAGE_EULER:
        angle0[b] = body_angle[b]
        omega0[b] = body_omega[b]
    th0 = angle0[b]
    om0 = omega0[b]
    tau_fluid = body_fluid_torque(b, body_particles, terms)
    tau = tau_fluid + gravity_torque(float(body_angle[b]), body_mass[b], cg[b], p)
    h = dt
    if stage == STAGE_PREDICT:
        h = 0.5 * dt
    om = (I * om0 + h * tau) / (I + nu * h)
    th = th0 + wp.float64(h * om0)
    if stage == STAGE_CORRECT:
        th = th0 + wp.float64(0.5 * dt * (om0 + om))
    elif stage == STAGE_EULER:
        th = th0 + wp.float64(dt * om)
    lim = angle_limit[b]
    if lim > 0.0:
        if th > wp.float64(lim):
            th = wp.float64(lim)
            om = wp.min(om, 0.0)
        elif th < wp.float64(-lim):
            th = wp.float64(-lim)
            om = wp.max(om, 0.0)
    body_angle[b] = th
    body_omega[b] = om
    if stage != STAGE_PREDICT:
        fluid_torque[b] = tau_fluid
        mean_rate = om
        if stage == STAGE_CORRECT:
            mean_rate = 0.5 * (om0 + om)
        energy[b] = energy[b] + wp.float64(nu * om * mean_rate * dt)
