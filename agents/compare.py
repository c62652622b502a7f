"""``owsc compare``: several controllers on identical starts in ONE batched episode, their energy gains
over each other, and one chart of energy against time for all of them.

    owsc compare CONFIG --policy SPEC [--policy SPEC ...] [--phases K ...] [--count N] [--centre NU]
                 [--factors F ...] [--set K=V ...] [--agent-config FILE] [env flags] [--device cpu|cuda] [--out DIR]

SPEC: ``best-constant`` (the search of owsc search: ``--count`` log-spaced dampings, its best one
counts), ``linear-optimum`` (the constant nu_opt of linear theory, agents.linear_theory),
``best-switched`` (SwitchedDamping on the ``--centre`` x ``--factors`` grid, default centre the linear
optimum; its best counts), ``constant:NU``, ``switched:NU_OUT:NU_BACK``, or a run folder of owsc train
(``model:DIR`` or DIR; its env arguments and overrides then define the env, ``--set`` is added after
them, e.g. ``--set waves.height_over_dp=15`` to check a controller at the sweep's resolution). Every
candidate runs from each warm phase of ``--phases`` (default all): same waves, same window (the whole
wave periods that end the episode), same number of periods.

Writes ``summary.json`` (per policy: mean power, CF, energy over the window, per phase; the gain in
percent of every policy over every other; every search candidate; the linear optimum; the env),
``timeseries.csv`` (per policy and phase: damping, angle, rate, energy against time) and, with
matplotlib, ``energy.png`` (energy over time, mean over phases, all policies on one chart) and
``controllers.png`` (damping beside angle and rate against time, first phase). Exit 1 if a tank
diverged, 2 bad input.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

from . import env_args, search
from .device_arg import check_device

SEARCH_SPECS = ("best-constant", "best-switched")


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="owsc compare", description=__doc__.split("\n\n")[0])
    env_args.add_arguments(p)
    p.add_argument("--policy", dest="policies", action="append", required=True, metavar="SPEC",
                   help="best-constant | linear-optimum | best-switched | constant:NU | switched:NU_OUT:NU_BACK | [model:]RUN_DIR")
    p.add_argument("--phases", type=int, nargs="+", default=None, help="warm phases to start from (default all)")
    p.add_argument("--count", type=int, default=32, help="best-constant: dampings to try (default 32)")
    p.add_argument("--centre", type=float, default=None, help="best-switched: centre damping (default linear optimum)")
    p.add_argument("--factors", type=float, nargs="+", default=list(search.DEFAULT_FACTORS),
                   help=f"best-switched: factors of the centre (default {search.DEFAULT_FACTORS})")
    return p


def _damping(spec: str, name: str, text: str) -> float:
    """The damping ``name`` of a spec: a finite number >= 0 (N m s/rad per m); ValueError naming the spec."""
    try:
        nu = float(text)
    except ValueError:
        raise ValueError(f"{spec!r}: {name} must be a damping (a number, N m s/rad per m), got {text!r}") from None
    if not (math.isfinite(nu) and nu >= 0):
        raise ValueError(f"{spec!r}: {name} must be a finite damping >= 0 (N m s/rad per m), got {text}")
    return nu


def parse_spec(spec: str):
    """(kind, value): kind in best-constant, best-switched, linear-optimum, constant, switched, model.
    ValueError naming the spec where it is none of them or a damping in it is not a finite number >= 0
    (whether it lies in the env's range is checked once the env arguments are known: check_specs)."""
    if spec in SEARCH_SPECS or spec == "linear-optimum":
        return spec, None
    head, _, rest = spec.partition(":")
    if head == "constant":
        if not rest or ":" in rest:
            raise ValueError(f"{spec!r}: expected constant:NU (one damping, N m s/rad per m)")
        return "constant", _damping(spec, "NU", rest)
    if head == "switched":
        if rest.count(":") != 1:
            raise ValueError(f"{spec!r}: expected switched:NU_OUT:NU_BACK (two dampings, N m s/rad per m)")
        out, back = rest.split(":")
        return "switched", (_damping(spec, "NU_OUT", out), _damping(spec, "NU_BACK", back))
    path = rest if head == "model" else spec
    if not Path(path).is_dir():
        raise ValueError(f"{spec!r} is no policy spec and no run folder")
    return "model", path


def check_specs(parser, specs, kinds, spec: dict, args) -> None:
    """``parser.error`` naming ``--policy`` and the spec whose damping lies outside the env's range, and
    ``--centre`` where best-switched's grid would clip to one end of it (before the env is built)."""
    from .env_args import damping_range

    lo, hi = damping_range(spec)
    for text, (kind, value) in zip(specs, kinds):
        names = {"constant": ("NU",), "switched": ("NU_OUT", "NU_BACK")}.get(kind, ())
        values = (value,) if kind == "constant" else (value if kind == "switched" else ())
        for name, nu in zip(names, values):
            if not lo * (1 - 1e-12) <= nu <= hi * (1 + 1e-12):
                parser.error(f"argument --policy: {text!r}: {name} = {nu:g} lies outside the env's damping range "
                             f"[{lo:g}, {hi:g}] N m s/rad per m (--nu-min, --nu-max)")
        if kind == "best-switched" and args.centre is not None:
            problem = search.centre_problem(args.centre, args.factors, lo, hi)
            if problem:
                parser.error(f"argument --centre: {problem}")


def candidates_for(kind, value, venv, args, lin, models) -> list[search.Candidate]:
    dm = venv.damping_map
    if kind == "best-constant":
        return search.constant_grid(dm.nu_min, dm.nu_max, args.count)
    if kind == "best-switched":
        centre = args.centre if args.centre is not None else (lin or {}).get("optimal_damping_n_m_s")
        if centre is None:
            raise ValueError("best-switched needs --centre where linear theory gives no optimum (a submerged flap)")
        return search.switched_grid(centre, args.factors, dm.nu_min, dm.nu_max)
    if kind == "linear-optimum":
        if lin is None:
            raise ValueError("linear-optimum: linear theory gives no optimum for a submerged flap")
        return [search.constant(lin["optimal_damping_n_m_s"], "linear optimum")]
    if kind == "constant":
        return [search.constant(value)]
    if kind == "switched":
        return [search.switched(*value)]
    model = models[value]
    model.check_env(venv)
    return [search.Candidate(f"model {value}", "model", {"path": str(model.path)}, lambda env: model)]


def group_size(kind, args) -> int:
    return {"best-constant": args.count, "best-switched": len(args.factors) ** 2}.get(kind, 1)


def gains_pct(power: dict) -> dict:
    """gains[a][b] = 100 (P_a / P_b - 1): the energy policy a absorbs over the window beyond policy b's."""
    return {a: {b: 100.0 * (pa / pb - 1.0) for b, pb in power.items() if b != a and pb > 0 and math.isfinite(pb)}
            for a, pa in power.items()}


def plot_energy(t_s, curves: dict):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    for label, e in curves.items():
        ax.plot(t_s, e, label=label)
    ax.set_xlabel("time since the warm start (s)")
    ax.set_ylabel("absorbed energy, mean over phases (J/m)")
    ax.legend(fontsize=7)
    return fig


def plot_controllers(t_s, series: dict):
    """series[label] = (damping, angle, rate) arrays over t_s (flap 0, first phase)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7, 7))
    for label, (nu, angle, rate) in series.items():
        axes[0].step(t_s, nu, where="pre", label=label)
        axes[1].plot(t_s, angle, label=label)
        axes[2].plot(t_s, rate, label=label)
    for ax, name in zip(axes, ("damping (N m s/rad per m)", "angle (rad)", "rate (rad/s)")):
        ax.set_ylabel(name)
    axes[-1].set_xlabel("time since the warm start (s)")
    axes[0].legend(fontsize=7)
    return fig


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    # Everything the arguments alone decide is checked before the env is built or --out is made.
    try:
        kinds = [parse_spec(s) for s in args.policies]
    except ValueError as e:
        parser.error(f"argument --policy: {e}")
    search.check_grid_arguments(args, parser)  # --count, --factors, --centre: as owsc search
    env_args.check_flags(args, parser)
    check_device(args, parser)
    env_args.check_new_out(parser, args.out)
    from solver.running import output

    from solver.running.warp_log import set_warp_log_level

    from .linear_theory import control_headroom, headroom_line, linear_optimum
    from .policies import SB3Policy

    set_warp_log_level()  # no module-load chatter unless $OWSC_WARP_LOG=info
    try:
        models = {v: SB3Policy(v) for k, v in kinds if k == "model"}
    except FileNotFoundError as e:
        parser.error(f"argument --policy: {e}")
    model_env = next(iter(models.values())).env_spec if models else None
    try:
        spec = env_args.resolve(args, model_env)
    except (OSError, ValueError) as e:
        parser.error(f"argument --agent-config: {e}")
    phases = env_args.check_phases(parser, args.phases, spec)
    check_specs(parser, args.policies, kinds, spec, args)
    sizes = [group_size(k, args) for k, _ in kinds]
    venv, notes = env_args.make_vector_env_or_exit(parser, spec, sum(sizes) * len(phases), args.device, args.cache_dir)
    lin = linear_optimum(venv.sim.config, venv.tanks.scene)
    headroom = control_headroom(venv.sim.config, venv.tanks.scene)
    try:
        groups = [candidates_for(k, v, venv, args, lin, models) for k, v in kinds]
        out, top = output.prepare_run_dir(args.out, Path(args.config).stem, root="runs/compare")
    except ValueError as e:
        parser.error(f"argument --policy: {e}")
    except FileExistsError as e:
        parser.error(f"argument --out: {e}")
    flat = [c for g in groups for c in g]
    wall0 = time.perf_counter()
    try:
        scores = search.run_candidates(venv, flat, phases)
    except ValueError as e:
        output.discard_run_dir(out, top)  # nothing ran: no empty --out left to refuse the corrected command
        parser.error(f"argument --policy: {e}")
    wall = time.perf_counter() - wall0
    flux = venv.tanks.flux_w_m
    rows = search.score_table(flat, scores, flux)
    ep, n_ph = scores.episode, len(phases)
    w0, w1 = scores.window_s
    policies, searches, power = [], {}, {}
    energy_curves, controller_series, ts_rows = {}, {}, []
    start = 0
    for spec_text, group in zip(args.policies, groups):
        g_rows = rows[start:start + len(group)]
        chosen = search.best(g_rows) if len(group) > 1 else g_rows[0]
        if len(group) > 1:
            searches[spec_text] = g_rows
        c = start + (g_rows.index(chosen) if chosen is not None else 0)
        start += len(group)
        label = spec_text if len(group) == 1 else f"{spec_text} ({chosen['label'] if chosen else '-'})"
        power[spec_text] = chosen["mean_power_w"] if chosen else math.nan
        policies.append({"spec": spec_text, "label": label, **(chosen or {}),
                         "energy_window_j": power[spec_text] * (w1 - w0)})
        tanks = np.arange(c * n_ph, (c + 1) * n_ph)
        energy_curves[label] = ep.energy_j[:, tanks].sum(axis=2).mean(axis=1)
        controller_series[label] = (ep.damping[:, tanks[0], 0], ep.angle_rad[:, tanks[0], 0], ep.rate_rad_s[:, tanks[0], 0])
        for p, tank in zip(phases, tanks):
            for k, t in enumerate(ep.t_s):
                row = {"policy": spec_text, "phase": p, "t_s": float(t)}
                for f in range(ep.energy_j.shape[2]):
                    row.update({f"damping_{f}": float(ep.damping[k, tank, f]), f"angle_{f}_rad": float(ep.angle_rad[k, tank, f]),
                                f"rate_{f}_rad_s": float(ep.rate_rad_s[k, tank, f]), f"energy_{f}_j": float(ep.energy_j[k, tank, f])})
                ts_rows.append(row)
    gains = gains_pct(power)
    summary = {"policies": policies, "gains_pct": gains, "searches": searches, "linear_optimum": lin, "control_headroom": headroom,
               "phases": phases, "power_window_s": scores.window_s, "periods_in_window": (w1 - w0) / venv.tanks.scene.period_s,
               "incident_energy_flux_w_m": flux, "tanks": venv.num_envs, "wall_time_s": wall, "warnings": notes,
               "env": spec, "device": venv.sim.device_name, "config": venv.sim.config.to_dict()}
    output.write_json(out / "summary.json", summary)
    output.write_csv(out / "timeseries.csv", ts_rows)
    try:
        output.write_png(out / "energy.png", plot_energy(ep.t_s, energy_curves))
        output.write_png(out / "controllers.png", plot_controllers(ep.t_s, controller_series))
    except ImportError:  # matplotlib missing: the figures are optional
        pass
    print(f"window {w0:.3g}-{w1:.3g} s ({summary['periods_in_window']:.3g} periods), {n_ph} phases, "
          f"{venv.num_envs} tanks, {wall:.1f} s")
    for pol in policies:
        g = " ".join(f"{gains[pol['spec']][b]:+.1f}% vs {b}" for b in gains[pol["spec"]])
        print(f"{pol['label']:>40}  P {pol.get('mean_power_w', math.nan):.5g} W/m  CF {pol.get('capture_factor', math.nan):.4f}  {g}")
    print(headroom_line(headroom))
    print(f"wrote {out}")
    return 1 if scores.diverged.any() else 0


if __name__ == "__main__":
    sys.exit(main())
