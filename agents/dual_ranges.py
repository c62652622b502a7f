"""The dual rows of a sweep table condition by condition: the ranges behind the paper's claims on pairs.

For each wave condition, spacing and shape, over the table's dampings (``by_layout``):
- ``dual_over_single``: the pair's total over the single flap's power (claim 3, dual_beats_single);
- ``dual_over_two_singles``: the same over twice it, two isolated flaps (claim 4);
- ``flap_one_over_single``: flap I's power over the single flap's;
- ``flap_two_over_flap_one``: P_II / P_I (claim 9);
- ``flaps_difference``: abs(P_I - P_II) / (P_I + P_II) (claim 10);
- ``over_rectangular``: the pair's total over the rectangular pair's at the same spacing and damping (claim 1).

For each wave condition and shape (``one_wavelength``): over the dampings with spacing 1 L and another, the
1 L total over the least total of the other spacings (claim 5), and in how many of them 1 L is the least.

A ratio needs its partner row (the single flap of the same shape, condition and damping; the rectangular
pair of the same condition, spacing and damping), and a partner that absorbed something; a ratio with no
partner in the table, or whose partner is the row itself (the rectangular pair against itself), is left
out (None; a dash in the markdown). Each range is [least, largest].
``owsc conclusions`` writes both tables below its verdicts, so the figures quoted from them can be rerun.
"""

from __future__ import annotations

from .conclusions import ONE_WAVELENGTH
from .plot_sweep import _by

RATIOS = ("dual_over_single", "dual_over_two_singles", "flap_one_over_single", "flap_two_over_flap_one",
          "flaps_difference", "over_rectangular")
HEADERS = ("dual / single", "dual / (2 x single)", "flap I / single", "II / I", "abs(P_I - P_II) / (P_I + P_II)",
           "over the rectangular pair")


def _range(values: list[float]) -> list[float] | None:
    return [min(values), max(values)] if values else None


def _ratio(num: float, den: float) -> float | None:
    return num / den if den > 0 else None


def _ratios(r: dict, single: dict | None, rectangular: dict | None) -> dict[str, float | None]:
    """The ratios of one dual row ``r``, given its single row and its rectangular pair's row (or None)."""
    p, p1, p2 = r["power_total_w"], r["power_0_w"], r["power_1_w"]
    s = single["power_total_w"] if single else None
    return {"dual_over_single": _ratio(p, s) if s is not None else None,
            "dual_over_two_singles": _ratio(p, 2 * s) if s is not None else None,
            "flap_one_over_single": _ratio(p1, s) if s is not None else None,
            "flap_two_over_flap_one": _ratio(p2, p1),
            "flaps_difference": _ratio(abs(p1 - p2), p),
            "over_rectangular": _ratio(p, rectangular["power_total_w"]) if rectangular and rectangular is not r else None}


def by_layout(rows: list[dict]) -> list[dict]:
    """Per (wave condition, spacing, shape) of the dual rows among the healthy ``rows``: the dampings and the
    range of each of RATIOS over them."""
    single = {(r["shape"], r["wave_condition"], r["damping"]): r for r in rows if r["flaps"] == 1}
    dual = [r for r in rows if r["flaps"] == 2]
    rect = {(r["wave_condition"], r["spacing_wavelengths"], r["damping"]): r for r in dual if r["shape"] == "rectangular"}
    out = []
    for (wc, spacing, shape), group in _by(dual, "wave_condition", "spacing_wavelengths", "shape").items():
        each = [_ratios(r, single.get((shape, wc, r["damping"])), rect.get((wc, spacing, r["damping"])))
                for r in group]
        out.append({"wave_condition": wc, "spacing_wavelengths": spacing, "shape": shape, "dampings": len(group),
                    **{k: _range([e[k] for e in each if e[k] is not None]) for k in RATIOS}})
    return out


def one_wavelength(rows: list[dict]) -> list[dict]:
    """Per (wave condition, shape) of the dual rows: the dampings with spacing 1 L and another, in how many
    the 1 L total is the least, and the range of the 1 L total over the least of the other spacings'."""
    dual = [r for r in rows if r["flaps"] == 2 and r["spacing_wavelengths"] is not None]
    out = []
    for (wc, shape), group in _by(dual, "wave_condition", "shape").items():
        ratios = []
        for _, at_damping in _by(group, "damping").items():
            total = {r["spacing_wavelengths"]: r["power_total_w"] for r in at_damping}
            others = [v for s, v in total.items() if s != ONE_WAVELENGTH]
            if ONE_WAVELENGTH in total and others and min(others) > 0:
                ratios.append(total[ONE_WAVELENGTH] / min(others))
        if ratios:
            out.append({"wave_condition": wc, "shape": shape, "cases": len(ratios),
                        "one_wavelength_least": sum(x < 1 for x in ratios), "over_next_least": _range(ratios)})
    return out


def _cell(r: list[float] | None, digits: int = 2) -> str:
    return "-" if r is None else f"{r[0]:.{digits}f}-{r[1]:.{digits}f}"


def markdown(layouts: list[dict], spacings: list[dict]) -> str:
    """Both tables as markdown ("" where the table has no dual rows)."""
    if not layouts:
        return ""
    lines = ["## The dual rows by condition, spacing and shape", "",
             "Ranges over the dampings (agents/dual_ranges.py); a dash where the partner row is not in the table "
             "(or is the row itself).", "",
             "| condition | spacing (L) | shape | dampings | " + " | ".join(HEADERS) + " |",
             "|---|---:|---|---:|" + "---:|" * len(HEADERS)]
    for r in layouts:
        spacing = "by x" if r["spacing_wavelengths"] is None else f"{r['spacing_wavelengths']:g}"
        lines.append(f"| {r['wave_condition']} | {spacing} | {r['shape']} | {r['dampings']} | "
                     + " | ".join(_cell(r[k], 3 if k == "dual_over_two_singles" else 2) for k in RATIOS) + " |")
    if spacings:
        lines += ["", "## One wavelength against the next least spacing", "",
                  "| condition | shape | dampings with 1 L and another | 1 L the least | 1 L total / next least |",
                  "|---|---|---:|---:|---:|"]
        lines += [f"| {r['wave_condition']} | {r['shape']} | {r['cases']} | {r['one_wavelength_least']} | "
                  f"{_cell(r['over_next_least'])} |" for r in spacings]
    return "\n".join(lines) + "\n"
