"""The ellipsoid mesh resolution N: one name, one range and one Richardson step.

N is the number of panels along each direction of a quadrant (about N² panels per
quadrant, shallowmass.mesh.bodies.panel_counts). ``shallowmass solve --resolution``,
``shallowmass table --resolution``, ``solve_ellipsoid(resolution=)`` and ``SweepSpec``
all take it with this range. :func:`richardson` is the extrapolation from the pair
(N, 2N) that ``solve_ellipsoid(resolution="high"|"table")``, the table sweep and the
squat coefficients of a cell all use. Light on purpose (no solver import): the sweep
and the CLI check the resolution before any work starts.
"""
from __future__ import annotations

from .errors import InputError

#: Accepted integer resolutions N (4: coarsest mesh that closes with both symmetries;
#: 96: ~37 000 panels, the largest dense system that fits in memory on a 24 GiB machine
#: with the deep reference).
RESOLUTION_RANGE = (4, 96)


def check_resolution(value, name="resolution") -> int:
    """A mesh resolution N as int, checked against RESOLUTION_RANGE.

    Parameters
    ----------
    value : int
        N: panels along each direction of a quadrant.
    name : str
        Parameter name for the message.

    Returns
    -------
    int

    Raises
    ------
    InputError
        For a non-integer or a value outside RESOLUTION_RANGE.
    """
    import numbers

    lo, hi = RESOLUTION_RANGE
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InputError(f"{name} = {value!r} is not valid; expected an integer N in [{lo}, {hi}]")
    v = int(value)
    if not lo <= v <= hi:
        raise InputError(f"{name} = {v} is outside the valid range [{lo}, {hi}] (N: panels along each "
                         "direction of a quadrant, about N^2 panels per quadrant)")
    return v


#: Order p of convergence in panel size assumed by :func:`richardson`: the panel method
#: converges at second order for these bodies (observed 1.84–2.09, docs/bem.md).
RICHARDSON_ORDER = 2.0


def richardson(coarse, fine, *, order=RICHARDSON_ORDER):
    """Richardson extrapolation from two meshes N and 2N (panel size ratio 2, panels ×4).

    X_R = X_2N + (X_2N − X_N)/(2^p − 1), and the error estimate |X_2N − X_R| (the error
    of the finer solve: a conservative bound for X_R). The one Richardson step of the
    package; applied to each tabulated quantity itself — for k = μ(h)/μ(∞) that is the
    extrapolation of the ratio, not the ratio of extrapolated μ (the two differ by at
    most 6.8e-5 relative on the shipped grid, 3.6 % of the cells' own estimates:
    docs/tables.md).

    Parameters
    ----------
    coarse, fine : float, numpy array or xarray.DataArray
        The quantity on the N and the 2N mesh [its unit] (broadcastable).
    order : float
        Convergence order p in panel size [-] (> 0).

    Returns
    -------
    (value, error)
        X_R and |X_2N − X_R| [unit of the inputs] (NaN where either input is).
    """
    value = fine + (fine - coarse) / (2.0 ** order - 1.0)
    return value, abs(fine - value)
