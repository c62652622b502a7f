"""``owsc search``: the best constant damping, or the best switched controller, of a scene, all
candidates as the tanks of ONE OWSCVectorEnv, so the whole search is one batched episode.

    owsc search CONFIG [--controller constant|switched] [--count N] [--centre NU] [--factors F ...]
                [--phases K ...] [--set K=V ...] [--agent-config FILE] [env flags] [--device cpu|cuda] [--out DIR]
                [--checkpoint-every-s S]

constant: ``--count`` dampings log-spaced over the env's [nu_min, nu_max]. switched: SwitchedDamping
(nu_out, nu_back) on the grid ``--centre`` x ``--factors`` squared (default centre: the linear-theory
optimum, agents.linear_theory), its diagonal being constant dampings. Every candidate runs from each
warm phase of ``--phases`` (default all) on identical starts; its score is the mean PTO power over the
whole wave periods that end the episode (as owsc evaluate; the whole episode if shorter than a
period), summed over flaps, averaged over phases.
Writes ``search.json`` (every candidate, the best, the linear optimum, the window, the env) and, with
matplotlib, ``search.png`` (power against damping). Exit 1 if a candidate diverged, 2 bad input.

Resumable (constant candidates): the batched episode is checkpointed to ``DIR/checkpoint.npz`` every
``--checkpoint-every-s`` of wall time (default 120; agents.rollout_checkpoint), and SIGTERM or SIGINT
stops the search at the end of the control interval it is on, after a checkpoint (exit 128 + the
signal's number). The same command with ``--out DIR`` then resumes it, and ends with the search.json an
uninterrupted search writes (bit for bit on the CPU, but for the wall time); ``DIR/search_args.json``
holds the arguments a resume must match. Switched candidates keep state and are not checkpointed: a
stopped switched search starts again from its warm start.
"""

from __future__ import annotations

import argparse
import json
import math
import shlex
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import env_args, resumable
from .device_arg import check_device

DEFAULT_FACTORS = (0.25, 0.5, 1.0, 2.0, 4.0)


@dataclass
class Candidate:
    """A controller to try: ``make(env)`` builds its policy for the batch env."""

    label: str
    kind: str  # constant | switched | model
    params: dict
    make: object = field(repr=False)


def constant(nu: float, label: str | None = None) -> Candidate:
    from .policies import ConstantDamping

    return Candidate(label or f"constant {nu:.4g}", "constant", {"damping": float(nu)},
                     lambda env: ConstantDamping(nu, env))


def switched(nu_out: float, nu_back: float, label: str | None = None) -> Candidate:
    from .controllers import SwitchedDamping

    return Candidate(label or f"switched {nu_out:.4g}/{nu_back:.4g}", "switched",
                     {"nu_out": float(nu_out), "nu_back": float(nu_back)},
                     lambda env: SwitchedDamping.for_env(env, nu_out, nu_back))


def constant_grid(nu_min: float, nu_max: float, count: int) -> list[Candidate]:
    return [constant(nu) for nu in np.geomspace(nu_min, nu_max, count)]


def centre_problem(centre: float, factors, nu_min: float | None = None, nu_max: float | None = None) -> str | None:
    """What is wrong with the centre damping of a switched grid (the text after ``--centre``), or None: it
    must be finite and > 0, and with the env's range given, not so far out that every candidate clips
    to one end of [nu_min, nu_max] (the grid would then be one constant damping)."""
    if not (math.isfinite(centre) and centre > 0):
        return f"must be a finite damping > 0 (N m s/rad per m), got {centre}"
    if nu_min is not None and nu_max is not None:
        lo, hi = centre * min(factors), centre * max(factors)
        if hi <= nu_min:
            return (f"{centre:g} x --factors spans {lo:.4g} to {hi:.4g}, all at or below the env's nu_min = {nu_min:g}: "
                    "every candidate would be that one damping (--nu-min, --nu-max)")
        if lo >= nu_max:
            return (f"{centre:g} x --factors spans {lo:.4g} to {hi:.4g}, all at or above the env's nu_max = {nu_max:g}: "
                    "every candidate would be that one damping (--nu-min, --nu-max)")
    return None


def check_grid_arguments(args, parser) -> None:
    """``parser.error`` for a bad ``--count``, ``--factors`` or ``--centre`` (owsc search and owsc compare)."""
    if args.count < 2:  # a log-spaced grid needs both ends
        parser.error(f"argument --count: must be >= 2, got {args.count}")
    if any(not (math.isfinite(f) and f > 0) for f in args.factors):
        parser.error(f"argument --factors: must be finite and > 0, got {args.factors}")
    if args.centre is not None:
        problem = centre_problem(args.centre, args.factors)
        if problem:
            parser.error(f"argument --centre: {problem}")


def switched_grid(centre: float, factors, nu_min: float, nu_max: float) -> list[Candidate]:
    """(centre f_out, centre f_back) for every pair of factors (len(factors)^2), clipped to [nu_min, nu_max]."""
    clip = lambda nu: float(np.clip(nu, nu_min, nu_max))  # noqa: E731
    return [switched(clip(centre * a), clip(centre * b)) for a in factors for b in factors]


@dataclass
class Scores:
    """Per candidate: mean power (W/m, summed over flaps, mean over phases), per phase, the episode."""

    power_w: np.ndarray  # (candidates,)
    power_per_phase_w: np.ndarray  # (candidates, phases)
    diverged: np.ndarray  # (candidates,) bool
    window_s: list
    episode: object  # rollout.BatchEpisode, tanks ordered candidate-major (tank = c * phases + p)


def run_candidates(venv, candidates: list[Candidate], phases, checkpoint=None) -> Scores:
    """One batched episode: tank c * len(phases) + p runs candidate c from warm phase phases[p]
    (resumed from and saved to ``checkpoint``, agents.rollout.run_batch's)."""
    from .policies import TankGroups
    from .rollout import run_batch, window_power

    phases = list(phases)
    groups = TankGroups([(c.make(venv), len(phases)) for c in candidates])
    ep = run_batch(venv, groups, np.tile(phases, len(candidates)), checkpoint)
    power, window = window_power(ep, venv.unwrapped.tanks.scene.period_s)
    per_phase = power.sum(axis=1).reshape(len(candidates), len(phases))
    diverged = ep.diverged.reshape(len(candidates), len(phases)).any(axis=1)
    return Scores(np.where(diverged, np.nan, per_phase.mean(axis=1)), per_phase, diverged, window, ep)


def score_table(candidates: list[Candidate], scores: Scores, flux_w_m: float) -> list[dict]:
    return [{"label": c.label, "kind": c.kind, **c.params, "mean_power_w": float(p),
             "capture_factor": float(p / flux_w_m), "power_per_phase_w": pp.tolist(), "diverged": bool(d)}
            for c, p, pp, d in zip(candidates, scores.power_w, scores.power_per_phase_w, scores.diverged)]


def best(rows: list[dict]) -> dict | None:
    ok = [r for r in rows if not r["diverged"] and math.isfinite(r["mean_power_w"])]
    return max(ok, key=lambda r: r["mean_power_w"]) if ok else None


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="owsc search", description=__doc__.split("\n\n")[0])
    env_args.add_arguments(p)
    p.add_argument("--controller", choices=("constant", "switched"), default="constant")
    p.add_argument("--count", type=int, default=32, help="constant: dampings to try (default 32)")
    p.add_argument("--centre", type=float, default=None, help="switched: centre damping (default: linear optimum)")
    p.add_argument("--factors", type=float, nargs="+", default=list(DEFAULT_FACTORS),
                   help=f"switched: factors of the centre for nu_out and nu_back (default {DEFAULT_FACTORS})")
    p.add_argument("--phases", type=int, nargs="+", default=None, help="warm phases to start from (default all)")
    p.add_argument("--checkpoint-every-s", type=float, default=120.0,
                   help="constant: checkpoint the episode this often (s of wall time, default 120; 0: every control "
                        "interval); the same command with --out DIR resumes a stopped search")
    return p


ARGS = "search_args.json"
NOT_MATCHED = ("out", "checkpoint_every_s")  # what a resume may change


def search_arguments(args) -> dict:
    """The arguments a resume must repeat."""
    return resumable.arguments(args, NOT_MATCHED)


def open_out(args, parser) -> tuple[Path, bool]:
    """(the search folder, whether it resumes a stopped search): agents.resumable.open_out."""
    return resumable.open_out(args, parser, args_file=ARGS, done_file="search.json", not_matched=NOT_MATCHED,
                              stem=Path(args.config).stem, root="runs/search", command="search")


def check_out(args, parser) -> None:
    """What open_out would refuse, checked before the env is built: ``--out`` a file, a folder holding a
    stopped search with other arguments, or a folder that is not empty."""
    if args.out is None:
        return
    out = Path(args.out)
    if (out / ARGS).is_file() and not (out / "search.json").exists():
        try:
            theirs = json.loads((out / ARGS).read_text())
        except (OSError, ValueError):
            theirs = None
        if theirs != json.loads(json.dumps(search_arguments(args))):
            parser.error(f"argument --out: {out} holds a stopped search with other arguments ({out / ARGS}); "
                         "run that command to resume it, or choose another folder")
        return
    env_args.check_new_out(parser, out)


def _discard_out(out: Path, created: bool) -> None:
    """Takes back the folder open_out has just made (its search_args.json, and the folder if it made it)."""
    (out / ARGS).unlink(missing_ok=True)
    if created:
        try:
            out.rmdir()
        except OSError:
            pass


def plot_search(rows: list[dict], linear_nu: float | None):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogx([r["damping"] for r in rows], [r["mean_power_w"] for r in rows], "o-", label="SPH, one batched episode")
    if linear_nu is not None:
        ax.axvline(linear_nu, color="k", ls="--", label=f"linear-theory optimum {linear_nu:.3g}")
    ax.set_xlabel("PTO damping (N m s/rad per m)")
    ax.set_ylabel("mean power (W/m)")
    ax.legend(fontsize=8)
    return fig


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    # Everything the arguments alone decide is checked before the env is built or --out is written.
    check_grid_arguments(args, parser)
    if not (math.isfinite(args.checkpoint_every_s) and args.checkpoint_every_s >= 0):
        parser.error(f"argument --checkpoint-every-s: must be finite and >= 0, got {args.checkpoint_every_s}")
    env_args.check_flags(args, parser)
    check_device(args, parser)
    from solver.running import output

    from solver.running.warp_log import set_warp_log_level

    from .linear_theory import control_headroom, headroom_line, linear_optimum

    set_warp_log_level()  # no module-load chatter unless $OWSC_WARP_LOG=info
    try:
        spec = env_args.resolve(args, None)
    except (OSError, ValueError) as e:
        parser.error(f"argument --agent-config: {e}")
    phases = env_args.check_phases(parser, args.phases, spec)
    if args.controller == "switched" and args.centre is not None:
        problem = centre_problem(args.centre, args.factors, *env_args.damping_range(spec))
        if problem:
            parser.error(f"argument --centre: {problem}")
    check_out(args, parser)
    per_phase = args.count if args.controller == "constant" else len(args.factors) ** 2
    venv, notes = env_args.make_vector_env_or_exit(parser, spec, per_phase * len(phases), args.device, args.cache_dir)
    lin = linear_optimum(venv.sim.config, venv.tanks.scene)
    headroom = control_headroom(venv.sim.config, venv.tanks.scene)
    dm = venv.damping_map
    if args.controller == "constant":
        candidates = constant_grid(dm.nu_min, dm.nu_max, args.count)
    else:
        centre = args.centre if args.centre is not None else (lin or {}).get("optimal_damping_n_m_s")
        if centre is None:
            parser.error("argument --centre: needed where linear theory gives no optimum (a submerged flap)")
        problem = centre_problem(centre, args.factors, dm.nu_min, dm.nu_max) if args.centre is None else None
        if problem:  # the linear optimum, outside the env's range (a --centre given was checked above)
            parser.error(f"argument --centre: the linear-theory optimum (the default) {problem}; give --centre")
        candidates = switched_grid(centre, args.factors, dm.nu_min, dm.nu_max)
    from solver.errors import RunStopped
    from solver.running.runner import StopSignals

    from .rollout_checkpoint import RolloutCheckpoint

    created = args.out is None or not Path(args.out).exists()
    out, resuming = open_out(args, parser)
    argv = sys.argv[1:] if argv is None else list(argv)
    resume = "owsc search " + shlex.join(argv + ([] if args.out is not None else ["--out", str(out)]))
    wall0 = time.perf_counter()
    with StopSignals() as stop:
        checkpoint = None
        if args.controller == "constant":
            checkpoint = RolloutCheckpoint(out / "checkpoint.npz", json.dumps(search_arguments(args)),
                                           args.checkpoint_every_s, stop, resume_hint=resume)
        elif resuming:
            print("owsc search: switched candidates are not checkpointed: the search starts again", file=sys.stderr)
        try:
            scores = run_candidates(venv, candidates, phases, checkpoint)
        except ValueError as e:
            if not resuming:  # nothing ran: take back search_args.json, so that the corrected command may start
                _discard_out(out, created)
            parser.error(f"argument --phases: {e}")
        except RunStopped as e:
            print(f"owsc search: stopped by {e.signal_name} at t = {e.time_s:.4g} s; checkpoint {e.out_dir}; "
                  f"resume: {resume}", file=sys.stderr)
            return e.exit_code
    wall = checkpoint.wall_time_s() if checkpoint is not None else time.perf_counter() - wall0
    flux = venv.tanks.flux_w_m
    rows = score_table(candidates, scores, flux)
    top = best(rows)
    summary = {"controller": args.controller, "best": top, "candidates": rows, "linear_optimum": lin, "control_headroom": headroom,
               "phases": phases, "power_window_s": scores.window_s, "incident_energy_flux_w_m": flux,
               "tanks": venv.num_envs, "wall_time_s": wall, "warnings": notes, "env": spec,
               "device": venv.sim.device_name, "config": venv.sim.config.to_dict()}
    output.write_json(out / "search.json", summary)
    if checkpoint is not None:
        checkpoint.remove()
    if args.controller == "constant":
        try:
            output.write_png(out / "search.png", plot_search(rows, lin and lin["optimal_damping_n_m_s"]))
        except ImportError:  # matplotlib missing: the figure is optional
            pass
    for r in rows:
        print(f"{r['label']:>28} P {r['mean_power_w']:.5g} W/m  CF {r['capture_factor']:.4f}"
              + ("  DIVERGED" if r["diverged"] else ""))
    if top is not None:
        print(f"best: {top['label']} (P {top['mean_power_w']:.5g} W/m, CF {top['capture_factor']:.4f})"
              + (f"; linear-theory optimum {lin['optimal_damping_n_m_s']:.4g}" if lin else ""))
    print(headroom_line(headroom))
    print(f"{len(candidates)} candidates x {len(phases)} phases in one batch of {venv.num_envs} tanks, {wall:.1f} s; wrote {out}")
    return 1 if scores.diverged.any() else 0


if __name__ == "__main__":
    sys.exit(main())
