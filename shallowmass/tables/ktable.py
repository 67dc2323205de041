""":class:`KTable`, the user's view of a k table, and :func:`load_table`.

A thin read-only class over the table modules: the Dataset layout and its checks
(:mod:`~shallowmass.tables.format`), files (:mod:`~shallowmass.tables.io`) and
interpolation (:mod:`~shallowmass.tables.interpolation`). What is here is the
lookup's contract: input checks, refusals with their messages, and the assembly of
depth columns and L/B, B/d weights.

Importable without shallowmass.bem / shallowmass.green / numba: the manoeuvring model
reads tables through it.
"""
from __future__ import annotations

import math
import pathlib

import numpy as np
import xarray as xr

from .. import LIMITS
from ..errors import InputError
from . import io
from .format import cell_undefined, check_limit, normalize_pair, validate
from .interpolation import (H_SCHEMES, DepthColumn, abscissa_of_d_over_h, bilinear, bilinear_scalar, casadi_hermite,
                            corner_weights, depth_abscissa, linear_weights, scalar_weight)


def load_table(path=None) -> "KTable":
    """Read a table file.

    Parameters
    ----------
    path : str or path-like, optional
        A netCDF-4 file written by ``shallowmass table`` / :meth:`KTable.save`; None:
        the shipped default ``shallowmass/data/k_table_default.nc``.

    Returns
    -------
    KTable

    Raises
    ------
    TableError
        When the file is missing, unreadable or damaged (content hash mismatch),
        foreign (no/other ``format`` attribute), or of another format version.

    Warns
    -----
    TableWarning
        When the CSV written with it holds another table's numbers.
    """
    return KTable(io.read_dataset(path))


class KTable:
    """A k table (read-only) with interpolation of k_ij(L/B, B/d, h/d) and mu_ij(L/B, B/d).

    Parameters
    ----------
    dataset : xarray.Dataset
        A table in the layout of :mod:`shallowmass.tables.format`.
    h_scheme : str
        Interpolation in depth, one of H_SCHEMES (default "pchip-s"; the others exist
        for the leave-one-out comparison in docs/tables.md).

    Raises
    ------
    InputError
        For an unknown ``h_scheme``.
    TableError
        If the Dataset is not a valid table.
    """

    def __init__(self, dataset: xr.Dataset, *, h_scheme: str = "pchip-s"):
        if h_scheme not in H_SCHEMES:
            raise InputError(f"h_scheme = {h_scheme!r} is not one of {H_SCHEMES}")
        validate(dataset, where="the dataset")
        self._ds = dataset
        self.h_scheme = h_scheme
        self._columns = {}
        self.L_over_B = np.asarray(dataset["L_over_B"].values, dtype=float)
        self.B_over_d = np.asarray(dataset["B_over_d"].values, dtype=float)
        self.h_over_d = np.asarray(dataset["h_over_d"].values, dtype=float)
        self.pairs = tuple(str(p) for p in dataset["pair"].values)
        self._LB_list, self._Bd_list = self.L_over_B.tolist(), self.B_over_d.tolist()

    # ---- description
    @property
    def dataset(self) -> xr.Dataset:
        """The table's Dataset (do not edit it in place: make a new KTable)."""
        return self._ds

    @property
    def source(self) -> str:
        """Who made the numbers (attribute ``source``)."""
        return str(self._ds.attrs.get("source", ""))

    def __repr__(self):
        return (f"KTable(source={self.source!r}, pairs={self.pairs}, L_over_B={self.L_over_B.tolist()}, "
                f"B_over_d={self.B_over_d.tolist()}, h_over_d={self.h_over_d.tolist()})")

    def with_scheme(self, h_scheme: str) -> "KTable":
        """The same data with another depth interpolation scheme (one of H_SCHEMES)."""
        return KTable(self._ds, h_scheme=h_scheme)

    def defined(self, limit: str, mode) -> bool:
        """True if the table holds a value of k_``mode`` at ``limit`` ("zero"/"infinite")."""
        pair = normalize_pair(mode)
        if pair not in self.pairs:
            return False
        return bool(np.any(np.isfinite(self._ds["k"].sel(limit=check_limit(limit), pair=pair).values)))

    def h_range(self, limit, mode):
        """(h_min, inf): the depth/draft range [-] where k of (limit, mode) is tabulated."""
        return (self._column(limit, mode).h_min, math.inf)

    def undefined_cells(self, limit, mode):
        """[(L_over_B, B_over_d, h_over_d, reason)] of the cells of a defined entry that
        have no value (marked in the file's cell_reason); a lookup next to one raises."""
        col = self._column(limit, mode)
        return [(float(self.L_over_B[a]), float(self.B_over_d[b]), float(col.h_nodes[h]),
                 "" if col.reasons is None else str(col.reasons[a, b, h]))
                for a, b, h in np.argwhere(col.undefined)]

    # ---- files
    @classmethod
    def from_paper_csv(cls, path=None, *, creation_command: str = "") -> "KTable":
        """Table of the transcribed Fig. 10 charts of Kan & Haraguchi (1984)
        (:func:`shallowmass.tables.io.paper_dataset`; ``path`` None: the shipped copy)."""
        return cls(io.paper_dataset(path, creation_command=creation_command))

    def save(self, path, *, csv=None) -> pathlib.Path:
        """Write the table as netCDF-4 atomically, and its CSV to ``csv`` if given
        (:func:`shallowmass.tables.io.write_dataset`). Raises TableError, writing
        nothing, if the Dataset was edited into an impossible table."""
        return io.write_dataset(self._ds, path, csv=csv)

    def csv_rows(self):
        """Rows (dicts) of the CSV in the transcription's order (:func:`~shallowmass.tables.io.csv_rows`)."""
        return io.csv_rows(self._ds)

    def to_csv(self, path=None) -> str:
        """CSV text (with ``table_sha256``); written atomically to ``path`` when given."""
        return io.csv_text(self._ds) if path is None else io.write_csv(self._ds, path)

    # ---- interpolation
    def _column(self, limit, mode) -> DepthColumn:
        limit = check_limit(limit)
        pair = normalize_pair(mode)
        if pair not in self.pairs:
            raise InputError(f"mode = {pair!r} is not in this table; it has {list(self.pairs)}")
        key = (limit, pair)
        if key not in self._columns:
            ds = self._ds
            il, ip = LIMITS.index(limit), self.pairs.index(pair)
            k = np.array(ds["k"].values[il, ip], dtype=float)  # (LB, Bd, h)
            k[cell_undefined(ds)[il, ip]] = np.nan
            if not np.any(np.isfinite(k)):
                why = str(ds["reason"].values[il, ip]) or "no finite values in the table"
                raise InputError(f"k{pair} at limit {limit!r} is not defined by this table: {why}")
            reasons = np.asarray(ds["cell_reason"].values[il, ip], dtype=str) if "cell_reason" in ds else None
            self._columns[key] = DepthColumn(k, self.h_over_d, self.h_scheme, reasons=reasons)
        return self._columns[key]

    def k(self, limit, mode, L_over_B, B_over_d, h_over_d, *, extrapolate=False):
        """Shallow-water factor k_ij = mu_ij(h)/mu_ij(inf) at the given ratios.

        PCHIP in s = d/h through the table nodes and (s = 0, k = 1), bilinear in L/B
        and B/d; exact at the nodes.

        Parameters
        ----------
        limit : str
            "zero" (K = 0) or "infinite" (K = inf).
        mode : str, int or (int, int)
            Mode pair, e.g. "22" or "k66".
        L_over_B, B_over_d : float or array_like
            Length/beam and beam/draft [-].
        h_over_d : float or array_like
            Depth/draft [-] (inf: deep water, k = 1); numpy broadcasting with the others.
        extrapolate : bool
            Outside the table continue linearly instead of raising: in L/B and B/d from
            the two end nodes, in h/d below the first node with the end slope of the
            cubic in s (both can be far off; no warning).

        Returns
        -------
        float or ndarray
            A float for scalar input, else an array of the broadcast shape.

        Raises
        ------
        InputError
            Outside the table (naming the parameter, the value and the range), for NaN
            input, a mode the table lacks or leaves undefined, a lookup that needs an
            undefined cell, or an extrapolated diagonal factor <= 0.
        """
        col = self._column(limit, mode)
        if all(isinstance(v, (int, float, np.floating, np.integer)) for v in (L_over_B, B_over_d, h_over_d)):
            return self._k_scalar(col, mode, limit, float(L_over_B), float(B_over_d), float(h_over_d), extrapolate)
        LB, Bd, hd = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (L_over_B, B_over_d, h_over_d)))
        shape = LB.shape
        scalar = LB.ndim == 0
        LB, Bd, hd = (np.atleast_1d(v).ravel() for v in (LB, Bd, hd))
        for name, v in (("L_over_B", LB), ("B_over_d", Bd), ("h_over_d", hd)):
            if np.any(np.isnan(v)):
                raise InputError(f"{name} contains NaN; expected numbers")
        if np.any(np.isinf(LB)) or np.any(np.isinf(Bd)):
            raise InputError("L_over_B and B_over_d must be finite")
        if np.any(hd <= 0):
            raise InputError(f"h_over_d = {hd[hd <= 0][0]:g} must be positive (and >= {col.h_min:g} in this table)")
        if not extrapolate and np.any(hd < col.h_min):
            raise InputError(f"h_over_d = {hd[hd < col.h_min][0]:g} is outside the table range [{col.h_min:g}, inf] "
                             f"for k{normalize_pair(mode)} at limit {limit!r}; pass extrapolate=True for a linear extrapolation")
        ia, ta = linear_weights(LB, self.L_over_B, "L_over_B", extrapolate)
        ib, tb = linear_weights(Bd, self.B_over_d, "B_over_d", extrapolate)
        out = bilinear(col.values(depth_abscissa(hd, col.scheme)), ia, ta, ib, tb)
        bad = ~np.isfinite(out)
        if np.any(bad):
            q0 = int(np.flatnonzero(bad)[0])
            self._refuse_undefined(col, limit, mode, LB[q0], Bd[q0], hd[q0], ia[q0], ta[q0], ib[q0], tb[q0])
        _refuse_nonpositive(out, mode, limit, LB, Bd, hd)
        out = out.reshape(shape)
        return float(out) if scalar else out

    def _k_scalar(self, col, mode, limit, lb, bd, hd, extrapolate):
        """KTable.k for one point: the same checks and arithmetic in plain Python."""
        for name, v in (("L_over_B", lb), ("B_over_d", bd), ("h_over_d", hd)):
            if math.isnan(v):
                raise InputError(f"{name} is NaN; expected a number")
        if hd <= 0 or (not extrapolate and hd < col.h_min):
            raise InputError(f"h_over_d = {hd:g} is outside the table range [{col.h_min:g}, inf] for "
                             f"k{normalize_pair(mode)} at limit {limit!r}; pass extrapolate=True for a linear extrapolation")
        ia, ta = scalar_weight(lb, self._LB_list, "L_over_B", extrapolate)
        ib, tb = scalar_weight(bd, self._Bd_list, "B_over_d", extrapolate)
        xq = depth_abscissa(hd, col.scheme)
        out = bilinear_scalar(lambda a, b: col.scalar(xq, a, b), ia, ta, ib, tb,
                              len(self._LB_list), len(self._Bd_list))
        if not math.isfinite(out):
            self._refuse_undefined(col, limit, mode, lb, bd, hd, ia, ta, ib, tb)
        if out <= 0.0:
            _refuse_nonpositive(np.array([out]), mode, limit, [lb], [bd], [hd])
        return out

    def _refuse_undefined(self, col, limit, mode, lb, bd, hd, ia, ta, ib, tb):
        nL, nB = self.L_over_B.size, self.B_over_d.size
        ias = [int(ia)] + ([min(int(ia) + 1, nL - 1)] if ta != 0.0 else [])
        ibs = [int(ib)] + ([min(int(ib) + 1, nB - 1)] if tb != 0.0 else [])
        near = col.cells_near(ias, ibs, float(hd)) or \
            [tuple(int(v) for v in c) for c in np.argwhere(col.undefined)][:1]
        raise InputError(f"k{normalize_pair(mode)} at limit {limit!r}, L/B = {lb:g}, B/d = {bd:g}, h/d = {hd:g} "
                         f"needs table cells that have no value: {self._cells_text(col, near)}. The table does "
                         f"not interpolate across an undefined cell; query away from it (KTable.undefined_cells "
                         f"lists them) or regenerate the table")

    def _cells_text(self, col, cells):
        return "; ".join(
            f"(L/B {self.L_over_B[a]:g}, B/d {self.B_over_d[b]:g}, h/d {col.h_nodes[h]:g})"
            + (f": {col.reasons[a, b, h]}" if col.reasons is not None and col.reasons[a, b, h] else "")
            for a, b, h in cells)

    def mu_deep(self, limit, mode, L_over_B, B_over_d, *, extrapolate=False):
        """Deep-water coefficient mu_ij of the d = c = 1 m ellipsoid, bilinear in L/B, B/d.

        Parameters
        ----------
        limit, mode : as :meth:`k`.
        L_over_B, B_over_d : float or array_like
            Length/beam and beam/draft [-] (broadcast together).
        extrapolate : bool
            Linear beyond the end nodes instead of raising.

        Returns
        -------
        float or ndarray
            mu11, mu22, mu33 [-]; mu66 [m^2] for this 1 m draft (it scales with the
            square of the body size).

        Raises
        ------
        InputError
            Outside the table unless ``extrapolate``, or a mode the table lacks.
        """
        limit = check_limit(limit)
        pair = normalize_pair(mode)
        if pair not in self.pairs:
            raise InputError(f"mode = {pair!r} is not in this table; it has {list(self.pairs)}")
        LB, Bd = np.broadcast_arrays(np.asarray(L_over_B, dtype=float), np.asarray(B_over_d, dtype=float))
        shape = LB.shape
        LB, Bd = np.atleast_1d(LB).ravel(), np.atleast_1d(Bd).ravel()
        ia, ta = linear_weights(LB, self.L_over_B, "L_over_B", extrapolate)
        ib, tb = linear_weights(Bd, self.B_over_d, "B_over_d", extrapolate)
        mu = np.asarray(self._ds["mu_deep"].sel(limit=limit, pair=pair).values, dtype=float)
        out = bilinear(np.broadcast_to(mu, (LB.size,) + mu.shape), ia, ta, ib, tb).reshape(shape)
        return float(out) if out.ndim == 0 else out

    def casadi_function(self, limit, modes=("11", "22", "66"), L_over_B=None, B_over_d=None, *,
                        extrapolate=False, of="h_over_d"):
        """The depth interpolant at a fixed (L/B, B/d) as a CasADi function.

        The same piecewise cubic Hermite in s = d/h as :meth:`k` (identical to
        rounding), written with ``if_else`` on an SX symbol so it works with SX, MX and
        numbers and has exact derivatives; h_over_d = inf gives s = 0, k = 1. Below the
        table's first node it continues linearly in s with the end slope (a symbolic
        function cannot raise): callers that must stay in range bound h/d themselves.

        Parameters
        ----------
        limit : str
            "zero" or "infinite".
        modes : sequence
            Mode pairs of the output column, e.g. ("11", "22", "66").
        L_over_B, B_over_d : float
            The ship's ratios [-] (required).
        extrapolate : bool
            Accept L/B, B/d outside the table (linear from the end nodes).
        of : str
            The input: "h_over_d" (depth/draft [-], inf = deep water) or "d_over_h"
            (s = d/h [-] itself, 0 = deep water: the coordinate of the maneuver model,
            no 1/x on the way).

        Returns
        -------
        casadi.Function
            ``k_of_h_over_d`` (or ``k_of_d_over_h``): the input -> k [-] (one entry per mode).

        Raises
        ------
        InputError
            For another ``of``; without L_over_B/B_over_d, outside the table, when a needed depth node is
            undefined, or when a diagonal factor would reach <= 0 anywhere in
            h/d in [1, inf] (checked here, before a model is built with it).
        """
        import casadi

        if L_over_B is None or B_over_d is None:
            raise InputError("casadi_function needs L_over_B and B_over_d (the ship's ratios)")
        ia, ta = linear_weights(np.atleast_1d(float(L_over_B)), self.L_over_B, "L_over_B", extrapolate)
        ib, tb = linear_weights(np.atleast_1d(float(B_over_d)), self.B_over_d, "B_over_d", extrapolate)
        used = corner_weights(int(ia[0]), float(ta[0]), int(ib[0]), float(tb[0]),
                              self.L_over_B.size, self.B_over_d.size)
        if of not in ("h_over_d", "d_over_h"):
            raise InputError(f"of = {of!r} is not valid; expected 'h_over_d' or 'd_over_h'")
        h = casadi.SX.sym(of)
        abscissa = depth_abscissa if of == "h_over_d" else abscissa_of_d_over_h
        outs = []
        for mode in modes:
            col = self._column(limit, mode)
            y, m = col.combined(used)
            pair = normalize_pair(mode)
            where = f"k{pair} at limit {limit!r}, L/B = {float(L_over_B):g}, B/d = {float(B_over_d):g}"
            if not (np.all(np.isfinite(y)) and (m is None or np.all(np.isfinite(m)))):
                near = [(a, b, hh) for a, b in used for hh in range(col.h_nodes.size) if col.undefined[a, b, hh]]
                raise InputError(f"{where}: the depth interpolant needs every depth node, and these cells have "
                                 f"no value: {self._cells_text(col, near)}; use a table without undefined cells "
                                 f"for this ship")
            if pair[0] == pair[1]:
                low, at_h = col.minimum_over_depth(y, m)
                if not low > 0.0:
                    raise InputError(f"{where} reaches {low:.4g} <= 0 at h/d = {at_h:.4g} (extrapolated beyond "
                                     "the table); a shallow-water factor of a diagonal added mass is > 0, and a "
                                     "model must not run with it: use a table that covers this ship's L/B and B/d")
            outs.append(casadi_hermite(casadi, abscissa(h, col.scheme), col.x, y, m))
        return casadi.Function(f"k_of_{of}", [h], [casadi.vertcat(*outs)], [of], ["k"])


def _refuse_nonpositive(values, mode, limit, LB, Bd, hd):
    """InputError if a diagonal k is <= 0 (only an extrapolation can give one: every
    stored diagonal k is > 0 and the interpolation stays between its nodes)."""
    pair = normalize_pair(mode)
    if pair[0] != pair[1]:
        return
    bad = np.flatnonzero(np.asarray(values).ravel() <= 0.0)
    if bad.size:
        q = int(bad[0])
        raise InputError(f"k{pair} at limit {limit!r}, L/B = {LB[q]:g}, B/d = {Bd[q]:g}, h/d = {hd[q]:g} "
                         f"comes out {np.asarray(values).ravel()[q]:.4g} <= 0 (extrapolated beyond the table); "
                         "a shallow-water factor of a diagonal added mass is > 0: stay inside the table's "
                         "range or use a table that covers this ship")
