"""agents/dual_ranges.py: the dual rows' ranges by condition, spacing and shape, on a small synthetic table
whose ratios are known by construction (CPU, no simulation), and their place in owsc conclusions' files."""

import json

import pytest

from agents import cli, conclusions, dual_ranges
from helpers import sweep_row as row, write_sweep_table as write

# single flap: 10 W/m at nu = 10, 5 W/m at nu = 40, for both shapes
SINGLE_W = {10.0: 10.0, 40.0: 5.0}
# (shape, spacing) -> {damping: (flap I, flap II) as fractions of the single flap's power}; the diamond's 1.35 L
# is not run
SHARES = {("rectangular", 0.68): {10.0: (1.2, 0.3), 40.0: (1.0, 0.4)},
          ("rectangular", 1.0): {10.0: (0.6, 0.45), 40.0: (0.8, 0.4)},
          ("rectangular", 1.35): {10.0: (1.3, 0.2), 40.0: (1.1, 0.3)},
          ("diamond", 0.68): {10.0: (0.9, 0.3), 40.0: (0.9, 0.2)},
          ("diamond", 1.0): {10.0: (0.5, 0.5), 40.0: (0.6, 0.3)}}


def table():
    rows = []
    for shape in ("rectangular", "diamond"):
        for nu, p in SINGLE_W.items():
            rows.append(row(f"s_{shape}_{nu:g}", [p], shape, "wc3", nu))
            rows += [row(f"d_{shape}_{nu:g}_{s:g}", [share[nu][0] * p, share[nu][1] * p], shape, "wc3", nu, s)
                     for (sh, s), share in SHARES.items() if sh == shape]
    return rows


def test_each_ratio_is_the_constructed_one():
    layouts = {(r["shape"], r["spacing_wavelengths"]): r for r in dual_ranges.by_layout(table())}
    rect1 = layouts[("rectangular", 1.0)]  # nu = 10: 0.6 + 0.45 = 1.05 of one flap; nu = 40: 0.8 + 0.4 = 1.2
    assert rect1["dampings"] == 2 and rect1["values"]["dual_over_single"] == 2
    assert rect1["dual_over_single"] == pytest.approx([1.05, 1.2])
    assert rect1["dual_over_two_singles"] == pytest.approx([0.525, 0.6])
    assert rect1["flap_one_over_single"] == pytest.approx([0.6, 0.8])
    assert rect1["flap_two_over_flap_one"] == pytest.approx([0.5, 0.75])
    assert rect1["flaps_difference"] == pytest.approx([0.15 / 1.05, 0.4 / 1.2])
    assert rect1["over_rectangular"] is None and rect1["values"]["over_rectangular"] == 0  # the pair against itself
    diamond1 = layouts[("diamond", 1.0)]  # 1.0 against 1.05 at nu = 10, 0.9 against 1.2 at nu = 40
    assert diamond1["over_rectangular"] == pytest.approx([0.9 / 1.2, 1.0 / 1.05])
    assert diamond1["flaps_difference"] == pytest.approx([0.0, 0.3 / 0.9])
    assert ("diamond", 1.35) not in layouts


def test_one_wavelength_against_the_least_of_the_other_spacings():
    spacing = {r["shape"]: r for r in dual_ranges.one_wavelength(table())}
    # rectangular: 1.05 against min(1.5, 1.5) at nu = 10, 1.2 against min(1.4, 1.4) at 40;
    # diamond: 1.0 against its 0.68 L's 1.2 alone, 0.9 against 1.1
    assert spacing["rectangular"]["cases"] == 2 and spacing["rectangular"]["one_wavelength_least"] == 2
    assert spacing["rectangular"]["over_next_least"] == pytest.approx([1.05 / 1.5, 1.2 / 1.4])
    assert spacing["diamond"]["over_next_least"] == pytest.approx([0.9 / 1.1, 1.0 / 1.2])


def test_a_zero_total_keeps_claim_fives_count_and_leaves_only_its_ratio_out():
    rows = [r for r in table() if r["shape"] == "rectangular"]
    for r in rows:  # the 0.68 and 1.35 L pairs absorb nothing at nu = 40: 1 L is not the least there
        if r["damping"] == 40.0 and r["spacing_wavelengths"] in (0.68, 1.35):
            r.update(power_total_w=0.0, power_0_w=0.0, power_1_w=0.0)
    (rect,) = dual_ranges.one_wavelength(rows)
    verdict = conclusions.one_wavelength_worst(rows)
    assert rect["cases"] == verdict.counts["cases"] == 2
    assert rect["one_wavelength_least"] == verdict.counts["worst_counts"]["spacing 1 L"] == 1
    assert rect["over_next_least"] == pytest.approx([1.05 / 1.5, 1.05 / 1.5])  # nu = 10 alone


def test_a_missing_single_row_leaves_its_ratios_out_and_is_marked():
    rows = [r for r in table() if r["case"] != "s_diamond_40"]
    diamond = {r["spacing_wavelengths"]: r for r in dual_ranges.by_layout(rows) if r["shape"] == "diamond"}
    assert diamond[1.0]["dual_over_single"] == pytest.approx([1.0, 1.0])  # nu = 10 alone
    assert diamond[1.0]["values"]["dual_over_single"] == 1 and diamond[1.0]["values"]["flap_two_over_flap_one"] == 2
    md = dual_ranges.markdown(dual_ranges.by_layout(rows), dual_ranges.one_wavelength(rows))
    assert "| wc3 | 1 | diamond | 2 | 1.00-1.00 (1 of 2) | 0.500-0.500 (1 of 2) | 0.50-0.50 (1 of 2) | 0.50-1.00 |" in md
    assert "| wc3 | 1 | rectangular | 2 | 1.05-1.20 | 0.525-0.600 | 0.60-0.80 | 0.50-0.75 | 0.14-0.33 | - |" in md
    assert dual_ranges.markdown([], []) == ""


def test_owsc_conclusions_writes_them_below_its_verdicts(tmp_path):
    path = write(tmp_path / "sweep", table())
    assert cli.main(["conclusions", str(path)]) == 0
    md = (tmp_path / "sweep" / "conclusions.md").read_text()
    assert md.index("| # | claim |") < md.index("## The dual rows by condition, spacing and shape")
    assert "| wc3 | diamond | 2 | 2 | 0.82-0.83 |" in md
    out = json.loads((tmp_path / "sweep" / "conclusions.json").read_text())
    assert len(out["dual_ranges"]["by_layout"]) == 5 and len(out["dual_ranges"]["one_wavelength"]) == 2


def test_the_best_spacing_over_the_cases_with_every_spacing_and_a_tie_apart():
    """The rectangular pairs at 0.68 and 1.35 L tie at both dampings (1.5 and 1.4 of one flap); raised to 1.6 at
    nu = 40, 1.35 L is the best there. The diamond, without 1.35 L, has no case with every spacing."""
    spacing = {r["shape"]: r for r in dual_ranges.one_wavelength(table())}
    assert (spacing["rectangular"]["best_spacing"], spacing["rectangular"]["tied"]) == ({}, 2)
    assert (spacing["diamond"]["best_spacing"], spacing["diamond"]["tied"]) == ({}, 0)
    rows = table()
    for r in rows:
        if r["case"] == "d_rectangular_40_1.35":
            r.update(power_0_w=1.3 * 5.0, power_total_w=1.6 * 5.0)
    rect = next(r for r in dual_ranges.one_wavelength(rows) if r["shape"] == "rectangular")
    assert (rect["best_spacing"], rect["tied"]) == ({"1.35": 1}, 1)
    assert "| 1.35 L: 1, tied: 1 |" in dual_ranges.markdown(dual_ranges.by_layout(rows), [rect])
