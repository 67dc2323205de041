"""Shared pieces of the shipped representations of f(R, Z; h): the solid harmonics of
the image tail and the template class (the public interface: :mod:`.interface`)."""
import numpy as np

from .interface import GreenFunction, source_term


def solid_harmonics(R, Z, kmax):
    """Phi_k = rho^k P_k(Z/rho) and dPhi_k/dR for k = 0..kmax (arrays, lists).

    Legendre recurrence (k+1) Phi_{k+1} = (2k+1) Z Phi_k - k rho^2 Phi_{k-1}; the
    polynomials are harmonic, dPhi_k/dZ = k Phi_{k-1}.
    """
    rho2 = R * R + Z * Z
    P = [np.ones_like(R), Z.copy()]
    D = [np.zeros_like(R), np.zeros_like(R)]
    for k in range(1, kmax):
        P.append(((2 * k + 1) * Z * P[k] - k * rho2 * P[k - 1]) / (k + 1))
        D.append(((2 * k + 1) * Z * D[k] - k * (2.0 * R * P[k - 1] + rho2 * D[k - 1])) / (k + 1))
    return P, D


class Representation(GreenFunction):
    """Template of the shipped representations: :meth:`regular` checks the points and
    calls ``_regular(R, Z)`` (float arrays of one shape, already checked), which each
    representation implements. R [m] >= 0, Z [m]; results in [1/m], [1/m^2]."""

    def _points(self, R, Z):
        return self.points(R, Z)

    _source_term = staticmethod(source_term)

    def evaluate(self, R, Z):
        R, Z = self.points(R, Z)
        s, sr, sz = source_term(R, Z)
        F, Fr, Fz = self._regular(R, Z)
        return F + s, Fr + sr, Fz + sz

    evaluate.__doc__ = GreenFunction.evaluate.__doc__

    def regular(self, R, Z):
        R, Z = self.points(R, Z)
        return self._regular(R, Z)

    regular.__doc__ = GreenFunction.regular.__doc__

    def _regular(self, R, Z):  # pragma: no cover - abstract
        raise NotImplementedError
