"""``owsc train-many``: several ``owsc train`` runs (seeds x hyperparameter values), locally or on Ray, one table.

    owsc train-many CONFIG --algo ppo|sac --seeds 0 1 2 [--param KEY=V1,V2 ...] [--timesteps N]
                    [--agent-config configs/agents/owsc.yaml] [--num-envs N] [--set K=V ...] [--device cpu|cuda]
                    [--torch-device cpu|cuda] [--cache-dir DIR] [--out DIR] [--backend local|ray] [--address A]

The runs are the product of ``--seeds`` and the values of each ``--param`` (a key of the algorithm's
section of the agent config, e.g. ``learning_rate=0.0003,0.001`` or ``gamma=0.9,0.99``; values read as
YAML). Each run is an ordinary ``owsc train`` folder ``OUT/runs/<name>/`` trained on the agent config
``OUT/agent_configs/<variant>.yaml`` (the base config with that variant's values). With ``--backend ray``
each run is one Ray task with one GPU (``--device cuda``) or one CPU (agents.ray_tasks: lost workers
are retried and reported). ``OUT/runs.parquet`` (and ``runs.csv``) has one row per run: name, seed,
the parameter values, steps done and targeted, finished, wall time, tank-steps/s, the recent mean
episode capture factor, device, exit code; it is rewritten after every run. A killed command is
simply run again: finished runs are skipped, an interrupted one continues with ``owsc train --resume``.
Exit 0 when every run finished, 1 otherwise, 2 on bad input (naming the argument).
"""

from __future__ import annotations

import argparse
import copy
import itertools
import json
import sys
from pathlib import Path

import yaml

from .device_arg import check_device
from .ray_tasks import add_backend_arguments, check_backend_arguments


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="owsc train-many", description=__doc__.split("\n\n")[0])
    p.add_argument("config", help="a flap scene (case: waves, flaps.count >= 1)")
    p.add_argument("--algo", choices=("ppo", "sac"), required=True)
    p.add_argument("--seeds", type=int, nargs="+", default=[0], help="seeds of the runs (default 0)")
    p.add_argument("--param", action="append", default=[], metavar="KEY=V1,V2",
                   help="values of one hyperparameter of the algorithm's section (repeatable: their product)")
    p.add_argument("--agent-config", default="configs/agents/owsc.yaml")
    p.add_argument("--timesteps", type=int, default=None)
    p.add_argument("--num-envs", type=int, default=None)
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--device", choices=("cpu", "cuda"), default=None)
    p.add_argument("--torch-device", default="cpu")
    p.add_argument("--cache-dir", default=None)
    p.add_argument("--out", required=True, help="folder of the runs and their table (reused to resume)")
    add_backend_arguments(p, "local: the runs one after another here; ray: one Ray task per run, each on one GPU "
                             "(--device cuda) or one CPU (agents.ray_tasks)")
    return p


def parse_params(specs: list[str], algo: str, section: dict, parser) -> list[tuple[str, list]]:
    """(key, values) of each --param; a key must be one an agent config's section may hold (a keyword of
    the SB3 algorithm's class that owsc train does not set itself, policy, normalize), and each value
    one it may take there (agents.agent_config.hyperparam_problem)."""
    from . import agent_config

    known = set(agent_config.hyperparam_keys(algo))
    params, seen = [], set()
    for spec in specs:
        key, sep, values = spec.partition("=")
        if not sep or not key or not values:
            parser.error(f"argument --param: expected KEY=V1,V2,..., got {spec!r}")
        if key not in known:
            parser.error(f"argument --param: {key!r} is not a hyperparameter of the agent config's {algo} section "
                         f"(a keyword of SB3's {algo.upper()} that owsc train does not set; known: {', '.join(sorted(known))})")
        if key in seen:
            parser.error(f"argument --param: {key} is given twice")
        seen.add(key)
        try:
            parsed = [yaml.safe_load(v) for v in values.split(",")]
        except yaml.YAMLError as e:
            parser.error(f"argument --param: {spec!r}: a value is not valid YAML ({getattr(e, 'problem', None) or e})")
        for text, value in zip(values.split(","), parsed):
            problem = agent_config.hyperparam_problem(algo, key, value)
            if problem is not None:
                problem = problem[len(key) + 2:] if problem.startswith(key + ": ") else problem
                parser.error(f"argument --param: {key}={text}: {problem}")
        params.append((key, parsed))
    return params


def _variant_name(values: dict) -> str:
    return "_".join(f"{k}-{v}" for k, v in values.items()).replace("/", "-").replace(" ", "") or "base"


def _train_task(run: str, fresh_argv: list[str], resume_argv: list[str]) -> int:
    """One run: a fresh owsc train, or its --resume where the folder already holds one (a retried task
    whose worker died mid-run continues it)."""
    from .train import main as train_main

    try:
        return train_main(resume_argv if (Path(run) / "config.yaml").is_file() else fresh_argv)
    except SystemExit as e:  # bad input inside a run (the driver checks what it can first)
        return int(e.code or 0)


def _row(run: Path, name: str, seed: int, values: dict, code: int | None) -> dict:
    s = json.loads((run / "summary.json").read_text()) if (run / "summary.json").is_file() else {}
    device = ""
    if (run / "config.yaml").is_file():
        cmds = (yaml.safe_load((run / "config.yaml").read_text()) or {}).get("commands") or [{}]
        device = cmds[-1].get("device", "")
    return {"run": name, "seed": seed, **{f"param_{k}": str(v) for k, v in values.items()},
            "num_timesteps": s.get("num_timesteps"), "target_timesteps": s.get("target_timesteps"),
            "finished": bool(s.get("finished")), "wall_time_s": s.get("wall_time_s"),
            "tank_steps_per_s": s.get("tank_steps_per_s"), "recent_mean_capture_factor": s.get("recent_mean_capture_factor"),
            "device": device, "exit_code": code}


def _check_scene(args, parser) -> None:
    """``parser.error`` where CONFIG with ``--set`` is no flap scene or cannot be read (before OUT is
    written: each run would refuse it)."""
    from owsc_env.tanks import load_flap_config
    from solver.errors import ConfigError

    try:
        load_flap_config(args.config, args.overrides, tanks=1)  # the env's own check, as each run makes it
    except ConfigError as e:
        parser.error(str(e))
    except (OSError, ValueError) as e:
        parser.error(f"argument config: {e}")


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    from . import agent_config

    from .train import SEED_MAX, torch_device_problem

    check_backend_arguments(args, parser)
    check_device(args, parser, ray_workers_only=True)
    if len(set(args.seeds)) != len(args.seeds):
        parser.error(f"argument --seeds: repeated seed in {args.seeds}")
    bad_seeds = [s for s in args.seeds if not 0 <= s <= SEED_MAX]
    if bad_seeds:
        parser.error(f"argument --seeds: must be in [0, {SEED_MAX}], got {' '.join(map(str, bad_seeds))}")
    for name, value in (("--timesteps", args.timesteps), ("--num-envs", args.num_envs)):
        if value is not None and value < 1:  # 0 is a value, not "the agent config's"
            parser.error(f"argument {name}: must be >= 1, got {value}")
    problem = torch_device_problem(args.torch_device)
    if problem:
        parser.error(f"argument --torch-device: {problem}")
    try:  # load checks the file first (YAML, keys, values); then the document as it is, for the variants
        section = agent_config.load(args.agent_config, args.algo)["hyperparams"]
        with open(args.agent_config) as f:
            base = yaml.safe_load(f)
    except (OSError, ValueError) as e:
        parser.error(f"argument --agent-config: {e}")
    params = parse_params(args.param, args.algo, section, parser)
    _check_scene(args, parser)

    from solver.running import output

    out = Path(args.out)
    (out / "agent_configs").mkdir(parents=True, exist_ok=True)
    jobs = []  # (name, seed, values, train argv)
    for combo in itertools.product(*[[(k, v) for v in vals] for k, vals in params]):
        values = dict(combo)
        doc = copy.deepcopy(base)
        doc[agent_config.ENV_ID][args.algo].update(values)
        variant = _variant_name(values)
        cfg_path = out / "agent_configs" / f"{variant}.yaml"
        output.write_text(cfg_path, yaml.safe_dump(doc, sort_keys=False))
        for seed in args.seeds:
            name = f"{args.algo}_seed{seed}" + ("" if not values else f"_{variant}")
            run = out / "runs" / name
            common = (["--timesteps", str(args.timesteps)] if args.timesteps is not None else []) + ["--no-progress"]
            if args.device:
                common += ["--device", args.device]
            fresh = [args.config, "--algo", args.algo, "--agent-config", str(cfg_path), "--seed", str(seed),
                     "--out", str(run), "--torch-device", args.torch_device, *common]
            fresh += [a for o in args.overrides for a in ("--set", o)]
            fresh += ["--num-envs", str(args.num_envs)] if args.num_envs is not None else []
            fresh += ["--cache-dir", args.cache_dir] if args.cache_dir else []
            resume = ["--resume", str(run), "--torch-device", args.torch_device] + common
            done = (run / "summary.json").is_file() and json.loads((run / "summary.json").read_text()).get("finished")
            jobs.append((name, seed, values, None if done else (str(run), fresh, resume)))

    codes = {name: (0 if task is None else None) for name, _, _, task in jobs}

    def write_table():
        rows = [_row(out / "runs" / name, name, seed, values, codes[name]) for name, seed, values, _ in jobs]
        output.write_table(out / "runs.parquet", out / "runs.csv", rows)

    todo = [(i, j) for i, j in enumerate(jobs) if j[3] is not None]
    print(f"owsc train-many: {len(jobs)} runs, {len(jobs) - len(todo)} finished before, {len(todo)} to train", file=sys.stderr)
    if args.backend == "ray":
        from .ray_tasks import map_tasks

        device = args.device or "cuda"
        finished = map_tasks(_train_task, [j[3] for _, j in todo], device, lambda k: f"run {todo[k][1][0]}",
                             lambda k, reason: 1, args.address, command="owsc train-many")
        for k, code in finished:
            codes[todo[k][1][0]] = code
            write_table()
    else:
        for _, (name, _, _, task) in todo:
            codes[name] = _train_task(*task)
            write_table()
    write_table()
    bad = [n for n, c in codes.items() if c != 0]
    print(f"wrote {out / 'runs.csv'}" + (f"; not finished: {', '.join(bad)}" if bad else ""))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
