"""Issue 10, section 1 (tables): no impossible number in or out of a table, undefined cells
explicit and never bridged, no factor <= 0 into a model, the netCDF/CSV pair checked.

References: the shipped table's own stored values (a lookup at a node must return the
stored number exactly, and a lookup whose stencil does not touch an edited cell must
return what the unedited table returns — the same arithmetic on the same numbers)."""
import math
import warnings

import numpy as np
import pytest

from shallowmass.errors import InputError, TableError, TableWarning
from shallowmass.tables import KTable, content_hash, load_table, make_dataset


@pytest.fixture(scope="module")
def default():
    return load_table()


def _args(ds):
    """make_dataset keywords that rebuild ``ds`` (so an edited copy gets a fresh hash)."""
    return dict(L_over_B=ds.L_over_B.values, B_over_d=ds.B_over_d.values, h_over_d=ds.h_over_d.values,
                pairs=[str(p) for p in ds.pair.values], k=ds.k.values.copy(), k_error=ds.k_error.values,
                mu_deep=ds.mu_deep.values.copy(), mu_deep_error=ds.mu_deep_error.values,
                panels=ds.panels.values, panels_deep=ds.panels_deep.values,
                reason=ds.reason.values.tolist(), mu_deep_source=ds.mu_deep_source.values.tolist(),
                source="edited copy of the shipped table")


CELL = dict(L_over_B=6.0, B_over_d=2.5, h_over_d=1.5)  # the tester's cell


def _index(ds, pair="22", limit="zero"):
    return (list(ds.limit.values).index(limit), list(ds.pair.values).index(pair),
            int(np.flatnonzero(ds.L_over_B.values == CELL["L_over_B"])[0]),
            int(np.flatnonzero(ds.B_over_d.values == CELL["B_over_d"])[0]),
            int(np.flatnonzero(ds.h_over_d.values == CELL["h_over_d"])[0]))


def test_shipped_table_still_loads(default):
    assert default.k("zero", "22", 6, 2.5, 1.5) == float(default.dataset.k.values[_index(default.dataset)])


@pytest.mark.parametrize("value", [-0.172, 0.0, np.nan, np.inf])
def test_impossible_k_is_refused_naming_the_cell(default, value):
    kw = _args(default.dataset)
    kw["k"][_index(default.dataset)] = value
    with pytest.raises(TableError, match=r"k22 at limit 'zero', cell L/B = 6, B/d = 2.5, h/d = 1.5"):
        make_dataset(**kw)


def test_impossible_mu_deep_is_refused(default):
    kw = _args(default.dataset)
    kw["mu_deep"][0, 1, 1, 1] = -0.2
    with pytest.raises(TableError, match=r"mu22_deep at limit 'zero', cell L/B = 6, B/d = 2.5 is -0.2"):
        make_dataset(**kw)


def test_save_refuses_a_table_edited_after_construction(tmp_path, default):
    t = KTable(default.dataset.copy(deep=True))
    t.dataset["k"].values[_index(t.dataset)] = -2.87  # the tester's k66-like value, in k22
    with pytest.raises(TableError, match="h/d = 1.5"):
        t.save(tmp_path / "bad.nc")
    assert list(tmp_path.iterdir()) == []  # nothing written, no temporary left


def test_load_refuses_a_bad_value_even_with_a_matching_hash(tmp_path, default):
    # a file whose numbers were edited and whose hash was recomputed (not damage: a bad table)
    ds = default.dataset.copy(deep=True)
    ds["k"].values[_index(ds)] = np.nan
    ds.attrs["content_sha256"] = content_hash(ds)
    ds.to_netcdf(tmp_path / "nan.nc", engine="netcdf4")
    with pytest.raises(TableError, match=r"k22 at limit 'zero', cell L/B = 6, B/d = 2.5, h/d = 1.5 is nan"):
        load_table(tmp_path / "nan.nc")


@pytest.fixture(scope="module")
def holed(default, tmp_path_factory):
    """The shipped table with k22 (zero) at (6, 2.5, 1.5) explicitly undefined, saved and loaded."""
    kw = _args(default.dataset)
    kw["k"][_index(default.dataset)] = np.nan
    reason = np.full(kw["k"].shape, "", dtype=object)
    reason[_index(default.dataset)] = "solver check failed in this cell"
    path = tmp_path_factory.mktemp("holed") / "holed.nc"
    KTable(make_dataset(**kw, cell_reason=reason)).save(path)
    return load_table(path)


def test_undefined_cell_is_explicit_in_the_file(holed):
    assert holed.undefined_cells("zero", "22") == [(6.0, 2.5, 1.5, "solver check failed in this cell")]
    assert holed.undefined_cells("zero", "11") == []
    assert holed.h_range("zero", "22") == (1.0, math.inf)  # every depth node is still used


@pytest.mark.parametrize("q", [(5.0, 2.3, 1.3), (6.0, 2.5, 1.5), (6.0, 2.5, 1.4), (7.0, 2.8, 2.0)])
def test_lookup_next_to_an_undefined_cell_refuses(holed, q):
    # was: 1.661 at the cell itself (file 1.623) and 1.8093 instead of 1.7908 at (5, 2.3, 1.3)
    with pytest.raises(InputError, match=r"\(L/B 6, B/d 2\.5, h/d 1\.5\): solver check failed"):
        holed.k("zero", "22", *q)
    with pytest.raises(InputError, match="L/B 6, B/d 2.5, h/d 1.5"):
        holed.k("zero", "22", np.array([q[0]]), np.array([q[1]]), np.array([q[2]]))


@pytest.mark.parametrize("q", [(4.0, 2.2, 1.3), (7.0, 3.0, 1.3), (8.0, 2.7, 1.1), (5.0, 2.0, 2.0)])
def test_lookups_away_from_it_are_the_unedited_values(default, holed, q):
    # the stencil has no corner at (6, 2.5): the same numbers as the full table, to the bit
    assert holed.k("zero", "22", *q) == default.k("zero", "22", *q)
    vec = holed.k("zero", "22", np.array([q[0]]), np.array([q[1]]), np.array([q[2]]))
    assert float(vec[0]) == pytest.approx(default.k("zero", "22", *q), rel=1e-14)
    # other pairs are untouched everywhere, also at the cell
    assert holed.k("zero", "11", 5.0, 2.3, 1.3) == default.k("zero", "11", 5.0, 2.3, 1.3)


def test_casadi_interpolant_refuses_undefined_cells(default, holed):
    ref = default.casadi_function("zero", ("22",), 4.0, 2.2)
    ok = holed.casadi_function("zero", ("22",), 4.0, 2.2)
    assert float(ok(1.3)) == pytest.approx(float(ref(1.3)), rel=1e-14)
    with pytest.raises(InputError, match=r"L/B 6, B/d 2\.5, h/d 1\.5"):
        holed.casadi_function("zero", ("22",), 5.0, 2.3)


def test_a_nan_cell_without_a_mark_is_refused(default):
    kw = _args(default.dataset)
    kw["k"][_index(default.dataset)] = np.nan
    with pytest.raises(TableError, match="mark the cell undefined"):
        make_dataset(**kw)


def _decreasing_table():
    # two L/B nodes with k11 falling from 2.0 to 1.2 at h/d = 1.5: linear extrapolation in
    # L/B reaches k = 0 at L/B = 4 + 2 * 2.0 / 0.8 = 9 (straight line through the nodes)
    k = np.full((2, 1, 2, 1, 1), np.nan)
    k[0, 0, :, 0, 0] = (2.0, 1.2)
    reason = [[""], ["not computed"]]
    return KTable(make_dataset(L_over_B=[4.0, 6.0], B_over_d=[2.0], h_over_d=[1.5], pairs=["11"], k=k,
                               reason=reason, source="synthetic"))


def test_no_factor_at_or_below_zero_reaches_a_model():
    t = _decreasing_table()
    assert t.k("zero", "11", 8.0, 2.0, 1.5, extrapolate=True) == pytest.approx(0.4, rel=1e-12)
    with pytest.raises(InputError, match=r"k11 .* L/B = 10, .* comes out -0\.4 <= 0"):
        t.k("zero", "11", 10.0, 2.0, 1.5, extrapolate=True)
    with pytest.raises(InputError, match=r"k11 at limit 'zero', L/B = 10, B/d = 2 reaches .* <= 0"):
        t.casadi_function("zero", ("11",), 10.0, 2.0, extrapolate=True)
    f = t.casadi_function("zero", ("11",), 8.0, 2.0, extrapolate=True)  # 0.4 > 0: allowed
    assert float(f(1.5)) == pytest.approx(0.4, rel=1e-12)


def test_csv_names_its_netcdf_and_a_stale_pair_is_reported(tmp_path, default):
    nc, csv = tmp_path / "k.nc", tmp_path / "k.csv"
    default.save(nc, csv=csv)
    with warnings.catch_warnings():
        warnings.simplefilter("error", TableWarning)
        load_table(nc)  # the pair belongs together: no warning
    old_csv = csv.read_bytes()
    kw = _args(default.dataset)
    kw["k"][_index(default.dataset)] *= 1.001
    other = KTable(make_dataset(**kw))
    other.save(nc, csv=csv)
    csv.write_bytes(old_csv)  # a kill between the two writes: new netCDF beside the old CSV
    with pytest.warns(TableWarning, match=r"k\.csv does not belong to .*k\.nc"):
        t = load_table(nc)
    assert t.dataset.attrs["content_sha256"] == content_hash(other.dataset)
