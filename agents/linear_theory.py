"""The linear-theory optimum constant PTO damping of a scene's flap (solver.bodies.flap_theory's potential flow).

For a hinged flap in linear theory, theta = X / (C - omega^2 (I + A) + i omega (B + nu)), so the mean
power P = nu omega^2 |theta|^2 / 2 is largest at nu_opt = sqrt(B^2 + (omega (I + A) - C / omega)^2)
(N m s/rad per m), with I the flap's inertia about the hinge (solver.bodies.flaps.properties), A and B the
added inertia and radiation damping of a thin flap from the hinge to the surface radiating both ways
(solver.bodies.flap_theory.radiation_coefficients, 200 evanescent modes) and C the hydrostatic restoring moment
of buoyancy less weight (solver.bodies.flap_theory.hydrostatics); solver.bodies.flap_theory.linear_response evaluates them.
In an irregular sea the optimum is taken at the peak period (waves.period_s = Tp).
"""

from __future__ import annotations

import math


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
