"""Fluid torque on a held, turned flap in still water against hydrostatics (CPU, ~40 s).

The tiny scene's flap (R = 0.06 m, l = 0.14 m, hinge 0.05 m, d = 0.2 m: fully submerged) starts
turned by +/-0.1 rad and is held by a PTO of 1e4 N m s/rad (it moves < 1e-4 rad in 1 s). The
buoyancy of the section then turns it back with tau = -rho g A s_b sin(theta0) = -0.576 N m/m
(A, s_b from solver.bodies.flap_theory.hydrostatics). Measured when written, at dp = 0.02 m: -0.656 N m/m
(+14 %, std 0.03 over 0.4-1 s), exactly antisymmetric in theta0; at dp = 0.01 m (not in the
suite, 4x the cost) -0.451 N m/m (-22 %, std 0.29: the start's pressure waves ring longer at
finer dp). With the hinge seal (default since) at dp = 0.02 m: -0.682 N m/m (+18 %); counting the
seal's particles in the torque gave +30 % and fails this test. Tolerance: 25 %, sign, antisymmetry 1 %.
"""

import csv
import math

import numpy as np
import pytest

from solver.bodies import flap_theory
from solver.config import load_config
from solver.running.runner import run_case

CFG = ["case=free_decay", "tank.length_m=3.2", "tank.height_m=0.4", "tank.water_depth_m=0.2", "sph.dp=0.02",
       "sph.alpha_visc=0.003", "flaps.count=1", "flaps.x_m=[1.6]", "flaps.hinge_height_m=0.05", "flaps.length_m=0.14",
       "flaps.thickness_m=0.06", "flaps.inertia_hinge_kg_m2=0.004", "flaps.inertia_centre_kg_m2=0.0015",
       "pto.damping=1e4", "run.duration_s=1.0", "run.output_interval_s=0.01", "run.progress=false"]


def held_torque(tmp_path, theta0):
    out = tmp_path / f"theta{theta0:+.2f}"
    cfg = load_config(None, CFG + [f"flaps.initial_angle_rad={theta0}"])
    s = run_case(cfg, out, device="cpu")
    assert not s["diverged"]
    with open(out / "timeseries.csv") as fh:
        rows = list(csv.DictReader(fh))
    t = np.array([float(r["t_s"]) for r in rows])
    tau = np.array([float(r["torque_0_n_m"]) for r in rows])
    theta = np.array([float(r["theta_0_rad"]) for r in rows])
    assert np.max(np.abs(theta - theta0)) < 1e-3  # held
    return float(tau[t > 0.4].mean()), cfg


def test_held_flap_feels_the_buoyancy_moment(tmp_path):
    up, cfg = held_torque(tmp_path, 0.1)
    down, _ = held_torque(tmp_path, -0.1)
    hs = flap_theory.hydrostatics(cfg.flaps, 0.2)
    expected = -1000 * 9.81 * hs["submerged_area_m2"] * hs["buoyancy_centre_m"] * math.sin(0.1)
    assert up < 0 < down  # restoring
    assert up == pytest.approx(expected, rel=0.25)
    assert down == pytest.approx(-up, rel=0.01)
