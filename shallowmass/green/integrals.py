"""Integral representations of f(R, Z; h): the correct infinite integral (2.20) and
the WRONG finite integral (2.24), kept only to demonstrate the paper's finding.

Both are slow (adaptive quadrature, scipy.integrate.quad_vec over all points at
once); they serve as references and for ``shallowmass reproduce`` (Figs. 3-4).
"""
from dataclasses import dataclass

import numpy as np
from scipy.integrate import quad_vec
from scipy.special import j0, j1

from ..errors import InputError
from ._base import Representation
from .interface import source_term
from ._validate import check_depth

EPS_ABS = 1e-14
EPS_REL = 1e-13


@dataclass(frozen=True)
class InfiniteIntegral(Representation):
    """f1(R, Z) = int_0^inf [cosh((2h-|Z|)t) J0(Rt) - e^{-2ht}] / sinh(2ht) dt  (2.20).

    h [m] > 0; valid for R >= 0, |Z| <= 4h except at the sources (R = 0, Z = 0 or
    |Z| = 4h): the geometric sum (2.18) behind (2.20) holds only for |Z| <= 4h, and
    beyond it the integrand grows like e^{(|Z|-4h)t}, so (2.20) diverges.

    Quadrature: the integrand decays only like e^{-|Z|t} (not at all at Z = 0, where
    it oscillates like J0(Rt)). With cosh((2h-|Z|)t)/sinh(2ht) = (e^{-|Z|t} +
    e^{-(4h-|Z|)t}) / (1 - e^{-4ht}), the two slowest exponentials are integrated
    in closed form by Lipschitz's formula (2.17), leaving

        f1 = 1/sqrt(R^2+Z^2) + 1/sqrt(R^2+(4h-|Z|)^2)
             + int_0^inf w(t) [(e^{-|Z|t} + e^{-(4h-|Z|)t}) J0(Rt) - 2] dt,

    w = e^{-4ht}/(1 - e^{-4ht}): an integrand that is finite at t = 0 and decays
    like e^{-4ht}, integrated adaptively (quad_vec, tolerance 1e-13).

    Parameters
    ----------
    h : float
        Water depth [m], > 0 and finite.

    Raises
    ------
    InputError
        For h ≤ 0, NaN or inf; at |Z| > 4h or a source (R = 0, Z = 0 or |Z| = 4h).
    """

    h: float
    z_limit = 4.0

    def __post_init__(self):
        object.__setattr__(self, "h", check_depth(self.h))

    def _parts(self, R, Z):
        h = self.h
        a = np.abs(Z)
        b = 4.0 * h - a
        sg = np.sign(Z)
        shape = R.shape
        r, aa, bb, s = (np.ravel(x) for x in (R, a, b, sg))

        def integrand(t):
            if t == 0.0:  # limit t -> 0 of w(t) * bracket: -(a + b) / (4h) = -1
                return np.concatenate([-np.ones_like(r), np.zeros_like(r), np.zeros_like(r)])
            w = np.exp(-4.0 * h * t) / (-np.expm1(-4.0 * h * t))
            ea = np.exp(-aa * t)
            eb = np.exp(-bb * t)
            J0 = j0(r * t)
            return np.concatenate(
                [w * ((ea + eb) * J0 - 2.0), w * (ea + eb) * (-t * j1(r * t)), w * s * t * (eb - ea) * J0]
            )

        val, _err = quad_vec(integrand, 0.0, np.inf, epsabs=EPS_ABS, epsrel=EPS_REL, norm="max", limit=20000)
        n = r.size
        I, Ir, Iz = (val[i * n:(i + 1) * n].reshape(shape) for i in range(3))
        rb = np.hypot(R, b)
        if np.any(rb == 0.0):
            raise InputError(f"f1 is singular at R = 0, |Z| = 4h = {4 * h:g} m (image n = +-1)")
        return I, Ir, Iz, rb, b, sg

    def _regular(self, R, Z):
        I, Ir, Iz, rb, b, sg = self._parts(R, Z)
        return I + 1.0 / rb, Ir - R / rb**3, Iz + sg * b / rb**3


@dataclass(frozen=True)
class FiniteIntegralWrong(Representation):
    """WRONG finite integral (2.24) of the authors' earlier report -- demonstration only:

    f2 = -(1/2h) int_0^{pi/2} sec(th) [e^{-u} - c] / [cosh(u) - c] d(th) + ln2/(2h),
    u = pi R sec(th) / (2h), c = cos(pi Z / (2h)),

    integrated (quad_vec, tolerance 1e-13) after the substitution sec(th) = cosh(v).

    h [m] > 0, R > 0 [m] (at R = 0 the integrand is sec(th): divergent), any Z [m].
    f2 - f depends on R only (so f2_Z = f_Z, and the error cancels in G_inf but
    doubles in G_0); see docs/green.md. The solver never uses it.

    Parameters
    ----------
    h : float
        Water depth [m], > 0 and finite.

    Raises
    ------
    InputError
        For h ≤ 0, NaN or inf; at R ≤ 0.
    """

    h: float

    def __post_init__(self):
        object.__setattr__(self, "h", check_depth(self.h))

    def evaluate(self, R, Z):
        """The wrong f₂(R, Z) of (2.24) and its gradient, by quadrature.

        Parameters
        ----------
        R, Z : array_like
            Horizontal distance [m] (> 0) and vertical argument [m], broadcast together.

        Returns
        -------
        tuple of numpy.ndarray
            (f₂ [1/m], ∂f₂/∂R [1/m²], ∂f₂/∂Z [1/m²]).

        Raises
        ------
        InputError
            At R ≤ 0, where (2.24) diverges.
        """
        R, Z = self.points(R, Z)
        if np.any(R <= 0.0):
            raise InputError("FiniteIntegralWrong needs R > 0 m: (2.24) diverges at R = 0")
        h = self.h
        k = np.pi / (2.0 * h)
        shape = R.shape
        r = np.ravel(R)
        c = np.cos(k * np.ravel(Z))
        dc = -k * np.sin(k * np.ravel(Z))

        def integrand(v):
            # sec(th) = cosh(v) turns sec(th) d(th) into dv and the end th -> pi/2,
            # where the integrand varies on a scale 1/sec ~ R/h, into a smooth decay
            # in v. With E = e^{-u} nothing overflows: cosh u - c = D / (2E),
            # D = 1 - 2cE + E^2 > 0 unless R = 0 and c = 1.
            ch_v = np.cosh(v)
            E = np.exp(-k * r * ch_v)
            D = 1.0 - 2.0 * c * E + E * E
            g = 2.0 * E * (E - c) / D
            g_u = (-2.0 * E * E * D - 2.0 * E * (E - c) * (1.0 - E * E)) / (D * D)
            g_c = -2.0 * E * (1.0 - E * E) / (D * D)
            return np.concatenate([g, g_u * k * ch_v, g_c * dc])

        # beyond u = k R cosh v = 40 the integrand is < e^{-40} relative: cut there
        v_max = float(np.arccosh(max(1.0, 40.0 / (k * float(np.min(r)))))) + 1.0
        val, _err = quad_vec(integrand, 0.0, v_max, epsabs=EPS_ABS, epsrel=EPS_REL, norm="max", limit=20000)
        n = r.size
        I, Ir, Iz = (val[i * n:(i + 1) * n].reshape(shape) for i in range(3))
        pre = -1.0 / (2.0 * h)
        return pre * I + np.log(2.0) / (2.0 * h), pre * Ir, pre * Iz

    def regular(self, R, Z):
        """f₂ − 1/√(R² + Z²) and its gradient (R > 0).

        Parameters
        ----------
        R, Z : array_like
            Horizontal distance [m] (> 0) and vertical argument [m], broadcast together.

        Returns
        -------
        tuple of numpy.ndarray
            (F₂ [1/m], ∂F₂/∂R [1/m²], ∂F₂/∂Z [1/m²]).
        """
        f, fr, fz = self.evaluate(R, Z)
        R, Z = self.points(R, Z)
        s, sr, sz = source_term(R, Z)
        return f - s, fr - sr, fz - sz
