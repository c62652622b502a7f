"""What control could add to the best constant damping, in linear theory, at the paper's conditions.

    python benchmarks/control_headroom.py

Prints a Markdown table (agents.linear_theory.control_headroom) for WC1-6 with one rectangular flap
and for the JONSWAP sea of the RL study (WC4's Hm0 and Tp, seed 1).
"""

import sys

from solver.config import load_config
from solver.scene.build import resolve_wave_scene

from agents.linear_theory import control_headroom

CASES = [(f"WC{n}", f"configs/paper/wc{n}.yaml", []) for n in range(1, 7)] + [
    ("WC4 JONSWAP (Hm0 0.147 m, Tp 1.8 s, gamma 3.3, seed 1, 64 components)", "configs/paper/wc4.yaml",
     ["waves.kind=jonswap", "waves.order=1", "waves.seed=1"])]


def main() -> int:
    print("| waves | best constant nu (N m s/rad per m) | its CF | ideal passive gain | any controller's gain |")
    print("|---|---:|---:|---:|---:|")
    for label, path, extra in CASES:
        cfg, scene = resolve_wave_scene(load_config(path, ["flaps.count=1"] + extra))
        r = control_headroom(cfg, scene)
        if r is None:
            print(f"| {label} | submerged flap: no linear bound | | | |")
            continue
        print(f"| {label} | {r['best_constant_damping_n_m_s']:.2f} | {r['capture_factor_best_constant']:.4f} | "
              f"{r['max_gain_ideal_passive_pct']:.3f} % | {r['max_gain_any_controller_pct']:.2f} % |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
