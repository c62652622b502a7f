"""Case grids: a YAML file of axes expanded into named runs (config path + overrides).

Format (see configs/paper/grid.yaml): ``base`` is a config path with ``{axis}`` placeholders,
``axes`` maps an axis name (a dotted config key, or a placeholder name) to its values, and
``layouts`` maps a layout name to fixed keys and further axes (lists). Every combination of the
axes within each layout is one run; each run's config is validated when it is built.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path

import yaml

from ..config import Config, load_config
from ..errors import ConfigError


@dataclass(frozen=True)
class GridRun:
    name: str
    config_path: str
    overrides: tuple[str, ...]

    def config(self) -> Config:
        return load_config(self.config_path, list(self.overrides))


def _fmt(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def expand_grid(path: str | Path) -> list[GridRun]:
    spec = yaml.safe_load(Path(path).read_text())
    if not isinstance(spec, dict) or "base" not in spec:
        raise ConfigError("grid.base", f"{path}: a grid needs a 'base' config path")
    for key in spec:
        if key not in ("base", "axes", "layouts"):
            raise ConfigError(f"grid.{key}", "unknown grid key (expected base, axes, layouts)")
    axes = dict(spec.get("axes") or {})
    layouts = spec.get("layouts") or {"run": {}}
    runs = []
    for layout, entries in layouts.items():
        fixed = {k: v for k, v in (entries or {}).items() if not isinstance(v, list)}
        own_axes = {**axes, **{k: v for k, v in (entries or {}).items() if isinstance(v, list)}}
        names = list(own_axes)
        for i, name in enumerate(names):
            if not isinstance(own_axes[name], list) or not own_axes[name]:
                raise ConfigError(f"grid.axes.{name}", "an axis needs a non-empty list of values")
        for combo in itertools.product(*(own_axes[n] for n in names)):
            values = dict(zip(names, combo))
            placeholders = {k: v for k, v in values.items() if "." not in k}
            try:
                base = spec["base"].format(**placeholders)
            except KeyError as err:
                raise ConfigError("grid.base", f"placeholder {err} has no axis") from None
            overrides = [f"{k}={_fmt(v)}" for k, v in {**fixed, **values}.items() if "." in k]
            tag = "_".join([layout] + [f"{k.split('.')[-1]}-{_fmt(v)}" for k, v in values.items()])
            runs.append(GridRun(tag, base, tuple(overrides)))
    return runs
