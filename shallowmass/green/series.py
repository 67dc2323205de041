"""Reference representations of f(R, Z; h): the image series (2.16) itself, its
modal (Fourier in Z) form with scipy's K0, and the deep-water limit.
"""
from dataclasses import dataclass, field

import numpy as np
from scipy.special import k0, k1, zeta

from ..errors import InputError
from ._base import Representation, solid_harmonics
from .interface import source_term
from ._validate import check_depth

#: ratio rho / (4 h (N+1)) at which the explicit image sum is cut; the pair tail
#: expansion then converges like TAIL_RATIO^k
TAIL_RATIO = 0.25
#: highest even order of the tail: 0.5 * 0.25^(K+2) < 1e-17
TAIL_ORDER = 26
MIN_IMAGES = 8


@dataclass(frozen=True)
class ImageSeries(Representation):
    """f(R, Z; h) = sum_n 1/sqrt(R^2 + (Z - 4nh)^2) - sum_{n != 0} 1/|4nh|  (2.16).

    h [m] > 0. The images n = -N..N are summed explicitly in symmetric pairs
    (+n, -n), N chosen per call so that rho <= 4h(N+1)/4; the rest of the series is
    summed analytically: each pair minus its renormalisation 2/(4nh) expands as
    (2/(4nh)) sum_{k even >= 2} rho^k P_k(Z/rho) / (4nh)^k, and sum_{n > N} of
    (4nh)^-(k+1) is a Hurwitz zeta value. Converged to ~1e-15 relative (checked
    against brute-force sums in tests/test_green.py). Any finite Z is allowed.

    Parameters
    ----------
    h : float
        Water depth [m], > 0 and finite.

    Raises
    ------
    InputError
        For h ≤ 0, NaN or inf; ``regular`` at an image point (R = 0, Z = ±4nh, n ≠ 0).
    """

    h: float

    def __post_init__(self):
        object.__setattr__(self, "h", check_depth(self.h))

    def images_needed(self, R, Z):
        """Number N of image pairs summed explicitly for these points (≥ MIN_IMAGES).

        Parameters
        ----------
        R, Z : numpy.ndarray
            Horizontal distance [m] and vertical argument [m].

        Returns
        -------
        int
            N with ρ_max ≤ 4h(N + 1)·TAIL_RATIO, so that the analytic tail converges.
        """
        rho_max = float(np.max(np.hypot(R, Z), initial=0.0))
        return max(MIN_IMAGES, int(np.ceil(rho_max / (4.0 * self.h * TAIL_RATIO))))

    def _regular(self, R, Z):
        h = self.h
        N = self.images_needed(R, Z)
        R2 = R * R
        F = np.zeros_like(R)
        Fr = np.zeros_like(R)
        Fz = np.zeros_like(R)
        with np.errstate(divide="ignore"):
            for n in range(N, 0, -1):  # smallest terms first
                a = 4.0 * n * h
                im = 1.0 / np.sqrt(R2 + (Z - a) ** 2)
                ip = 1.0 / np.sqrt(R2 + (Z + a) ** 2)
                if not (np.all(np.isfinite(im)) and np.all(np.isfinite(ip))):
                    raise InputError(f"f(R, Z) is singular at R = 0, Z = +-{a:g} m (image n = {n}); h = {h:g} m")
                F += (im + ip) - 2.0 / a
                Fr -= R * (im**3 + ip**3)
                Fz -= (Z - a) * im**3 + (Z + a) * ip**3
        P, D = solid_harmonics(R, Z, TAIL_ORDER)
        for k in range(TAIL_ORDER, 1, -2):
            c = 2.0 * float(zeta(k + 1, N + 1)) / (4.0 * h) ** (k + 1)
            F += c * P[k]
            Fr += c * D[k]
            Fz += c * k * P[k - 1]
        return F, Fr, Fz


@dataclass(frozen=True)
class ModalSeries(Representation):
    """Modal form of (2.16) for R > 0 [m], period L = 4h [m] in Z:

    f = -(2/L)[ln(R/(2L)) + gamma] + (4/L) sum_{m>=1} K0(2 pi m R/L) cos(2 pi m Z/L),

    with scipy.special.k0/k1 (an independent check of the kernel's Bessel fits).
    Terms are summed until e^{-2 pi m R/L} < 1e-17, so it is slow for R << h.

    Parameters
    ----------
    h : float
        Water depth [m], > 0 and finite.
    max_terms : int
        Largest number of modal terms; the smallest usable R is then
        40 L / (2π max_terms) [m].

    Raises
    ------
    InputError
        For h ≤ 0, NaN or inf; ``evaluate``/``regular`` at R = 0 or at an R that needs
        more than ``max_terms`` terms.
    """

    h: float
    max_terms: int = field(default=20000)

    def __post_init__(self):
        object.__setattr__(self, "h", check_depth(self.h))

    def evaluate(self, R, Z):
        """The full f(R, Z; h) and its gradient by the modal sum.

        Parameters
        ----------
        R, Z : array_like
            Horizontal distance [m] (> 0) and vertical argument [m], broadcast together.

        Returns
        -------
        tuple of numpy.ndarray
            (f [1/m], f_R [1/m²], f_Z [1/m²]).

        Raises
        ------
        InputError
            At R = 0 (ln R diverges) or when more than ``max_terms`` terms are needed.
        """
        R, Z = self.points(R, Z)
        if np.any(R == 0.0):
            raise InputError("ModalSeries needs R > 0 (ln R diverges); use ImageSeries at R = 0")
        L = 4.0 * self.h
        q1 = 2.0 * np.pi / L
        M = int(np.ceil(40.0 / (q1 * float(np.min(R)))))
        if M > self.max_terms:
            raise InputError(f"ModalSeries needs {M} terms for R = {np.min(R):g} m; valid: R >= {40.0 / (q1 * self.max_terms):g} m")
        f = -(2.0 / L) * (np.log(R / (2.0 * L)) + np.euler_gamma)
        fr = -(2.0 / L) / R
        fz = np.zeros_like(R)
        for m in range(M, 0, -1):
            q = q1 * m
            x = q * R
            kk0 = k0(x)
            f = f + (4.0 / L) * kk0 * np.cos(q * Z)
            fr = fr - (4.0 / L) * q * k1(x) * np.cos(q * Z)
            fz = fz - (4.0 / L) * q * kk0 * np.sin(q * Z)
        return f, fr, fz

    def regular(self, R, Z):
        """Regular part f − 1/√(R² + Z²) and its gradient (R > 0).

        Parameters
        ----------
        R, Z : array_like
            Horizontal distance [m] (> 0) and vertical argument [m], broadcast together.

        Returns
        -------
        tuple of numpy.ndarray
            (F [1/m], F_R [1/m²], F_Z [1/m²]).

        Raises
        ------
        InputError
            As :meth:`evaluate`, and at R = Z = 0.
        """
        f, fr, fz = self.evaluate(R, Z)
        R, Z = self.points(R, Z)
        s, sr, sz = source_term(R, Z)
        return f - s, fr - sr, fz - sz


@dataclass(frozen=True)
class DeepGreen(Representation):
    """Deep water (h = infinity): f = 1/√(R² + Z²) [1/m], regular part 0.

    Parameters
    ----------
    h : float
        Water depth [m]: only ``inf`` (the default).

    Raises
    ------
    InputError
        For any finite h (use FastGreen(h)).
    """

    h: float = float("inf")

    def __post_init__(self):
        if self.h != float("inf"):
            raise InputError(f"DeepGreen is for h = inf only, got h = {self.h!r}; use FastGreen(h)")

    def _regular(self, R, Z):
        zero = np.zeros_like(R)
        return zero, zero.copy(), zero.copy()
