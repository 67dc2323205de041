"""End to end: a hull table made by hull_table drives MMGModel(ship, table=FILE)."""
import pytest

from maneuver import model as M
from maneuver.maneuvers import turning
from maneuver.params import load_ship
from shallowmass.tables.hull import hull_table, offsets_pair
from shallowmass.mesh import kvlcc2_like
from shallowmass.tables import load_table


@pytest.fixture(scope="module")
def hull_file(tmp_path_factory):
    ship = load_ship("kvlcc2")
    # the KVLCC2-like form at the 7 m model's own particulars, so the table's single
    # L/B, B/d node is the ship's (coarse: 12 x 4 panels per side)
    off = kvlcc2_like(L=ship.L, B=ship.B, d=ship.d, Cb=ship.C_b)
    fine, coarse = offsets_pair(off, n_x=12, n_girth=4, name="kvlcc2-like 7 m")
    tab = hull_table(fine, coarse=coarse, volume=off.volume(), progress=False)
    return tab.save(tmp_path_factory.mktemp("hull") / "kvlcc2_hull.nc")


def test_turning_circle_with_the_hull_table(hull_file):
    ship = load_ship("kvlcc2")
    model = M.MMGModel(ship, table=str(hull_file))
    tab = load_table(hull_file)
    assert model.inertia_source.kind == "table" and model.inertia_source.shift == 0.0
    got = model.factors(1.5)
    for m in ("11", "22", "66"):
        # independent path: the table's numpy interpolator at h/d itself (no C_b shift)
        ref = tab.k("zero", m, ship.L / ship.B, ship.B / ship.d, 1.5)
        assert got[f"k{m}"] == pytest.approx(ref, rel=0, abs=1e-12)
        assert ref > 1.0
    # Limits, not "it differs": toward deep water (h/d = 40: k -> 1 within 0.3 %, the
    # correction set's ratios within 0.2 %) the hull-table model approaches the deep-water
    # model (advance within 0.5 %), while at h/d = 1.5 the shallow water changes the turn
    # far beyond that (docs/maneuver.md: advance -1.4 %, transfer +12 % with the estimate)
    deep_model = M.MMGModel(ship, model="deep")
    _, deep_met = turning(deep_model, rudder_deg=35.0, t_final=200.0)
    _, far = turning(model, rudder_deg=35.0, h_over_d=40.0, t_final=200.0)
    _, met = turning(model, rudder_deg=35.0, h_over_d=1.5, t_final=200.0)
    assert far["advance_L"] == pytest.approx(deep_met["advance_L"], rel=5e-3)
    assert far["transfer_L"] == pytest.approx(deep_met["transfer_L"], rel=5e-3)
    assert abs(met["transfer_L"] / deep_met["transfer_L"] - 1.0) > 0.05


def test_hull_table_gives_the_squat_coefficients(hull_file):
    # a hull table with squat variables replaces the ship file's [squat] data with the
    # hull's own (independent path: the table's numpy lookup at the ship's ratios)
    from shallowmass.tables.squat import squat_coefficient

    ship = load_ship("kvlcc2")
    model = M.MMGModel(ship, table=str(hull_file))
    tab = load_table(hull_file)
    assert model.ship.squat_source.startswith("table")
    i = model.ship.squat_h_over_d.index(1.5)
    assert model.ship.squat_C_s[i] == pytest.approx(
        squat_coefficient(tab, "C_s", ship.L / ship.B, ship.B / ship.d, 1.5), rel=1e-12)
    assert M.MMGModel(ship).ship.squat_C_s == ship.squat_C_s  # no table: the ship file's
