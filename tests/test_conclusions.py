"""owsc conclusions (agents/conclusions.py): each of the paper's claims on synthetic sweep tables built to
make it hold and to make it fail; claims a table lacks the rows for are "not testable"; the command's
files and bad input (CPU, no simulation)."""

import json

import pytest

from agents import cli, conclusions, dual_ranges
from helpers import sweep_row as row, write_sweep_table as write

# wc1: 0.358 m of water (the flap of 0.445 m pierces the surface); wc5: 0.538 m (the flap is submerged)
DEPTH = {"wc1": 0.358, "wc4": 0.448, "wc5": 0.538}
FLAP_TOP_M = 0.445


def scene(wc):
    return (DEPTH[wc], FLAP_TOP_M) if wc in DEPTH else None


def holds(claim, rows):
    return getattr(conclusions, claim)(rows, scene).holds


def grid(power, shapes=("rectangular", "diamond"), wcs=("wc1", "wc5"), dampings=(10.0, 40.0, 100.0),
         spacings=(0.68, 1.0, 1.35)):
    """Single and dual rows with power(shape, wc, damping, spacing or None) -> per-flap powers (W/m)."""
    rows = []
    for wc in wcs:
        for shape in shapes:
            for nu in dampings:
                rows.append(row(f"s_{wc}_{shape}_{nu:g}", power(shape, wc, nu, None), shape, wc, nu))
                rows += [row(f"d_{wc}_{shape}_{nu:g}_{s:g}", power(shape, wc, nu, s), shape, wc, nu, s) for s in spacings]
    return rows


def paper_like(shape, wc, nu, spacing):
    """Every claim true: rectangular best, CF <= 0.5 (flux 2 W/m), dual above one flap but below two,
    1 L worst, less power in deeper water, a peak in damping only where the flap is submerged (falling from the
    least damping where it pierces the surface), flap I ahead, the two flaps closest at 1 L."""
    p = (0.8 if shape == "rectangular" else 0.6) * (1.0 if wc == "wc1" else 0.7)
    p *= (1 - (nu - 40.0) ** 2 / 1e4) if wc == "wc5" else 1.1 - nu / 100
    if spacing is None:
        return [p]
    gain = 1.2 if spacing == 1.0 else 1.6
    share = 0.52 if spacing == 1.0 else 0.55  # flap I's share: the flaps closest at 1 L
    return [share * gain * p, (1 - share) * gain * p]


def contrary(shape, wc, nu, spacing):
    """Every claim false: diamond best, CF above 0.5, dual below one flap or above two, 1 L best, more power
    in deeper water, no peak inside the dampings where the flap is submerged (and CF rising with the damping where
    it pierces the surface), flap II ahead, the two flaps furthest apart at 1 L."""
    p = (1.2 if shape == "diamond" else 1.1) * (1.0 if wc == "wc1" else 1.3) * nu / 100
    if spacing is None:
        return [p]
    gain = 2.5 if spacing == 1.0 else 0.9
    share = 0.3 if spacing == 1.0 else 0.4  # flap I's share: the flaps furthest apart at 1 L
    return [share * gain * p, (1 - share) * gain * p]


CLAIMS = [c.__name__ for c in conclusions.CLAIMS]


@pytest.mark.parametrize("claim", CLAIMS)
def test_each_claim_holds_on_a_paper_like_table_and_fails_on_a_contrary_one(claim):
    assert holds(claim, grid(paper_like)) is True
    assert holds(claim, grid(contrary)) is False


def test_claims_without_their_rows_are_not_testable():
    single_only = [r for r in grid(paper_like, shapes=("rectangular",), wcs=("wc1",), dampings=(10.0, 40.0))
                   if r["flaps"] == 1]
    v = {x.claim: x for x in conclusions.verdicts(single_only, scene)}
    untestable = {c for c, x in v.items() if x.holds is None}
    assert untestable == {"rectangular_best", "dual_beats_single", "dual_below_two_singles", "one_wavelength_worst",
                          "cf_falls_with_depth", "optimum_damping_when_deeper", "cf_falls_from_least_damping",
                          "flap_one_beats_flap_two", "flaps_closest_at_one_wavelength"}
    assert v["single_cf_at_most_half"].holds is True
    assert "no single-flap rows" in conclusions.single_cf_at_most_half([], scene).evidence


def test_the_clean_windows_cf_is_given_beside_the_tables():
    rows = [dict(r, capture_factor_clean_total=0.4 if r["case"].startswith("s_") else None) for r in grid(contrary)]
    v = conclusions.single_cf_at_most_half(rows, scene)
    assert v.holds is False and v.counts["clean_rows"] == 12 and v.counts["clean_above"] == 0
    assert "over the clean window largest 0.4" in v.evidence
    assert "clean" not in conclusions.single_cf_at_most_half(grid(contrary), scene).evidence


def test_depth_claims_name_a_condition_without_a_config():
    rows = grid(paper_like, wcs=("wc1", "wc9"))
    v = conclusions.cf_falls_with_depth(rows, scene)
    assert v.holds is None and "wc9" in v.evidence


def test_water_a_few_mm_over_the_flaps_top_is_level_with_it_not_deeper():
    """WC3-4's 0.448 m of water over the 0.445 m flap is the paper's "flap height" case (Fig. 9): a CF
    peak there is no evidence for the claim about deeper water, and is reported beside it."""
    assert [conclusions.submergence(d, FLAP_TOP_M) for d in (0.358, 0.448, 0.538)] == ["piercing", "level", "submerged"]
    peaked = grid(paper_like, shapes=("rectangular",), wcs=("wc4",))
    peaked = [dict(r, power_total_w=p, capture_factor_total=p / 2) for r, p in
              zip(peaked, [1 - (r["damping"] - 40.0) ** 2 / 1e4 for r in peaked])]
    v = conclusions.optimum_damping_when_deeper(peaked, scene)
    assert v.holds is None and "level with the flap's top: 4 of 4 peak inside" in v.evidence
    both = peaked + grid(paper_like, shapes=("rectangular",), wcs=("wc5",))
    v = conclusions.optimum_damping_when_deeper(both, scene)
    assert v.holds is True and v.counts["level_curves"] == 4 and v.counts["submerged_curves"] == 4


def test_the_fall_from_the_least_damping_is_counted_apart_for_level_and_piercing_water():
    """WC1-2 (below the flap's top) and WC3-4 (level with it) are the paper's Figs. 8 and 9: a curve that
    peaks inside the dampings, or falls but not at every step, does not fall from the least damping."""
    falls = grid(paper_like, shapes=("rectangular",), wcs=("wc1",))
    peaked = [dict(r, capture_factor_total=1 - (r["damping"] - 40.0) ** 2 / 1e4) for r in
              grid(paper_like, shapes=("rectangular", "diamond"), wcs=("wc4",))]
    v = conclusions.cf_falls_from_least_damping(falls + peaked, scene)
    assert v.holds is False and (v.counts["piercing_falling"], v.counts["piercing_curves"]) == (4, 4)
    assert (v.counts["level_falling"], v.counts["level_curves"]) == (0, 8)
    assert "4 of 12 CF curves fall" in v.evidence and "level with the flap's top: 0 of 8" in v.evidence
    flat = [dict(r, capture_factor_total=0.3) for r in falls]  # equal CFs do not fall
    assert conclusions.cf_falls_from_least_damping(flat, scene).holds is False
    assert conclusions.cf_falls_from_least_damping(grid(paper_like, wcs=("wc5",)), scene).holds is None


def test_the_command_writes_the_table_of_verdicts(tmp_path, capsys):
    table = write(tmp_path / "sweep", grid(paper_like) + [row("bad", [0.0], damping=200.0, diverged=True)])
    assert cli.main(["conclusions", str(table)]) == 0
    out = json.loads((tmp_path / "sweep" / "conclusions.json").read_text())
    assert out["rows"] == 49 and out["diverged"] == 1
    assert [v["holds"] for v in out["verdicts"]] == [True] * len(CLAIMS)  # wc1 / wc5 from configs/paper
    md = (tmp_path / "sweep" / "conclusions.md").read_text()
    assert md.count("**holds**") == len(CLAIMS) and "49 rows, 1 diverged" in md
    assert "rectangular has the best total power in 8 of 8" in capsys.readouterr().out
    assert out["grid_cases"] is None  # no sweep.json beside the table
    (tmp_path / "sweep" / "sweep.json").write_text(json.dumps({"grid": "grid.yaml", "cases": 60}))
    assert cli.main(["conclusions", str(table)]) == 0
    assert json.loads((tmp_path / "sweep" / "conclusions.json").read_text())["grid_cases"] == 60
    assert "49 rows of the grid's 60 cases (sweep.json), 1 diverged" in (tmp_path / "sweep" / "conclusions.md").read_text()


def test_bad_input_exits_2_naming_the_fault(tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["conclusions", str(tmp_path / "missing.parquet")])
    assert e.value.code == 2 and "no such file" in capsys.readouterr().err
    table = write(tmp_path / "sweep", grid(paper_like))
    (tmp_path / "file").write_text("")
    with pytest.raises(SystemExit) as e:
        cli.main(["conclusions", str(table), "--out", str(tmp_path / "file")])
    assert e.value.code == 2 and "is a file" in capsys.readouterr().err


def test_the_pair_nearest_each_dual_bound_is_named():
    """Claims 3 and 4 name the case that comes nearest to breaking them (or breaks them): here one pair
    (diamond, wc1, nu = 100, 1 L) below its single flap, another (rectangular, wc5, nu = 10, 1.35 L) at 0.99
    of two single flaps."""
    def power(shape, wc, nu, spacing):
        one = paper_like(shape, wc, nu, None)[0]  # the single flap's power
        if (shape, wc, nu, spacing) == ("diamond", "wc1", 100.0, 1.0):
            return [0.5 * one, 0.4 * one]
        if (shape, wc, nu, spacing) == ("rectangular", "wc5", 10.0, 1.35):
            return [1.0 * one, 0.98 * one]
        return paper_like(shape, wc, nu, spacing)

    rows = grid(power)
    beats, below = conclusions.dual_beats_single(rows, scene), conclusions.dual_below_two_singles(rows, scene)
    assert beats.holds is True and beats.counts["above"] == beats.counts["cases"] - 1
    assert beats.counts["min_case"] == "d_wc1_diamond_100_1" and beats.counts["min_ratio"] == pytest.approx(0.9)
    assert "least ratio dual / single 0.900 (d_wc1_diamond_100_1)" in beats.evidence
    assert below.holds is True and below.counts["max_case"] == "d_wc5_rectangular_10_1.35"
    assert below.counts["max_ratio"] == pytest.approx(0.99)
    assert "largest ratio dual / (2 x single) 0.990 (d_wc5_rectangular_10_1.35)" in below.evidence


def test_flaps_closest_at_one_wavelength_counts_each_case_and_gives_the_ranges():
    """The flaps' difference |P_I - P_II| / (P_I + P_II): 0.04 at 1 L and 0.10 elsewhere in every case of the
    paper-like table; one case (rectangular, wc1, nu = 10) made closest at 0.68 L (0.02) counts against it."""
    rows = grid(paper_like)
    v = conclusions.flaps_closest_at_one_wavelength(rows, scene)
    assert v.holds is True and v.counts["closest_at_one_wavelength"] == v.counts["cases"] == 12
    assert v.counts["difference_range_by_spacing"]["spacing 1 L"] == pytest.approx([0.04, 0.04])
    assert v.counts["difference_range_by_spacing"]["spacing 0.68 L"] == pytest.approx([0.10, 0.10])
    (r,) = [r for r in rows if r["case"] == "d_wc1_rectangular_10_0.68"]
    r["power_0_w"], r["power_1_w"] = 0.51 * r["power_total_w"], 0.49 * r["power_total_w"]
    v = conclusions.flaps_closest_at_one_wavelength(rows, scene)
    assert v.counts["closest_at_one_wavelength"] == 11 and "least at 1 L in 11 of 12 cases" in v.evidence
    assert v.counts["exceptions"] == ["wc1 rectangular nu = 10 (0.68 L least)"]
    assert "not so: wc1 rectangular nu = 10 (0.68 L least)" in v.evidence


def test_each_claims_exceptions_are_named_and_only_the_first_few():
    """Claims 5, 7, 9 and 10 name the cases, curves or rows against them (the first MAX_NAMED, then a count);
    the paper-like table has none to name."""
    clean = {c: getattr(conclusions, c)(grid(paper_like), scene) for c in
             ("one_wavelength_worst", "optimum_damping_when_deeper", "flap_one_beats_flap_two")}
    assert all("not so" not in v.evidence for v in clean.values())
    rows = grid(paper_like)
    for r in rows:  # the diamond's submerged curves made to fall from the least damping; its 1 L pairs made best
        if r["shape"] == "diamond" and r["wave_condition"] == "wc5":
            r["capture_factor_total"] = 1 / r["damping"]
            if r["spacing_wavelengths"] == 1.0:
                r["power_total_w"] *= 10
    worst = conclusions.one_wavelength_worst(rows, scene)
    assert worst.counts["exceptions"] == [f"wc5 diamond nu = {nu} (0.68 L least)" for nu in (10, 40, 100)]
    optimum = conclusions.optimum_damping_when_deeper(rows, scene)
    assert optimum.counts["submerged_at_an_end"] == [
        f"wc5 diamond {layout} (peak at nu = 10)" for layout in ("single", "pair at 0.68 L", "pair at 1 L", "pair at 1.35 L")]
    assert "; not so: wc5 diamond single (peak at nu = 10), wc5 diamond pair at 0.68 L" in optimum.evidence
    swapped = [dict(r, power_0_w=r["power_1_w"], power_1_w=r["power_0_w"]) if r["flaps"] == 2 else r for r in rows]
    flap_one = conclusions.flap_one_beats_flap_two(swapped, scene)
    assert len(flap_one.counts["exceptions"]) == 36  # every dual row of the table
    named = flap_one.evidence.split("not so: ")[1].split("; by condition")[0]
    assert named.count(", ") == conclusions.MAX_NAMED - 1 and named.endswith(f"and {36 - conclusions.MAX_NAMED} more")


def test_the_case_counting_claims_are_tallied_per_condition_and_name_where_they_fail():
    """Claims 3, 5, 9 and 10 count their cases per wave condition. With wc5's 1 L pairs made the best and their
    flaps swapped, claims 5 and 9 still hold over the table (wc1 and wc4 for them) but fail at wc5, and say so in
    the evidence, the counts and the verdict's cell; wc5's 1.35 L rows left out are named as missing there."""
    rows = grid(paper_like, wcs=("wc1", "wc4", "wc5"))
    clean = conclusions.one_wavelength_worst(rows, scene)
    assert clean.counts["by_condition"] == {"wc1": [6, 6], "wc4": [6, 6], "wc5": [6, 6]}
    assert clean.counts["conditions_against"] == [] and "against it" not in clean.evidence
    rows = [r for r in rows if not (r["wave_condition"] == "wc5" and r["spacing_wavelengths"] == 1.35)]
    for r in rows:
        if r["wave_condition"] == "wc5" and r["spacing_wavelengths"] == 1.0:
            r["power_total_w"] *= 10
            r["power_0_w"], r["power_1_w"] = r["power_1_w"] * 10, r["power_0_w"] * 10
    worst = conclusions.one_wavelength_worst(rows, scene)
    assert worst.holds is True and worst.counts["by_condition"]["wc5"] == [0, 6]
    assert worst.counts["conditions_against"] == ["wc5"]
    assert "by condition: wc1 6 of 6, wc4 6 of 6, wc5 0 of 6 (6 without 1.35 L); against it at wc5" in worst.evidence
    flap_one = conclusions.flap_one_beats_flap_two(rows, scene)
    assert flap_one.counts["by_condition"] == {"wc1": [18, 18], "wc4": [18, 18], "wc5": [6, 12]}
    assert flap_one.holds is True and flap_one.counts["conditions_against"] == ["wc5"]
    closest = conclusions.flaps_closest_at_one_wavelength(rows, scene)
    assert closest.counts["by_condition"]["wc5"] == [6, 6] and closest.counts["conditions_against"] == []
    assert conclusions.dual_beats_single(rows, scene).counts["by_condition"]["wc5"] == [12, 12]
    assert flap_one.evidence.endswith("by condition: wc1 18 of 18, wc4 18 of 18, wc5 6 of 12; against it at wc5")
    table = conclusions.markdown([worst, flap_one, closest], "t.parquet", len(rows), 0)
    assert table.count("| **holds**, not at wc5 |") == 2 and table.count("not at") == 2


def test_a_tie_is_not_the_worst_and_a_spacing_is_missing_wherever_a_dual_row_has_it():
    """wc1's pairs at 1 L and 0.68 L made equal, its 1.35 L rows left out: no case has 1 L the least. wc4
    keeps 1.35 L only for the diamond, whose 1 L rows are left out, so 1.35 L lies only in cases the spacing claims
    do not count, yet wc1's and wc4's rectangular cases still lack it. wc1's pairs, weaker than one flap, fail
    claim 3 there."""
    rows = [r for r in grid(paper_like, wcs=("wc1", "wc4")) if not (
        r["spacing_wavelengths"] == 1.35 and (r["wave_condition"] == "wc1" or r["shape"] == "rectangular")
        or r["spacing_wavelengths"] == 1.0 and r["wave_condition"] == "wc4" and r["shape"] == "diamond")]
    for r in rows:
        if r["wave_condition"] == "wc1" and r["flaps"] == 2:  # 0.68 and 1 L tied, each below one flap
            r["power_total_w"] = 1e-3
    worst = conclusions.one_wavelength_worst(rows, scene)
    assert worst.counts["by_condition"] == {"wc1": [0, 6], "wc4": [3, 3]}
    assert "wc1 0 of 6 (6 without 1.35 L), wc4 3 of 3 (3 without 1.35 L)" in worst.evidence
    assert [r["one_wavelength_least"] for r in dual_ranges.one_wavelength(rows)] == [0, 0, 3]
    single = conclusions.dual_beats_single(rows, scene)
    assert single.counts["by_condition"]["wc1"] == [0, 12] and single.counts["conditions_against"] == ["wc1"]


def test_claim_one_counts_the_groups_a_running_grid_leaves_without_every_shape():
    """wc5's diamond pairs at 1.35 L left out: that group still counts (two shapes of three), and is said to lack
    one; with every row the evidence says nothing of it."""
    rows = grid(paper_like, shapes=("rectangular", "cylindrical", "diamond"))
    whole = conclusions.rectangular_best(rows, scene)
    assert whole.counts["groups_without_every_shape"] == 0 and "without every" not in whole.evidence
    rows = [r for r in rows if not (r["shape"] == "diamond" and r["wave_condition"] == "wc5"
                                    and r["spacing_wavelengths"] == 1.35)]
    short = conclusions.rectangular_best(rows, scene)
    assert short.counts["groups"] == whole.counts["groups"] == 8 and short.counts["groups_without_every_shape"] == 1
    assert short.evidence.endswith("; 1 of the groups without every one of the table's 3 shapes")
