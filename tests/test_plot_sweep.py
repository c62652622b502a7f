"""owsc plot-sweep (agents/plot_sweep.py): the figures from synthetic sweep tables of the sweep's own schema;
figures skipped without dual rows; the linear-theory curve at its optimum; --compare's % difference; bad
input (CPU, no simulation)."""

import json
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
import pytest

pytest.importorskip("matplotlib", reason="the figures need matplotlib: pip install -e '.[plots]'")

from agents import cli, plot_sweep
from helpers import sweep_row as row, write_sweep_table as write


def paper_rows(dual=True):
    """wc4 (a surface-piercing flap) and wc5 (submerged), 2 shapes, 3 dampings; dual at 2 spacings; one diverged."""
    rows = []
    for wc in ("wc4", "wc5"):
        for k, shape in enumerate(("rectangular", "diamond")):
            for nu in (10.0, 40.0, 100.0):
                p = 0.5 + 0.1 * k + nu / 200
                rows.append(row(f"single_{wc}_{shape}_{nu:g}", [p], shape, wc, nu))
                for s in (0.68, 1.0) if dual else ():
                    rows.append(row(f"dual_{wc}_{shape}_{nu:g}_{s:g}", [1.1 * p, 0.8 * p], shape, wc, nu, s))
    rows.append(row("single_wc4_rectangular_200", [0.0], damping=200.0, diverged=True))
    return rows


def figures_json(folder):
    return json.loads((folder / "figures.json").read_text())


def test_every_figure_of_a_paper_like_table(tmp_path, capsys):
    table = write(tmp_path / "sweep", paper_rows())
    out = tmp_path / "figs"
    assert cli.main(["plot-sweep", str(table), "--out", str(out)]) == 0
    meta = figures_json(out)
    assert meta["written"] == ["cf_vs_damping.png", "cf_dual_vs_damping.png", "power_per_flap.png", "dual_vs_single.png",
                               "one_wavelength.png", "power_by_shape.png"]
    assert list(meta["skipped"]) == ["speed_accuracy.png"]
    assert (meta["rows"], meta["diverged"]) == (37, 1)
    for name in meta["written"]:
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "wc5: the flap is submerged: no linear theory" in meta["notes"]
    assert "1 of 37 rows" in capsys.readouterr().out


def test_without_dual_rows_the_dual_figures_are_skipped(tmp_path, capsys):
    table = write(tmp_path, [r for r in paper_rows(dual=False) if r["wave_condition"] == "wc5"])
    assert plot_sweep.main([str(table)]) == 0  # --out: the table's folder
    meta = figures_json(tmp_path)
    assert meta["written"] == ["cf_vs_damping.png", "power_by_shape.png"]
    assert (meta["skipped"]["power_per_flap.png"] == meta["skipped"]["dual_vs_single.png"]
            == meta["skipped"]["cf_dual_vs_damping.png"]
            == meta["skipped"]["one_wavelength.png"] == "no dual-flap case")
    assert "power_per_flap.png skipped: no dual-flap case" in capsys.readouterr().out
    assert not (tmp_path / "power_per_flap.png").exists()


def test_one_wavelength_over_the_other_spacings_least_and_the_cases_short_of_a_spacing():
    """one_wavelength.png: per condition, the 1 L pair's total over the least of the other spacings'. The
    paper-like pairs give 1.9 p at 0.68 and 1 L; wc4 gets 1.35 L pairs of 1.5 p, the least there (1.9 / 1.5),
    and wc5, without them, keeps 1.0 with hollow markers (a spacing missing)."""
    rows = [r for r in paper_rows() if r["flaps"] == 2]
    rows += [row(f"dual_wc4_{shape}_{nu:g}_1.35", [1.0 * p, 0.5 * p], shape, "wc4", nu, 1.35)
             for k, shape in enumerate(("rectangular", "diamond")) for nu in (10.0, 40.0, 100.0)
             for p in [0.5 + 0.1 * k + nu / 200]]
    fig = plot_sweep.plot_one_wavelength(rows)
    wc4, wc5 = fig.axes[0], fig.axes[1]
    assert (wc4.get_title(), wc5.get_title()) == ("wc4", "wc5")
    points = {ax.get_title(): [ln for ln in ax.get_lines() if ln.get_marker() not in (None, "None", "")
                               and len(ln.get_xdata())] for ax in (wc4, wc5)}  # the cases' markers, by panel
    assert sum(len(ln.get_xdata()) for ln in points["wc4"]) == sum(len(ln.get_xdata()) for ln in points["wc5"]) == 6
    assert all(y == pytest.approx(1.9 / 1.5) for ln in points["wc4"] for y in ln.get_ydata())
    assert all(y == pytest.approx(1.0) for ln in points["wc5"] for y in ln.get_ydata())
    hollow = {title: {ln.get_markerfacecolor() == "none" for ln in lines} for title, lines in points.items()}
    assert hollow == {"wc4": {False}, "wc5": {True}}  # wc4 has every spacing, wc5 lacks 1.35 L
    assert wc4.get_ylim() == wc5.get_ylim()  # one scale across conditions


def test_linear_theory_curve_holds_the_optimum():
    nus, cf, lin = plot_sweep.theory_curve(plot_sweep.REPO / "configs/paper/wc4.yaml", "rectangular", 110.0)
    i = nus.index(lin["optimal_damping_n_m_s"])
    assert cf[i] == pytest.approx(lin["capture_factor_at_optimal_damping"], rel=1e-12)
    assert cf[i] == max(cf) and nus[0] == 0.0 and nus[-1] == 110.0
    assert plot_sweep.theory_curve(plot_sweep.REPO / "configs/paper/wc5.yaml", "rectangular", 110.0) is None


def test_theory_config_from_the_grid_base(tmp_path):
    table = tmp_path / "results.parquet"
    assert plot_sweep.config_for("wc2", table) == plot_sweep.REPO / "configs/paper/wc2.yaml"
    assert plot_sweep.config_for("single_flap", table) is None  # no sweep.json: no grid
    (tmp_path / "sweep.json").write_text(json.dumps({"grid": "configs/tiny/grid.yaml"}))
    assert plot_sweep.config_for("single_flap", table).resolve() == plot_sweep.REPO / "configs/tiny/single_flap.yaml"


def test_compare_gives_the_percent_difference(tmp_path, capsys):
    fine = write(tmp_path / "fine", [row("a", [1.0], dp=0.01, wall=20.0), row("b", [2.0], dp=0.01, wall=20.0),
                                     row("only_here", [3.0], dp=0.01, wall=20.0)])
    coarse = write(tmp_path / "coarse", [row("a", [1.1], dp=0.02, wall=2.5), row("b", [1.5], dp=0.02, wall=2.5),
                                         row("c", [0.0], dp=0.02, diverged=True)])
    # the coarse table first: the reference is still the finer one
    assert plot_sweep.main([str(coarse), "--compare", str(fine), "--out", str(tmp_path / "out")]) == 0
    acc = figures_json(tmp_path / "out")["speed_accuracy"]
    assert acc["reference"] == "fine/results.parquet" and acc["cases"] == 2
    assert acc["percent_difference"] == pytest.approx({"a": 10.0, "b": 25.0})
    assert (acc["median_percent"], acc["max_percent"], acc["max_case"]) == (pytest.approx(17.5), pytest.approx(25.0), "b")
    assert acc["dp"] == ["dp 0.02 m", "dp 0.01 m"] and acc["median_wall_time_per_tank_s"] == [2.5, 20.0]
    assert "median 17.5 %, max 25 % (b)" in capsys.readouterr().out
    assert (tmp_path / "out" / "speed_accuracy.png").is_file()


def test_the_clean_windows_cf_is_drawn_beside_the_windows():
    rows = [dict(row(f"s{nu}", [nu / 10], damping=float(nu)), capture_factor_clean_total=nu / 100 if nu > 10 else None)
            for nu in (10, 20, 40)]
    fig = plot_sweep.plot_cf_vs_damping(rows, lambda wc, shape, nu_max: "no theory")
    lines = {ln.get_label(): ln for ln in fig.axes[0].get_lines()}
    clean = lines["rectangular SPH, clean window"]
    assert list(clean.get_xdata()) == [20.0, 40.0] and list(clean.get_ydata()) == [0.2, 0.4]
    assert len(lines["rectangular SPH"].get_xdata()) == 3
    # one legend for all panels (a single panel has no spare one: beside it), none inside a panel
    assert fig.axes[0].get_legend() is None and len(fig.legends) == 1
    assert [t.get_text() for t in fig.legends[0].get_texts()] == [
        "rectangular", "SPH, over the window", "SPH, clean window (before the paddle returns the reflection)"]
    assert fig.axes[0].texts[0].get_text() == "no theory"
    assert "clean window" not in " ".join(ln.get_label() for ln in plot_sweep.plot_cf_vs_damping(
        [row("a", [1.0])], lambda *a: "no theory").axes[0].get_lines())


def test_every_committed_sweep_table_reads():
    """The tables under benchmarks/results were written by earlier versions of owsc sweep: a column the sweep
    adds must be optional here (OPTIONAL_COLUMNS), or owsc plot-sweep and owsc conclusions refuse them."""
    tables = sorted(Path("benchmarks/results").glob("*/results.parquet"))
    assert tables
    for path in tables:
        assert plot_sweep.read_table(path), path


def test_a_table_from_before_the_later_columns_reads_with_them_empty(tmp_path):
    old = tmp_path / "old.parquet"
    later = list(plot_sweep.OPTIONAL_COLUMNS)
    pq.write_table(pa.Table.from_pylist([row("a", [1.0])]).drop(later), old)
    (r,) = plot_sweep.read_table(old)
    assert r["power_total_w"] == 1.0 and all(r[c] is None for c in later)


def test_bad_input_exits_2_naming_the_file(tmp_path, capsys):
    missing = tmp_path / "nothere.parquet"
    garbage = tmp_path / "garbage.parquet"
    garbage.write_text("not parquet")
    partial = tmp_path / "partial.parquet"
    pq.write_table(pa.Table.from_pylist([row("a", [1.0])]).drop(["damping", "power_0_w"]), partial)
    good = write(tmp_path, [row("a", [1.0])])
    for argv, expected in (([str(missing)], f"no such file {missing}"),
                           ([str(garbage)], f"{garbage} is not a readable table"),
                           ([str(partial)], f"{partial} is not an owsc sweep table: it lacks the columns damping, power_0_w"),
                           ([str(good), "--compare", str(partial)], f"{partial} is not an owsc sweep table")):
        with pytest.raises(SystemExit) as e:
            cli.main(["plot-sweep", *argv])
        assert e.value.code == 2
        err = capsys.readouterr().err
        assert "owsc plot-sweep: error: " in err and expected in err, err


def test_a_table_no_sweep_writes_is_refused_by_both_commands(tmp_path, capsys):
    """An empty table, a column of the wrong type, a NaN where a sweep writes a number or null: plot-sweep and
    conclusions (which read tables alike) exit 2 naming the file and the fault, drawing and concluding nothing."""
    empty = tmp_path / "empty.parquet"
    pq.write_table(pa.Table.from_pylist([row("a", [1.0])]).slice(0, 0), empty)
    worded = tmp_path / "worded.csv"  # a CSV whose diverged column says "no": every row would count as diverged
    good = pa.Table.from_pylist([row("a", [1.0]), row("b", [2.0], damping=20.0)])
    import pyarrow.csv as pacsv

    pacsv.write_csv(good.set_column(good.schema.get_field_index("diverged"), "diverged", pa.array(["no", "no"])), worded)
    nan_power = write(tmp_path / "nan", [row("a", [1.0]), row("b", [float("nan")], damping=20.0)])
    for table, expected in ((empty, f"{empty} holds no rows"),
                            (worded, f"{worded}: column diverged holds string values; a sweep table's are bool"),
                            (nan_power, f"{nan_power}: case b: power_total_w is nan, which no sweep writes")):
        for command in ("plot-sweep", "conclusions"):
            with pytest.raises(SystemExit) as e:
                cli.main([command, str(table), "--out", str(tmp_path / "out")])
            assert e.value.code == 2
            err = capsys.readouterr().err
            assert f"owsc {command}: error: " in err and expected in err, err
    assert not (tmp_path / "out").exists()


def test_the_pairs_cf_beside_their_single_flap_and_the_papers_power_increase():
    """cf_dual_vs_damping.png: a panel per condition and spacing, the pair's total CF solid and the single flap's
    dashed; dual_vs_single.png: the paper's 100 (P_dual - P_single) / P_single, here 90 % (pairs of 1.1 p and
    0.8 p against p), between the lines at 0 and 100 %."""
    rows = [r for r in paper_rows() if not r["diverged"]]
    single, dual = [r for r in rows if r["flaps"] == 1], [r for r in rows if r["flaps"] == 2]
    fig = plot_sweep.plot_cf_dual_vs_damping(dual, single)
    panels = {ax.get_title(): ax for ax in fig.axes}
    assert set(panels) == {f"{wc}, spacing {s:g} L" for wc in ("wc4", "wc5") for s in (0.68, 1.0)}
    lines = {ln.get_label(): ln for ln in panels["wc5, spacing 1 L"].get_lines()}
    cf = {(r["shape"], r["damping"]): r["capture_factor_total"] for r in single if r["wave_condition"] == "wc5"}
    assert list(lines["diamond single flap"].get_ydata()) == [cf["diamond", nu] for nu in (10.0, 40.0, 100.0)]
    assert list(lines["diamond pair"].get_ydata()) == pytest.approx([1.9 * c for c in lines["diamond single flap"].get_ydata()])
    assert lines["diamond single flap"].get_linestyle() == "--" and len(fig.legends) == 1
    assert plot_sweep.plot_cf_dual_vs_damping([], single) == "no dual-flap case"
    alone = plot_sweep.plot_cf_dual_vs_damping(dual, [r for r in single if r["shape"] != "diamond"])
    labels = {ln.get_label() for ax in alone.axes for ln in ax.get_lines()}
    assert "rectangular single flap" in labels and "diamond single flap" not in labels and "diamond pair" in labels
    no_single = plot_sweep.plot_cf_dual_vs_damping(dual, [])
    assert [t.get_text() for t in no_single.legends[0].get_texts()] == ["rectangular", "diamond", "pair, total"]
    gain = plot_sweep.plot_dual_vs_single(dual, single)
    ax = gain.axes[0]
    assert ax.get_ylabel() == "(P dual - P single) / P single (%)"
    curves = [ln for ln in ax.get_lines() if ln.get_label() in ("rectangular", "diamond")]
    assert len(curves) == 2 and all(y == pytest.approx(90.0) for ln in curves for y in ln.get_ydata())
    assert sorted(ln.get_ydata()[0] for ln in ax.get_lines() if ln not in curves) == [0.0, 100.0]
