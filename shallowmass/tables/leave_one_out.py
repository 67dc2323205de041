"""Leave-one-out study of the interpolation (docs/tables.md, "Why PCHIP in s").

Drop one node, interpolate with a scheme, compare with the dropped value: the errors of
a grid with twice the spacing, an upper estimate of the interpolation error between the
nodes. Used by the tests that justify the default scheme and by the docs' tables.
"""
from __future__ import annotations

import numpy as np

from .. import LIMITS
from ..errors import InputError
from .ktable import KTable


def leave_one_out_h(table: KTable, h_scheme: str):
    """Leave-one-out errors of the depth interpolation.

    For each interior h/d node (and the last one, predicted from deep water), drop it,
    interpolate with ``h_scheme`` and compare with the dropped value. The first node
    (keel contact) is not predictable by interpolation and is skipped.

    Parameters
    ----------
    table : KTable
    h_scheme : str
        One of shallowmass.tables.H_SCHEMES.

    Returns
    -------
    list of dict
        Keys limit, pair, h_over_d [-], max_abs [-] and max_rel [-] (over all L/B, B/d).
    """
    ds = table.dataset
    out = []
    hd = table.h_over_d
    for limit in LIMITS:
        for pair in table.pairs:
            if not table.defined(limit, pair):
                continue
            for i in range(1, hd.size):
                keep = [j for j in range(hd.size) if j != i]
                sub = KTable(ds.isel(h_over_d=keep), h_scheme=h_scheme)
                truth = ds["k"].sel(limit=limit, pair=pair).values[:, :, i]
                if not np.all(np.isfinite(truth)):
                    continue
                LB, Bd = np.meshgrid(table.L_over_B, table.B_over_d, indexing="ij")
                pred = sub.k(limit, pair, LB, Bd, np.full(LB.shape, hd[i]))
                err = pred - truth
                out.append({"limit": limit, "pair": pair, "h_over_d": float(hd[i]),
                            "max_abs": float(np.max(np.abs(err))),
                            "max_rel": float(np.max(np.abs(err) / np.abs(truth)))})
    return out


def leave_one_out_ratio(table: KTable, axis: str):
    """Leave-one-out errors of the linear interpolation along one ratio axis.

    Each interior node is predicted from its two neighbours at every h/d node.

    Parameters
    ----------
    table : KTable
    axis : str
        "L_over_B" or "B_over_d".

    Returns
    -------
    list of dict
        Keys limit, pair, node [-], max_abs [-], max_rel [-].

    Raises
    ------
    InputError
        For another ``axis``.
    """
    if axis not in ("L_over_B", "B_over_d"):
        raise InputError(f"axis = {axis!r} is not 'L_over_B' or 'B_over_d'")
    nodes = getattr(table, axis)
    out = []
    for limit in LIMITS:
        for pair in table.pairs:
            if not table.defined(limit, pair):
                continue
            k = table.dataset["k"].sel(limit=limit, pair=pair)
            for i in range(1, nodes.size - 1):
                lo, mid, hi = (k.isel({axis: j}).values for j in (i - 1, i, i + 1))
                t = (nodes[i] - nodes[i - 1]) / (nodes[i + 1] - nodes[i - 1])
                err = lo + t * (hi - lo) - mid
                ok = np.isfinite(err)
                if not np.any(ok):
                    continue
                out.append({"limit": limit, "pair": pair, "node": float(nodes[i]),
                            "max_abs": float(np.max(np.abs(err[ok]))),
                            "max_rel": float(np.max(np.abs(err[ok]) / np.abs(mid[ok])))})
    return out
