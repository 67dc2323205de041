"""Hulls from offsets: exact bodies (box, Wigley), CSV, closure, and the KVLCC2-like form."""
import math

import numpy as np
import pytest
from scipy import integrate

from shallowmass.errors import InputError
from shallowmass.mesh.checks import check_mesh
from shallowmass.mesh.geometry import edge_use, enclosed_volume
from shallowmass.mesh.tanker import kvlcc2_like, section_coefficient, tanker_form
from shallowmass.mesh.offsets import (
    Offsets,
    offsets_mesh,
    read_offsets_csv,
    write_offsets_csv,
)


def wigley(L=100.0, B=10.0, d=6.25, n_x=21, n_h=11):
    """Wigley hull y = (B/2)(1 − (2x/L)²)(1 − (1 − h/d)²): exact C_b = (2/3)² = 4/9."""
    x = np.linspace(-L / 2, L / 2, n_x)
    h = d * (1 - np.cos(0.5 * np.pi * np.linspace(0, 1, n_h)))
    h[-1] = d
    y = 0.5 * B * (1 - (2 * x[:, None] / L) ** 2) * (1 - (1 - h[None, :] / d) ** 2)
    return Offsets(x=x, heights=h, half_breadths=y, name="wigley")


def mesh_lcb(m):
    """x of the centre of buoyancy [m]: ∫x dV = ∮ x z n_z dS (field (0, 0, xz); the
    waterplane z = 0 and centreplane (n_z = 0) add nothing), centroid rule."""
    c, n, a = m.centroids, m.normals, m.areas
    return float(np.sum(c[:, 0] * c[:, 2] * n[:, 2] * a) * 2 / enclosed_volume(m))


def test_box_barge_is_exact_and_closed_by_transoms():
    L, b, d = 20.0, 3.0, 2.0
    off = Offsets(x=[-10, 0, 10], heights=[0, 1, 2], half_breadths=np.full((3, 3), b))
    m = offsets_mesh(off, n_x=6, n_girth=5)
    assert m.symmetry == ("y",)
    # Flat bottom, vertical sides, flat transoms: the panels represent the box exactly.
    assert enclosed_volume(m) == pytest.approx(L * 2 * b * d, rel=1e-12)
    check_mesh(m)
    aft = np.isclose(m.centroids[:, 0], -10.0)
    fore = np.isclose(m.centroids[:, 0], 10.0)
    assert aft.sum() > 0 and np.allclose(m.normals[aft], [-1, 0, 0])
    assert fore.sum() > 0 and np.allclose(m.normals[fore], [1, 0, 0])
    assert m.draft == pytest.approx(d) and m.vertices[:, 2].min() == 0.0


def test_wigley_hull_converges_to_exact_block_coefficient():
    L, B, d = 100.0, 10.0, 6.25
    exact = 4.0 / 9.0  # (2/3)(2/3): the two parabolas of the Wigley form
    off = wigley(n_x=41, n_h=21)
    # Spline of the table (PCHIP of the parabolas): measured 4e-6 off at 41 × 21.
    assert off.volume() / (L * B * d) == pytest.approx(exact, rel=1e-3)
    errs = []
    for n in (10, 20, 40):
        m = offsets_mesh(off, n_x=2 * n, n_girth=n)
        check_mesh(m)
        errs.append(abs(enclosed_volume(m) / off.volume() - 1))
    # Flat panels on the spline surface: second order (measured 0.56 %, 0.14 %, 0.035 %).
    assert errs[0] / errs[1] > 3.0 and errs[1] / errs[2] > 3.0
    assert errs[1] < 5e-3  # default-like 40 × 20 within 0.5 % of the spline volume
    # Fore/aft symmetric form: LCB = 0 up to the centroid rule on warped quads, whose
    # diagonal is not mirrored (measured 0.004 m = 4e-5 L).
    assert abs(mesh_lcb(offsets_mesh(off))) < 2e-4 * L
    assert off.breadth == pytest.approx(B, rel=1e-12)


def test_rising_keel_and_zero_ends_close_without_centreplane_panels():
    # End stations without breadth at the lower waterlines (a cut-up keel line).
    x = np.linspace(-30, 30, 13)
    h = np.linspace(0, 5, 6)
    ramp = np.clip((np.abs(x)[:, None] - 15) / 3.0, 0, None)  # keel height rising toward the ends
    y = 4.0 * (1 - (x[:, None] / 30) ** 2) * np.clip(h[None, :] - ramp, 0, 1.0)
    off = Offsets(x=x, heights=h, half_breadths=y)
    m = offsets_mesh(off, n_x=24, n_girth=10)
    check_mesh(m)  # closed (open edges only on y = 0 and z = 0) and oriented
    on_plane = np.all(m.vertices[m.faces][:, :, 1] == 0.0, axis=1)
    assert not on_plane.any()  # no zero-breadth panel lying in the centreplane
    edges, count, _ = edge_use(m)
    p = m.vertices[edges[count == 1]]
    assert np.all((p[:, :, 1] == 0).all(axis=1) | (p[:, :, 2] == 0).all(axis=1))


def test_csv_round_trip_and_errors(tmp_path):
    off = wigley(n_x=7, n_h=5)
    p = tmp_path / "w.csv"
    write_offsets_csv(off, p)
    r = read_offsets_csv(p)
    assert np.array_equal(r.x, off.x) and np.array_equal(r.heights, off.heights)
    assert np.array_equal(r.half_breadths, off.half_breadths) and r.draft == off.draft
    lines = p.read_text().splitlines()
    p.write_text("\n".join(lines[:3] + [lines[3] + ",1.0"] + lines[4:]))
    with pytest.raises(InputError, match=r"line 4: 7 cells, the header has 6"):
        read_offsets_csv(p)
    p.write_text("\n".join(lines[:3] + [lines[3].replace(lines[3].split(",")[2], "abc")] + lines[4:]))
    with pytest.raises(InputError, match=r"line 4: value 'abc' is not a number"):
        read_offsets_csv(p)
    p.write_text("\n".join(lines[:3] + [lines[3].replace(lines[3].split(",")[2], "-1")] + lines[4:]))
    with pytest.raises(InputError, match=r"w.csv: half_breadths\[1, 1\] = -1 is outside the valid range"):
        read_offsets_csv(p)
    with pytest.raises(InputError, match="draft = 9 is outside the valid range"):
        read_offsets_csv(_write(tmp_path, lines), draft=9.0)


def _write(tmp_path, lines):
    q = tmp_path / "ok.csv"
    q.write_text("\n".join(lines) + "\n")
    return q


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(x=[0, 0, 1]), r"x must be strictly increasing: x\[0\] = 0 >= x\[1\] = 0"),
        (dict(heights=[0.5, 1, 2]), r"heights\[0\] = 0.5 must be 0"),
        (dict(half_breadths=np.ones((2, 3))), r"must have shape \(len\(x\), len\(heights\)\) = \(3, 3\)"),
        (dict(half_breadths=np.zeros((3, 3))), "all zero"),
        (dict(draft=0.0), r"draft = 0 is outside the valid range \(0, 2\]"),
        (dict(x=[0, 1, float("nan")]), "x has a non-finite value nan at index"),
    ],
)
def test_offsets_validation(kwargs, match):
    args = dict(x=[0, 1, 2], heights=[0, 1, 2], half_breadths=np.ones((3, 3)))
    args.update(kwargs)
    with pytest.raises(InputError, match=match):
        Offsets(**args)


def test_section_coefficient_limits():
    assert section_coefficient(2.0) == pytest.approx(math.pi / 4, rel=1e-14)  # quarter ellipse
    # Numerical area of the quarter superellipse for n = 7 (scipy quad): an independent check.
    ref, _ = integrate.quad(lambda t: (1 - t ** 7) ** (1 / 7), 0, 1, epsabs=1e-13)
    assert section_coefficient(7.0) == pytest.approx(ref, rel=1e-10)


def test_tanker_form_meets_cb_and_lcb_by_independent_quadrature():
    f = tanker_form()  # KVLCC2: L 320, B 58, T 20.8, Cb 0.8098, Cm 0.998, LCB +3.48 % L
    # Section areas by scipy quad of the exact half-breadth over the height, then over x
    # (Gauss–Legendre per region, breakpoints at the ends of the parallel middle body).
    xa, xf = -f.L / 2 + f.run, f.L / 2 - f.entrance
    t, w = np.polynomial.legendre.leggauss(12)
    # Height: tanh-sinh quadrature (exponentially convergent despite the infinite slope
    # of the half-breadth at the keel), no use of the Γ-function formula.
    tau = np.arange(-4.0, 4.0 + 1e-12, 0.05)
    u = 0.5 * (1 + np.tanh(0.5 * np.pi * np.sinh(tau)))
    wu = 0.05 * 0.25 * np.pi * np.cosh(tau) / np.cosh(0.5 * np.pi * np.sinh(tau)) ** 2
    vol = mom = 0.0
    for a, b in ((-f.L / 2, xa), (xa, xf), (xf, f.L / 2)):
        xs = 0.5 * (b - a) * (t + 1) + a
        ar = 2 * f.d * (f.half_breadth(xs[:, None], f.d * u[None, :]) @ wu)
        vol += 0.5 * (b - a) * np.sum(w * ar)
        mom += 0.5 * (b - a) * np.sum(w * ar * xs)
    assert vol / (f.L * f.B * f.d) == pytest.approx(0.8098, rel=1e-6)
    assert mom / vol == pytest.approx(0.0348 * 320, abs=1e-3)  # 11.136 m forward of midship
    with pytest.raises(InputError, match="Cb = 0.3 is outside the valid range"):
        tanker_form(Cb=0.3)


def test_kvlcc2_like_mesh_reaches_cb_within_one_percent():
    off = kvlcc2_like()
    L, B, d = 320.0, 58.0, 20.8
    assert off.length == L and off.breadth == pytest.approx(B, rel=1e-12) and off.draft == d
    # The table's spline: measured Cb 0.80951 (−0.04 %), second order in the table spacing.
    assert off.volume() / (L * B * d) == pytest.approx(0.8098, rel=2e-3)
    m = offsets_mesh(off)  # default 40 × 16 panels per side
    check_mesh(m)
    cb = enclosed_volume(m) / (L * B * d)
    # Measured 0.80700 (−0.35 %) at the default; the requirement is 1 %.
    assert cb == pytest.approx(0.8098, rel=1e-2)
    assert mesh_lcb(m) == pytest.approx(0.0348 * L, abs=0.005 * L)  # measured 11.07 m vs 11.136 m
    fine = offsets_mesh(off, n_x=80, n_girth=32)  # panels × 4: error 0.31 % → 0.078 % (measured)
    assert abs(enclosed_volume(fine) / off.volume() - 1) < abs(cb * L * B * d / off.volume() - 1) / 3
