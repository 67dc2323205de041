"""Production representation of f(R, Z; h): the numba kernel plus the source term."""
from dataclasses import dataclass

import numpy as np

from ._base import Representation
from .interface import source_term
from ._validate import check_depth, check_points
from .kernels import _f_regular_loop


@dataclass(frozen=True)
class FastGreen(Representation):
    """Production representation: the numba kernel :func:`~shallowmass.green.kernels.f_regular`.

    Images with a Hurwitz-zeta tail for R < 4h, the modal K0 sum beyond (docs/green.md).
    ``evaluate`` takes any finite Z (reduced by the period 4h); ``regular`` is the
    kernel's f − 1/√(R² + Z²), for |Z| ≤ 3h. Accuracy 1e-10 relative to
    max(|f|, 1/h), measured ~1e-15 (tests/test_green.py).

    Parameters
    ----------
    h : float
        Water depth [m], > 0 and finite.

    Raises
    ------
    InputError
        For h ≤ 0, NaN or inf.
    """

    h: float
    z_limit = 3.0

    def __post_init__(self):
        object.__setattr__(self, "h", check_depth(self.h))

    def _kernel(self, R, Z):
        shape = R.shape
        Rf = np.ascontiguousarray(R, dtype=float).ravel()
        Zf = np.ascontiguousarray(Z, dtype=float).ravel()
        out = [np.empty_like(Rf) for _ in range(3)]
        _f_regular_loop(Rf, Zf, self.h, *out)
        return tuple(o.reshape(shape) for o in out)

    def _regular(self, R, Z):
        return self._kernel(R, Z)

    def evaluate(self, R, Z):
        """The full f(R, Z; h) and its gradient, for any finite Z (period 4h).

        Parameters
        ----------
        R, Z : array_like
            Horizontal distance [m] (≥ 0) and vertical argument [m], broadcast
            together; not at a source (R = 0, Z = 4nh).

        Returns
        -------
        tuple of numpy.ndarray
            (f [1/m], f_R [1/m²], f_Z [1/m²]).

        Raises
        ------
        InputError
            For R < 0, non-finite values or a source point.
        """
        R, Z = check_points(R, Z)
        period = 4.0 * self.h
        Zr = Z - period * np.round(Z / period)  # f has period 4h in Z
        s, sr, sz = source_term(R, Zr)
        F, Fr, Fz = self._kernel(R, Zr)
        return F + s, Fr + sr, Fz + sz
