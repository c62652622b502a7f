"""Hinge equation of motion with prescribed torques (CPU): I dOmega/dt = tau + tau_g - nu Omega."""

import math

import numpy as np
import pytest
import warp as wp

from solver.core.kernels import bodies as kb
from solver.core.kernels.common import SphParams


def integrate(torque_of_t, inertia, nu, dt, t_end, mass=0.0, cg=(0.0, 0.0), limit=0.0, g=9.81, stages="symplectic"):
    """Drive the hinge kernel as the step does; returns times, angles, rates, final energy."""
    dev = "cpu"
    p = SphParams()
    p.gravity = wp.vec2(0.0, -g)
    clock = wp.array([[0.0, dt, 0.0]], wp.float64, device=dev)  # one tank: [t, dt, t_end]
    arrays = dict(
        motion_kind=wp.array([3], wp.int32, device=dev), inertia=wp.array([inertia], float, device=dev),
        mass=wp.array([mass], float, device=dev), cg=wp.array([cg], wp.vec2, device=dev),
        limit=wp.array([limit], float, device=dev), pto=wp.array([nu], float, device=dev))
    torque = wp.zeros(1, float, device=dev)  # one body of one particle: its torque term is the torque
    body_particles = wp.array([wp.vec2i(0, 1)], wp.vec2i, device=dev)
    angle, omega = wp.zeros(1, wp.float64, device=dev), wp.zeros(1, float, device=dev)
    angle0, omega0 = wp.zeros(1, wp.float64, device=dev), wp.zeros(1, float, device=dev)
    fluid_torque, energy = wp.zeros(1, float, device=dev), wp.zeros(1, wp.float64, device=dev)

    def launch(stage):
        wp.launch(kb.hinge_update, 1, inputs=[p, clock, 1, stage, arrays["motion_kind"], arrays["inertia"], arrays["mass"],
                                               arrays["cg"], arrays["limit"], arrays["pto"], body_particles, torque, angle, omega,
                                               angle0, omega0, fluid_torque, energy], device=dev)

    ts, th, om = [0.0], [0.0], [0.0]
    n = int(round(t_end / dt))
    for i in range(n):
        t = i * dt
        if stages == "symplectic":
            torque.assign([torque_of_t(t)])
            launch(kb.STAGE_PREDICT)
            torque.assign([torque_of_t(t + 0.5 * dt)])
            launch(kb.STAGE_CORRECT)
        else:
            torque.assign([torque_of_t(t)])
            launch(kb.STAGE_EULER)
        ts.append(t + dt)
        th.append(float(angle.numpy()[0]))
        om.append(float(omega.numpy()[0]))
    return np.array(ts), np.array(th), np.array(om), float(energy.numpy()[0])


def test_constant_torque_against_the_exact_spin_up():
    # Omega(t) = tau/nu (1 - exp(-nu t / I)). The implicit damping is first order in nu dt / I
    # (0.02 here; ~1e-3 in SPH runs, where the added inertia dominates I): error < 0.5 %, halving with dt.
    I, nu, tau = 0.1, 2.0, 0.5
    errors = []
    for dt in (1e-3, 5e-4):
        t, th, om, _ = integrate(lambda t: tau, I, nu, dt, 0.3)
        exact = tau / nu * (1 - np.exp(-nu * t / I))
        exact_th = tau / nu * (t - I / nu * (1 - np.exp(-nu * t / I)))
        errors.append(np.max(np.abs(om - exact)) / (tau / nu))
        assert np.max(np.abs(th - exact_th)) < 5e-3 * np.max(exact_th)
    assert errors[0] < 5e-3
    assert errors[0] / errors[1] == pytest.approx(2.0, rel=0.1)


def test_very_large_damping_stays_stable():
    # nu dt / I = 100: an explicit damping term would blow up; the implicit one settles on tau / nu.
    I, nu, tau, dt = 0.1, 1e4, 5.0, 1e-3
    for stages in ("symplectic", "euler"):
        t, th, om, _ = integrate(lambda t: tau, I, nu, dt, 0.05, stages=stages)
        assert np.all(np.isfinite(om)) and np.all(om >= -1e-9)
        assert np.max(om) <= tau / nu * (1 + 1e-4)
        assert om[-1] == pytest.approx(tau / nu, rel=1e-4)


def test_absorbed_energy_is_the_integral_of_nu_omega_squared():
    I, nu = 0.05, 10.0
    w = 2 * math.pi / 1.8
    t, th, om, energy = integrate(lambda t: 3.0 * math.sin(w * t), I, nu, 5e-4, 3.6)
    assert energy == pytest.approx(np.trapezoid(nu * om**2, t), rel=2e-3)
    assert energy > 0


def test_pendulum_period_from_gravity_torque():
    # Centre of mass below the hinge: small oscillations with T = 2 pi sqrt(I / (m g l)).
    I, m, l = 0.02, 1.5, 0.1
    t, th, om, _ = integrate(lambda t: 0.0 if t > 0.01 else 0.5, I, 0.0, 2e-4, 2.0, mass=m, cg=(0.0, -l))
    ups = t[1:][(om[:-1] < 0) & (om[1:] >= 0)]
    period = np.mean(np.diff(ups))
    assert period == pytest.approx(2 * math.pi * math.sqrt(I / (m * 9.81 * l)), rel=5e-3)


def test_end_stops_hold_the_angle():
    t, th, om, _ = integrate(lambda t: 2.0, 0.05, 0.0, 1e-3, 0.5, limit=0.2)
    assert np.max(th) <= 0.2 + 1e-7  # the limit is held in float32
    assert th[-1] == pytest.approx(0.2) and om[-1] == 0.0
