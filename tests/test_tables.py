"""Table file format, loading checks, CSV layout, interpolation and the CasADi export."""
import csv
import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from shallowmass.errors import InputError, TableError
from shallowmass.tables import (FORMAT_NAME, H_SCHEMES, KTable, content_hash, leave_one_out_h,
                                load_table)

ROOT = pathlib.Path(__file__).resolve().parents[1]
PAPER_CSV = ROOT / "shallowmass" / "data" / "kan_haraguchi_1984_fig10.csv"
PAPER_NC = ROOT / "tests" / "data" / "paper_fig10_table.nc"


@pytest.fixture(scope="module")
def paper():
    return KTable.from_paper_csv(PAPER_CSV)


def test_import_does_not_pull_in_the_solver():
    code = ("import sys, shallowmass.tables, shallowmass.tables.estimate, shallowmass.commands.estimate;"
            "bad = [m for m in sys.modules if m.startswith(('shallowmass.bem', 'shallowmass.green', 'numba'))];"
            "print(bad)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_shipped_paper_csv_is_the_shared_transcription():
    # sha256 of the project's transcription of the paper's Fig. 10 (shared/data/
    # kan_haraguchi_1984_fig10.csv, Dec 2026): the shipped copy must be byte-identical
    # (pinned here, so that the test reads nothing outside the repository)
    import hashlib

    assert hashlib.sha256(PAPER_CSV.read_bytes()).hexdigest() == \
        "255d8bcd191bc6b9629c615c7873b725c9bc1170ae9fa698f77e55871f6c5351"


def test_committed_paper_table_loads_and_matches_csv(paper):
    t = load_table(PAPER_NC)
    assert t.source == "Kan & Haraguchi 1984 Fig. 10 transcription"
    assert t.dataset.attrs["content_sha256"] == content_hash(paper.dataset)


def test_save_load_roundtrip(tmp_path, paper):
    p = paper.save(tmp_path / "t.nc")
    t = load_table(p)
    xr.testing.assert_identical(t.dataset.drop_attrs(), paper.dataset.drop_attrs())
    assert t.dataset.attrs["format"] == FORMAT_NAME
    assert not list(tmp_path.glob(".*tmp"))  # the temporary file was renamed away


def test_csv_compares_line_by_line_with_the_paper(paper):
    # reference: the transcription itself; the table built from it must give it back
    # row for row (same keys in the same order, same numbers; error empty = unknown)
    with open(PAPER_CSV, newline="") as fh:
        ref = list(csv.DictReader(fh))
    rows = list(csv.DictReader(paper.to_csv().splitlines()))
    assert len(rows) == len(ref) == 441
    for a, b in zip(ref, rows):
        for key in ("figure", "mode", "limit", "quantity", "mu_deep_source"):
            assert a[key] == b[key]
        for key in ("B_over_d", "L_over_B", "h_over_d", "value"):
            assert float(a[key]) == float(b[key])
        assert b["error"] == ""
    assert list(rows[0]) == ["figure", "mode", "limit", "quantity", "B_over_d", "L_over_B",
                             "h_over_d", "value", "mu_deep_source", "error", "table_sha256"]
    # the column names the netCDF content the CSV was written from
    assert {r["table_sha256"] for r in rows} == {content_hash(paper.dataset)}


def test_csv_written_atomically(tmp_path, paper):
    p = tmp_path / "t.csv"
    paper.to_csv(p)
    assert p.read_text() == paper.to_csv()


def _rewrite(src, dst, edit):
    with xr.open_dataset(src, engine="netcdf4") as h:
        ds = h.load()
    edit(ds)
    ds.to_netcdf(dst, engine="netcdf4")


def test_damaged_value_is_detected(tmp_path):
    dst = tmp_path / "bad.nc"
    _rewrite(PAPER_NC, dst, lambda ds: ds["k"].values.__setitem__((0, 0, 0, 0, 0), 9.99))
    with pytest.raises(TableError, match="damaged"):
        load_table(dst)


def test_truncated_and_garbage_files_are_refused(tmp_path):
    data = PAPER_NC.read_bytes()
    (tmp_path / "trunc.nc").write_bytes(data[: len(data) // 2])
    (tmp_path / "junk.nc").write_bytes(b"not a netcdf file at all")
    for name in ("trunc.nc", "junk.nc"):
        with pytest.raises(TableError, match="cannot be read"):
            load_table(tmp_path / name)
    with pytest.raises(TableError, match="does not exist"):
        load_table(tmp_path / "missing.nc")


def test_foreign_and_other_version_files_are_refused(tmp_path):
    xr.Dataset({"x": ("n", np.arange(3.0))}).to_netcdf(tmp_path / "foreign.nc", engine="netcdf4")
    with pytest.raises(TableError, match="not a shallowmass k table"):
        load_table(tmp_path / "foreign.nc")
    _rewrite(PAPER_NC, tmp_path / "v99.nc", lambda ds: ds.attrs.__setitem__("format_version", 99))
    with pytest.raises(TableError, match="format_version 99"):
        load_table(tmp_path / "v99.nc")


def test_default_table_loads():
    t = load_table()
    assert t.k("zero", "11", 6, 2.5, math.inf) == 1.0


# ---------------------------------------------------------------- interpolation
def test_exact_at_every_node(paper):
    ds = paper.dataset
    for limit in ("zero", "infinite"):
        for pair in paper.pairs:
            if not paper.defined(limit, pair):
                continue
            ref = ds["k"].sel(limit=limit, pair=pair).values
            LB, Bd, hd = np.meshgrid(paper.L_over_B, paper.B_over_d, paper.h_over_d, indexing="ij")
            got = paper.k(limit, pair, LB, Bd, hd)
            np.testing.assert_array_equal(got, ref)  # exact: the node values are the data
            assert paper.k(limit, pair, 8.0, 3.0, 1.0) == ref[-1, -1, 0]


def test_deep_water_is_exactly_one_and_approached_smoothly(paper):
    for limit, pair in (("zero", "11"), ("zero", "22"), ("infinite", "33"), ("infinite", "66")):
        assert paper.k(limit, pair, 5.0, 2.2, math.inf) == 1.0
        far = paper.k(limit, pair, 5.0, 2.2, np.array([10.0, 100.0, 1e4]))
        # k decreases toward 1 (the paper's charts fall monotonically with depth)
        assert np.all(np.diff(far) <= 0) and far[-1] - 1.0 < 1e-3 and np.all(far >= 1.0)


def test_monotone_between_nodes(paper):
    # PCHIP keeps each interval between its node values (Fritsch-Carlson): the data
    # decrease with h/d, so must the interpolant
    h = np.linspace(1.0, 8.0, 400)
    for limit in ("zero", "infinite"):
        for pair in ("11", "22", "66"):
            k = paper.k(limit, pair, np.full_like(h, 6.7), np.full_like(h, 2.3), h)
            assert np.all(np.diff(k) <= 1e-12)


def test_first_derivative_is_continuous_across_nodes(paper):
    # PCHIP is C1: one-sided difference quotients at a node agree to O(step)
    eps = 1e-6
    for h0 in (1.1, 1.25, 1.5, 2.5, 5.0):
        left = (paper.k("zero", "22", 6.0, 2.5, h0) - paper.k("zero", "22", 6.0, 2.5, h0 - eps)) / eps
        right = (paper.k("zero", "22", 6.0, 2.5, h0 + eps) - paper.k("zero", "22", 6.0, 2.5, h0)) / eps
        assert abs(left - right) <= 1e-3 * max(1.0, abs(left))


def test_vectorised_equals_scalar_path(paper):
    rng = np.random.default_rng(3)
    LB, Bd, h = rng.uniform(4, 8, 50), rng.uniform(2, 3, 50), 1.0 / rng.uniform(0, 1, 50)
    vec = paper.k("infinite", "22", LB, Bd, h)
    sca = [paper.k("infinite", "22", float(a), float(b), float(c)) for a, b, c in zip(LB, Bd, h)]
    np.testing.assert_allclose(vec, sca, rtol=0, atol=1e-14)
    assert paper.k("zero", "11", LB.reshape(5, 10), 2.5, 1.3).shape == (5, 10)


def test_bilinear_between_ratio_nodes(paper):
    # independent check: midway in L/B and B/d at a depth node the bilinear value is
    # the mean of the four corner values (read from the dataset directly)
    c = paper.dataset["k"].sel(limit="zero", pair="11", h_over_d=1.5).values
    expected = 0.25 * (c[0, 0] + c[1, 0] + c[0, 1] + c[1, 1])
    assert paper.k("zero", "11", 5.0, 2.25, 1.5) == pytest.approx(expected, rel=1e-14)


@pytest.mark.parametrize("kwargs,name", [
    (dict(L_over_B=3.0, B_over_d=2.5, h_over_d=2.0), "L_over_B"),
    (dict(L_over_B=6.0, B_over_d=3.5, h_over_d=2.0), "B_over_d"),
    (dict(L_over_B=6.0, B_over_d=2.5, h_over_d=0.9), "h_over_d"),
])
def test_outside_the_table_raises_naming_parameter_and_range(paper, kwargs, name):
    for args in (kwargs, {k: np.array([v, v]) for k, v in kwargs.items()}):
        with pytest.raises(InputError, match=name) as exc:
            paper.k("zero", "11", **args)
        assert "range" in str(exc.value)


def test_extrapolation_on_request_is_continuous(paper):
    edge = paper.k("zero", "11", 8.0, 3.0, 1.0)
    below = paper.k("zero", "11", 8.0, 3.0, 1.0 - 1e-9, extrapolate=True)
    assert abs(below - edge) < 1e-6 and below > edge
    wide = paper.k("zero", "11", 9.0, 3.0, 1.5, extrapolate=True)
    # linear continuation from L/B = 6, 8: 2*k(8) - k(6)
    c = paper.dataset["k"].sel(limit="zero", pair="11", B_over_d=3.0, h_over_d=1.5).values
    assert wide == pytest.approx(c[2] + 0.5 * (c[2] - c[1]), rel=1e-14)


def test_bad_mode_limit_and_undefined_entry(paper):
    with pytest.raises(InputError, match="limit"):
        paper.k("low", "11", 6, 2.5, 2)
    with pytest.raises(InputError, match="mode"):
        paper.k("zero", "77", 6, 2.5, 2)
    with pytest.raises(InputError, match="ln\\(Kh\\)"):
        paper.k("zero", "33", 6, 2.5, 2)
    with pytest.raises(InputError, match="NaN"):
        paper.k("zero", "11", 6, 2.5, float("nan"))


def test_leave_one_out_justifies_pchip_in_s(paper):
    # the depth scheme is chosen by leave-one-out on the paper's table (docs/tables.md):
    # PCHIP in s = d/h must beat linear in s by a wide margin and stay monotone where
    # the unconstrained cubic spline may not; the numbers below are the measured study
    rms = {}
    for scheme in H_SCHEMES:
        errs = [r["max_rel"] for r in leave_one_out_h(paper, scheme)]
        rms[scheme] = math.sqrt(sum(e * e for e in errs) / len(errs))
    assert rms["pchip-s"] < 0.6 * rms["linear-s"]
    assert rms["pchip-s"] < 0.04  # measured 0.0327 (RMS of per-node max relative errors)


# ---------------------------------------------------------------------- casadi
def test_casadi_function_matches_numpy_and_takes_symbols(paper):
    casadi = pytest.importorskip("casadi")
    modes = ("11", "22", "66")
    f = paper.casadi_function("zero", modes, 5.3, 2.7)
    assert f.name() == "k_of_h_over_d"
    h = np.concatenate([paper.h_over_d, np.linspace(1.0, 20.0, 97), [math.inf]])
    for hv in h:
        got = np.array(f(hv)).ravel()
        ref = [paper.k("zero", m, 5.3, 2.7, hv) for m in modes]
        # same Hermite polynomial evaluated in another order of operations: 1e-12
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12)
    for sym in (casadi.SX.sym("h"), casadi.MX.sym("h")):
        expr = f(sym)
        g = casadi.Function("g", [sym], [expr, casadi.jacobian(expr, sym)])
        val, jac = g(2.0)
        assert np.allclose(np.array(val).ravel(), [paper.k("zero", m, 5.3, 2.7, 2.0) for m in modes])
        # derivative vs central difference of the numpy path (step 1e-6: error ~1e-9)
        fd = [(paper.k("zero", m, 5.3, 2.7, 2.0 + 1e-6) - paper.k("zero", m, 5.3, 2.7, 2.0 - 1e-6)) / 2e-6 for m in modes]
        np.testing.assert_allclose(np.array(jac).ravel(), fd, rtol=1e-6, atol=1e-8)


def test_casadi_function_refuses_ratios_outside(paper):
    pytest.importorskip("casadi")
    with pytest.raises(InputError, match="L_over_B"):
        paper.casadi_function("zero", ("11",), 12.0, 2.5)
    f = paper.casadi_function("infinite", ("33",), 12.0, 2.5, extrapolate=True)
    assert np.isfinite(float(f(1.5)))
