"""The paper-reproduction figures of the tables role (Figs. 6, 7, 9, 10, paper vs solver)."""
import csv
import pathlib

import numpy as np
import pytest

from shallowmass.paper import body_figures as rp
from shallowmass.paper.registry import FIGURES
from shallowmass.tables import KTable


def test_figures_are_registered():
    for name in ("fig6", "fig7", "fig9", "fig10", "paper_vs_solver"):
        assert name in FIGURES


def test_comparison_with_a_scaled_table_reports_the_scaling():
    # independent reference: scale every k of the paper by 1.01, the relative
    # difference must then be exactly 1 % wherever k is defined (to print rounding 1e-6)
    paper = KTable.from_paper_csv()
    ds = paper.dataset.copy(deep=True)
    ds["k"] = ds["k"] * 1.01
    rows = [r for r in rp.comparison_rows(KTable(ds), paper) if r["quantity"].startswith("k")]
    np.testing.assert_allclose([r["rel_difference"] for r in rows], 0.01, atol=1e-5)


def test_paper_vs_solver_files(tmp_path):
    # The written file, with a "solver" whose k are the paper's scaled by 1.02 and whose
    # deep mu are the paper's: every defined k row must read paper, 1.02 paper and a
    # relative difference of 2 % (to the file's printed rounding), every mu row zero.
    paper = KTable.from_paper_csv()
    ds = paper.dataset.copy(deep=True)
    ds["k"] = ds["k"] * 1.02
    paths = rp.reproduce_paper_vs_solver(tmp_path, table=KTable(ds))
    with open(paths[0], newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 441 and list(rows[0]) == rp.COMPARISON_HEADER  # every transcribed value
    k_rows = [r for r in rows if r["quantity"].startswith("k") and r["solver"] not in ("", "nan")]
    mu_rows = [r for r in rows if r["quantity"].startswith("mu")]
    assert len(k_rows) > 300 and len(mu_rows) > 0
    for r in k_rows:
        assert float(r["solver"]) == pytest.approx(1.02 * float(r["paper"]), rel=1e-5, abs=1e-6), r
        assert float(r["rel_difference"]) == pytest.approx(0.02, abs=1e-5), r
    for r in mu_rows:
        assert float(r["difference"]) == pytest.approx(0.0, abs=1e-9), r


def test_paper_vs_solver_summary_explains_the_known_differences(tmp_path):
    # the shipped table against the paper: the two differences docs/tables.md explains
    # (K = inf deep surge/sway/yaw mu of the paper 11-45 % low; k33 at keel contact +35 %)
    paths = rp.reproduce_paper_vs_solver(tmp_path)
    with open(paths[1], newline="") as fh:
        first = fh.readline()
        rows = list(csv.DictReader(fh))
    assert first.startswith("#") and "docs/tables.md" in first
    assert list(rows[0]) == rp.SUMMARY_HEADER
    by = {(r["figure"], r["h_over_d"]): r for r in rows}
    assert float(by[("g", "1.00")]["max_abs_rel_difference"]) > 0.3  # measured 47 %
    assert "item 4" in by[("g", "1.00")]["explanation"] and "keel" in by[("g", "1.00")]["explanation"]
    for fig in ("d", "e", "f"):
        assert "item 2" in by[(fig, "inf")]["explanation"]
    # every difference above 5 % has an explanation
    for r in rows:
        if float(r["max_abs_rel_difference"]) > 0.05:
            assert r["explanation"], r


@pytest.mark.slow
def test_fig10_writes_charts_and_csv(tmp_path):
    paths = rp.reproduce_fig10(tmp_path)
    names = {pathlib.Path(p).name for p in paths}
    assert "fig10a_k11_zero.csv" in names and "fig10g_k33_infinite.png" in names
    assert len(paths) == 14


@pytest.mark.slow
def test_fig6_sphere_heave_converges_to_the_exact_value(tmp_path):
    # exact K = inf, h = inf: mu33 = 0.5 (paper sec. 3.1); second-order convergence
    # means the error falls about 4x per doubling of N; at N = 16 within 0.5 %
    paths = rp.reproduce_fig6(tmp_path, levels=(8, 16))
    with open(paths[0]) as fh:
        rows = [r for r in csv.DictReader(line for line in fh if not line.startswith("#"))]
    errs = [abs(float(r["rel_error_vs_exact_0.5"])) for r in rows]
    assert errs[1] < 0.005 and errs[1] < errs[0] / 3
