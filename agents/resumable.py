"""An output folder that the same command, run again with ``--out DIR``, resumes (owsc search, owsc evaluate).

The folder holds the command's arguments (``args_file``) from its first start; until the command's
result (``done_file``) is written there, the same command with the same ``--out`` resumes it, and a
command with other arguments is refused, naming the file. Any other ``--out`` must be new or empty.
"""

from __future__ import annotations

import json
from pathlib import Path


def arguments(args, not_matched: tuple[str, ...]) -> dict:
    """The parsed arguments a resume must repeat: all but ``not_matched`` (the output folder, and what
    cannot change the result)."""
    return {k: v for k, v in vars(args).items() if k not in not_matched}


def open_out(args, parser, *, args_file: str, done_file: str, not_matched: tuple[str, ...], stem: str,
             root: str, command: str) -> tuple[Path, bool]:
    """(the output folder, whether it resumes a stopped run): ``--out`` holding this run's arguments and
    no ``done_file`` is resumed; else a new or empty folder (solver.running.output.prepare_run_dir) with
    the arguments written into it. Bad ``--out``: ``parser.error`` naming it."""
    from solver.running import output

    mine = json.loads(json.dumps(arguments(args, not_matched)))  # as a resume reads it back (tuples as lists)
    if args.out is not None and (Path(args.out) / args_file).is_file() and not (Path(args.out) / done_file).exists():
        out = Path(args.out)
        if json.loads((out / args_file).read_text()) != mine:
            parser.error(f"argument --out: {out} holds a stopped {command} with other arguments ({out / args_file}); "
                         "run that command to resume it, or choose another folder")
        return out, True
    try:
        out, _ = output.prepare_run_dir(args.out, stem, root=root)
    except FileExistsError as e:
        parser.error(f"argument --out: {e}")
    output.write_json(out / args_file, mine)
    return out, False
