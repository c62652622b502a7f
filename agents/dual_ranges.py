"""The dual rows of a sweep table condition by condition: the ranges behind the paper's claims on pairs.

For each wave condition, spacing and shape, over the table's dampings (``by_layout``), the range of each ratio
of RATIOS:
- ``dual_over_single``: the pair's total over the single flap's power (claim 3, dual_beats_single);
- ``dual_over_two_singles``: the same over twice it, two isolated flaps (claim 4);
- ``flap_one_over_single``: flap I's power over the single flap's;
- ``flap_two_over_flap_one``: P_II / P_I (claim 9);
- ``flaps_difference``: abs(P_I - P_II) / (P_I + P_II) (claim 10);
- ``over_rectangular``: the pair's total over the rectangular pair's at the same spacing and damping (claim 1
  compares each shape's best over the dampings; this is the same comparison damping by damping).

For each wave condition and shape (``one_wavelength``): the dampings with spacing 1 L and another (claim 5's
cases), in how many of them the 1 L total is the least, the range of the 1 L total over the least total
of the other spacings, and, among those cases that hold every spacing of the table's dual rows, how often each
spacing gives the largest total (the paper: "enhanced when d_s = 0.68 lambda or d_s = 1.35 lambda"). As every
claim here, strictly: a lead inside the run-to-run band counts; only an equal total is a tie, counted apart.

A ratio needs its partner row (the single flap of the same shape, condition and damping; the rectangular
pair of the same condition, spacing and damping) and a denominator above zero. A ratio without one, or
whose partner is the row itself (the rectangular pair against itself), is left out, so a range may cover fewer
dampings than its group has: ``values`` gives each range's count, and the markdown marks a short range
"(k of n)". Each range is [least, largest], None where no value is left. Rows placed by x (no spacing) form
one group per condition and shape, as in agents.conclusions. ``owsc conclusions`` writes both tables below its
verdicts, so the figures quoted from them can be rerun.
"""

from __future__ import annotations

from collections import Counter

from .plot_sweep import _by, _key, cases_by_spacing, dual_spacings, one_wavelength_least, over_the_others_least

# ratio -> its column heading in the markdown
RATIOS = {"dual_over_single": "dual / single", "dual_over_two_singles": "dual / (2 x single)",
          "flap_one_over_single": "flap I / single", "flap_two_over_flap_one": "II / I",
          "flaps_difference": "abs(P_I - P_II) / (P_I + P_II)", "over_rectangular": "over the rectangular pair"}
DIGITS = {"dual_over_two_singles": 3}  # claim 4 turns on the third digit (WC2's 1.003); the others get 2


def _ratio(num: float, den: float | None) -> float | None:
    return num / den if den is not None and den > 0 else None


def _ratios(r: dict, single: dict | None, rectangular: dict | None) -> dict[str, float | None]:
    """The ratios of one dual row ``r``, given its single row and its rectangular pair's row (or None)."""
    p, p1, p2 = r["power_total_w"], r["power_0_w"], r["power_1_w"]
    s = single["power_total_w"] if single else None
    return {"dual_over_single": _ratio(p, s),
            "dual_over_two_singles": _ratio(p, 2 * s if s is not None else None),
            "flap_one_over_single": _ratio(p1, s),
            "flap_two_over_flap_one": _ratio(p2, p1),
            "flaps_difference": _ratio(abs(p1 - p2), p),
            "over_rectangular": _ratio(p, rectangular["power_total_w"]) if rectangular is not r and rectangular else None}


def by_layout(rows: list[dict]) -> list[dict]:
    """Per (wave condition, spacing, shape) of the dual rows among the healthy ``rows``: its dampings, the range
    of each of RATIOS over them and (``values``) how many dampings each range covers."""
    single = {(r["shape"], r["wave_condition"], r["damping"]): r for r in rows if r["flaps"] == 1}
    dual = [r for r in rows if r["flaps"] == 2]
    rect = {(r["wave_condition"], r["spacing_wavelengths"], r["damping"]): r for r in dual if r["shape"] == "rectangular"}
    out = []
    for (wc, spacing, shape), group in _by(dual, "wave_condition", "spacing_wavelengths", "shape").items():
        each = [_ratios(r, single.get((shape, wc, r["damping"])), rect.get((wc, spacing, r["damping"])))
                for r in group]
        values = {k: [e[k] for e in each if e[k] is not None] for k in RATIOS}
        out.append({"wave_condition": wc, "spacing_wavelengths": spacing, "shape": shape, "dampings": len(group),
                    **{k: [min(v), max(v)] if v else None for k, v in values.items()},
                    "values": {k: len(v) for k, v in values.items()}})
    return out


def largest_spacing(totals: dict[float, float]) -> float | None:
    """A case of cases_by_spacing: the spacing of its largest value, None where two or more share it."""
    top = max(totals.values())
    best = [s for s, v in totals.items() if v == top]
    return best[0] if len(best) == 1 else None


def one_wavelength(rows: list[dict]) -> list[dict]:
    """Per (wave condition, shape) of the dual rows: ``cases``, the dampings with spacing 1 L and another (as
    claim 5 counts them: agents.plot_sweep.cases_by_spacing); ``one_wavelength_least``, those where the 1 L
    total is below every other spacing's; ``over_next_least``, the range of the 1 L total over the least of the
    others' (None where every such least is zero); ``best_spacing``, {spacing as text: those of the cases that
    hold every spacing of the table's dual rows where it gives the largest total}, and ``tied``, those where two
    or more share the largest."""
    by_shape: dict[tuple, list[dict[float, float]]] = {}
    for (shape, wc, _), total in cases_by_spacing(rows, lambda r: r["power_total_w"]).items():
        by_shape.setdefault((wc, shape), []).append(total)
    every = set(dual_spacings(rows))
    out = []
    for wc, shape in sorted(by_shape, key=lambda k: [_key(v) for v in k]):
        totals = by_shape[(wc, shape)]
        ratios = [r for t in totals if (r := over_the_others_least(t)) is not None]
        best = Counter(largest_spacing(t) for t in totals if set(t) == every)
        out.append({"wave_condition": wc, "shape": shape, "cases": len(totals),
                    "one_wavelength_least": sum(one_wavelength_least(t) for t in totals),
                    "over_next_least": [min(ratios), max(ratios)] if ratios else None,
                    "best_spacing": {f"{s:g}": best[s] for s in sorted(every) if best[s]}, "tied": best[None]})
    return out


def _cell(r: list[float] | None, digits: int = 2, count: int | None = None, of: int | None = None) -> str:
    if r is None:
        return "-"
    short = f" ({count} of {of})" if count is not None and of is not None and count < of else ""
    return f"{r[0]:.{digits}f}-{r[1]:.{digits}f}{short}"


def _best_cell(r: dict) -> str:
    parts = [f"{s} L: {n}" for s, n in r["best_spacing"].items()] + ([f"tied: {r['tied']}"] if r["tied"] else [])
    return ", ".join(parts) or "-"


def markdown(layouts: list[dict], spacings: list[dict]) -> str:
    """Both tables as markdown ("" where the table has no dual rows)."""
    if not layouts:
        return ""
    lines = ["## The dual rows by condition, spacing and shape", "",
             "Ranges over the dampings (agents/dual_ranges.py). A dash: no partner row in the table, a partner "
             "that absorbed nothing, or the row itself; \"(k of n)\": the range covers k of the group's n dampings.", "",
             "| condition | spacing (L) | shape | dampings | " + " | ".join(RATIOS.values()) + " |",
             "|---|---:|---|---:|" + "---:|" * len(RATIOS)]
    for r in layouts:
        spacing = "by x" if r["spacing_wavelengths"] is None else f"{r['spacing_wavelengths']:g}"
        lines.append(f"| {r['wave_condition']} | {spacing} | {r['shape']} | {r['dampings']} | "
                     + " | ".join(_cell(r[k], DIGITS.get(k, 2), r["values"][k], r["dampings"]) for k in RATIOS) + " |")
    if spacings:
        lines += ["", "## The spacings: one wavelength against the least of the others, and the best", "",
                  "| condition | shape | dampings with 1 L and another | 1 L the least | 1 L total / the others' least "
                  "| the largest total, of the dampings with every spacing |",
                  "|---|---|---:|---:|---:|---|"]
        lines += [f"| {r['wave_condition']} | {r['shape']} | {r['cases']} | {r['one_wavelength_least']} | "
                  f"{_cell(r['over_next_least'])} | {_best_cell(r)} |" for r in spacings]
    return "\n".join(lines) + "\n"
