"""``owsc evaluate``: run a policy through the OWSC env and write what it absorbed.

    owsc evaluate CONFIG --policy constant --damping NU [--set K=V ...] [--episode-s S]
                  [--control-interval-s S] [--episodes N] [--warmup-s S] [--warm-phases K] [--device cpu|cuda] [--out DIR] [--seed N]
    owsc evaluate CONFIG --policy classical --nu-out NU --nu-back NU [same options]
    owsc evaluate CONFIG --policy RUN_DIR [--set K=V ...] [--episode-s S] [--episodes N] [--seed N] ...
    owsc evaluate ... --episodes N --backend ray [--address ADDRESS]

``classical``: agents.controllers.SwitchedDamping. RUN_DIR: a model saved by owsc train (or a .zip in
it), predicting deterministically; the env is the run's (its control interval, damping range and map,
warm phases, warm-up and overrides, then ``--set``), so the same seed repeats the same episodes.

Episode k starts from ``reset(seed = --seed + k)``. With ``--backend ray`` each episode is a Ray task
of its own (one GPU with ``--device cuda``, else one CPU; agents.ray_tasks retries lost workers and
reports it), building the same env from the warm-start cache; the outputs are those of the local
backend, episode for episode. Every step goes through ``env.step`` (the same path an agent takes). Writes into --out:
``timeseries.csv`` (one row per control step: episode, episode time, action, damping, flap angle and
rate at the step's end, mean PTO power over the step per flap, reward), ``summary.json`` (per episode
and over all: mean power per flap over the whole wave periods that end the episode, capture factor,
absorbed energy, steps, wall time, the resolved config and the env arguments) and, with matplotlib,
``episode.png``. Exit codes: 0 done, 1 an episode diverged, 2 bad input (the message names the argument).

Resumable by episode: each finished episode is kept in ``DIR/episodes/`` (written whole, then renamed)
until the summary is written, and ``DIR/evaluate_args.json`` holds the arguments. SIGTERM or SIGINT
stops the evaluation at the end of the control step it is in (exit 128 + the signal's number); the same
command with ``--out DIR`` (the backend may differ) then runs only the episodes not yet finished, so a
stop repeats at most the episode it cut, and the outputs are those of an uninterrupted evaluation.
"""

from __future__ import annotations

import argparse
import json
import math
import shlex
import shutil
import sys
import time
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import resumable
from .device_arg import check_device
from .ray_tasks import add_backend_arguments, check_backend_arguments

POLICIES = ("constant", "classical")  # or a run folder of owsc train


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="owsc evaluate", description=__doc__.split("\n\n")[0])
    p.add_argument("config", help="a flap scene (case: waves, flaps.count >= 1)")
    p.add_argument("--policy", default="constant", help="constant | classical | RUN_DIR of owsc train (default constant)")
    p.add_argument("--damping", type=float, default=None, help="constant: PTO damping NU of every flap (N m s/rad per m)")
    p.add_argument("--nu-out", type=float, default=None, help="classical: damping while the flap swings out (N m s/rad per m)")
    p.add_argument("--nu-back", type=float, default=None, help="classical: damping while it swings back (N m s/rad per m)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="config override, as for owsc run")
    p.add_argument("--episode-s", type=float, default=None, help="episode length (s of simulated time, default 20 or the model's)")
    p.add_argument("--control-interval-s", type=float, default=0.1, help="control interval (s, default 0.1)")
    p.add_argument("--episodes", type=int, default=1, help="episodes to run (default 1)")
    p.add_argument("--warmup-s", type=float, default=None,
                   help="warm-up before the first phase (s; default ramp + travel to the last flap + 2 periods)")
    p.add_argument("--warm-phases", type=int, default=8, help="warm-start phases over one period (default 8)")
    p.add_argument("--cache-dir", default=None, help="warm-start cache (default $OWSC_CACHE or ~/.cache/owsc_env)")
    p.add_argument("--device", choices=("cpu", "cuda"), default=None, help="default: CUDA when present")
    p.add_argument("--out", default=None, help="new or empty folder (default runs/evaluate/<config>/<timestamp>)")
    p.add_argument("--seed", type=int, default=0, help="episode k is reset with seed + k (default 0)")
    add_backend_arguments(p, "local: the episodes one after another here; ray: one Ray task per episode, each on one "
                             "GPU (--device cuda) or one CPU (agents.ray_tasks)")
    return p


def _check(args, parser) -> None:
    if args.policy not in POLICIES and not Path(args.policy).exists():
        parser.error(f"argument --policy: must be one of {POLICIES} or a run folder of owsc train, got {args.policy!r}")
    needed = {"constant": ("damping",), "classical": ("nu_out", "nu_back")}.get(args.policy, ())
    for name in needed:
        if getattr(args, name) is None:
            parser.error(f"argument --{name.replace('_', '-')}: needed by --policy {args.policy}")
    for name in ("damping", "nu_out", "nu_back", "episode_s", "control_interval_s", "warmup_s"):
        v = getattr(args, name)
        if v is None:
            continue
        dampings = ("damping", "nu_out", "nu_back")
        if not math.isfinite(v) or v < 0 or (v == 0 and name not in dampings):
            parser.error(f"argument --{name.replace('_', '-')}: must be finite and {'>= 0' if name in dampings else '> 0'}, got {v}")
    if args.episode_s is not None and args.control_interval_s > args.episode_s:
        parser.error(f"argument --control-interval-s: {args.control_interval_s} s exceeds --episode-s {args.episode_s} s")
    for name in ("episodes", "warm_phases"):
        if getattr(args, name) < 1:
            parser.error(f"argument --{name.replace('_', '-')}: must be >= 1, got {getattr(args, name)}")
    check_backend_arguments(args, parser)
    check_device(args, parser)


def period_window_power(t_s: np.ndarray, energy_j: np.ndarray, period_s: float) -> tuple[np.ndarray, list[float]]:
    """Mean power per flap (W/m) over the whole periods that end at the last sample, and that window (s);
    (None, []) where the samples hold no whole period. ``t_s`` starts at 0 with ``energy_j`` (samples, flaps)
    the energy absorbed since then."""
    from solver.bodies.flap_power import window_mean_power

    n = math.floor(t_s[-1] / period_s + 1e-9)
    if n < 1:
        return None, []
    t0 = t_s[-1] - n * period_s
    return window_mean_power(t_s, energy_j, t0, t_s[-1]), [float(t0), float(t_s[-1])]


def run_episode(env, policy, seed: int | None, episode: int, stop=None) -> tuple[list[dict], dict]:
    """One episode through ``env.step``: its time-series rows and its summary. With ``stop`` (a
    solver.running.runner.StopSignals) a signal received ends it after the control step it is in, raising
    RunStopped (the episode is not kept)."""
    u = env.unwrapped
    obs, info = env.reset(seed=seed)
    phase = info["warm_phase"]
    n = u.action_space.shape[0]
    if hasattr(policy, "reset"):
        policy.reset()
    rows = []
    t, energy = [0.0], [np.zeros(n)]
    reward_sum, steps, solver_steps, diverged, divergence = 0.0, 0, 0, False, ""
    wall0 = time.perf_counter()
    truncated = terminated = False
    while not (truncated or terminated):
        action = policy(obs)
        obs, reward, terminated, truncated, info = env.step(action)
        fs = u.sim.flap_state()
        steps += 1
        solver_steps += info["solver_steps"]
        reward_sum += reward
        t.append(info["episode_time_s"])
        energy.append(energy[-1] + info["energy_j"])
        row = {"episode": episode, "t_s": info["episode_time_s"]}
        for f in range(n):
            row.update({f"action_{f}": float(action[f]), f"damping_{f}": float(info["damping"][f]),
                        f"angle_{f}_rad": float(fs["angle_rad"][0, f]), f"rate_{f}_rad_s": float(fs["omega_rad_s"][0, f]),
                        f"power_{f}_w": float(info["power_w"][f]), f"energy_{f}_j": float(energy[-1][f])})
        row["reward"] = reward
        rows.append(row)
        if info["diverged"]:
            diverged, divergence = True, info["divergence"]
        if stop is not None and stop.received and not (truncated or terminated):
            from solver.errors import RunStopped

            raise RunStopped(None, info["episode_time_s"], stop.received)
    wall = time.perf_counter() - wall0
    t_arr, e_arr = np.array(t), np.array(energy)
    power, window = period_window_power(t_arr, e_arr, u.tanks.scene.period_s)
    flux = u.tanks.flux_w_m
    summary = {"episode": episode, "warm_phase": phase, "steps": steps, "solver_steps": solver_steps,
               "episode_s": float(t_arr[-1]), "energy_j": e_arr[-1].tolist(), "power_window_s": window,
               "mean_power_w": power.tolist() if window else None,
               "capture_factor": float(np.sum(power) / flux) if window else None,
               "capture_factor_episode": reward_sum * u.tanks.control_interval_s / t_arr[-1],
               "wall_time_s": wall, "diverged": diverged, "divergence": divergence}
    return rows, summary


@dataclass
class Evaluation:
    """What one process needs to run episodes: the env, the policy and what the summary records."""

    env: object
    policy: object
    notes: list
    env_kw: dict
    overrides: list


def make_evaluation(args, parser) -> Evaluation:
    """The env and the policy of ``args`` (bad input: ``parser.error``, naming the argument)."""
    import gymnasium as gym

    import owsc_env  # noqa: F401  (registers the env)
    from solver.errors import ConfigError

    from .policies import ConstantDamping, SB3Policy

    from solver.running.warp_log import set_warp_log_level

    set_warp_log_level()  # no module-load chatter unless $OWSC_WARP_LOG=info
    try:
        model = SB3Policy(args.policy) if args.policy not in POLICIES else None
    except FileNotFoundError as e:
        parser.error(f"argument --policy: {e}; or one of {', '.join(POLICIES)}")
    if model is not None:  # the run's env: what the model was trained on
        spec = model.env_spec
        overrides, env_kw = list(spec["overrides"]) + list(args.overrides), dict(spec["args"])
        if args.episode_s is not None:
            env_kw["episode_s"] = args.episode_s
        cache_dir = args.cache_dir if args.cache_dir is not None else spec.get("cache_dir")
    else:
        # A fixed policy is exact in any range that holds it: a linear map over [1, 100] widened to its dampings.
        nus = [v for v in (args.damping, args.nu_out, args.nu_back) if v is not None]
        overrides = list(args.overrides)
        env_kw = {"control_interval_s": args.control_interval_s, "episode_s": args.episode_s or 20.0,
                  "nu_min": min([1.0, *nus]), "nu_max": max([100.0, *nus]), "damping_map": "linear",
                  "warm_phases": args.warm_phases, "warmup_s": args.warmup_s}
        cache_dir = args.cache_dir
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            env = gym.make("owsc_env/OWSC-v0", config=args.config, overrides=overrides, cache_dir=cache_dir,
                           device=args.device, **env_kw)
    except ConfigError as e:
        parser.error(str(e))
    except ValueError as e:
        parser.error(f"argument config: {e}" if "config" in str(e) else str(e))
    notes = [str(w.message) for w in caught]
    tanks = env.unwrapped.tanks
    episode_s = tanks.max_steps * tanks.control_interval_s  # whole control intervals
    if episode_s < tanks.scene.period_s * (1 - 1e-9):
        notes.append(f"an episode of {episode_s:g} s holds no whole wave period ({tanks.scene.period_s:g} s): its mean "
                     f"power and capture factor over whole periods are not given, only capture_factor_episode "
                     f"(the mean reward)")
    if model is not None:
        try:
            model.check_env(env)
        except ValueError as e:
            parser.error(f"argument --policy: {e}")
        policy = model
    elif args.policy == "classical":
        from .controllers import SwitchedDamping

        policy = SwitchedDamping.for_env(env, args.nu_out, args.nu_back)
    else:
        policy = ConstantDamping(args.damping, env)
    return Evaluation(env, policy, notes, env_kw, overrides)


def episode_seed(args, k: int) -> int:
    """Episode k starts from reset(seed = --seed + k), so any backend, in any order, repeats it."""
    return args.seed + k


def ray_episode(argv: list[str], k: int) -> tuple[list[dict], dict]:
    """A Ray task: episode k of the evaluation ``argv`` describes, in a process of its own."""
    parser = _parser()
    args = parser.parse_args(argv)
    ev = make_evaluation(args, parser)
    return run_episode(ev.env, ev.policy, episode_seed(args, k), k)


def _episodes_on_ray(argv: list[str], args, device: str, todo: list[int], keep, stop) -> None:
    """Episodes ``todo`` as Ray tasks, each handed to ``keep(k, result)`` as it finishes; a signal
    received stops the loop at the next finished episode (RunStopped)."""
    from solver.errors import RunStopped

    from .ray_tasks import map_tasks

    def on_lost(k, reason):
        return [], {"episode": k, "warm_phase": None, "steps": 0, "solver_steps": 0, "episode_s": 0.0,
                    "energy_j": None, "power_window_s": [], "mean_power_w": None, "capture_factor": None,
                    "capture_factor_episode": None, "wall_time_s": 0.0, "diverged": True, "divergence": reason}

    items = [(argv, k) for k in todo]
    for i, result in map_tasks(ray_episode, items, device, lambda i: f"episode {todo[i]}",
                               lambda i, reason: on_lost(todo[i], reason), args.address, command="owsc evaluate"):
        keep(todo[i], result)
        if stop.received:
            raise RunStopped(None, 0.0, stop.received)


# ---------------------------------------------------------------- the folder's finished episodes
ARGS = "evaluate_args.json"
NOT_MATCHED = ("out", "backend", "address")  # what a resume may change: the backends give the same episodes
EPISODES = "episodes"  # DIR/episodes/<k>.json: a finished episode's rows and summary, until summary.json


def episode_file(out: Path, k: int) -> Path:
    return out / EPISODES / f"{k:06d}.json"


def keep_episode(out: Path, k: int, result: tuple[list[dict], dict]) -> None:
    """Episode k's rows and summary, written whole (a JSON that keeps NaN, so a resume reads back the
    same numbers)."""
    from solver.running import output

    rows, summary = result
    episode_file(out, k).parent.mkdir(exist_ok=True)
    output.write_text(episode_file(out, k), json.dumps({"rows": rows, "summary": summary}))


def kept_episodes(out: Path, count: int) -> dict[int, tuple[list[dict], dict]]:
    """The episodes a stopped evaluation in ``out`` finished."""
    done = {}
    for k in range(count):
        f = episode_file(out, k)
        if f.is_file():
            d = json.loads(f.read_text())
            done[k] = (d["rows"], d["summary"])
    return done


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = _parser()
    args = parser.parse_args(argv)
    _check(args, parser)
    from solver.running import output

    ev = make_evaluation(args, parser)  # here too with Ray: bad input stops before any task, and the warm start is cached
    env, u = ev.env, ev.env.unwrapped
    for note in ev.notes:
        print(f"warning: {note}", file=sys.stderr)
    # After the env is made, so that bad input leaves no folder.
    out, resuming = resumable.open_out(args, parser, args_file=ARGS, done_file="summary.json", not_matched=NOT_MATCHED,
                                       stem=Path(args.config).stem, root="runs/evaluate", command="evaluation")
    kept = kept_episodes(out, args.episodes) if resuming else {}
    todo = [k for k in range(args.episodes) if k not in kept]
    if resuming:
        print(f"owsc evaluate: resuming {out}: {len(kept)} of {args.episodes} episodes finished", file=sys.stderr)

    def keep(k, result):
        keep_episode(out, k, result)
        kept[k] = result

    from solver.errors import RunStopped
    from solver.running.runner import StopSignals

    resume = "owsc evaluate " + shlex.join(argv + ([] if args.out is not None else ["--out", str(out)]))
    with StopSignals() as stop:
        try:
            if args.backend == "ray":
                device = "cuda" if u.sim.device_name.startswith("cuda") else "cpu"  # the workers use what the driver found
                _episodes_on_ray(argv + ["--device", device], args, device, todo, keep, stop)
            else:
                for k in todo:
                    keep(k, run_episode(env, ev.policy, episode_seed(args, k), k, stop))
        except RunStopped as e:
            print(f"owsc evaluate: stopped by {e.signal_name}; {len(kept)} of {args.episodes} episodes finished "
                  f"and kept in {out / EPISODES}; resume: {resume}", file=sys.stderr)
            return e.exit_code
    done = [kept[k] for k in range(args.episodes)]
    rows = [r for episode_rows, _ in done for r in episode_rows]
    episodes = [e for _, e in done]
    output.write_csv(out / "timeseries.csv", rows)
    finished = [e for e in episodes if e["mean_power_w"] is not None]
    cf = [e["capture_factor"] for e in finished if e["capture_factor"] is not None]
    summary = {"policy": args.policy, "damping": args.damping, "nu_out": args.nu_out, "nu_back": args.nu_back,
               "episodes": episodes, "backend": args.backend,
               "mean_power_w": np.mean([e["mean_power_w"] for e in finished], axis=0).tolist() if finished else None,
               "capture_factor": float(np.mean(cf)) if cf else None,
               "incident_energy_flux_w_m": u.tanks.flux_w_m, "wave_period_s": u.tanks.scene.period_s,
               "clean_window_s": u.clean_window_s, "warnings": ev.notes,
               "env": {**ev.env_kw, "overrides": ev.overrides, "warmup_s": u.tanks.warmup_s, "seed": args.seed,
                       "device": u.sim.device_name},
               "power_note": "mean over the whole wave periods ending at the episode's end, from the PTO energy counter",
               "config": u.sim.config.to_dict()}
    output.write_json(out / "summary.json", summary)
    shutil.rmtree(out / EPISODES, ignore_errors=True)  # the summary and the time series now hold them
    try:
        from .episode_plot import plot_episode
    except ImportError:  # matplotlib missing: the figure is optional
        plot_episode = None
    if plot_episode is not None and rows:
        output.write_png(out / "episode.png", plot_episode(rows, u.action_space.shape[0]))

    print(f"{'episode':>7} {'phase':>5} {'steps':>5} {'P_mean W/m':>24} {'CF':>7} {'wall s':>7}")
    for e in episodes:
        p = " ".join(f"{v:.4g}" for v in e["mean_power_w"]) if e["mean_power_w"] is not None else "-"
        cf_text = f"{e['capture_factor']:.4f}" if e["capture_factor"] is not None else "-"
        phase = e["warm_phase"] if e["warm_phase"] is not None else "-"
        print(f"{e['episode']:>7} {phase:>5} {e['steps']:>5} {p:>24} {cf_text:>7} {e['wall_time_s']:>7.2f}"
              + ("  DIVERGED " + e["divergence"] if e["diverged"] else ""))
    print(f"wrote {out}")
    return 1 if any(e["diverged"] for e in episodes) else 0


if __name__ == "__main__":
    sys.exit(main())
