"""Crash-safe output: every file is written to a temporary name in its folder, then renamed.

A killed run therefore leaves each file either complete (old or new content) or absent, never
half-written.
"""

from __future__ import annotations

import csv
import io
import json
import os
import tempfile
from datetime import datetime
from pathlib import Path

import numpy as np


def write_bytes(path: Path, data: bytes) -> None:
    """Writes ``data`` to ``path`` whole or not at all: a temporary file in the same folder, fsynced, renamed."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; the result gets the mode any new file would
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def default_cache_dir() -> Path:
    """Where warm starts and wave calibrations are kept: $OWSC_CACHE, else ~/.cache/owsc_env."""
    return Path(os.environ.get("OWSC_CACHE") or Path.home() / ".cache" / "owsc_env")


def _umask() -> int:
    mask = os.umask(0)  # the only way to read it is to set it
    os.umask(mask)
    return mask


def write_text(path: Path, text: str) -> None:
    write_bytes(path, text.encode())


def write_json(path: Path, obj) -> None:
    """``obj`` as strict JSON: a value that is not a finite number (NaN, inf: undefined, as a fit with too
    few points) is written as null, since a bare NaN is not JSON and breaks other readers (jq, browsers)."""
    write_text(path, json.dumps(_finite_or_null(obj), indent=2, default=_json_default, allow_nan=False) + "\n")


def _finite_or_null(o):
    if isinstance(o, dict):
        return {k: _finite_or_null(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_finite_or_null(v) for v in o]
    if isinstance(o, np.ndarray):
        return _finite_or_null(o.tolist())
    if isinstance(o, (float, np.floating)) and not np.isfinite(o):
        return None
    return o


def write_csv(path: Path, rows: list[dict]) -> None:
    """``rows`` as CSV, the columns every key of any row in first-seen order (a row without one, or a
    value that is not a finite number: empty, which pandas and pyarrow read as missing)."""
    buf = io.StringIO()
    if rows:
        w = csv.DictWriter(buf, fieldnames=list(dict.fromkeys(k for r in rows for k in r)))
        w.writeheader()
        w.writerows([{k: ("" if isinstance(v, (float, np.floating)) and not np.isfinite(v) else v) for k, v in r.items()}
                     for r in rows])
    write_text(path, buf.getvalue())


class MissingColumns(ValueError):
    """A CSV file lacks columns a reader asked for (a value that is not a number is a plain ValueError)."""


def write_table(parquet_path: Path, csv_path: Path, rows: list[dict], schema=None) -> None:
    """One table as Parquet and CSV (pyarrow; the schema inferred from the rows unless given), each
    written whole to a temporary name and renamed."""
    import pyarrow as pa
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    table = pa.Table.from_pylist(rows, schema=schema)
    for path, write in ((csv_path, pacsv.write_csv), (parquet_path, pq.write_table)):
        sink = pa.BufferOutputStream()
        write(table, sink)
        write_bytes(Path(path), sink.getvalue().to_pybytes())


def read_csv_columns(path: Path, columns: list[str]) -> dict[str, np.ndarray]:
    """The named columns of a CSV file written by write_csv, as float arrays (an empty cell: NaN, as
    write_csv writes one). A missing column (or an empty file) raises MissingColumns naming the file
    and the columns."""
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    missing = [c for c in columns if not rows or c not in rows[0]]
    if missing:
        raise MissingColumns(f"{path} has no {', '.join(missing)} column" + ("s" if len(missing) > 1 else ""))
    return {c: np.array([float(r[c]) if r[c] != "" else np.nan for r in rows]) for c in columns}


def write_npz(path: Path, **arrays) -> None:
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    write_bytes(path, buf.getvalue())


def _json_default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def _topmost_missing(path: Path) -> Path | None:
    top = None
    for p in (path, *path.parents):
        if p.exists():
            break
        top = p
    return top


def check_new_out(out: str | Path) -> Path:
    """``out`` as a Path where it is a new or empty folder (it is not made); FileExistsError naming --out
    where it is a file or a folder that holds something."""
    path = Path(out)
    if path.exists() and not path.is_dir():
        raise FileExistsError(f"--out {path} is a file; give the path of a new (or empty) folder")
    if path.exists() and any(path.iterdir()):
        raise FileExistsError(f"--out {path} already exists and is not empty; choose a new folder")
    return path


def prepare_run_dir(out: str | Path | None, name: str, root: str | Path = "runs") -> tuple[Path, Path | None]:
    """The run folder: ``out`` if given (must be new or empty), else runs/NAME/YYYYmmdd-HHMMSS[-k].

    Returns (the folder, the topmost folder this call created, or None where ``out`` existed), so that
    :func:`discard_run_dir` can take back what a failed start made.
    """
    if out is not None:
        path = check_new_out(out)
        top = _topmost_missing(path)
        path.mkdir(parents=True, exist_ok=True)
        return path, top
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    base = Path(root) / name / stamp
    path, k = base, 1
    while True:
        top = _topmost_missing(path)
        try:
            path.mkdir(parents=True, exist_ok=False)
            return path, top
        except FileExistsError:
            k += 1
            path = base.with_name(f"{stamp}-{k}")


def discard_run_dir(path: Path, top: Path | None) -> bool:
    """Takes back a run folder whose run failed before writing a result: removes its config.yaml and
    the folders up to ``top`` (as made by :func:`prepare_run_dir`) that are then empty. A folder with
    anything else in it (a time series, a checkpoint to resume from) is kept. True if it was removed."""
    path = Path(path)
    if any(p.name != "config.yaml" for p in path.iterdir()):
        return False
    (path / "config.yaml").unlink(missing_ok=True)
    if top is None:
        return False
    p = path
    while True:
        try:
            p.rmdir()  # only while empty: a parent shared with another run stays
        except OSError:
            break
        if p == top:
            break
        p = p.parent
    return not path.exists()


def write_png(path: Path, fig, dpi: int = 130) -> None:
    """A matplotlib figure as PNG, written atomically (tight layout; the saved box takes in a legend
    placed outside the panels)."""
    import io

    buf = io.BytesIO()
    fig.tight_layout()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    write_bytes(Path(path), buf.getvalue())
