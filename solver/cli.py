"""The ``owsc`` command: ``owsc run CONFIG``, ``owsc grid GRID``, ``owsc bench``, ``owsc calibrate CONFIG``,
``owsc config-table``.

Exit codes: 0 done, 1 the simulation diverged (its summary is still written), 2 bad input.
"""

from __future__ import annotations

import argparse
import fnmatch
import json
import sys
from pathlib import Path

from .config import load_config, reference_table
from .errors import ConfigError, RunStopped, SimulationDiverged
from .running import calibration
from .running.warp_log import set_warp_log_level


def resolve_device(name: str | None) -> str:
    """cuda when present (or asked for), else cpu; a request for a missing CUDA device is an error."""
    import warp as wp

    set_warp_log_level()
    wp.init()
    if name is None:
        return "cuda:0" if wp.is_cuda_available() else "cpu"
    if name.startswith("cuda") and not wp.is_cuda_available():
        raise ConfigError("--device", "CUDA was requested but no CUDA device is available (use --device cpu)")
    if name not in ("cpu",) and not name.startswith("cuda"):
        raise ConfigError("--device", f"unknown device {name!r}; use cpu or cuda")
    return name


def _parse_sizes(text: str) -> list[int]:
    """--sizes: comma-separated whole particle counts, k or m for thousands or millions (1.5m), 1000 to 400m."""
    from decimal import Decimal, InvalidOperation

    from .running.bench import MAX_PARTICLES as MAX_BENCH_PARTICLES

    out = []
    for raw in text.split(","):
        part = raw.strip().lower()
        mult = 1
        if part.endswith("m"):
            mult, part = 1_000_000, part[:-1]
        elif part.endswith("k"):
            mult, part = 1_000, part[:-1]
        try:
            value = Decimal(part) * mult
        except InvalidOperation:
            raise ConfigError("--sizes", f"cannot read {raw.strip()!r} in {text!r}; use e.g. 250k,1m,4m") from None
        except ArithmeticError:  # decimal.Overflow: beyond any count
            value = Decimal("Infinity") if not part.startswith("-") else Decimal("-Infinity")
        if value.is_nan():
            raise ConfigError("--sizes", f"{raw.strip()!r} is not a particle count; use e.g. 250k,1m,4m")
        if value.is_infinite() and value > 0:
            raise ConfigError("--sizes", f"{raw.strip()!r} is not a finite particle count (at most {MAX_BENCH_PARTICLES:,})")
        if value.is_finite() and value != value.to_integral_value():
            raise ConfigError("--sizes", f"{raw.strip()!r} is not a whole number of particles")
        if value < 1000:
            raise ConfigError("--sizes", f"{raw.strip()!r} is too few particles for a benchmark (at least 1000)")
        if value > MAX_BENCH_PARTICLES:
            raise ConfigError("--sizes", f"{raw.strip()!r}: more than {MAX_BENCH_PARTICLES:,} particles, the most the "
                                         "benchmark tank lays out with 32-bit particle ids")
        out.append(int(value))
    return out


def _check_out_file(flag: str, text: str) -> Path:
    """A file path to write at the end (--out of owsc bench): refused before the work when it cannot be written."""
    import os

    path = Path(text)
    if path.is_dir():
        raise ConfigError(flag, f"{text} is a folder; give the path of a file to write (e.g. {Path(text) / 'bench.json'})")
    if path.exists() and not path.is_file():
        raise ConfigError(flag, f"{text} exists and is not a file")
    parent = path.parent
    if not parent.is_dir():
        raise ConfigError(flag, f"the folder {parent} of {text} does not exist (or is not a folder)")
    if not os.access(parent, os.W_OK) or (path.exists() and not os.access(path, os.W_OK)):
        raise ConfigError(flag, f"{text} cannot be written (no permission)")
    return path


def _print_warnings(texts: list[str], indent: str = "") -> None:
    for text in texts:
        print(f"{indent}owsc: warning: {text}", file=sys.stderr)


def cmd_run(args) -> int:
    from .running.output import discard_run_dir, prepare_run_dir
    from .running.runner import check_scene, run_case

    progress = False if args.no_progress else None
    if args.resume:
        out = Path(args.resume)
        if args.config or args.set or args.out:
            raise ConfigError("--resume", "takes the run folder alone: its config.yaml is the run's config")
        if not (out / "config.yaml").is_file():
            raise ConfigError("--resume", f"{out} is not a run folder (no config.yaml)")
        if (out / "summary.json").is_file():
            raise ConfigError("--resume", f"{out} has finished (summary.json exists)")
        cfg = load_config(out / "config.yaml")
    else:
        if not args.config:
            raise ConfigError("CONFIG", "give a config file, or --resume DIR")
        cfg = load_config(args.config, args.set)
    _print_warnings(check_scene(cfg))  # a config problem of the scene stops here, before any folder exists
    device = resolve_device(args.device)
    made = None
    if not args.resume:
        out, made = prepare_run_dir(args.out, Path(args.config).stem)
    print(f"owsc run: {args.config or 'resume'} on {device} -> {out}", file=sys.stderr)
    try:
        summary = run_case(cfg, out, device=device, progress=progress, resume=bool(args.resume))
    except SimulationDiverged as exc:
        print(f"owsc run: {exc}\nsummary written to {out / 'summary.json'}", file=sys.stderr)
        return 1
    except RunStopped as exc:
        print(f"owsc run: {exc}", file=sys.stderr)
        return exc.exit_code
    except BaseException:
        if not args.resume and discard_run_dir(out, made):
            print(f"owsc run: the run failed before writing a result; removed {out}", file=sys.stderr)
        raise
    keys = ("particles", "steps", "sim_time_s", "wall_time_s", "particle_steps_per_s", "device")
    print(json.dumps({k: summary[k] for k in keys}, indent=2))
    return 0


def _name_matches(name: str, text: str) -> bool:
    """--only TEXT: an fnmatch pattern on the whole name when it holds * ? or [ (as owsc sweep's), else a part of it."""
    return fnmatch.fnmatchcase(name, text) if any(c in text for c in "*?[") else text in name


def _check_sets(sets: list[str]) -> None:
    """--set KEY=VALUE of a command that applies it to many configs: its form, checked once, naming --set."""
    from .config import parse_override

    for text in sets:
        try:
            parse_override(text)
        except ConfigError as exc:
            raise ConfigError("--set", f"{text!r}: {str(exc).split(': ', 1)[-1]}") from None


def cmd_grid(args) -> int:
    """List or run the runs of a grid file; a rerun skips finished runs and resumes interrupted ones. Every chosen
    run's config is built and validated first (as owsc sweep's cases), so a bad grid, --set or run stops before
    any run (--list too); before running, each chosen run's scene is checked too."""
    from .running.grid import expand_grid, run_configs
    from .running.output import discard_run_dir
    from .running.runner import CHECKPOINT, check_scene, run_case

    _check_sets(args.set)
    runs = [r for r in expand_grid(args.grid) if all(_name_matches(r.name, s) for s in args.only)]
    if not runs:
        raise ConfigError("--only", f"no run of {args.grid} matches {args.only}")
    # each chosen run's config, validated (a GridError names the run and field), as the runs below use it
    configs = dict(zip((r.name for r in runs), run_configs(runs, args.set + ["run.progress=false"], args.grid)))
    if args.list:
        for r in runs:
            print(r.name, "  owsc run", r.config_path, " ".join(f"--set {o}" for o in r.overrides + tuple(args.set)))
        print(f"{len(runs)} runs", file=sys.stderr)
        return 0
    from .running.grid import GridError

    root = Path(args.out)
    if root.exists() and not root.is_dir():
        raise ConfigError("--out", f"{root} is a file; give the folder of the runs")
    todo = {}  # name -> (config, warnings) of each run to do, its scene checked before any run
    for r in runs:
        if not (root / r.name / "summary.json").is_file():
            try:
                todo[r.name] = configs[r.name], check_scene(configs[r.name])
            except ConfigError as exc:
                raise GridError(args.grid, exc.field, str(exc), run=r.name) from None
    device = resolve_device(args.device)
    done = diverged = 0
    stopped: RunStopped | None = None
    for i, r in enumerate(runs):
        folder = root / r.name
        if r.name not in todo:
            done += 1
            continue
        resume = (folder / CHECKPOINT).is_file()
        cfg, warnings = todo[r.name]
        print(f"[{i + 1}/{len(runs)}] {'resuming' if resume else 'running'} {r.name}", file=sys.stderr)
        _print_warnings(warnings, "  ")
        fresh = not folder.exists()
        folder.mkdir(parents=True, exist_ok=True)
        try:
            run_case(cfg, folder, device=device, resume=resume)
            done += 1
        except SimulationDiverged as exc:
            diverged += 1
            print(f"  diverged: {exc}", file=sys.stderr)
        except RunStopped as exc:
            print(f"  {exc}; rerun the grid to continue", file=sys.stderr)
            stopped = exc
            break
        except BaseException:
            discard_run_dir(folder, folder if fresh else None)
            raise
    report = {"runs": len(runs), "finished": done, "diverged": diverged, "out": str(root)}
    if stopped is not None:
        report["stopped"] = folder.name
    print(json.dumps(report))
    return stopped.exit_code if stopped is not None else 0


def cmd_bench(args) -> int:
    """Every input is checked before the benchmark: --sizes, --steps, --set (each size's config) and --out."""
    from .running.bench import bench_config, run_bench
    from .running.output import write_json

    sizes = _parse_sizes(args.sizes) if args.sizes is not None else None
    if args.steps < 1:
        raise ConfigError("--steps", f"must be at least 1, got {args.steps}")
    out = _check_out_file("--out", args.out) if args.out is not None else None
    _check_sets(args.set)
    defaults = {"cuda": [250_000, 1_000_000, 4_000_000], "cpu": [20_000]}
    for size in sizes or defaults["cpu"] + defaults["cuda"]:
        bench_config(size, args.set)  # a bad --set names its field here, before any size runs
    device = resolve_device(args.device)
    if sizes is None:
        sizes = defaults["cuda"] if device != "cpu" else defaults["cpu"]
    results = run_bench(sizes, device, steps=args.steps, overrides=args.set, profile=args.profile,
                        log=lambda s: print(s, file=sys.stderr))
    if out is not None:
        write_json(out, {"command": " ".join(sys.argv), "results": results})
    print(json.dumps(results, indent=2))
    return 0


def cmd_calibrate(args) -> int:
    from .running.calibration import CalibrationFailed, calibrate, empty_tank_config

    cfg = load_config(args.config, args.set)
    empty_tank_config(cfg)  # a config that cannot be calibrated stops here, naming its field
    for flag, value, ok in (("--tolerance", args.tolerance, 0 < args.tolerance < 0.5),
                            ("--max-iterations", args.max_iterations, args.max_iterations >= 1)):
        if not ok:
            raise ConfigError(flag, f"{value!r} is out of range (tolerance in (0, 0.5), at least 1 iteration)")
    try:
        result = calibrate(cfg, resolve_device(args.device), args.cache_dir, args.tolerance, args.max_iterations,
                           log=lambda s: print(s, file=sys.stderr))
    except CalibrationFailed as exc:
        print(f"owsc calibrate: {exc}", file=sys.stderr)
        return 1
    print(json.dumps({**result.to_dict(), "cached": result.cached}, indent=2))
    return 0 if result.converged else 1


def main(argv: list[str] | None = None, other_commands: tuple[str, ...] = ()) -> int:
    """``other_commands``: the names of commands that the caller runs itself (agents.cli's), listed with the
    solver's in the usage line and where an unknown command is refused."""
    parser = argparse.ArgumentParser(prog="owsc", description="2D SPH numerical wave tank")
    sub = parser.add_subparsers(dest="command", required=True)

    run = sub.add_parser("run", help="run a configured case")
    run.add_argument("config", nargs="?", help="YAML config file, e.g. configs/validation/dam_break.yaml")
    run.add_argument("--resume", default=None, metavar="DIR", help="continue an interrupted run from DIR/checkpoint.npz")
    run.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                     help="override a config field by its dotted path (repeatable), e.g. --set sph.dp=0.01")
    run.add_argument("--device", default=None, help="cpu or cuda (default: cuda when present, else cpu)")
    run.add_argument("--out", default=None, help="output folder (must be new or empty; default runs/CONFIG/TIMESTAMP)")
    run.add_argument("--no-progress", action="store_true", help="no progress bar")
    run.set_defaults(func=cmd_run)

    grid = sub.add_parser("grid", help="list or run the runs of a case grid (e.g. configs/paper/grid.yaml)")
    grid.add_argument("grid", help="grid YAML file")
    grid.add_argument("--list", action="store_true", help="print each run's name and command, run nothing")
    grid.add_argument("--only", action="append", default=[], metavar="TEXT",
                      help="keep runs whose name contains TEXT, or matches it as an fnmatch pattern when it holds * ? or [ "
                           "(repeatable: all must match), e.g. --only single --only wc-4_, or --only 'dual_*'")
    grid.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override for every run")
    grid.add_argument("--device", default=None, help="cpu or cuda (default: cuda when present, else cpu)")
    grid.add_argument("--out", default="runs/grid", help="folder of the runs, one sub-folder each (default runs/grid)")
    grid.set_defaults(func=cmd_grid)

    bench = sub.add_parser("bench", help="particle-steps per second at several sizes")
    bench.add_argument("--device", default=None, help="cpu or cuda (default: cuda when present, else cpu)")
    bench.add_argument("--sizes", default=None, help="particle counts, e.g. 250k,1m,4m (default: those on CUDA, 20k on CPU)")
    bench.add_argument("--steps", type=int, default=200, help="timed steps per size")
    bench.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override the scheme, e.g. sph.integrator=verlet")
    bench.add_argument("--profile", action="store_true", help="also time each kernel (CUDA)")
    bench.add_argument("--out", default=None, help="write the results as JSON here")
    bench.set_defaults(func=cmd_bench)

    cal = sub.add_parser("calibrate", help="scale the paddle until the empty tank's wave at the structure is the target")
    cal.add_argument("config", help="a waves config (its flaps are taken out for the calibration runs)")
    cal.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="config override (repeatable)")
    cal.add_argument("--device", default=None, help="cpu or cuda (default: cuda when present, else cpu)")
    cal.add_argument("--tolerance", type=float, default=calibration.TOLERANCE,
                     help=f"relative height error to reach (default {calibration.TOLERANCE:g})")
    cal.add_argument("--max-iterations", type=int, default=3, help="runs at most (default 3)")
    cal.add_argument("--cache-dir", default=None, help="where calibrations are kept (default $OWSC_CACHE or ~/.cache/owsc_env)")
    cal.set_defaults(func=cmd_calibrate)

    table = sub.add_parser("config-table", help="print the reference table of config keys (Markdown)")
    table.set_defaults(func=lambda a: print(reference_table()) or 0)

    if other_commands:
        names = [*sub.choices, *(c for c in other_commands if c not in sub.choices)]
        parser.usage = f"%(prog)s [-h] {{{','.join(names)}}} ..."
        argv = sys.argv[1:] if argv is None else list(argv)
        if argv and not argv[0].startswith("-") and argv[0] not in sub.choices:
            parser.error(f"argument command: invalid choice: {argv[0]!r} (choose from {', '.join(map(repr, names))})")
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ConfigError, FileExistsError, FileNotFoundError) as exc:  # bad input, as argparse reports it: exit 2
        print(f"owsc {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
