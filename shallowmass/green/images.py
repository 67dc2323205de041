"""G+ and G- of the paper (2.10-2.15) from any representation of f, and the two
limits G_0 = G+ - G- (K = 0) and G_inf = G+ + G- (K = inf).

Families of images (docs/architecture.md), Z arguments of f for a source at
depth z' and a field point at depth z (z down, 0 <= z, z' <= h):
A: z - z', B: z + z' - 2h, C: z + z', D: z - z' + 2h;
G+ = -(f_A + f_B), G- = f_C + f_D. In deep water (h = inf) B and D vanish
(the renormalised f of a family at distance ~2h tends to 0 like 1/h).
"""
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, check_range


@dataclass(frozen=True)
class GreenPair:
    """G⁺ and G⁻ with their gradients, and the two frequency limits as properties.

    Parameters
    ----------
    plus, minus : numpy.ndarray
        G⁺ and G⁻ [1/m] at the broadcast shape of the points.
    grad_plus, grad_minus : numpy.ndarray
        Their gradients with respect to the field point [1/m²], last axis (x, y, z).

    Attributes
    ----------
    zero, infinite : numpy.ndarray
        G₀ = G⁺ − G⁻ (K = 0) and G_∞ = G⁺ + G⁻ (K = ∞) [1/m].
    grad_zero, grad_infinite : numpy.ndarray
        Their gradients [1/m²].
    """

    plus: np.ndarray
    minus: np.ndarray
    grad_plus: np.ndarray
    grad_minus: np.ndarray

    @property
    def zero(self):
        """G_0 = G+ - G- (K = 0, rigid free surface)."""
        return self.plus - self.minus

    @property
    def infinite(self):
        """G_inf = G+ + G- (K = inf, phi = 0 on the free surface)."""
        return self.plus + self.minus

    @property
    def grad_zero(self):
        """Gradient of G_0 with respect to the field point [1/m²]."""
        return self.grad_plus - self.grad_minus

    @property
    def grad_infinite(self):
        """Gradient of G_inf with respect to the field point [1/m²]."""
        return self.grad_plus + self.grad_minus


def _representation(rep, h):
    from .fast import FastGreen
    from .integrals import FiniteIntegralWrong, InfiniteIntegral
    from .series import DeepGreen, ImageSeries

    if np.isinf(h):
        if rep not in (None, "deep") and not isinstance(rep, DeepGreen):
            raise InputError(f"h = inf needs the deep-water representation, got rep = {rep!r}")
        return DeepGreen()
    if rep is None or isinstance(rep, str):
        names = {"fast": FastGreen, "series": ImageSeries, "integral": InfiniteIntegral, "wrong": FiniteIntegralWrong}
        key = "fast" if rep is None else rep
        if key not in names:
            raise InputError(f"rep = {rep!r} is not one of {sorted(names)} or a representation object")
        return names[key](h)
    if not callable(getattr(rep, "evaluate", None)):
        raise InputError(f"rep = {rep!r} is not valid; expected a name or a shallowmass.green.GreenFunction")
    if getattr(rep, "h", None) != h:
        raise InputError(f"rep = {rep!r}: representation depth {getattr(rep, 'h', None)!r} m differs "
                         f"from h = {h:g} m")
    return rep


def green_pm(field_xyz, source_xyz, h, rep=None):
    """G⁺ and G⁻ (paper 2.10-2.15) for field points P and sources Q.

    Parameters
    ----------
    field_xyz, source_xyz : array_like
        Points (..., 3) [m] (x, y, z; z down), broadcast together; 0 ≤ z ≤ h.
    h : float
        Water depth [m], > 0 or inf.
    rep : str or GreenFunction, optional
        "fast" (default, :class:`FastGreen`), "series", "integral", "wrong", or a
        representation object of depth h (any :class:`~shallowmass.green.GreenFunction`).
        In deep water only the deep-water representation ("deep" or None).

    Returns
    -------
    GreenPair
        G⁺, G⁻ [1/m] and their gradients [1/m²] with respect to the field point.

    Raises
    ------
    InputError
        For h ≤ 0 or NaN, points without a last axis of 3, non-finite points, z outside
        [0, h], an unknown ``rep`` or one of another depth.
    """
    h = check_range("h", h, 0.0, None, lo_open=True, allow_inf=True)
    P = np.asarray(field_xyz, dtype=float)
    Q = np.asarray(source_xyz, dtype=float)
    if P.shape[-1:] != (3,) or Q.shape[-1:] != (3,):
        raise InputError(f"points need a last axis of length 3, got {P.shape} and {Q.shape}")
    for name, pts in (("field_xyz", P), ("source_xyz", Q)):
        if not np.all(np.isfinite(pts)):
            raise InputError(f"{name} contains non-finite coordinates")
        z = pts[..., 2]
        if np.any(z < 0.0) or np.any(z > h):
            bad = z[(z < 0.0) | (z > h)].flat[0]
            raise InputError(f"{name} has z = {bad:g} m, outside the fluid [0, {h:g}] m (z down)")
    P, Q = np.broadcast_arrays(P, Q)
    f = _representation(rep, h)
    dx = P[..., 0] - Q[..., 0]
    dy = P[..., 1] - Q[..., 1]
    R = np.hypot(dx, dy)
    with np.errstate(invalid="ignore", divide="ignore"):
        cx = np.where(R > 0.0, dx / np.where(R > 0.0, R, 1.0), 0.0)
        cy = np.where(R > 0.0, dy / np.where(R > 0.0, R, 1.0), 0.0)
    z, zs = P[..., 2], Q[..., 2]

    def family(Zarg):
        v, vr, vz = f.evaluate(R, Zarg)
        return v, np.stack([vr * cx, vr * cy, vz], axis=-1)

    vA, gA = family(z - zs)
    vC, gC = family(z + zs)
    if np.isinf(h):
        return GreenPair(plus=-vA, minus=vC, grad_plus=-gA, grad_minus=gC)
    vB, gB = family(z + zs - 2.0 * h)
    vD, gD = family(z - zs + 2.0 * h)
    return GreenPair(plus=-(vA + vB), minus=vC + vD, grad_plus=-(gA + gB), grad_minus=gC + gD)
