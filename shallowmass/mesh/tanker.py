"""A KVLCC2-like tanker form built from published particulars (an approximation), as a
table of offsets for :func:`shallowmass.mesh.offsets.offsets_mesh`."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.optimize import brentq
from scipy.special import gamma

from ..errors import InputError, check_range
from .offsets import Offsets


def section_coefficient(n: float) -> float:
    """Area of the quarter superellipse (y/b)^n + (1 − h/d)^n ≤ 1 over b·d.

    Parameters
    ----------
    n : float
        Superellipse exponent [-], > 0.

    Returns
    -------
    float
        Γ(1 + 1/n)² / Γ(1 + 2/n) [-] (π/4 for n = 2, → 1 as n → ∞).
    """
    return float(gamma(1.0 + 1.0 / n) ** 2 / gamma(1.0 + 2.0 / n))


@dataclasses.dataclass(frozen=True, kw_only=True)
class TankerForm:
    """The solved parameters of :func:`kvlcc2_like` (x from midship).

    Parameters
    ----------
    L, B, d : float
        Length between perpendiculars, beam and draft [m].
    Cb, Cm : float
        Block and midship-section coefficients [-].
    lcb : float
        Longitudinal centre of buoyancy [m], forward of midship positive.
    entrance, run : float
        Lengths of the fine bow and stern regions [m].
    n_mid, n_end : float
        Superellipse exponents of the midship and end sections [-].
    waterline_exponent : float
        m of the waterline ends 1 − ξ^m [-].

    Attributes
    ----------
    parallel_middle_body : float
        Its length [m].
    """

    L: float
    B: float
    d: float
    Cb: float
    Cm: float
    lcb: float
    entrance: float
    run: float
    n_mid: float
    n_end: float
    waterline_exponent: float

    @property
    def parallel_middle_body(self) -> float:
        """Length of the parallel middle body [m]."""
        return self.L - self.entrance - self.run

    def _xi_n(self, x):
        x = np.asarray(x, float)
        xf, xa = self.L / 2 - self.entrance, -self.L / 2 + self.run
        xi = np.where(x > xf, (x - xf) / self.entrance, np.where(x < xa, (xa - x) / self.run, 0.0))
        xi = np.clip(xi, 0.0, 1.0)  # stations are inside [−L/2, L/2]; clip only round-off
        n = np.exp((1.0 - xi) * math.log(self.n_mid) + xi * math.log(self.n_end))
        return xi, n

    def half_breadth(self, x, height) -> np.ndarray:
        """Exact half-breadth of the form, (B/2)(1 − ξ^m)[1 − (1 − h/d)^n]^(1/n).

        Parameters
        ----------
        x : array_like
            Stations [m] in [−L/2, L/2].
        height : array_like
            Heights above the keel [m], broadcast with x.

        Returns
        -------
        numpy.ndarray
            Half-breadths [m], ≥ 0 (0 above no breadth).
        """
        xi, n = self._xi_n(x)
        height = np.asarray(height, float)
        w = 1.0 - xi ** self.waterline_exponent
        q = np.clip(1.0 - height / self.d, 0.0, 1.0)
        return 0.5 * self.B * w * np.maximum(1.0 - q ** n, 0.0) ** (1.0 / n)


def _end_integrals(m, n_mid, n_end, k=64):
    """I = ∫₀¹ W C_s dξ and J = ∫₀¹ ξ W C_s dξ for W = 1 − ξ^m, log-linear n(ξ) (Gauss–Legendre)."""
    t, w = np.polynomial.legendre.leggauss(k)
    xi = 0.5 * (t + 1.0)
    n = np.exp((1.0 - xi) * math.log(n_mid) + xi * math.log(n_end))
    cs = gamma(1.0 + 1.0 / n) ** 2 / gamma(1.0 + 2.0 / n)
    f = (1.0 - xi ** m) * cs
    return float(0.5 * np.sum(w * f)), float(0.5 * np.sum(w * xi * f))


def tanker_form(L: float = 320.0, B: float = 58.0, d: float = 20.8, Cb: float = 0.8098, *, Cm: float = 0.998,
                lcb: float = 0.0348, waterline_exponent: float = 2.0, end_section_exponent: float = 2.0) -> TankerForm:
    """Solve the entrance and run lengths of the tanker form for the requested C_b and LCB.

    The C_b equation is linear in entrance + run, the LCB equation is then solved for
    the split.

    Parameters
    ----------
    L, B, d : float
        Length, beam and draft [m], > 0.
    Cb : float
        Block coefficient [-], between the all-fine form's and Cm.
    Cm : float
        Midship-section coefficient [-] in [0.8, 1).
    lcb : float
        Longitudinal centre of buoyancy [-] as a fraction of L, forward of midship
        positive, in [−0.1, 0.1].
    waterline_exponent : float
        m of the waterline ends 1 − ξ^m [-], in [1, 10].
    end_section_exponent : float
        Superellipse exponent n at the ends [-] (2: elliptic sections), in [1.5, 10].

    Returns
    -------
    TankerForm

    Raises
    ------
    InputError
        For a value out of range, a Cm whose midship exponent is not above the end
        exponent, or an LCB this form cannot reach with this Cb.
    """
    L = check_range("L", L, 0.0, lo_open=True)
    B = check_range("B", B, 0.0, lo_open=True)
    d = check_range("d", d, 0.0, lo_open=True)
    Cm = check_range("Cm", Cm, 0.8, 1.0, hi_open=True)
    m = check_range("waterline_exponent", waterline_exponent, 1.0, 10.0)
    n_end = check_range("end_section_exponent", end_section_exponent, 1.5, 10.0)
    n_mid = brentq(lambda n: section_coefficient(n) - Cm, 1.5, 1e6, xtol=1e-10)
    if n_mid <= n_end:
        raise InputError(f"Cm = {Cm:g} gives a midship exponent {n_mid:.3g} <= end_section_exponent = {n_end:g}")
    big_i, big_j = _end_integrals(m, n_mid, n_end)
    cb_min = big_i  # the whole length fine (entrance + run = L)
    Cb = check_range("Cb", Cb, cb_min, Cm, lo_open=True, hi_open=True)
    s = L * (Cm - Cb) / (Cm - big_i)  # entrance + run
    lcb = check_range("lcb", lcb, -0.1, 0.1)

    def moment(le):  # ∫ A x dx / (B d) minus the target
        lr = s - le
        xf, xa = L / 2 - le, -L / 2 + lr
        mom = Cm * (xf * xf - xa * xa) / 2 + le * (xf * big_i + le * big_j) + lr * (xa * big_i - lr * big_j)
        return mom - lcb * L * Cb * L

    lo, hi = 1e-9 * s, s * (1 - 1e-9)
    if moment(lo) * moment(hi) > 0:
        raise InputError(f"lcb = {lcb:g} L cannot be reached with Cb = {Cb:g} by this form "
                         f"(range {moment(lo) / (Cb * L * L) + lcb:.4g} .. {moment(hi) / (Cb * L * L) + lcb:.4g})")
    le = brentq(moment, lo, hi, xtol=1e-12 * L)
    return TankerForm(L=L, B=B, d=d, Cb=Cb, Cm=Cm, lcb=lcb * L, entrance=le, run=s - le, n_mid=n_mid,
                      n_end=n_end, waterline_exponent=m)


def kvlcc2_like(L: float = 320.0, B: float = 58.0, d: float = 20.8, Cb: float = 0.8098, *,
                n_stations: int = 61, n_heights: int = 31, **form) -> Offsets:
    """Offsets of a KVLCC2-like tanker (an APPROXIMATION from the published particulars).

    Not the KVLCC2 lines. Published particulars used (KVLCC2, full scale): L_pp = 320 m, B = 58 m, T = 20.8 m,
    C_b = 0.8098, C_m = 0.998, LCB 3.48 % L forward of midship. The form: a parallel
    middle body between a fine entrance (bow) and run (stern), their lengths solved so
    that C_b and LCB are met exactly by the analytic form (:func:`tanker_form`). Sections
    are quarter superellipses (y/b)^n + (1 − h/d)^n = 1 whose exponent n goes
    log-linearly from the midship value (C_m = 0.998: n ≈ 28, a near-rectangular
    section with a tight bilge) to n = 2 (elliptic U-sections) at the perpendiculars;
    the waterline half-breadth is b = (B/2)(1 − ξ^2) over each end region (ξ from 0 at
    the parallel body to 1 at the perpendicular), so both ends close to a stem line. No
    bulb, skeg, stern overhang or rising keel. x from −L/2 (AP) to L/2 (FP), midship 0.

    The returned table samples that form at ``n_stations`` stations (clustered toward
    the ends) and ``n_heights`` waterlines (clustered toward the keel, where the bilge
    is steep); the mesh of it (:func:`offsets_mesh`) reaches C_b within 1 %.

    Parameters
    ----------
    L, B, d : float
        Length between perpendiculars, beam and draft [m].
    Cb : float
        Block coefficient [-].
    n_stations : int
        Stations of the table, ≥ 5 (plus the two ends of the parallel middle body).
    n_heights : int
        Waterlines of the table, ≥ 3.
    **form
        Cm, lcb, waterline_exponent, end_section_exponent for :func:`tanker_form`.

    Returns
    -------
    Offsets
        x from −L/2 (AP) to L/2 (FP), heights from the keel to the draft.

    Raises
    ------
    InputError
        For a station or height count out of range, or from :func:`tanker_form`.
    """
    f = tanker_form(L, B, d, Cb, **form)
    for nm, v, lo in (("n_stations", n_stations, 5), ("n_heights", n_heights, 3)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
            raise InputError(f"{nm} = {v!r} is outside the valid range: an integer >= {lo}")
    t = np.linspace(0.0, 1.0, n_stations)
    x = -f.L / 2 + f.L * (0.5 * t + 0.25 * (1.0 - np.cos(np.pi * t)))
    x[0], x[-1] = -f.L / 2, f.L / 2
    # Include the two ends of the parallel middle body, where the shape changes.
    x = np.unique(np.concatenate([x, [f.L / 2 - f.entrance, -f.L / 2 + f.run]]))
    s = np.linspace(0.0, 1.0, n_heights)
    heights = f.d * (1.0 - np.cos(0.5 * np.pi * s))
    heights[-1] = f.d
    y = f.half_breadth(x[:, None], heights[None, :])
    return Offsets(x=x, heights=heights, half_breadths=y, draft=f.d, name=f"kvlcc2_like(L={f.L:g})")
