"""Case grids: a YAML file of axes expanded into named runs (config path + overrides).

Format (see configs/paper/grid.yaml): ``base`` is a config path with ``{axis}`` placeholders,
``axes`` maps an axis name (a dotted config key, or a placeholder name) to its values, and
``layouts`` maps a layout name to fixed keys and further axes (lists). Every combination of the
axes within each layout is one run. :func:`expand_grid` checks the file's form (a :class:`GridError`
naming the file and the grid key); :func:`run_configs` builds and validates each run's config
(a :class:`GridError` naming the file, the run and the config field), as ``owsc grid`` (``--list``
too) does before any run.
"""

from __future__ import annotations

import itertools
import string
from dataclasses import dataclass
from pathlib import Path

import yaml

from ..config import Config, load_config
from ..errors import ConfigError

GRID_KEYS = ("base", "axes", "layouts")


class GridError(ConfigError):
    """A grid file that cannot be expanded, or a run of it whose config is invalid. The message names the
    file (and the run); ``field`` is the grid key (e.g. ``grid.layouts.single``) or the run's config field
    (e.g. ``pto.damping``); ``path`` the grid file, ``run`` the run's name (None for the file's form)."""

    def __init__(self, path, field: str, message: str, run: str | None = None):
        self.field, self.path, self.run, self.message = field, str(path), run, message
        where = f"grid {path}" + (f", run {run}" if run is not None else "")
        ValueError.__init__(self, f"{where}: {message}")


@dataclass(frozen=True)
class GridRun:
    name: str
    config_path: str
    overrides: tuple[str, ...]

    def config(self) -> Config:
        return load_config(self.config_path, list(self.overrides))


def _fmt(v) -> str:
    """A value as a run's name shows it (floats to 6 significant digits)."""
    return f"{v:g}" if isinstance(v, float) else str(v)


def _type(v) -> str:
    return "null" if v is None else type(v).__name__


def _read(path) -> dict:
    p = Path(path)
    if p.is_dir():
        raise GridError(path, "grid", "is a folder, not a grid file (a YAML file of base, axes and layouts)")
    if not p.is_file():
        raise GridError(path, "grid", "no such grid file")
    try:
        spec = yaml.safe_load(p.read_text())
    except (OSError, UnicodeDecodeError) as exc:
        raise GridError(path, "grid", f"cannot read it: {exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        what = " ".join(filter(None, (getattr(exc, "context", None), getattr(exc, "problem", None)))) or str(exc)
        raise GridError(path, "grid", f"invalid YAML{where}: {' '.join(what.split())}") from None
    if not isinstance(spec, dict):
        raise GridError(path, "grid", f"a grid file is a mapping of {', '.join(GRID_KEYS)}, got {_type(spec)}")
    return spec


def _bad(path, field: str, message: str) -> GridError:
    return GridError(path, field, f"config field '{field}': {message}")


def _placeholders(path, base: str) -> set[str]:
    """The ``{name}`` placeholders of ``base``; a GridError for one that is not a plain name."""
    try:
        fields = [f for _, f, _, _ in string.Formatter().parse(base) if f is not None]
    except ValueError as exc:
        raise _bad(path, "grid.base", f"cannot read its placeholders ({exc}): {base!r}") from None
    for f in fields:
        if not f.isidentifier():
            raise _bad(path, "grid.base", f"placeholder {{{f}}} is not an axis name (a plain name, e.g. {{wc}}): {base!r}")
    return set(fields)


def _axes(path, entries: dict, prefix: str, lists_only: bool) -> tuple[dict, dict]:
    """(fixed keys, axes) of a mapping of names to values (``lists_only``: the grid's ``axes``)."""
    fixed, axes = {}, {}
    for key, value in entries.items():
        field = f"{prefix}.{key}"
        if not isinstance(key, str) or not key.strip():
            raise _bad(path, field, "a key must be a dotted config key (e.g. pto.damping) or a placeholder of base")
        if isinstance(value, list) or lists_only:
            if not isinstance(value, list) or not value:
                raise _bad(path, field, "an axis needs a non-empty list of values")
            for v in value:
                if v is None or isinstance(v, dict):
                    raise _bad(path, field, f"an axis value must be a number, a string or a list, got {_type(v)}")
            axes[key] = value
        else:
            if "." not in key:
                raise _bad(path, field, "a fixed key must be a dotted config key (e.g. flaps.count); a placeholder of "
                                        f"base takes a list of values (an axis), e.g. {key}: [{_fmt(value)}]")
            if isinstance(value, dict):
                raise _bad(path, field, "a fixed value must be a number, a string or a list, got a mapping")
            fixed[key] = value
    return fixed, axes


def expand_grid(path: str | Path) -> list[GridRun]:
    """The runs of the grid file ``path``, in its order; a GridError (a ConfigError) naming the file and the
    grid key where the file is not a grid. The runs' configs are not loaded here: :func:`run_configs`."""
    spec = _read(path)
    for key in spec:
        if key not in GRID_KEYS:
            raise _bad(path, f"grid.{key}", f"unknown grid key (expected {', '.join(GRID_KEYS)})")
    if "base" not in spec:
        raise _bad(path, "grid.base", "a grid needs a 'base' config path")
    base = spec["base"]
    if not isinstance(base, str) or not base.strip():
        raise _bad(path, "grid.base", f"must be a config path (with {{axis}} placeholders), got {base!r}")
    needed = _placeholders(path, base)
    if not isinstance(spec.get("axes") or {}, dict):
        raise _bad(path, "grid.axes", f"must be a mapping of axis names to lists of values, got {_type(spec['axes'])}")
    _, axes = _axes(path, spec.get("axes") or {}, "grid.axes", lists_only=True)
    layouts = spec.get("layouts") or {"run": {}}
    if not isinstance(layouts, dict):
        raise _bad(path, "grid.layouts", f"must be a mapping of layout names to their keys, got {_type(layouts)}")
    runs, seen = [], set()
    for layout, entries in layouts.items():
        field = f"grid.layouts.{layout}"
        if not isinstance(layout, str) or not layout or any(c in layout for c in "/\\") or layout.strip() != layout:
            raise _bad(path, field, "a layout name must be a plain name (it starts its runs' names and folders)")
        if entries is not None and not isinstance(entries, dict):
            raise _bad(path, field, f"a layout must be a mapping of config keys to values (lists for axes), "
                                    f"got {_type(entries)}")
        fixed, own = _axes(path, entries or {}, field, lists_only=False)
        for key in fixed:
            if key in axes:
                raise _bad(path, f"{field}.{key}", "is also an axis of the grid (grid.axes); give it here as a list "
                                                    "to replace that axis for this layout")
        own_axes = {**axes, **own}
        for name in own_axes:
            if "." not in name and name not in needed:
                where = "grid.axes" if name in axes and name not in own else field
                raise _bad(path, f"{where}.{name}", f"is neither a dotted config key (e.g. pto.damping) nor a "
                                                    f"placeholder of base {base!r}")
        missing = sorted(needed - set(own_axes))
        if missing:
            raise _bad(path, "grid.base", f"placeholder {{{missing[0]}}} has no axis"
                                          + (f" in layout {layout}" if "layouts" in spec else ""))
        names = list(own_axes)
        for combo in itertools.product(*(own_axes[n] for n in names)):
            values = dict(zip(names, combo))
            placeholders = {k: v for k, v in values.items() if "." not in k}
            try:
                config_path = base.format(**placeholders)
            except (ValueError, TypeError, KeyError, IndexError, AttributeError) as exc:
                raise _bad(path, "grid.base", f"cannot fill in {placeholders}: {exc}") from None
            overrides = [f"{k}={_fmt(v)}" for k, v in {**fixed, **values}.items() if "." in k]
            tag = "_".join([layout] + [f"{k.split('.')[-1]}-{_fmt(v)}" for k, v in values.items()])
            if tag in seen:
                raise GridError(path, field if "layouts" in spec else "grid.axes",
                                f"two runs are named {tag} (an axis with a repeated value, or two that agree to 6 "
                                f"significant digits?)")
            if any(c in tag for c in "/\\") or tag in (".", ".."):
                raise GridError(path, field if "layouts" in spec else "grid.axes",
                                f"run name {tag!r} would not be one folder (a value holds / or \\)")
            seen.add(tag)
            runs.append(GridRun(tag, config_path, tuple(overrides)))
    return runs


def where_paths_are_read(config_path: str) -> str:
    """A hint for a run's config file that is not there: a grid's relative ``base`` is read from the working
    directory, not from the grid file's folder ("" where the file exists or the path is absolute)."""
    if Path(config_path).is_absolute() or Path(config_path).is_file():
        return ""
    return f" (a grid's base path is read from the working directory, {Path.cwd()}, not from the grid file's folder)"


def run_configs(runs: list[GridRun], sets: list[str] | tuple[str, ...] = (), grid="grid") -> list[Config]:
    """Each run's config with ``sets`` (KEY=VALUE, as ``--set``) on top, validated by load_config (no scene is
    built); a GridError naming ``grid``, the first bad run and its config field."""
    out = []
    for r in runs:
        try:
            out.append(load_config(r.config_path, list(r.overrides) + list(sets)))
        except ConfigError as exc:
            raise GridError(grid, exc.field, str(exc) + where_paths_are_read(r.config_path), run=r.name) from None
    return out
