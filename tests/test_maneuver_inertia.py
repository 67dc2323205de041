"""Depth-dependent added masses: table path, deep-water identity, range errors, direction."""
import math
import pathlib
import re

import numpy as np
import pytest

from maneuver import model as M
from maneuver.maneuvers import turning
from shallowmass.errors import InputError

DATA = pathlib.Path(__file__).resolve().parent / "data" / "paper_fig10_table.nc"


@pytest.fixture(scope="module")
def corrected():
    return M.MMGModel("kvlcc2", model="added-mass-only")


@pytest.fixture(scope="module")
def deep():
    return M.MMGModel("kvlcc2", model="deep")


def test_deep_water_is_bit_for_bit_the_deep_model(corrected, deep):
    # h = inf must reproduce the deep-inertia model exactly (k = 1 by if_else, not by a limit)
    x = np.array([1.0, -0.1, 0.03, 5.0, 2.0, 0.7, 0.4, 11.0])
    u = [0.5, 11.0]
    a = np.asarray(corrected.dynamics(x, u, corrected.parameters(math.inf))).ravel()
    b = np.asarray(deep.dynamics(x, u, deep.parameters(math.inf))).ravel()
    assert np.array_equal(a, b)
    assert corrected.factors(math.inf) == {"k11": 1.0, "k22": 1.0, "k66": 1.0}


@pytest.mark.parametrize("h", [1.2, 1.5, 2.0, 4.0, 20.0])
def test_factors_are_the_paper_estimate(corrected, h):
    # independent path: the table's numpy interpolator KTable.k at the effective depth of
    # shallowmass.tables.estimate.effective_h_over_d (paper eq. 3.9); same interpolant -> 1e-12
    from shallowmass.tables.estimate import effective_h_over_d
    from shallowmass.tables import load_table

    sh = corrected.ship
    tab = load_table(None)
    he = effective_h_over_d(h, sh.C_b)
    f = corrected.factors(h)
    for mode in ("11", "22", "66"):
        ref = tab.k("zero", mode, sh.L / sh.B, sh.B / sh.d, he)
        assert f["k" + mode] == pytest.approx(ref, rel=1e-12)


def test_factors_grow_toward_the_bottom(corrected):
    # physical check: added masses increase monotonically as the keel approaches the bottom
    hs = [20.0, 5.0, 3.0, 2.0, 1.5, 1.2]
    for mode in ("k11", "k22", "k66"):
        ks = [corrected.factors(h)[mode] for h in hs]
        assert all(b > a for a, b in zip(ks, ks[1:])) and ks[0] >= 1.0


def test_dynamics_use_the_scaled_masses(corrected, deep):
    # du/dt from a pure surge force imbalance scales with 1/(m + k11 m_x): check the ratio
    x = corrected.initial_state()
    x[M.NPROP] *= 1.2  # accelerating
    h = 1.5
    k11 = corrected.factors(h)["k11"]
    a = np.asarray(corrected.dynamics(x, [0, x[M.NPROP]], corrected.parameters(h))).ravel()[M.U]
    b = np.asarray(deep.dynamics(x, [0, x[M.NPROP]], deep.parameters(h))).ravel()[M.U]
    sh = corrected.ship
    mx = sh.added_masses_deep()[0]
    assert a / b == pytest.approx((sh.mass + mx) / (sh.mass + k11 * mx), rel=1e-12)


def test_too_shallow_for_the_chart_raises_with_numbers(corrected):
    # KVLCC2: h_e/d = h/d - (0.81 - pi/6)/2 = h/d - 0.1432; below the table's first node
    # (h_min = 1 for the paper chart: limit h/d = 1.1432) there is no value
    src = corrected.inertia_source
    assert src.shift == pytest.approx((0.81 - math.pi / 6) / 2, rel=1e-15)
    limit = src.h_min + src.shift
    with pytest.raises(InputError, match="h_e/d.*" + re.escape(f"{limit:.4f}")):
        corrected.parameters(limit - 0.01)
    corrected.parameters(limit + 0.01)  # inside the chart
    ext = M.MMGModel("kvlcc2", extrapolate=True)
    assert ext.factors(limit - 0.01)["k22"] > corrected.factors(limit + 0.01)["k22"]


def test_user_table_is_read_without_cb_shift():
    # a table solved on the ship's own hull is read at h/d itself (no C_b shift)
    from shallowmass.tables import load_table

    m = M.MMGModel("kvlcc2", model="added-mass-only", table=str(DATA))
    sh = m.ship
    tab = load_table(DATA)
    assert m.inertia_source.kind == "table" and m.inertia_source.shift == 0.0
    assert m.factors(1.5)["k22"] == pytest.approx(tab.k("zero", "22", sh.L / sh.B, sh.B / sh.d, 1.5), rel=1e-12)
    m.parameters(1.05)  # allowed: the user's table covers h/d >= 1
    # the complete model adds the correction set, whose data end at h/d = 1.2
    with pytest.raises(InputError, match="taimuri2020"):
        M.MMGModel("kvlcc2", table=str(DATA)).parameters(1.05)


def test_corrected_inertia_shrinks_the_tactical_diameter_at_h_over_d_1_2(corrected, deep):
    # Physics (docs/maneuver.md): with the ideal-fluid terms consistent with the added masses
    # (k11 = 3.29, k22 = 3.39 at h/d = 1.2), the destabilising Munk moment (m_x - m_y) u v
    # grows with m_y - m_x while the damping keeps its deep-water value: the added-mass
    # part alone makes the ship turn much tighter (measured 3.118 L -> 1.347 L). It is a
    # decomposition, not a prediction: the complete model turns wider (test_maneuver_shallow).
    # Threshold 5 %: far above the integration error (rtol 1e-9 -> < 1e-6 L).
    _, a = turning(corrected, rudder_deg=35.0, h_over_d=1.2)
    _, b = turning(deep, rudder_deg=35.0, h_over_d=1.2)
    assert a["tactical_diameter_L"] < 0.95 * b["tactical_diameter_L"]


def test_public_factor_function_matches_factors():
    # Two routes to the same numbers: the casadi Function and MMGModel.factors (1e-12).
    import numpy as np

    from maneuver.model import MMGModel

    m = MMGModel("kvlcc2")
    for hd in (1.3, 2.0, 5.0):
        k = np.asarray(m.factor_function(m.parameters(hd)[0])).ravel()
        f = m.factors(hd)
        assert np.allclose(k, [f["k11"], f["k22"], f["k66"]], rtol=1e-12, atol=0)
