"""``owsc conclusions``: the paper's conclusions (Cui, Chen & Dai, sections 4.2 and 5) tested one by one
on a table of ``owsc sweep``.

    owsc conclusions TABLE [--out DIR]

TABLE: ``results.parquet`` (or ``results.csv``) of owsc sweep (agents.plot_sweep.read_table checks it).
Rows that diverged are left out and counted. Each claim below is a function of the healthy rows that
returns a Verdict: whether it holds on this table (True / False, or None where the table lacks the rows
it needs, with the reason), a sentence of evidence and the counts behind it. Claims 5, 7, 9 and 10 name
the cases, curves or rows against them in their evidence (the first MAX_NAMED) and list them all in their
counts. Claims 3, 5, 9 and 10, which hold in most cases, count them per wave condition too and name the
conditions where they fail (``by_condition``, ``conditions_against``); claims 5 and 10 say there how many
cases lack a spacing of the table's dual rows, as a grid still running leaves them (a spacing added can only
take cases from 1 L). "Best" of a curve is its largest value over the table's dampings; a case pairs rows of
equal shape, wave condition and damping.

1. ``rectangular_best``: the rectangular flap absorbs the most (section 5, 1): per layout, spacing and
   condition with two shapes or more, the shape of the best total power; holds where rectangular is
   the best in more than half of them.
2. ``single_cf_at_most_half``: a single flap's capture factor stays at or below 0.5, the limit of a
   two-dimensional body that radiates to both sides: holds where no single row exceeds it. Where the table has
   the clean window's CF (before the paddle returns the flaps' reflections), its largest is given beside it.
3. ``dual_beats_single``: the dual total exceeds the single power in most cases (section 5, 2); the case
   of the least ratio dual / single is named.
4. ``dual_below_two_singles``: the dual total is below twice the single power, two isolated flaps
   (section 5): holds where it is in every case; the case of the largest ratio is named.
5. ``one_wavelength_worst``: one wavelength is the worst spacing (section 5, 3): per shape, condition
   and damping with spacing 1 L and another, the spacing of the least dual total; holds where it is
   1 L in more than half.
6. ``cf_falls_with_depth``: the capture factor falls as the water deepens (section 5, 4): per layout,
   spacing and shape over conditions of two depths or more, the best capture factor averaged per
   depth; holds where it falls from each depth to the next in more than half the curves.
7. ``optimum_damping_when_deeper``: with water deeper than the flap's top (by more than
   LEVEL_TOLERANCE_M), the capture factor has an optimum damping (section 5, 4): holds where more than
   half of those curves of three dampings or more peak inside the damping range, not at its ends. The
   fractions for water level with the flap's top (WC3-4) and below it (WC1-2) are given beside it.
8. ``cf_falls_from_least_damping``: with the water at the flap's top or below it (within LEVEL_TOLERANCE_M
   or lower: WC1-4), the capture factor falls as the damping rises from the least (section 4.2.2.1, Figs.
   8-9): holds where more than half of those curves of three dampings or more fall at every step; the
   counts for water below the flap's top and level with it are given apart.
9. ``flap_one_beats_flap_two``: the flap nearer the paddle absorbs more (section 4.2): holds where
   power_0 > power_1 in more than half the dual rows.
10. ``flaps_closest_at_one_wavelength``: the two flaps differ least at a spacing of one wavelength (section
   4.2.2.1): per shape, condition and damping with spacing 1 L and another, the flaps' difference
   abs(P_I - P_II) / (P_I + P_II); holds where it is least at 1 L in more than half. Whether the difference
   is "not significant", as the paper has it, is the reader's call: the evidence gives its range by spacing.

Depths and the flap's top (``flaps.hinge_height_m + flaps.length_m``) come from each condition's
config, found as plot-sweep finds it (agents.plot_sweep.config_for). Writes ``conclusions.json`` and
``conclusions.md`` (the rows against the grid's cases where sweep.json beside TABLE gives them, as a grid
still running has fewer; claim, verdict, evidence; below them the dual rows' ranges by condition, spacing and shape,
agents.dual_ranges) into DIR (default: TABLE's folder), each whole. Exit codes:
0 done (whatever the verdicts); 2 bad input (``owsc conclusions: error: ...``).
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import asdict, dataclass, field
from pathlib import Path

from . import dual_ranges
from .plot_sweep import (ONE_WAVELENGTH, _by, _key, _spacing, cases_by_spacing, config_for, dual_spacings, healthy,
                         least_other_spacing, one_wavelength_least, read_table)

SINGLE_CF_LIMIT = 0.5  # a 2D body radiating symmetrically absorbs at most half the incident flux
# Water within this of the flap's top is level with it: WC3-4's 0.448 m stands 3 mm over the 0.445 m flap,
# and the paper counts them as "the flap's height" (its Fig. 9), apart from WC5-6's submerged flap (Fig. 10).
LEVEL_TOLERANCE_M = 0.01


def submergence(depth_m: float, flap_top_m: float) -> str:
    """'submerged', 'level' or 'piercing': the water against the flap's top (LEVEL_TOLERANCE_M)."""
    if depth_m > flap_top_m + LEVEL_TOLERANCE_M:
        return "submerged"
    return "level" if depth_m >= flap_top_m - LEVEL_TOLERANCE_M else "piercing"


@dataclass
class Verdict:
    claim: str
    paper: str
    holds: bool | None
    evidence: str
    counts: dict = field(default_factory=dict)


def _best(rows: list[dict], key: str) -> float:
    return max(r[key] for r in rows)


def _most(k: int, n: int) -> bool:
    return 2 * k > n


MAX_NAMED = 5  # exceptions named in a claim's evidence; beyond this many only the first are


def _exceptions(labels: list[str]) -> str:
    """"; not so: a, b" naming a claim's exceptions (the first MAX_NAMED of them), or "" where there are none."""
    if not labels:
        return ""
    more = f" and {len(labels) - MAX_NAMED} more" if len(labels) > MAX_NAMED else ""
    return "; not so: " + ", ".join(labels[:MAX_NAMED]) + more


def _case_label(key: tuple) -> str:
    """A (shape, condition, damping) case of the spacing claims, as 'wc5 elliptical nu = 10'."""
    shape, wc, damping = key
    return f"{wc} {shape}" + ("" if damping is None else f" nu = {damping:g}")


def _curve_label(row: dict) -> str:
    """The layout of a damping curve, as 'wc5 diamond single' or 'wc5 diamond pair at 0.68 L'."""
    layout = "single" if row["flaps"] == 1 else (
        "pair" if row["spacing_wavelengths"] is None else f"pair at {row['spacing_wavelengths']:g} L")
    return f"{row['wave_condition']} {row['shape']} {layout}"


def _by_condition(flags, notes: dict | None = None) -> tuple[dict, list, str]:
    """Tallies a claim's cases per wave condition from (condition, hit) pairs: {condition: [hits, cases]}, the
    conditions where it fails (hits at most half), and "; by condition: wc1 24 of 24, ..." naming them after it;
    ``notes`` adds a remark to a condition's count ("wc6 4 of 12 (12 without 1.35 L)")."""
    counts = {}
    for wc, hit in flags:
        tally = counts.setdefault(wc, [0, 0])
        tally[0] += bool(hit)
        tally[1] += 1
    counts = dict(sorted(counts.items(), key=lambda kv: _key(kv[0])))
    against = [wc for wc, (k, n) in counts.items() if not _most(k, n)]
    notes = notes or {}
    text = "; by condition: " + ", ".join(f"{wc} {k} of {n}" + (f" ({notes[wc]})" if wc in notes else "")
                                          for wc, (k, n) in counts.items())
    return counts, against, text + (f"; against it at {', '.join(against)}" if against else "")


def _spacings_missing(cases: dict, rows: list[dict]) -> dict:
    """Per condition of the spacing claims' cases ((shape, condition, damping): {spacing: value}), a remark on the
    cases that lack a spacing of the table's dual rows ("12 without 1.35 L"): a grid still running. A spacing
    added can only take cases from 1 L, so the claim's count there can only fall."""
    every = dual_spacings(rows)
    missing = {}
    for (_, wc, _), spacings in cases.items():
        for s in every:
            if s not in spacings:
                missing.setdefault(wc, {}).setdefault(s, 0)
                missing[wc][s] += 1
    return {wc: ", ".join(f"{n} without {s:g} L" for s, n in sorted(m.items())) for wc, m in missing.items()}


def _single_and_dual(rows):
    return [r for r in rows if r["flaps"] == 1], [r for r in rows if r["flaps"] == 2]


def rectangular_best(rows, scene=None) -> Verdict:
    paper = "The rectangular flap absorbs the most wave energy (section 5, 1)."
    winners, short = {}, 0  # short: groups without every shape of the table (a grid still running)
    shapes = {r["shape"] for r in rows}
    for key, group in _by(rows, "flaps", "spacing_wavelengths", "wave_condition").items():
        by_shape = _by(group, "shape")
        if len(by_shape) >= 2:
            winners[key] = max(by_shape, key=lambda s: _best(by_shape[s], "power_total_w"))[0]
            short += len(by_shape) < len(shapes)
    if not winners:
        return Verdict("rectangular_best", paper, None, "no layout and condition with two shapes or more")
    tally = {s: list(winners.values()).count(s) for s in sorted(set(winners.values()))}
    k, n = tally.get("rectangular", 0), len(winners)
    others = ", ".join(f"{s} {c}" for s, c in tally.items() if s != "rectangular") or "none"
    missing = f"; {short} of the groups without every one of the table's {len(shapes)} shapes" if short else ""
    return Verdict("rectangular_best", paper, _most(k, n),
                   f"rectangular has the best total power in {k} of {n} layout-condition groups (others: {others})"
                   + missing, {"groups": n, "best_shape_counts": tally, "groups_without_every_shape": short})


def single_cf_at_most_half(rows, scene=None) -> Verdict:
    paper = "A single flap captures at most half the incident wave energy (CF <= 0.5)."
    single, _ = _single_and_dual(rows)
    if not single:
        return Verdict("single_cf_at_most_half", paper, None, "no single-flap rows")
    top = max(single, key=lambda r: r["capture_factor_total"])
    above = sum(r["capture_factor_total"] > SINGLE_CF_LIMIT for r in single)
    counts = {"rows": len(single), "above": above, "max_cf": top["capture_factor_total"], "max_case": top["case"]}
    evidence = f"largest single CF {top['capture_factor_total']:.3g} ({top['case']}); {above} of {len(single)} rows above {SINGLE_CF_LIMIT}"
    clean = [r for r in single if r.get("capture_factor_clean_total") is not None]
    if clean:  # the same flaps before the paddle returns their reflections: the open-sea bound applies there
        top_clean = max(clean, key=lambda r: r["capture_factor_clean_total"])
        above_clean = sum(r["capture_factor_clean_total"] > SINGLE_CF_LIMIT for r in clean)
        evidence += (f"; over the clean window largest {top_clean['capture_factor_clean_total']:.3g} "
                     f"({top_clean['case']}), {above_clean} of {len(clean)} above")
        counts.update(clean_rows=len(clean), clean_above=above_clean, max_clean_cf=top_clean["capture_factor_clean_total"])
    return Verdict("single_cf_at_most_half", paper, above == 0, evidence, counts)


def _pairs(rows):
    """(dual row, its single row) of equal shape, condition and damping."""
    single, dual = _single_and_dual(rows)
    alone = {(r["shape"], r["wave_condition"], r["damping"]): r for r in single}
    return [(d, alone[k]) for d in dual if (k := (d["shape"], d["wave_condition"], d["damping"])) in alone]


def _ratios(pairs, singles: float):
    """(dual total / (singles x single power), dual case) for each pair whose single flap absorbed anything."""
    return [(d["power_total_w"] / (singles * s["power_total_w"]), d["case"]) for d, s in pairs if s["power_total_w"] > 0]


def dual_beats_single(rows, scene=None) -> Verdict:
    paper = "In most cases two flaps absorb more in total than one (section 5, 2)."
    pairs = _pairs(rows)
    if not pairs:
        return Verdict("dual_beats_single", paper, None, "no dual row with a single row of its shape, condition and damping")
    k = sum(d["power_total_w"] > s["power_total_w"] for d, s in pairs)
    ratio, case = min(_ratios(pairs, 1.0), default=(None, None))
    least = f"; least ratio dual / single {ratio:.3f} ({case})" if case else ""
    by_wc, against, by_wc_text = _by_condition((d["wave_condition"], d["power_total_w"] > s["power_total_w"])
                                               for d, s in pairs)
    return Verdict("dual_beats_single", paper, _most(k, len(pairs)),
                   f"dual total above the single power in {k} of {len(pairs)} cases{least}{by_wc_text}",
                   {"cases": len(pairs), "above": k, "min_ratio": ratio, "min_case": case,
                    "by_condition": by_wc, "conditions_against": against})


def dual_below_two_singles(rows, scene=None) -> Verdict:
    paper = "Two flaps absorb less than two isolated flaps would (section 5)."
    pairs = _pairs(rows)
    if not pairs:
        return Verdict("dual_below_two_singles", paper, None, "no dual row with a single row of its shape, condition and damping")
    k = sum(d["power_total_w"] < 2 * s["power_total_w"] for d, s in pairs)
    ratio, case = max(_ratios(pairs, 2.0), default=(None, None))
    largest = f"; largest ratio dual / (2 x single) {ratio:.3f} ({case})" if case else ""
    return Verdict("dual_below_two_singles", paper, k == len(pairs),
                   f"dual total below twice the single power in {k} of {len(pairs)} cases{largest}",
                   {"cases": len(pairs), "below": k, "max_ratio": ratio, "max_case": case})


def one_wavelength_worst(rows, scene=None) -> Verdict:
    paper = "A spacing of one wavelength is the worst: the flaps move in phase (section 5, 3)."
    cases = cases_by_spacing(rows, lambda r: r["power_total_w"])
    # the spacing of the least total; 1 L only where it is below every other (a tie is not the worst)
    worst = {key: ONE_WAVELENGTH if one_wavelength_least(spacings) else least_other_spacing(spacings)
             for key, spacings in cases.items()}
    if not worst:
        return Verdict("one_wavelength_worst", paper, None, "no dual case with spacing 1 L and another")
    tally = {_spacing(s): list(worst.values()).count(s) for s in sorted(set(worst.values()))}
    k = list(worst.values()).count(ONE_WAVELENGTH)
    others = [f"{_case_label(key)} ({s:g} L least)" for key, s in worst.items() if s != ONE_WAVELENGTH]
    by_wc, against, by_wc_text = _by_condition(((key[1], s == ONE_WAVELENGTH) for key, s in worst.items()),
                                               _spacings_missing(cases, rows))
    return Verdict("one_wavelength_worst", paper, _most(k, len(worst)),
                   f"1 L gives the least dual total in {k} of {len(worst)} cases ("
                   + ", ".join(f"{s}: {c}" for s, c in tally.items()) + ")" + _exceptions(others) + by_wc_text,
                   {"cases": len(worst), "worst_counts": tally, "exceptions": others,
                    "by_condition": by_wc, "conditions_against": against})


def cf_falls_with_depth(rows, scene) -> Verdict:
    paper = "The capture factor falls as the water deepens (section 5, 4)."
    falls, curves, lacking = 0, 0, set()
    for key, group in _by(rows, "flaps", "spacing_wavelengths", "shape").items():
        by_depth: dict[float, list[float]] = {}
        for wc, g in _by(group, "wave_condition").items():
            s = scene(wc[0])
            if s is None:
                lacking.add(wc[0])
                continue
            by_depth.setdefault(s[0], []).append(_best(g, "capture_factor_total"))
        if len(by_depth) >= 2:
            means = [sum(v) / len(v) for _, v in sorted(by_depth.items())]
            curves += 1
            falls += all(b < a for a, b in zip(means, means[1:]))
    note = f" (no config for {', '.join(sorted(lacking))})" if lacking else ""
    if not curves:
        return Verdict("cf_falls_with_depth", paper, None, f"no layout and shape at two depths or more{note}")
    return Verdict("cf_falls_with_depth", paper, _most(falls, curves),
                   f"the best CF, averaged per depth, falls with every deepening in {falls} of {curves} "
                   f"layout-shape curves{note}", {"curves": curves, "falling": falls})


WATER_AGAINST_TOP = {"level": "level with", "piercing": "below"}  # submergence -> words before "the flap's top"


def _damping_curves(rows, scene):
    """(submergence, rows by rising damping) of each layout-spacing-shape-condition CF curve of three
    dampings or more whose condition's config is found."""
    for key, group in _by(rows, "flaps", "spacing_wavelengths", "shape", "wave_condition").items():
        s = scene(key[3])
        if s is not None and len({r["damping"] for r in group}) >= 3:
            yield submergence(*s), group  # _by keeps each group in rising damping


def _tally_counts(tallies: dict, hit: str) -> dict:
    """{submergence: [hits, curves]} as flat counts: <submergence>_<hit> and <submergence>_curves."""
    return {f"{name}_{what}": v for name, (k, n) in tallies.items() for what, v in ((hit, k), ("curves", n))}


def optimum_damping_when_deeper(rows, scene) -> Verdict:
    paper = "With water deeper than the flap there is an optimum PTO damping (section 4.2.2.1; Fig. 10)."
    # submergence -> [curves peaking inside the damping range, curves]
    inside = {"submerged": [0, 0], "level": [0, 0], "piercing": [0, 0]}
    at_an_end = []  # the submerged curves peaking at the least or the largest damping
    for water, curve in _damping_curves(rows, scene):
        peak = max(curve, key=lambda r: r["capture_factor_total"])["damping"]
        peaks_inside = curve[0]["damping"] < peak < curve[-1]["damping"]
        inside[water][0] += peaks_inside
        inside[water][1] += 1
        if water == "submerged" and not peaks_inside:
            at_an_end.append(f"{_curve_label(curve[0])} (peak at nu = {peak:g})")
    (k, n) = inside["submerged"]
    other = "".join(f"; water {WATER_AGAINST_TOP[name]} the flap's top: {k_o} of {n_o} peak inside"
                    for name, (k_o, n_o) in inside.items() if name != "submerged" and n_o)
    counts = _tally_counts(inside, "inside") | {"submerged_at_an_end": at_an_end}
    if not n:
        return Verdict("optimum_damping_when_deeper", paper, None,
                       f"no curve of three dampings or more with water deeper than the flap{other}", counts)
    return Verdict("optimum_damping_when_deeper", paper, _most(k, n),
                   f"with water deeper than the flap, {k} of {n} CF curves peak inside the damping range"
                   f"{_exceptions(at_an_end)}{other}", counts)


def cf_falls_from_least_damping(rows, scene) -> Verdict:
    paper = ("With the water at the flap's top or below it, CF falls as the PTO damping rises from the least "
             "(section 4.2.2.1; Figs. 8-9).")
    falling = {"level": [0, 0], "piercing": [0, 0]}  # submergence -> [curves falling at every step, curves]
    for water, curve in _damping_curves(rows, scene):
        if water in falling:
            cf = [r["capture_factor_total"] for r in curve]
            falling[water][0] += all(b < a for a, b in zip(cf, cf[1:]))
            falling[water][1] += 1
    k, n = (sum(v[i] for v in falling.values()) for i in (0, 1))
    counts = _tally_counts(falling, "falling")
    if not n:
        return Verdict("cf_falls_from_least_damping", paper, None,
                       "no curve of three dampings or more with the water at the flap's top or below it", counts)
    parts = [f"water {WATER_AGAINST_TOP[name]} the flap's top: {k_i} of {n_i}" for name, (k_i, n_i) in falling.items() if n_i]
    return Verdict("cf_falls_from_least_damping", paper, _most(k, n),
                   f"{k} of {n} CF curves fall at every step from the least damping ({'; '.join(parts)})", counts)


def flap_one_beats_flap_two(rows, scene=None) -> Verdict:
    paper = "Flap I, nearer the wavemaker, absorbs more than flap II (section 4.2)."
    _, dual = _single_and_dual(rows)
    if not dual:
        return Verdict("flap_one_beats_flap_two", paper, None, "no dual rows")
    k = sum(r["power_0_w"] > r["power_1_w"] for r in dual)
    by_spacing = {_spacing(s[0]): sum(r["power_0_w"] > r["power_1_w"] for r in g) / len(g)
                  for s, g in _by(dual, "spacing_wavelengths").items()}
    others = [r["case"] for r in dual if r["power_0_w"] <= r["power_1_w"]]
    by_wc, against, by_wc_text = _by_condition((r["wave_condition"], r["power_0_w"] > r["power_1_w"]) for r in dual)
    return Verdict("flap_one_beats_flap_two", paper, _most(k, len(dual)),
                   f"flap I absorbs more in {k} of {len(dual)} dual rows (" +
                   ", ".join(f"{s}: {100 * f:.0f} %" for s, f in by_spacing.items()) + ")" + _exceptions(others)
                   + by_wc_text,
                   {"rows": len(dual), "flap_one_more": k, "fraction_by_spacing": by_spacing, "exceptions": others,
                    "by_condition": by_wc, "conditions_against": against})


def flaps_closest_at_one_wavelength(rows, scene=None) -> Verdict:
    paper = ("Flap I and flap II differ least at a spacing of one wavelength, where the paper finds the difference "
             "not significant (section 4.2.2.1).")
    gap = cases_by_spacing(rows, lambda r: abs(r["power_0_w"] - r["power_1_w"]) / r["power_total_w"]
                            if r["power_total_w"] > 0 else None)  # the flaps' difference abs(P_I - P_II) / (P_I + P_II)
    if not gap:
        return Verdict("flaps_closest_at_one_wavelength", paper, None, "no dual case with spacing 1 L and another")
    closest = {key: one_wavelength_least(g) for key, g in gap.items()}  # as claim 5's least: a tie is not
    k = sum(closest.values())
    others = [f"{_case_label(key)} ({least_other_spacing(g):g} L least)" for key, g in gap.items() if not closest[key]]
    by_spacing = {}
    for g in gap.values():
        for spacing, v in g.items():
            by_spacing.setdefault(spacing, []).append(v)
    ranges = {_spacing(s): [min(vs), max(vs)] for s, vs in sorted(by_spacing.items())}
    spread = ", ".join(f"{name}: {lo:.2f}-{hi:.2f}" for name, (lo, hi) in ranges.items())
    by_wc, against, by_wc_text = _by_condition(((key[1], hit) for key, hit in closest.items()),
                                               _spacings_missing(gap, rows))
    return Verdict("flaps_closest_at_one_wavelength", paper, _most(k, len(gap)),
                   f"the flaps' difference abs(P_I - P_II) / (P_I + P_II) is least at 1 L in {k} of {len(gap)} cases "
                   f"(its range by spacing: {spread}){_exceptions(others)}{by_wc_text}",
                   {"cases": len(gap), "closest_at_one_wavelength": k, "difference_range_by_spacing": ranges,
                    "exceptions": others, "by_condition": by_wc, "conditions_against": against})


CLAIMS = (rectangular_best, single_cf_at_most_half, dual_beats_single, dual_below_two_singles,
          one_wavelength_worst, cf_falls_with_depth, optimum_damping_when_deeper, cf_falls_from_least_damping,
          flap_one_beats_flap_two, flaps_closest_at_one_wavelength)


def scene_source(table: Path):
    """scene(wave_condition) -> (water depth, flap top above the bed) in m from the condition's config, or None."""
    from solver.config import load_config

    cache: dict = {}

    def scene(wc: str):
        if wc not in cache:
            path = config_for(wc, table)
            try:
                cfg = load_config(str(path), ["flaps.count=1"]) if path else None
            except (ValueError, OSError):  # solver.ConfigError is a ValueError
                cfg = None
            cache[wc] = cfg and (cfg.tank.water_depth_m, cfg.flaps.hinge_height_m + cfg.flaps.length_m)
        return cache[wc]

    return scene


def verdicts(rows: list[dict], scene) -> list[Verdict]:
    """Every claim of CLAIMS on the healthy ``rows``; ``scene`` as scene_source's."""
    return [claim(rows, scene) for claim in CLAIMS]


def grid_cases(table: Path) -> int | None:
    """The cases of the grid TABLE's sweep runs (sweep.json next to it, ``cases``), or None where it has none."""
    try:
        cases = json.loads((Path(table).parent / "sweep.json").read_text())["cases"]
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return cases if isinstance(cases, int) and not isinstance(cases, bool) else None


def markdown(results: list[Verdict], table: Path, rows: int, diverged: int, of_cases: int | None = None) -> str:
    """The table of verdicts; ``of_cases``: the grid's cases, where the table is a sweep's still running."""
    word = {True: "holds", False: "does not hold", None: "not testable"}
    of = f" of the grid's {of_cases} cases (sweep.json)" if of_cases is not None else ""
    lines = [f"# The paper's conclusions on `{table}`", "",
             f"{rows} rows{of}, {diverged} diverged (left out). Written by `owsc conclusions` (agents/conclusions.py).",
             "",
             "| # | claim | the paper | this table | evidence |", "|---:|---|---|---|---|"]
    lines += [f"| {i} | `{v.claim}` | {v.paper} | **{word[v.holds]}**{_but_not_at(v)} | {v.evidence} |"
              for i, v in enumerate(results, 1)]
    return "\n".join(lines) + "\n"


def _but_not_at(v: Verdict) -> str:
    """", not at wc6" after a claim that holds over the table but fails at some of its conditions."""
    against = v.counts.get("conditions_against") if v.holds else None
    return f", not at {', '.join(against)}" if against else ""


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="owsc conclusions", description=__doc__.split("\n\n")[0])
    p.add_argument("table", metavar="TABLE", help="results.parquet (or results.csv) of owsc sweep")
    p.add_argument("--out", default=None, metavar="DIR", help="folder of conclusions.md/.json (default: TABLE's folder)")
    return p


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(sys.argv[1:] if argv is None else list(argv))
    table = Path(args.table)
    try:
        rows = read_table(table)
    except ValueError as e:
        parser.error(str(e))
    out = Path(args.out) if args.out else table.parent
    if out.exists() and not out.is_dir():
        parser.error(f"argument --out: {out} is a file; give a folder")
    from solver.running import output

    ok = healthy(rows)
    results = verdicts(ok, scene_source(table))
    of_cases = grid_cases(table)
    text = markdown(results, table, len(rows), len(rows) - len(ok), of_cases)
    layouts, spacings = dual_ranges.by_layout(ok), dual_ranges.one_wavelength(ok)
    ranges = dual_ranges.markdown(layouts, spacings)
    out.mkdir(parents=True, exist_ok=True)
    output.write_text(out / "conclusions.md", text + ("\n" + ranges if ranges else ""))
    output.write_json(out / "conclusions.json", {"table": str(table), "rows": len(rows), "grid_cases": of_cases,
                                                 "diverged": len(rows) - len(ok),
                                                 "verdicts": [asdict(v) for v in results],
                                                 "dual_ranges": {"by_layout": layouts, "one_wavelength": spacings}})
    print(text, end="")
    if ranges:
        print(f"and the dual rows' ranges by condition, spacing and shape ({len(layouts)} rows) in conclusions.md")
    print(f"wrote {out / 'conclusions.md'} and conclusions.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
