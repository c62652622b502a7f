"""The linear-theory optimum constant PTO damping of a scene's flap (solver.bodies.flap_theory's potential flow).

For a hinged flap in linear theory, theta = X / (C - omega^2 (I + A) + i omega (B + nu)), so the mean
power P = nu omega^2 |theta|^2 / 2 is largest at nu_opt = sqrt(B^2 + (omega (I + A) - C / omega)^2)
(N m s/rad per m), with I the flap's inertia about the hinge (solver.bodies.flaps.properties), A and B the
added inertia and radiation damping of a thin flap from the hinge to the surface radiating both ways
(solver.bodies.flap_theory.radiation_coefficients, 200 evanescent modes) and C the hydrostatic restoring moment
of buoyancy less weight (solver.bodies.flap_theory.hydrostatics); solver.bodies.flap_theory.linear_response evaluates them.
In an irregular sea the optimum is taken at the peak period (waves.period_s = Tp).

The same theory bounds what any controller can add (``control_headroom``): a flap that radiates
equally both ways absorbs at most half the incident flux, CF <= 0.5, and reaches it only with
complex-conjugate (reactive) control, nu = B with the reactance cancelled. So the best constant
damping's CF, against 0.5, caps the gain of every controller, learned or not, in linear theory; a
damping-only (passive) controller cannot even reach that cap.
"""

from __future__ import annotations

import math

import numpy as np

CAPTURE_FACTOR_BOUND = 0.5  # a symmetric radiator absorbs at most half the incident flux, whatever the control


def linear_optimum(config, scene) -> dict | None:
    """nu_opt and its pieces for the resolved ``config`` (its flaps, depth) in the wave ``scene``
    (height, period); None where the flap is submerged (the radiation model needs it to reach the surface)."""
    from solver.bodies.flap_theory import linear_response
    from solver.bodies.flaps import properties

    f, depth = config.flaps, config.tank.water_depth_m
    r = linear_response(f, depth, scene.height_m, scene.period_s, 1.0)
    if r is None:
        return None
    omega = 2 * math.pi / scene.period_s
    inertia = properties(f).inertia_hinge_kg_m2
    return {"optimal_damping_n_m_s": r["optimal_damping_n_m_s"], "radiation_damping_n_m_s": r["radiation_damping_n_m_s"],
            "added_inertia_kg_m2": r["added_inertia_kg_m2"], "inertia_hinge_kg_m2": inertia,
            "stiffness_n_m_rad": r["stiffness_n_m_rad"], "omega_rad_s": omega,
            "capture_factor_at_optimum": r["capture_factor_at_optimal_damping"],
            "formula": "nu_opt = sqrt(B^2 + (omega (I + A) - C / omega)^2)", "source": r["source"]}


def _component_pieces(config, height_m: float, period_s: float) -> dict:
    """Excitation X, reactance R = C - omega^2 (I + A), radiation damping B and flux of one regular component."""
    from solver.bodies.flap_theory import linear_response
    from solver.bodies.flaps import properties

    r = linear_response(config.flaps, config.tank.water_depth_m, height_m, period_s, 1.0)
    omega = 2 * math.pi / period_s
    inertia = properties(config.flaps).inertia_hinge_kg_m2 + r["added_inertia_kg_m2"]
    return {"omega": omega, "excitation": r["excitation_moment_n_m"], "b": r["radiation_damping_n_m_s"],
            "reactance": r["stiffness_n_m_rad"] - omega**2 * inertia,
            "flux": r["mean_power_w"] / r["capture_factor"]}


def _power(pieces: list[dict], nu: np.ndarray) -> np.ndarray:
    """Mean absorbed power (W/m) of a constant damping nu (array) summed over linear components."""
    nu = np.asarray(nu, dtype=float)
    total = np.zeros_like(nu)
    for c in pieces:
        w = c["omega"]
        total += 0.5 * nu * w**2 * c["excitation"] ** 2 / (c["reactance"] ** 2 + (w * (c["b"] + nu)) ** 2)
    return total


def control_headroom(config, scene) -> dict | None:
    """What control could add, in linear theory, to the best constant damping of ``config``'s flap.

    Regular waves: one component. JONSWAP (waves.kind): the sea's own components
    (solver.flume.wave_theory.jonswap_components), the best constant damping found on a fine log grid,
    and beside it the ideal passive damping that knows each component's frequency (nu_opt per
    component, not realisable causally, an upper estimate for a damping-only controller). The bound
    of any controller is CF = 0.5 (complex-conjugate control). None for a submerged flap.
    """
    from solver.bodies.flap_theory import surface_piercing
    from solver.flume.wave_theory import jonswap_components

    if not surface_piercing(config.flaps, config.tank.water_depth_m):
        return None
    w = config.waves
    if w.kind == "jonswap":
        amps, omegas, _ = jonswap_components(scene.height_m, scene.period_s, w.gamma, w.components, w.seed)
        pieces = [_component_pieces(config, 2 * a, 2 * math.pi / om) for a, om in zip(amps, omegas)]
    else:
        pieces = [_component_pieces(config, scene.height_m, scene.period_s)]
    flux = float(sum(c["flux"] for c in pieces))
    grid = np.geomspace(0.01, 1e4, 4001)  # 0.35 % steps: the power curve is flat at its top
    p = _power(pieces, grid)
    nu_best = float(grid[int(np.argmax(p))])
    cf_const = float(p.max()) / flux
    per_component = float(sum(float(_power([c], np.array([math.hypot(c["b"], c["reactance"] / c["omega"])]))[0])
                        for c in pieces)) / flux
    return {"best_constant_damping_n_m_s": nu_best, "capture_factor_best_constant": cf_const,
            "capture_factor_ideal_passive": per_component, "capture_factor_bound": CAPTURE_FACTOR_BOUND,
            "max_gain_any_controller_pct": 100 * (CAPTURE_FACTOR_BOUND / cf_const - 1),
            "max_gain_ideal_passive_pct": 100 * (per_component / cf_const - 1),
            "components": len(pieces),
            "note": "linear potential flow: CF <= 0.5 for a flap radiating both ways, reached only by "
                    "reactive (complex-conjugate) control; SPH adds viscous and nonlinear losses"}


def headroom_line(headroom: dict | None) -> str:
    """One line for a command's output: the gain linear theory leaves to control (or why it gives none)."""
    if headroom is None:
        return "linear theory: no bound (submerged flap)"
    return (f"linear theory: best constant CF {headroom['capture_factor_best_constant']:.3f} of the bound 0.5, so any "
            f"controller can add at most {headroom['max_gain_any_controller_pct']:.1f} % (ideal passive: "
            f"{headroom['max_gain_ideal_passive_pct']:.2f} %)")
