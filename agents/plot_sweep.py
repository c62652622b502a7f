"""``owsc plot-sweep``: the paper's kinds of figures (Cui, Chen & Dai, Figs. 8-18) from a table of ``owsc sweep``.

    owsc plot-sweep TABLE [--compare TABLE2] [--out DIR]

TABLE: the ``results.parquet`` (or ``results.csv``) of owsc sweep, with the columns of agents.sweep.schema.
Rows that diverged (``diverged`` true, null powers) are left out and counted. Single: the rows of one flap;
dual: of two. Each figure is a PNG in DIR (default: TABLE's folder), written whole (temporary file + rename,
solver.running.output.write_png), a colour and marker per flap shape:

- ``cf_vs_damping.png`` (Figs. 8-10): single flap, total capture factor against damping, a panel per wave
  condition. Beside the SPH points, dashed, the linear theory of an isolated flap
  (solver.bodies.flap_theory.linear_response) over 0 to 1.1 x the panel's largest damping, its optimum one
  of the points: the config is configs/paper/<wave_condition>.yaml, else the file of that name that the
  grid's ``base`` gives (sweep.json's ``grid``, next to TABLE), with flaps.count=1 and the row's shape (no
  other override of the grid). A submerged flap has no theory (the legend says so); nor has a condition
  without a config (a note). Where rows have the clean window's capture factor (the flap before the paddle
  returns its reflection), it is drawn beside them, dotted with hollow markers.
- ``cf_dual_vs_damping.png`` (Figs. 8-10's pairs): dual, the pair's total capture factor against damping, a
  panel per wave condition (down) and spacing (across), dashed beside it the single flap of the same shape,
  condition and damping where the table has it (the paper draws them together: a pair above its single flap
  gains from the second flap).
- ``power_per_flap.png`` (Figs. 11-13): dual, mean power of flap 0 (solid) and flap 1 (dashed) against
  damping, a panel per wave condition (down) and spacing (across).
- ``dual_vs_single.png`` (Figs. 14-16): the paper's power increase of a pair, 100 (P_dual - P_single) /
  P_single %, P_single the single flap's of the same shape, condition and damping, against damping, panels as
  above; the line at 0 % marks a pair no better than one flap, the one at 100 % two isolated flaps. A pair
  whose single flap the table lacks, or whose single flap absorbed nothing, is left out.
- ``one_wavelength.png`` (the paper's section 5, 3: one wavelength the worst spacing): dual, the total power of the
  1 L pair over the least of the other spacings' of the same shape, condition and damping, against damping, a
  panel per wave condition (below 1: 1 L the worst), one scale for all; hollow markers where the case lacks a
  spacing of the table's dual rows (a grid still running): its ratio can only rise with it.
- ``power_by_shape.png`` (Fig. 18): bars of the best total power over the dampings, per shape, grouped by
  wave condition; a panel for the single flap and one per dual spacing.
- ``speed_accuracy.png``, with ``--compare TABLE2`` (the same cases at another resolution): for each case
  healthy in both tables, 100 |P - P_ref| / |P_ref| of the total power, P_ref that of the table of the
  smaller dp (TABLE if equal), against each table's ``wall_time_per_tank_s``: a point set per table,
  labelled with its dp. The median and largest difference are printed.

A figure whose rows the table lacks (no dual case, say) is skipped with a printed note. ``figures.json``:
the tables, their row and diverged counts, the figures written, those skipped with why, the notes and the
speed/accuracy summary. Exit codes: 0 done; 2 bad input (``owsc plot-sweep: error: ...``: TABLE or TABLE2
missing, unreadable or lacking a sweep table's columns, named with the columns).
"""

from __future__ import annotations

import argparse
import glob
import json
import re
import statistics
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
SHAPES = ("rectangular", "cylindrical", "elliptical", "diamond")  # the paper's order; other shapes follow
ONE_WAVELENGTH = 1.0  # the paper's worst spacing of a pair, flaps.spacing_wavelengths
MARKERS = "osD^v<>p"
OPTIONAL_COLUMNS = ("calibration_factor", "incident_height_measured_m", "excluded_particles", "clean_window_start_s",
                    "clean_window_end_s", "power_clean_total_w", "capture_factor_clean_total",
                    "steps_per_tank")  # added after the first tables
THEORY_POINTS = 40
DAMPING_LABEL = "PTO damping (N m s/rad per m)"


def read_table(path: Path) -> list[dict]:
    """The rows of a sweep table (CSV by its suffix, else Parquet); ValueError naming the file and the fault."""
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    from .sweep import schema

    if not path.is_file():
        raise ValueError(f"no such file {path}")
    try:
        table = pacsv.read_csv(path) if path.suffix == ".csv" else pq.read_table(path)
    except (OSError, ValueError) as e:  # pyarrow.ArrowInvalid is a ValueError
        raise ValueError(f"{path} is not a readable table: {e}") from None
    missing = [c for c in schema(1).names if c not in table.column_names and c not in OPTIONAL_COLUMNS]
    if missing:
        raise ValueError(f"{path} is not an owsc sweep table: it lacks the columns {', '.join(missing)}")
    if table.num_rows == 0:
        raise ValueError(f"{path} holds no rows")
    flaps = sum(1 for c in table.column_names if re.fullmatch(r"power_\d+_w", c))
    for field in schema(max(flaps, 1)):
        if field.name in table.column_names and not _holds(table.schema.field(field.name).type, field.type):
            raise ValueError(f"{path}: column {field.name} holds {table.schema.field(field.name).type} values; "
                             f"a sweep table's are {field.type}")
    rows = table.to_pylist()
    for r in rows:
        bad = [k for k, v in r.items() if isinstance(v, float) and not np.isfinite(v)]
        if bad:  # a sweep writes a case that failed as a diverged row with null numbers and its cause
            raise ValueError(f"{path}: case {r['case']}: {bad[0]} is {r[bad[0]]}, which no sweep writes")
    return [{**dict.fromkeys(OPTIONAL_COLUMNS), **r} for r in rows]


def _holds(actual, expected) -> bool:
    """Whether a column of pyarrow type ``actual`` can hold a sweep table's ``expected`` values (a CSV's
    integers for its floats; an all-empty column's nulls for any)."""
    import pyarrow.types as t

    if t.is_null(actual) or actual == expected:
        return True
    if t.is_floating(expected):
        return t.is_floating(actual) or t.is_integer(actual)
    if t.is_integer(expected):
        return t.is_integer(actual)
    return False


def healthy(rows: list[dict]) -> list[dict]:
    return [r for r in rows if not r["diverged"] and r["power_total_w"] is not None]


def _key(v):
    """Sort key: shapes in the paper's order, then values; None (flaps placed by x, no spacing) last."""
    if v is None:
        return (len(SHAPES) + 1, 0.0)
    return (SHAPES.index(v), 0.0) if v in SHAPES else (len(SHAPES), v)


def _spacing(s) -> str:
    return "flaps placed by x" if s is None else f"spacing {s:g} L"


def _by(rows: list[dict], *keys) -> dict[tuple, list[dict]]:
    """``rows`` grouped by their values of ``keys``, in sorted order (shapes in the paper's), each group by damping."""
    out: dict[tuple, list[dict]] = {}
    for r in rows:
        out.setdefault(tuple(r[k] for k in keys), []).append(r)
    return {k: sorted(out[k], key=lambda r: r["damping"]) for k in sorted(out, key=lambda k: [_key(v) for v in k])}


def cases_by_spacing(rows: list[dict], value) -> dict[tuple, dict[float, float]]:
    """Per (shape, condition, damping) of the dual rows with spacing 1 L and another: {spacing: value(dual row)}
    (rows without a spacing, or whose value is None, left out): the cases of the claims on spacings."""
    dual = [r for r in rows if r["flaps"] == 2]
    cases = {}
    for key, group in _by(dual, "shape", "wave_condition", "damping").items():
        spacings = {r["spacing_wavelengths"]: v for r in group
                    if r["spacing_wavelengths"] is not None and (v := value(r)) is not None}
        if ONE_WAVELENGTH in spacings and len(spacings) >= 2:
            cases[key] = spacings
    return cases


def dual_spacings(rows: list[dict]) -> list[float]:
    """The spacings of the table's dual rows, sorted (flaps placed by x left out)."""
    return sorted({r["spacing_wavelengths"] for r in rows if r["flaps"] == 2 and r["spacing_wavelengths"] is not None})


def least_other_spacing(spacings: dict[float, float]) -> float:
    """A case of cases_by_spacing: the spacing other than 1 L of the least value."""
    return min((s for s in spacings if s != ONE_WAVELENGTH), key=spacings.get)


def over_the_others_least(spacings: dict[float, float]) -> float | None:
    """A case of cases_by_spacing: its 1 L value over the least of its other spacings' (None where that least is
    not above zero)."""
    least = spacings[least_other_spacing(spacings)]
    return spacings[ONE_WAVELENGTH] / least if least > 0 else None


def one_wavelength_least(spacings: dict[float, float]) -> bool:
    """A case of cases_by_spacing: whether its 1 L value is below every other spacing's (a tie is not)."""
    return all(spacings[ONE_WAVELENGTH] < v for s, v in spacings.items() if s != ONE_WAVELENGTH)


def _condition_grid(n: int):
    """A figure of n panels, three across, the spare ones hidden: (fig, axes)."""
    ncols = min(3, n)
    fig, axes = _subplots(-(-n // ncols), ncols)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, axes


def _style(shape: str) -> dict:
    i = SHAPES.index(shape) if shape in SHAPES else len(SHAPES) + sum(map(ord, shape)) % 4
    return {"color": f"C{i}", "marker": MARKERS[i]}


def _subplots(nrows: int, ncols: int):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(nrows, ncols, squeeze=False, figsize=(4.2 * ncols, 3.3 * nrows))
    return fig, axes


def _condition_spacing_panels(rows: list[dict]) -> tuple:
    """A figure of a panel per wave condition (down) and spacing (across); those without rows hidden."""
    groups = _by(rows, "wave_condition", "spacing_wavelengths")
    conds = sorted({c for c, _ in groups}, key=_key)
    spacings = sorted({s for _, s in groups}, key=_key)
    fig, axes = _subplots(len(conds), len(spacings))
    for i, c in enumerate(conds):
        for j, s in enumerate(spacings):
            axes[i][j].set_visible((c, s) in groups)
    return fig, [(axes[conds.index(c)][spacings.index(s)], f"{c}, {_spacing(s)}", g) for (c, s), g in groups.items()]


def _finish(ax, title: str, ylabel: str, xlabel: str = DAMPING_LABEL, legend: bool = True) -> None:
    ax.set_title(title, fontsize=9)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    if legend:
        ax.legend(fontsize=6)


def _shared_legend(fig, axes, used: int, shapes: list[str], kinds: list[tuple[str, dict]]) -> None:
    """One legend for the panels (in the first unused panel, else beside them): a colour and marker per
    shape, then a line style per kind of curve, so that six curves a panel do not hide points under legends."""
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], ls="-", label=s, **_style(s)) for s in shapes]
    handles += [Line2D([], [], color="k", label=label, **style) for label, style in kinds]
    if used < axes.size:
        spare = axes.flat[used]
        spare.set_visible(True)
        spare.axis("off")
        spare.legend(handles=handles, loc="center", fontsize=8, frameon=False)
    else:
        fig.legend(handles=handles, loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8, frameon=False)


def config_for(wave_condition: str, table: Path) -> Path | None:
    """configs/paper/<wave_condition>.yaml, else the file of that stem that the base of TABLE's grid
    (sweep.json next to it) names, its ``{axis}`` placeholders taken as wildcards; None if neither."""
    import yaml

    paper = REPO / "configs" / "paper" / f"{wave_condition}.yaml"
    try:
        grid = Path(json.loads((table.parent / "sweep.json").read_text())["grid"])
        grid = grid if grid.is_file() else REPO / grid  # the sweep ran from the checkout, most likely
        base = yaml.safe_load(grid.read_text())["base"]
    except (OSError, ValueError, KeyError, TypeError, yaml.YAMLError):
        return paper if paper.is_file() else None
    for pattern in (base, str(REPO / base)):  # the grid's own file first: relative to the working folder, the checkout
        for p in sorted(glob.glob(re.sub(r"\{[^}]*\}", "*", pattern))):
            if Path(p).stem == wave_condition:
                return Path(p)
    return paper if paper.is_file() else None


def theory_curve(config_path, shape: str, nu_max: float, points: int = THEORY_POINTS):
    """Linear theory of one isolated flap of ``shape`` in the wave of ``config_path``: (dampings from 0 to
    ``nu_max``, the optimum among them where it is below nu_max; their capture factors; linear_response at
    damping 0, which holds the optimum), or None where the flap is submerged."""
    from solver.bodies.flap_theory import linear_response
    from solver.config import load_config
    from solver.scene.build import resolve_wave_scene

    cfg, scene = resolve_wave_scene(load_config(str(config_path), ["flaps.count=1", f"flaps.shape={shape}"]))

    def at(nu: float):
        return linear_response(cfg.flaps, cfg.tank.water_depth_m, scene.height_m, scene.period_s, nu)

    first = at(0.0)
    if first is None:
        return None
    nus = set(np.linspace(0.0, nu_max, points).tolist())
    if first["optimal_damping_n_m_s"] <= nu_max:
        nus.add(first["optimal_damping_n_m_s"])
    nus = sorted(nus)
    return nus, [at(nu)["capture_factor"] for nu in nus], first


def theory_source(table: Path, notes: list[str]):
    """theory(wave_condition, shape, nu_max) -> (dampings, capture factors) or why there is none, cached;
    the reasons go into ``notes`` once each."""
    cache: dict = {}

    def note(text: str) -> str:
        if text not in notes:
            notes.append(text)
        return text

    def theory(wc: str, shape: str, nu_max: float):
        key = (wc, shape, nu_max)
        if key not in cache:
            path = config_for(wc, table)
            if path is None:
                note(f"{wc}: no configs/paper/{wc}.yaml nor a file of that name from the grid's base: no linear theory")
                cache[key] = "no linear theory (no config)"
            else:
                try:
                    curve = theory_curve(path, shape, nu_max)
                except (ValueError, OSError) as e:  # solver.ConfigError is a ValueError
                    cache[key] = note(f"no linear theory for {wc} {shape}: {e}")
                else:
                    if curve is None:
                        note(f"{wc}: the flap is submerged: no linear theory")
                    cache[key] = curve[:2] if curve else "no linear theory (submerged flap)"
        return cache[key]

    return theory


# The CF figure's kinds of curve: (legend entry, line style); a shape's colour and marker go on top
# (theory's curve keeps only the colour). One definition for the curves and the shared legend.
CF_CURVES = {
    "window": ("SPH, over the window", {"ls": "-"}),
    "clean": ("SPH, clean window (before the paddle returns the reflection)", {"ls": ":", "mfc": "none"}),
    "theory": ("linear theory (open sea)", {"ls": "--", "lw": 1}),
}


def plot_cf_vs_damping(single: list[dict], theory):
    """Figs. 8-10; ``theory`` as theory_source's. A figure, or why there is none. Every curve keeps its
    label ("<shape> SPH", "<shape> SPH, clean window", "<shape> linear theory"); one legend serves all panels."""
    if not single:
        return "no single-flap case"
    panels = _by(single, "wave_condition")
    fig, axes = _condition_grid(len(panels))
    drawn = {"window"}  # the kinds of curve drawn, for the legend
    for ax, ((wc,), rows) in zip(axes.flat, panels.items()):
        nu_max, missing = 1.1 * max(r["damping"] for r in rows), []
        for (shape,), g in _by(rows, "shape").items():
            st = _style(shape)
            ax.plot([r["damping"] for r in g], [r["capture_factor_total"] for r in g], label=f"{shape} SPH",
                    **CF_CURVES["window"][1], **st)
            clean = [r for r in g if r.get("capture_factor_clean_total") is not None]
            if clean:  # before the paddle returns the flap's reflection: hollow markers, dotted
                ax.plot([r["damping"] for r in clean], [r["capture_factor_clean_total"] for r in clean],
                        label=f"{shape} SPH, clean window", **CF_CURVES["clean"][1], **st)
                drawn.add("clean")
            curve = theory(wc, shape, nu_max)
            if isinstance(curve, str):
                missing += [curve] if curve not in missing else []
            else:
                ax.plot(*curve, color=st["color"], label=f"{shape} linear theory", **CF_CURVES["theory"][1])
                drawn.add("theory")
        if missing:
            ax.text(0.03, 0.03, "\n".join(missing), transform=ax.transAxes, fontsize=7, va="bottom")
        _finish(ax, f"{wc}, single flap", "capture factor (total)", legend=False)
    kinds = [(label, dict(style, marker=None if kind == "theory" else "o"))
             for kind, (label, style) in CF_CURVES.items() if kind in drawn]
    _shared_legend(fig, axes, len(panels), sorted({r["shape"] for r in single}, key=_key), kinds)
    return fig


def plot_power_per_flap(dual: list[dict]):
    """Figs. 11-13: a figure, or why there is none."""
    if not dual:
        return "no dual-flap case"
    fig, panels = _condition_spacing_panels(dual)
    for ax, title, rows in panels:
        for (shape,), g in _by(rows, "shape").items():
            for f, ls in ((0, "-"), (1, "--")):
                ax.plot([r["damping"] for r in g], [r[f"power_{f}_w"] for r in g], ls, label=f"{shape} flap {f}",
                        **_style(shape))
        _finish(ax, title, "mean power per flap (W/m)")
    return fig


def _single_reference(single: list[dict], column: str) -> dict[tuple, float]:
    """``column`` of the single-flap rows by (shape, wave condition, damping): what a pair is set against."""
    return {(r["shape"], r["wave_condition"], r["damping"]): r[column] for r in single}


# The pairs' CF figure's kinds of curve, as CF_CURVES: one definition for the curves and the shared legend.
PAIR_CURVES = {"pair": ("pair, total", {"ls": "-"}), "single": ("single flap", {"ls": "--", "lw": 1})}


def plot_cf_dual_vs_damping(dual: list[dict], single: list[dict]):
    """Figs. 8-10's pairs: a figure, or why there is none. One legend, beside the panels, serves them all."""
    if not dual:
        return "no dual-flap case"
    ref = _single_reference(single, "capture_factor_total")
    fig, panels = _condition_spacing_panels(dual)
    drawn = {"pair"}
    for ax, title, rows in panels:
        for (shape,), g in _by(rows, "shape").items():
            st = _style(shape)
            ax.plot([r["damping"] for r in g], [r["capture_factor_total"] for r in g], label=f"{shape} pair",
                    **PAIR_CURVES["pair"][1], **st)
            alone = [(r["damping"], ref[k]) for r in g if (k := (shape, r["wave_condition"], r["damping"])) in ref]
            if alone:
                ax.plot(*zip(*alone), color=st["color"], label=f"{shape} single flap", **PAIR_CURVES["single"][1])
                drawn.add("single")
        _finish(ax, title, "capture factor (total)", legend=False)
    all_panels = np.array(fig.axes)  # hidden ones among them: the legend goes beside the figure
    _shared_legend(fig, all_panels, all_panels.size, sorted({r["shape"] for r in dual}, key=_key),
                   [(label, dict(style, marker="o" if kind == "pair" else None))
                    for kind, (label, style) in PAIR_CURVES.items() if kind in drawn])
    return fig


def plot_dual_vs_single(dual: list[dict], single: list[dict]):
    """Figs. 14-16: a figure, or why there is none."""
    if not dual:
        return "no dual-flap case"
    ref = _single_reference(single, "power_total_w")
    pairs = [{**r, "increase": 100.0 * (r["power_total_w"] / ref[k] - 1.0)}
             for r in dual if ref.get(k := (r["shape"], r["wave_condition"], r["damping"]), 0) > 0]
    if not pairs:
        return "no dual case has a single case of its shape, wave condition and damping with power > 0"
    fig, panels = _condition_spacing_panels(pairs)
    for ax, title, rows in panels:
        for level in (0.0, 100.0):  # no better than one flap; two isolated flaps
            ax.axhline(level, color="k", lw=0.8)
        for (shape,), g in _by(rows, "shape").items():
            ax.plot([r["damping"] for r in g], [r["increase"] for r in g], "-", label=shape, **_style(shape))
        _finish(ax, title, "(P dual - P single) / P single (%)")
    return fig


def plot_one_wavelength(dual: list[dict]):
    """The 1 L pair's total over the least of the other spacings': a figure, or why there is none."""
    if not dual:
        return "no dual-flap case"
    every = set(dual_spacings(dual))
    ratios = [{"shape": shape, "wave_condition": wc, "damping": nu, "ratio": ratio, "complete": every <= set(g)}
              for (shape, wc, nu), g in cases_by_spacing(dual, lambda r: r["power_total_w"]).items()
              if (ratio := over_the_others_least(g)) is not None]
    if not ratios:
        return "no dual case with spacing 1 L and another whose other spacings absorbed anything"
    panels = _by(ratios, "wave_condition")
    fig, axes = _condition_grid(len(panels))
    lo, hi = min(min(r["ratio"] for r in ratios), 1.0), max(max(r["ratio"] for r in ratios), 1.0)
    pad = max(0.05 * (hi - lo), 0.02)
    for ax, ((wc,), rows) in zip(axes.flat, panels.items()):
        ax.set_ylim(lo - pad, hi + pad)  # one scale for every condition: the penalty of 1 L compares across them
        ax.axhline(1.0, color="k", lw=0.8)
        for (shape,), g in _by(rows, "shape").items():
            style = _style(shape)
            ax.plot([r["damping"] for r in g], [r["ratio"] for r in g], "-", color=style["color"])
            for complete in (True, False):
                pts = [r for r in g if r["complete"] == complete]
                ax.plot([r["damping"] for r in pts], [r["ratio"] for r in pts], ls="none", marker=style["marker"],
                        color=style["color"], mfc=style["color"] if complete else "none")
        _finish(ax, wc, "P 1 L / least P other spacings", legend=False)
    kinds = [("every spacing of the table", {"marker": "o", "ls": "none"})]
    if not all(r["complete"] for r in ratios):
        kinds.append(("a spacing missing", {"marker": "o", "ls": "none", "mfc": "none"}))
    _shared_legend(fig, axes, len(panels), sorted({r["shape"] for r in ratios}, key=_key), kinds)
    return fig


def plot_power_by_shape(single: list[dict], dual: list[dict]):
    """Fig. 18: a figure, or why there is none."""
    panels = ([("single flap", single)] if single else []) + [
        (f"dual, {_spacing(s)}", g) for (s,), g in _by(dual, "spacing_wavelengths").items()]
    if not panels:
        return "no single- or dual-flap case"
    fig, axes = _subplots(1, len(panels))
    for ax, (title, rows) in zip(axes[0], panels):
        best = {k: max(r["power_total_w"] for r in g) for k, g in _by(rows, "wave_condition", "shape").items()}
        conds = sorted({c for c, _ in best}, key=_key)
        shapes = sorted({s for _, s in best}, key=_key)
        width = 0.8 / len(shapes)
        for k, shape in enumerate(shapes):
            x = [i + (k - (len(shapes) - 1) / 2) * width for i, c in enumerate(conds) if (c, shape) in best]
            ax.bar(x, [best[c, shape] for c in conds if (c, shape) in best], width, color=_style(shape)["color"], label=shape)
        ax.set_xticks(range(len(conds)), conds)
        _finish(ax, title, "best mean power over dampings (W/m)", "wave condition")
    return fig


def _dp_label(rows: list[dict]) -> str:
    dps = sorted({r["dp_m"] for r in rows if r["dp_m"] is not None})
    return "dp ?" if not dps else f"dp {dps[0]:g} m" if len(dps) == 1 else f"dp {dps[0]:g}-{dps[-1]:g} m"


def accuracy(rows: list[dict], other: list[dict], names: tuple[str, str]):
    """The speed/accuracy summary of two tables' healthy rows (per case: % difference, wall times), or why
    there is none. Reference: the table of the smaller median dp (the first if equal)."""
    tables = [{r["case"]: r for r in healthy(t)} for t in (rows, other)]
    dp = [statistics.median([r["dp_m"] for r in t.values() if r["dp_m"] is not None] or [0.0]) for t in tables]
    ref = 0 if dp[0] <= dp[1] else 1
    common = [c for c in tables[0] if c in tables[1]]
    cases = {c: 100 * abs(tables[1 - ref][c]["power_total_w"] - tables[ref][c]["power_total_w"])
             / abs(tables[ref][c]["power_total_w"]) for c in common if tables[ref][c]["power_total_w"] != 0}
    if not cases:
        return "no case is healthy in both tables with a non-zero reference power"
    worst = max(cases, key=cases.get)
    return {"tables": list(names), "reference": names[ref], "cases": len(cases),
            "zero_reference_power": len(common) - len(cases),
            "median_percent": statistics.median(cases.values()), "max_percent": cases[worst], "max_case": worst,
            "dp": [_dp_label([t[c] for c in cases]) for t in tables],
            "median_wall_time_per_tank_s": [statistics.median(t[c]["wall_time_per_tank_s"] for c in cases) for t in tables],
            "percent_difference": cases,
            "wall_time_per_tank_s": [[t[c]["wall_time_per_tank_s"] for c in cases] for t in tables]}


def plot_speed_accuracy(acc: dict):
    fig, axes = _subplots(1, 1)
    ax = axes[0][0]
    y = list(acc["percent_difference"].values())
    for name, dp, walls, marker in zip(acc["tables"], acc["dp"], acc["wall_time_per_tank_s"], "os"):
        ax.plot(walls, y, marker, ls="none", label=f"{dp} ({name})")
    if all(w > 0 for walls in acc["wall_time_per_tank_s"] for w in walls):
        ax.set_xscale("log")
    _finish(ax, f"{acc['cases']} cases, reference {acc['reference']}", "|P total - P ref| / P ref (%)",
            "wall time per tank (s)")
    return fig


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="owsc plot-sweep", description=__doc__.split("\n\n")[0])
    p.add_argument("table", metavar="TABLE", help="results.parquet (or results.csv) of owsc sweep")
    p.add_argument("--compare", default=None, metavar="TABLE2",
                   help="a table of the same cases at another resolution: speed_accuracy.png")
    p.add_argument("--out", default=None, metavar="DIR", help="folder of the figures (default: TABLE's folder)")
    return p


def _name(path: Path) -> str:
    return f"{path.parent.name}/{path.name}" if path.parent.name else path.name


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(sys.argv[1:] if argv is None else list(argv))
    table, compare = Path(args.table), args.compare and Path(args.compare)
    try:
        rows = read_table(table)
        other = read_table(compare) if compare else None
    except ValueError as e:
        parser.error(str(e))
    out = Path(args.out) if args.out else table.parent
    if out.exists() and not out.is_dir():
        parser.error(f"argument --out: {out} is a file; give a folder")
    try:
        import matplotlib.pyplot as plt
    except ImportError:
        parser.error("the figures need matplotlib (pip install matplotlib)")
    from solver.running import output

    ok = healthy(rows)
    single, dual = [r for r in ok if r["flaps"] == 1], [r for r in ok if r["flaps"] == 2]
    notes = [f"{len(rows) - len(ok)} of {len(rows)} rows of {table} diverged: left out"] if len(ok) < len(rows) else []
    if len(single) + len(dual) < len(ok):
        notes.append(f"{len(ok) - len(single) - len(dual)} rows of more than two flaps: not drawn")
    acc = accuracy(rows, other, (_name(table), _name(compare))) if other is not None else "no --compare table"
    figures = {"cf_vs_damping": lambda: plot_cf_vs_damping(single, theory_source(table, notes)),
               "cf_dual_vs_damping": lambda: plot_cf_dual_vs_damping(dual, single),
               "power_per_flap": lambda: plot_power_per_flap(dual),
               "dual_vs_single": lambda: plot_dual_vs_single(dual, single),
               "one_wavelength": lambda: plot_one_wavelength(dual),
               "power_by_shape": lambda: plot_power_by_shape(single, dual),
               "speed_accuracy": lambda: acc if isinstance(acc, str) else plot_speed_accuracy(acc)}
    written, skipped = [], {}
    for name, make in figures.items():
        fig = make()
        if isinstance(fig, str):
            skipped[f"{name}.png"] = fig
            print(f"{name}.png skipped: {fig}")
            continue
        output.write_png(out / f"{name}.png", fig)
        plt.close(fig)
        written.append(f"{name}.png")
    for text in notes:
        print(f"note: {text}")
    if isinstance(acc, dict):
        print(f"speed/accuracy: {acc['cases']} cases in both tables; |P total - P ref| / P ref median "
              f"{acc['median_percent']:.3g} %, max {acc['max_percent']:.3g} % ({acc['max_case']}); reference "
              f"{acc['reference']}; wall time per tank, median: " + ", ".join(
                  f"{w:.3g} s ({dp}, {n})" for n, dp, w in zip(acc["tables"], acc["dp"], acc["median_wall_time_per_tank_s"])))
    output.write_json(out / "figures.json", {
        "table": str(table), "compare": str(compare) if compare else None, "rows": len(rows),
        "diverged": len(rows) - len(ok), "compare_rows": len(other) if other is not None else None,
        "compare_diverged": len(other) - len(healthy(other)) if other is not None else None,
        "written": written, "skipped": skipped, "notes": notes, "speed_accuracy": acc if isinstance(acc, dict) else None})
    print(f"{len(written)} figures, {len(skipped)} skipped; {len(rows) - len(ok)} of {len(rows)} rows diverged "
          f"(left out); wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
