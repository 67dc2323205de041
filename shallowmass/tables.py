"""Shallow-water factor tables k_ij(L/B, B/d, h/d): file format, loading, interpolation.

A table is an :class:`xarray.Dataset` stored as netCDF-4 (engine ``netcdf4``) with

- coordinates ``limit`` ("zero", "infinite"), ``pair`` ("11", "22", "33", "66", ...:
  the mode indices i, j of k_ij), ``L_over_B``, ``B_over_d``, ``h_over_d`` (finite
  nodes >= 1; deep water h/d = inf is not a node because k = 1 there by definition);
- ``k`` (limit, pair, L_over_B, B_over_d, h_over_d) [-] and its estimated absolute
  error ``k_error`` [-] (NaN when unknown);
- ``mu_deep`` (limit, pair, L_over_B, B_over_d) and ``mu_deep_error``: the deep-water
  coefficient mu_ij (paper 2.27) of the ellipsoid with d = c = 1 m, l = 1 m, so mu66
  is in m^2 numerically;
- ``panels`` (L_over_B, B_over_d, h_over_d) and ``panels_deep`` (L_over_B, B_over_d):
  panels on the complete wetted body surface used for the cell;
- ``reason`` (limit, pair): empty when the entry is defined, else why it is NaN;
- ``cell_reason`` (limit, pair, L_over_B, B_over_d, h_over_d), present only when some
  cell is undefined (without it every cell of a defined entry is defined): empty where the cell of a defined entry holds a value, else why that
  single cell has none. Where an entry is defined and a cell is not marked, k must be
  finite (and > 0 for a diagonal pair) — a table that breaks this is refused on
  construction, save and load (TableError naming the cell). Interpolation never
  bridges an undefined cell: a lookup whose stencil touches one raises InputError;
- ``mu_deep_source`` (limit, pair): "analytic", "numerical ..." (paper) or the solver.

Global attributes: ``format`` = "shallowmass-k-table", ``format_version``,
``shallowmass_version``, ``source``, ``solver_settings`` (JSON), ``creation_command``,
``content_sha256`` (sha256 over the canonical bytes of every coordinate and data
variable, checked on load), optionally ``csv_file`` (name of the CSV written with it by
:meth:`KTable.save`; its column ``table_sha256`` must equal ``content_sha256``, else
:func:`load_table` warns with TableWarning).

This module must stay importable without shallowmass.bem / shallowmass.green / numba:
the manoeuvring model reads tables through it.
"""
from __future__ import annotations

import bisect
import csv
import hashlib
import io
import json
import math
import pathlib
import warnings

import numpy as np
import xarray as xr

from . import __version__
from .errors import InputError, TableError, TableWarning
from .fileio import atomic_path

FORMAT_NAME = "shallowmass-k-table"
FORMAT_VERSION = 1
DATA_DIR = pathlib.Path(__file__).resolve().parent / "data"
DEFAULT_TABLE = DATA_DIR / "k_table_default.nc"
PAPER_CSV = DATA_DIR / "kan_haraguchi_1984_fig10.csv"
LIMITS = ("zero", "infinite")
MODE_NAMES = {1: "surge", 2: "sway", 3: "heave", 4: "roll", 5: "pitch", 6: "yaw"}
# The paper's Fig. 10 panels (a)-(g); other pairs get figure "" in the CSV.
FIGURE_OF = {
    ("zero", "11"): "a", ("zero", "22"): "b", ("zero", "66"): "c",
    ("infinite", "11"): "d", ("infinite", "22"): "e", ("infinite", "66"): "f",
    ("infinite", "33"): "g",
}
CSV_COLUMNS = ("figure", "mode", "limit", "quantity", "B_over_d", "L_over_B", "h_over_d",
               "value", "mu_deep_source", "error", "table_sha256")
HEAVE_ZERO_REASON = ("K=0 heave in finite depth has no finite value: mu33 diverges like "
                     "ln(Kh) (Kan & Haraguchi 1984, section 4)")
# The paper used M = 12 x N = 24 panels on the half body (port/starboard symmetry).
PAPER_PANELS = 2 * 12 * 24

_DIMS_K = ("limit", "pair", "L_over_B", "B_over_d", "h_over_d")
_DIMS_MU = ("limit", "pair", "L_over_B", "B_over_d")
_DIMS_CELL = ("L_over_B", "B_over_d", "h_over_d")
_REQUIRED = {
    "k": _DIMS_K, "k_error": _DIMS_K, "mu_deep": _DIMS_MU, "mu_deep_error": _DIMS_MU,
    "panels": _DIMS_CELL, "panels_deep": ("L_over_B", "B_over_d"),
    "reason": ("limit", "pair"), "mu_deep_source": ("limit", "pair"),
}


# ----------------------------------------------------------------------------- naming
def normalize_pair(mode) -> str:
    """'11', 11, 'k11' or (1, 1) -> '11'. Raises InputError otherwise."""
    if isinstance(mode, (tuple, list)) and len(mode) == 2:
        text = f"{int(mode[0])}{int(mode[1])}"
    else:
        text = str(mode).strip()
        if text.startswith("k"):
            text = text[1:]
    if len(text) != 2 or not all(c in "123456" for c in text):
        raise InputError(f"mode = {mode!r} is not a mode pair; expected 'ij' with i, j in 1..6, e.g. '11', '22', '66'")
    return text


def pair_mode_name(pair: str) -> str:
    """'11' -> 'surge', '26' -> 'sway-yaw'."""
    i, j = int(pair[0]), int(pair[1])
    return MODE_NAMES[i] if i == j else f"{MODE_NAMES[i]}-{MODE_NAMES[j]}"


def _check_limit(limit) -> str:
    if limit not in LIMITS:
        raise InputError(f"limit = {limit!r} is not one of {LIMITS}")
    return limit


# ------------------------------------------------------------------------- hashing
def content_hash(ds: xr.Dataset) -> str:
    """sha256 (hex) over the canonical bytes of all coordinates and data variables.

    Canonical: variables in sorted name order; for each a header with name, dims and
    shape, then the values as little-endian float64 (NaN normalised), int64, or
    UTF-8 strings separated by 0x1f. Attributes are not hashed (they describe, the
    numbers are what a consumer relies on), so a table survives attribute edits.
    """
    h = hashlib.sha256()
    names = sorted(set(ds.coords) | set(ds.data_vars))
    for name in names:
        var = ds[name].variable
        values = np.asarray(var.values)
        h.update(f"{name}|{','.join(var.dims)}|{values.shape}|".encode())
        if values.dtype.kind in "USO":
            h.update(b"S")
            h.update("\x1f".join(str(v) for v in values.ravel()).encode("utf-8"))
        elif values.dtype.kind == "f":
            a = np.ascontiguousarray(values, dtype="<f8")
            a = np.where(np.isnan(a), np.nan, a)  # one bit pattern for NaN
            h.update(b"F")
            h.update(np.ascontiguousarray(a, dtype="<f8").tobytes())
        elif values.dtype.kind in "iub":
            h.update(b"I")
            h.update(np.ascontiguousarray(values, dtype="<i8").tobytes())
        else:  # pragma: no cover - no other dtypes are written
            raise TableError(f"variable {name!r} has unsupported dtype {values.dtype}")
        h.update(b"\n")
    return h.hexdigest()


# ------------------------------------------------------------------- construction
def make_dataset(*, L_over_B, B_over_d, h_over_d, pairs, k, k_error=None, mu_deep=None,
                 mu_deep_error=None, panels=None, panels_deep=None, reason=None,
                 mu_deep_source=None, cell_reason=None, source, solver_settings=None,
                 creation_command="") -> xr.Dataset:
    """Assemble and validate a table Dataset (arrays in the dimension order of the module doc).

    ``k`` has shape (2, n_pair, n_LB, n_Bd, n_h) with limits in the order of LIMITS.
    Missing optional arrays are NaN (errors, mu) or 0 (panels = unknown). ``cell_reason``
    (shape of k, strings): why a single cell of a defined entry has no value (empty:
    defined); None: every cell of a defined entry is defined.
    """
    pairs = [normalize_pair(p) for p in pairs]
    LB = np.asarray(L_over_B, dtype=float)
    Bd = np.asarray(B_over_d, dtype=float)
    hd = np.asarray(h_over_d, dtype=float)
    shape = (2, len(pairs), LB.size, Bd.size, hd.size)
    k = np.asarray(k, dtype=float)
    if k.shape != shape:
        raise InputError(f"k has shape {k.shape}; expected {shape} (limit, pair, L_over_B, B_over_d, h_over_d)")

    def arr(x, shp, fill, dtype=float):
        return np.full(shp, fill, dtype=dtype) if x is None else np.asarray(x, dtype=dtype).reshape(shp)

    mshape = shape[:4]
    if reason is None:
        reason = [["" for _ in pairs] for _ in LIMITS]
    if mu_deep_source is None:
        mu_deep_source = [["" for _ in pairs] for _ in LIMITS]
    ds = xr.Dataset(
        {
            "k": (_DIMS_K, k, {"long_name": "shallow-water factor k_ij = mu_ij(h)/mu_ij(inf) (paper 2.28)", "units": "1"}),
            "k_error": (_DIMS_K, arr(k_error, shape, np.nan),
                        {"long_name": "estimated absolute error of k (NaN: unknown)", "units": "1"}),
            "mu_deep": (_DIMS_MU, arr(mu_deep, mshape, np.nan),
                        {"long_name": "deep-water added-mass coefficient mu_ij = m_ij/(rho V l^n), d = c = 1 m, l = 1 m (paper 2.27)",
                         "units": "1 (mu with one rotation: m; two rotations: m2, numerically for l = 1 m)"}),
            "mu_deep_error": (_DIMS_MU, arr(mu_deep_error, mshape, np.nan),
                              {"long_name": "estimated absolute error of mu_deep (NaN: unknown)", "units": "as mu_deep"}),
            "panels": (_DIMS_CELL, arr(panels, shape[2:], 0, np.int64),
                       {"long_name": "panels on the complete wetted surface for the cell (0: unknown)", "units": "1"}),
            "panels_deep": (("L_over_B", "B_over_d"), arr(panels_deep, shape[2:4], 0, np.int64),
                            {"long_name": "panels of the deep-water reference solve (0: unknown)", "units": "1"}),
            "reason": (("limit", "pair"), np.asarray(reason, dtype=str).reshape(2, len(pairs)),
                       {"long_name": "why an entry is NaN (empty: defined)"}),
            "mu_deep_source": (("limit", "pair"), np.asarray(mu_deep_source, dtype=str).reshape(2, len(pairs)),
                               {"long_name": "origin of mu_deep"}),
        },
        coords={
            "limit": ("limit", np.asarray(LIMITS, dtype=str), {"long_name": "frequency limit: zero (K = 0) or infinite (K = inf)"}),
            "pair": ("pair", np.asarray(pairs, dtype=str), {"long_name": "mode indices ij of k_ij (1..6 = surge, sway, heave, roll, pitch, yaw)"}),
            "L_over_B": ("L_over_B", LB, {"long_name": "length / beam of the ellipsoid, a/b", "units": "1"}),
            "B_over_d": ("B_over_d", Bd, {"long_name": "beam / draft, 2b/c", "units": "1"}),
            "h_over_d": ("h_over_d", hd, {"long_name": "water depth / draft (deep water inf is implicit, k = 1)", "units": "1"}),
        },
        attrs={
            "format": FORMAT_NAME,
            "format_version": FORMAT_VERSION,
            "shallowmass_version": __version__,
            "source": source,
            "solver_settings": json.dumps(solver_settings or {}, sort_keys=True),
            "creation_command": creation_command,
            "conventions": "frames, signs, units: shallowmass docs/conventions.md",
        },
    )
    if cell_reason is not None:
        cr = np.asarray(cell_reason, dtype=object).reshape(shape).astype(str)
        if np.any(np.char.str_len(cr) > 0):  # written only when a cell is undefined
            ds["cell_reason"] = (_DIMS_K, cr, {"long_name": "why this cell of a defined entry has no "
                                                             "value (empty: defined)"})
    _validate(ds, where="the new table")
    ds.attrs["content_sha256"] = content_hash(ds)
    return ds


def _validate(ds: xr.Dataset, *, where: str) -> None:
    """Structural checks shared by construction and loading."""
    for name, dims in _REQUIRED.items():
        if name not in ds:
            raise TableError(f"{where} has no variable {name!r}: not a complete shallowmass k table")
        if tuple(ds[name].dims) != dims:
            raise TableError(f"{where}: variable {name!r} has dims {ds[name].dims}, expected {dims}")
    if [str(x) for x in ds["limit"].values] != list(LIMITS):
        raise TableError(f"{where}: limit coordinate is {list(ds['limit'].values)}, expected {list(LIMITS)}")
    for name, lo in (("L_over_B", 0.0), ("B_over_d", 0.0), ("h_over_d", 1.0)):
        v = np.asarray(ds[name].values, dtype=float)
        if v.size == 0 or not np.all(np.isfinite(v)) or np.any(v < lo) or np.any(np.diff(v) <= 0):
            raise TableError(f"{where}: coordinate {name} = {v.tolist()} must be finite, >= {lo:g} and strictly increasing")
    if "h_over_d" in ds and np.any(ds["h_over_d"].values < 1.0):
        raise TableError(f"{where}: h_over_d below 1 (the body would cut the bottom)")
    if "cell_reason" in ds and tuple(ds["cell_reason"].dims) != _DIMS_K:
        raise TableError(f"{where}: variable 'cell_reason' has dims {ds['cell_reason'].dims}, expected {_DIMS_K}")
    _validate_values(ds, where)


def cell_undefined(ds: xr.Dataset) -> np.ndarray:
    """Boolean array (limit, pair, L_over_B, B_over_d, h_over_d): True where the file marks
    a cell of a defined entry as having no value (``cell_reason`` not empty)."""
    if "cell_reason" not in ds:
        return np.zeros(ds["k"].shape, dtype=bool)
    return np.char.str_len(np.asarray(ds["cell_reason"].values, dtype=str)) > 0


def _validate_values(ds, where):
    """No physically impossible number where the table says a value is defined: k finite
    (and > 0 on the diagonal, a ratio of two kinetic energies) in every unmarked cell of
    an entry whose ``reason`` is empty; mu_deep finite there and > 0 on the diagonal."""
    k = np.asarray(ds["k"].values, dtype=float)
    mu = np.asarray(ds["mu_deep"].values, dtype=float)
    marked = cell_undefined(ds)
    LB, Bd, hd = (np.asarray(ds[n].values, dtype=float) for n in ("L_over_B", "B_over_d", "h_over_d"))
    for il, limit in enumerate(LIMITS):
        for ip, pair in enumerate(str(p) for p in ds["pair"].values):
            if str(ds["reason"].values[il, ip]):
                continue  # the entry is undefined as a whole (reason says why)
            diag = pair[0] == pair[1]
            kk = k[il, ip]
            bad = ~marked[il, ip] & ~(np.isfinite(kk) & ((kk > 0) if diag else True))
            if np.any(bad):
                a, b, h = (int(x[0]) for x in np.nonzero(bad))
                raise TableError(
                    f"{where}: k{pair} at limit {limit!r}, cell L/B = {LB[a]:g}, B/d = {Bd[b]:g}, h/d = {hd[h]:g} "
                    f"is {kk[a, b, h]:g} ({int(bad.sum())} such cells); the table says k{pair} is defined there "
                    f"and a shallow-water factor must be finite{' and > 0' if diag else ''}. Regenerate the "
                    "table, or mark the cell undefined (cell_reason) so that no lookup uses it")
            src = str(ds["mu_deep_source"].values[il, ip])
            m = mu[il, ip]
            bad = (~np.isfinite(m) if src else np.zeros(m.shape, bool)) | (np.isfinite(m) & (m <= 0) & diag)
            if np.any(bad):
                a, b = (int(x[0]) for x in np.nonzero(bad))
                raise TableError(
                    f"{where}: mu{pair}_deep at limit {limit!r}, cell L/B = {LB[a]:g}, B/d = {Bd[b]:g} is "
                    f"{m[a, b]:g}; the table gives its source ({src!r}) and a deep-water added-mass "
                    f"coefficient must be finite{' and > 0' if diag else ''}. Regenerate the table")


# ------------------------------------------------------------------------- loading
def load_table(path=None) -> "KTable":
    """Read a table file (None: the shipped default ``shallowmass/data/k_table_default.nc``).

    Raises TableError when the file is missing, unreadable or damaged (content hash
    mismatch), foreign (no/other ``format`` attribute), or of another format version.
    """
    path = DEFAULT_TABLE if path is None else pathlib.Path(path)
    if not path.exists():
        hint = (" (the shipped default is missing: reinstall shallowmass or run "
                "`shallowmass table --out FILE.nc` and pass --table FILE.nc)") if path == DEFAULT_TABLE else ""
        raise TableError(f"table file {path} does not exist{hint}")
    try:
        with xr.open_dataset(path, engine="netcdf4") as handle:
            ds = handle.load()
    except Exception as exc:  # any reader failure means the bytes are not a readable netCDF
        raise TableError(f"table file {path} cannot be read as netCDF ({type(exc).__name__}: {exc}); "
                         "it is damaged or not a table: regenerate it with `shallowmass table --out FILE.nc`") from None
    fmt = ds.attrs.get("format")
    if fmt != FORMAT_NAME:
        raise TableError(f"{path} is not a shallowmass k table (format attribute {fmt!r}, expected {FORMAT_NAME!r}); "
                         "pass a file written by `shallowmass table`")
    version = ds.attrs.get("format_version")
    try:
        version = int(version)
    except (TypeError, ValueError):
        pass
    if version != FORMAT_VERSION:
        raise TableError(f"{path} has table format_version {version!r}; this shallowmass ({__version__}) reads "
                         f"version {FORMAT_VERSION}: regenerate the table with this version's `shallowmass table`")
    _validate(ds, where=str(path))
    stored = ds.attrs.get("content_sha256")
    actual = content_hash(ds)
    if stored != actual:
        raise TableError(f"{path} is damaged: content hash {actual[:12]}... does not match the stored "
                         f"{str(stored)[:12]}...; the numbers were changed or corrupted after writing. "
                         "Regenerate it with `shallowmass table --out FILE.nc`")
    _check_csv_companion(path, ds)
    return KTable(ds)


def _check_csv_companion(path, ds):
    """Warn when the CSV written with this netCDF (attribute csv_file) holds another
    table's numbers (e.g. a sweep killed between the two writes)."""
    name = ds.attrs.get("csv_file")
    if not name:
        return
    csv_path = pathlib.Path(path).parent / str(name)
    if not csv_path.exists():
        return
    try:
        with open(csv_path, newline="", encoding="utf-8") as fh:
            row = next(csv.DictReader(fh), None)
    except (OSError, UnicodeDecodeError, csv.Error):
        row = None
    got = (row or {}).get("table_sha256") or "(none)"
    want = ds.attrs.get("content_sha256")
    if got != want:
        warnings.warn(f"{csv_path} does not belong to {path}: its table_sha256 {got[:12]}... differs from the "
                      f"netCDF's content_sha256 {str(want)[:12]}... (one of the pair was rewritten alone); "
                      f"the netCDF is used. Rewrite the CSV with KTable.to_csv or `shallowmass table --csv`",
                      TableWarning, stacklevel=3)


def _atomic_write_bytes(path: pathlib.Path, write) -> None:
    """Call ``write(tmp_path)`` on a temporary file beside ``path``, then os.replace
    (shallowmass.fileio.atomic_path); creates the parent directory."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        write(tmp)


def _fmt(x: float, min_decimals: int) -> str:
    """Shortest fixed-point text with at least ``min_decimals`` decimals that reads back as x."""
    if not math.isfinite(x):
        return "inf" if x > 0 else "nan"
    for n in range(min_decimals, 17):
        text = f"{x:.{n}f}"
        if float(text) == x:
            return text
    return repr(x)


# --------------------------------------------------------------- interpolation core
# Interpolation in depth uses s = d/h in [0, 1]: deep water is the finite node s = 0
# with k = 1 exactly, and the steep rise toward keel contact (h/d -> 1, s -> 1) is a
# finite interval. The scheme is a monotone piecewise cubic Hermite (PCHIP) in s; see
# docs/tables.md for the leave-one-out study that chose it. In L/B and B/d it is
# (bi)linear: only three nodes each, and linear keeps every value between its nodes.
H_SCHEMES = ("pchip-s", "linear-s", "spline-s", "pchip-u")


def _x_of_h(h_over_d, scheme):
    """Interpolation abscissa for h/d (numpy or casadi); increasing toward deep water for
    'pchip-u' and decreasing for the s schemes (handled by sorting the nodes)."""
    return _x_of_s(1.0 / h_over_d, scheme)


def _x_of_s(d_over_h, scheme):
    """Interpolation abscissa for s = d/h (numpy or casadi): s itself, or u = sqrt(1 - s)."""
    if scheme == "pchip-u":  # u = sqrt(1 - d/h): stretches the keel-contact end
        return (1.0 - d_over_h) ** 0.5
    return d_over_h


def _node_slopes(x, y, scheme):
    """Slopes dy/dx at the (ascending) nodes x for the Hermite form of ``scheme``; y is
    (n, ...) along axis 0."""
    from scipy.interpolate import CubicSpline, PchipInterpolator

    if scheme == "linear-s":
        return None
    if scheme == "spline-s":
        return CubicSpline(x, y, axis=0, bc_type="not-a-knot").derivative()(x)
    return PchipInterpolator(x, y, axis=0).derivative()(x)


def _hermite(xq, x, y, m, *, extrapolate):
    """Evaluate the piecewise cubic Hermite (or linear if m is None) through (x, y, m)
    at xq (1-D); beyond the last node: linear with the end slope if extrapolate else NaN.
    y, m have shape (n, ...); returns (len(xq), ...)."""
    n = x.size
    idx = np.clip(np.searchsorted(x, xq, side="right") - 1, 0, n - 2)
    x0, x1 = x[idx], x[idx + 1]
    dx = x1 - x0
    t = (xq - x0) / dx
    shape = (-1,) + (1,) * (y.ndim - 1)
    tt = t.reshape(shape)
    dxx = dx.reshape(shape)
    y0, y1 = y[idx], y[idx + 1]
    if m is None:
        out = y0 + tt * (y1 - y0)
        out = np.where(tt == 1.0, y1, out)
    else:
        m0, m1 = m[idx], m[idx + 1]
        t2, t3 = tt * tt, tt * tt * tt
        out = ((2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + tt) * dxx * m0
               + (-2 * t3 + 3 * t2) * y1 + (t3 - t2) * dxx * m1)
    beyond = (xq > x[-1]).reshape(shape) | (xq < x[0]).reshape(shape)
    if np.any(beyond):
        # linear continuation from the nearest end node with that end's slope
        end_slope_hi = (y[-1] - y[-2]) / (x[-1] - x[-2]) if m is None else m[-1]
        end_slope_lo = (y[1] - y[0]) / (x[1] - x[0]) if m is None else m[0]
        xqq = xq.reshape(shape)
        hi = y[-1] + end_slope_hi * (xqq - x[-1])
        lo = y[0] + end_slope_lo * (xqq - x[0])
        ext = np.where(xqq > x[-1], hi, lo)
        out = np.where(beyond, ext if extrapolate else np.nan, out)
    return out


# A table solved on one ship's own hull (shallowmass.hull) has a single L/B and B/d node:
# the hull's. Its k are meant for that hull only, but ratios of the same ship from other
# sources differ by rounding (published particulars, model scale: KVLCC2 58/20.8 = 2.788
# at full scale, 1.27/0.46 = 2.761 for the 7 m model). Within this relative tolerance
# a query takes the node's values as they are; beyond it, InputError (docs/hull.md).
SINGLE_NODE_RTOL = 0.02


def _single_node_check(v, node, name):
    if abs(v - node) > SINGLE_NODE_RTOL * abs(node):
        raise InputError(f"{name} = {v:g} is not this table's single value {node:g} (a table solved on one "
                         f"hull; accepted within {100 * SINGLE_NODE_RTOL:g} %: [{node * (1 - SINGLE_NODE_RTOL):g}, "
                         f"{node * (1 + SINGLE_NODE_RTOL):g}]); pass extrapolate=True to use it anyway")


def _linear_weights(xq, nodes, name, extrapolate):
    """Index and weight for linear interpolation along one axis; raises InputError outside.
    A single-node axis accepts values within SINGLE_NODE_RTOL of the node (any value
    with ``extrapolate``) and gives the node's values."""
    lo, hi = nodes[0], nodes[-1]
    if nodes.size == 1:
        if np.any(~np.isfinite(xq)):
            raise InputError(f"{name} must be finite")
        if not extrapolate:
            for v in np.atleast_1d(xq).ravel():
                _single_node_check(float(v), float(lo), name)
        return np.zeros(xq.shape, dtype=int), np.zeros(xq.shape)
    if not extrapolate:
        bad = (xq < lo) | (xq > hi)
        if np.any(bad):
            v = xq[bad].flat[0]
            raise InputError(f"{name} = {v:g} is outside the table range [{lo:g}, {hi:g}]; "
                             "pass extrapolate=True for a linear extrapolation")
    if nodes.size == 1:
        return np.zeros(xq.shape, dtype=int), np.zeros(xq.shape)
    idx = np.clip(np.searchsorted(nodes, xq, side="right") - 1, 0, nodes.size - 2)
    t = (xq - nodes[idx]) / (nodes[idx + 1] - nodes[idx])
    return idx, t


def _scalar_weight(v, nodes, name, extrapolate):
    """Scalar version of _linear_weights."""
    lo, hi = nodes[0], nodes[-1]
    if len(nodes) == 1 and not math.isinf(v):
        if not extrapolate:
            _single_node_check(v, lo, name)
        return 0, 0.0
    if math.isinf(v) or (not extrapolate and (v < lo or v > hi)):
        raise InputError(f"{name} = {v:g} is outside the table range [{lo:g}, {hi:g}]; "
                         "pass extrapolate=True for a linear extrapolation")
    n = len(nodes)
    if n == 1:
        return 0, 0.0
    i = min(max(bisect.bisect_right(nodes, v) - 1, 0), n - 2)
    return i, (v - nodes[i]) / (nodes[i + 1] - nodes[i])


class _Column:
    """Interpolation data of one (limit, pair): nodes in x ascending with values and slopes
    of shape (n_x, n_LB, n_Bd); deep water included as a node.

    Every depth node is used. A cell the file marks undefined is NaN here, and so is
    every Hermite slope that would need it: the cubic is built on each run of defined
    nodes of a (L/B, B/d) column separately, so no value is carried across an undefined
    cell and a lookup whose stencil touches one comes out NaN (and is refused)."""

    def __init__(self, table: "KTable", limit: str, pair: str, scheme: str):
        ds = table.dataset
        k = np.array(ds["k"].sel(limit=limit, pair=pair).values, dtype=float)  # (LB, Bd, h)
        il, ip = LIMITS.index(limit), table.pairs.index(pair)
        marked = cell_undefined(ds)[il, ip]
        k[marked] = np.nan
        hd = ds["h_over_d"].values.astype(float)
        if not np.any(np.isfinite(k)):
            why = str(ds["reason"].sel(limit=limit, pair=pair).values) or "no finite values in the table"
            raise InputError(f"k{pair} at limit {limit!r} is not defined by this table: {why}")
        self.h_min = float(hd[0])
        self.reasons = np.asarray(ds["cell_reason"].values[il, ip], dtype=str) if "cell_reason" in ds else None
        self.undefined = ~np.isfinite(k)  # (LB, Bd, h)
        self.h_nodes = hd
        xs = np.concatenate([_x_of_h(hd, scheme), [_x_of_h(np.inf, scheme)]])
        ys = np.concatenate([np.moveaxis(k, 2, 0), np.ones((1,) + k.shape[:2])])
        order = np.argsort(xs)
        self.x = xs[order]
        self.y = ys[order]
        self.m = _node_slopes_runs(self.x, self.y, scheme)
        self.scheme = scheme
        # plain-Python copies for the scalar fast path (numpy call overhead dominates
        # a single lookup: ~400 us vectorised vs ~10 us here)
        self.x_list = self.x.tolist()
        self.y_list = self.y.tolist()
        self.m_list = None if self.m is None else self.m.tolist()
        # the keel-contact end (h = h_min) is the largest x for the s schemes, smallest for u
        self.shallow_is_high = scheme != "pchip-u"

    def cells_near(self, ia, ib, hd):
        """Undefined cells among the L/B, B/d corners (index lists) and the two depth
        nodes around h/d: [(ia, ib, ih)]."""
        j = int(np.searchsorted(self.h_nodes, hd))
        hs = {min(max(j - 1, 0), self.h_nodes.size - 1), min(j, self.h_nodes.size - 1)}
        if math.isfinite(hd) and hd >= self.h_nodes[-1]:
            hs = {self.h_nodes.size - 1}
        return [(a, b, h) for a in sorted(set(ia)) for b in sorted(set(ib)) for h in sorted(hs)
                if self.undefined[a, b, h]]


def _node_slopes_runs(x, y, scheme):
    """_node_slopes column by column over the runs of finite values (NaN elsewhere), so
    an undefined node leaves NaN slopes only beside itself and is never interpolated
    across; columns without NaN take the vectorised path unchanged."""
    finite = np.isfinite(y)
    if finite.all() or scheme == "linear-s":
        return _node_slopes(x, y, scheme)
    m = np.full(y.shape, np.nan)
    full = finite.all(axis=0)
    if full.any():
        m[:, full] = _node_slopes(x, y[:, full], scheme)
    for col in zip(*np.nonzero(~full)):
        ok = finite[(slice(None),) + col]
        i = 0
        while i < ok.size:
            if not ok[i]:
                i += 1
                continue
            j = i
            while j + 1 < ok.size and ok[j + 1]:
                j += 1
            if j > i:
                seg = y[(slice(i, j + 1),) + col]
                m[(slice(i, j + 1),) + col] = (_node_slopes(x[i:j + 1], seg, scheme) if j - i >= 2
                                               else (seg[1] - seg[0]) / (x[j] - x[i]))
            i = j + 1
    return m


# -------------------------------------------------------------------------- KTable
class KTable:
    """Thin read-only wrapper of a table Dataset with interpolation.

    Parameters
    ----------
    dataset : xarray.Dataset in the format of this module.
    h_scheme : interpolation in depth, one of H_SCHEMES (default "pchip-s"; the others
        exist for the leave-one-out comparison in docs/tables.md).
    """

    def __init__(self, dataset: xr.Dataset, *, h_scheme: str = "pchip-s"):
        if h_scheme not in H_SCHEMES:
            raise InputError(f"h_scheme = {h_scheme!r} is not one of {H_SCHEMES}")
        _validate(dataset, where="the dataset")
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
        return self._ds

    @property
    def source(self) -> str:
        return str(self._ds.attrs.get("source", ""))

    def __repr__(self):
        return (f"KTable(source={self.source!r}, pairs={self.pairs}, L_over_B={self.L_over_B.tolist()}, "
                f"B_over_d={self.B_over_d.tolist()}, h_over_d={self.h_over_d.tolist()})")

    def with_scheme(self, h_scheme: str) -> "KTable":
        """The same data with another depth interpolation scheme."""
        return KTable(self._ds, h_scheme=h_scheme)

    def defined(self, limit: str, mode) -> bool:
        pair = normalize_pair(mode)
        if pair not in self.pairs:
            return False
        return bool(np.any(np.isfinite(self._ds["k"].sel(limit=_check_limit(limit), pair=pair).values)))

    # ---- construction from the paper
    @classmethod
    def from_paper_csv(cls, path=None, *, creation_command: str = "") -> "KTable":
        """Table of the transcribed Fig. 10 charts of Kan & Haraguchi (1984).

        ``path`` None: the copy shipped in shallowmass/data. The paper's values carry no
        stated error (k_error NaN); panels are the paper's M = 12 x N = 24 on the half
        body, i.e. 576 on the complete wetted surface.
        """
        path = PAPER_CSV if path is None else pathlib.Path(path)
        try:
            with open(path, newline="", encoding="utf-8") as fh:
                rows = list(csv.DictReader(fh))
        except (OSError, UnicodeDecodeError) as exc:
            raise TableError(f"cannot read the paper CSV {path}: {exc}") from None
        need = set(CSV_COLUMNS) - {"error", "table_sha256"}
        if not rows or not need <= set(rows[0]):
            raise TableError(f"{path} is not a Fig. 10 transcription: it needs the columns {sorted(need)}")
        LB, Bd, hd, pairs = set(), set(), set(), []
        parsed = []
        for n, r in enumerate(rows, start=2):
            try:
                q = r["quantity"]
                deep = q.startswith("mu") and q.endswith("_deep")
                pair = normalize_pair(q[2:4] if deep else q)
                rec = (r["limit"], pair, deep, float(r["L_over_B"]), float(r["B_over_d"]),
                       float(r["h_over_d"]), float(r["value"]), r.get("mu_deep_source", ""))
            except (ValueError, KeyError, InputError) as exc:
                raise TableError(f"{path} line {n}: cannot parse {r} ({exc})") from None
            if rec[0] not in LIMITS:
                raise TableError(f"{path} line {n}: limit {rec[0]!r} is not one of {LIMITS}")
            parsed.append(rec)
            LB.add(rec[3]); Bd.add(rec[4])
            if not deep:
                hd.add(rec[5])
            if pair not in pairs:
                pairs.append(pair)
        pairs.sort()
        LB, Bd, hd = sorted(LB), sorted(Bd), sorted(hd)
        k = np.full((2, len(pairs), len(LB), len(Bd), len(hd)), np.nan)
        mu = np.full((2, len(pairs), len(LB), len(Bd)), np.nan)
        src = [["" for _ in pairs] for _ in LIMITS]
        for limit, pair, deep, lb, bd, h, v, s in parsed:
            il, ip = LIMITS.index(limit), pairs.index(pair)
            ia, ib = LB.index(lb), Bd.index(bd)
            if deep:
                mu[il, ip, ia, ib] = v
                src[il][ip] = s
            else:
                k[il, ip, ia, ib, hd.index(h)] = v
        reason = [["" if np.any(np.isfinite(k[il, ip])) else
                   (HEAVE_ZERO_REASON if (limit, pair) == ("zero", "33") else "not in the paper's Fig. 10")
                   for ip, pair in enumerate(pairs)] for il, limit in enumerate(LIMITS)]
        ds = make_dataset(
            L_over_B=LB, B_over_d=Bd, h_over_d=hd, pairs=pairs, k=k, mu_deep=mu,
            panels=np.full((len(LB), len(Bd), len(hd)), PAPER_PANELS),
            panels_deep=np.full((len(LB), len(Bd)), PAPER_PANELS),
            reason=reason, mu_deep_source=src,
            source="Kan & Haraguchi 1984 Fig. 10 transcription",
            solver_settings={"method": "Kan & Haraguchi 1984", "M": 12, "N": 24,
                             "symmetry": "port/starboard", "transcribed_from": path.name},
            creation_command=creation_command,
        )
        return cls(ds)

    # ---- writing
    def save(self, path, *, csv=None) -> pathlib.Path:
        """Write the table as netCDF-4 atomically (temporary file + os.replace).

        The numbers are checked again first (a Dataset can be edited after the KTable
        was made): TableError names the first impossible cell and nothing is written.
        ``csv``: also write the CSV there (after the netCDF); the netCDF records its
        name (attribute csv_file) and the CSV the netCDF's content hash (column
        table_sha256), so :func:`load_table` sees a pair that does not belong together.
        """
        path = pathlib.Path(path)
        ds = self._ds.copy()
        _validate(ds, where=f"the table to save as {path}")
        ds.attrs["content_sha256"] = content_hash(ds)
        if csv is not None:
            ds.attrs["csv_file"] = pathlib.Path(csv).name if pathlib.Path(csv).resolve().parent == \
                path.resolve().parent else str(pathlib.Path(csv).resolve())
        _atomic_write_bytes(path, lambda tmp: ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4"))
        if csv is not None:
            self.to_csv(csv)
        return path

    def csv_rows(self):
        """Rows (dicts with CSV_COLUMNS) in the order of the paper's transcription:
        per figure; k rows with h/d outer, B/d, then L/B inner; then the mu_deep rows."""
        ds = self._ds
        keys = [(lim, p) for (lim, p) in FIGURE_OF if p in self.pairs]
        keys.sort(key=lambda key: FIGURE_OF[key])
        keys += [(lim, p) for lim in LIMITS for p in self.pairs if (lim, p) not in FIGURE_OF]
        rows = []
        for limit, pair in keys:
            if str(ds["reason"].sel(limit=limit, pair=pair).values):
                continue  # undefined or not computed: no rows
            fig, mode = FIGURE_OF.get((limit, pair), ""), pair_mode_name(pair)
            k = ds["k"].sel(limit=limit, pair=pair).values
            ke = ds["k_error"].sel(limit=limit, pair=pair).values
            mu = ds["mu_deep"].sel(limit=limit, pair=pair).values
            mue = ds["mu_deep_error"].sel(limit=limit, pair=pair).values
            msrc = str(ds["mu_deep_source"].sel(limit=limit, pair=pair).values)
            for ih, h in enumerate(self.h_over_d):
                for ib, bd in enumerate(self.B_over_d):
                    for ia, lb in enumerate(self.L_over_B):
                        rows.append(self._row(fig, mode, limit, f"k{pair}", bd, lb, _fmt(h, 2),
                                              k[ia, ib, ih], "", ke[ia, ib, ih]))
            if np.any(np.isfinite(mu)):
                for ib, bd in enumerate(self.B_over_d):
                    for ia, lb in enumerate(self.L_over_B):
                        rows.append(self._row(fig, mode, limit, f"mu{pair}_deep", bd, lb, "inf",
                                              mu[ia, ib], msrc, mue[ia, ib]))
        return rows

    @staticmethod
    def _row(fig, mode, limit, quantity, bd, lb, h_text, value, msrc, err):
        return {"figure": fig, "mode": mode, "limit": limit, "quantity": quantity,
                "B_over_d": _fmt(float(bd), 1), "L_over_B": _fmt(float(lb), 0), "h_over_d": h_text,
                "value": "nan" if not np.isfinite(value) else f"{float(value):.6g}",
                "mu_deep_source": msrc, "error": "" if not np.isfinite(err) else f"{float(err):.3g}"}

    def _csv_hash(self):
        return content_hash(self._ds)

    def to_csv(self, path=None) -> str:
        """CSV text with the paper transcription's columns plus ``error`` and
        ``table_sha256`` (the content hash of the table's netCDF, the same in every row);
        written atomically to ``path`` when given."""
        buf = io.StringIO()
        writer = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, lineterminator="\n")
        writer.writeheader()
        sha = self._csv_hash()
        writer.writerows(dict(r, table_sha256=sha) for r in self.csv_rows())
        text = buf.getvalue()
        if path is not None:
            _atomic_write_bytes(pathlib.Path(path), lambda tmp: pathlib.Path(tmp).write_text(text, encoding="utf-8"))
        return text

    # ---- interpolation
    def _column(self, limit, mode):
        limit = _check_limit(limit)
        pair = normalize_pair(mode)
        if pair not in self.pairs:
            raise InputError(f"mode = {pair!r} is not in this table; it has {list(self.pairs)}")
        key = (limit, pair)
        if key not in self._columns:
            self._columns[key] = _Column(self, limit, pair, self.h_scheme)
        return self._columns[key]

    def h_range(self, limit, mode):
        """(h_min, inf): the depth range [h/d] where k of (limit, mode) is tabulated."""
        return (self._column(limit, mode).h_min, math.inf)

    def k(self, limit, mode, L_over_B, B_over_d, h_over_d, *, extrapolate=False):
        """Shallow-water factor k_ij [-] at the given ratios (numpy broadcasting).

        ``L_over_B`` [-], ``B_over_d`` [-], ``h_over_d`` [-] (inf = deep water, k = 1).
        PCHIP in s = d/h through the table nodes and (s = 0, k = 1), bilinear in L/B
        and B/d; exact at the nodes. Outside the table an InputError names the
        parameter, the value and the range; ``extrapolate=True`` continues linearly
        instead: in L/B and B/d from the two end nodes, in h/d below the first node
        with the end slope of the cubic in s (both can be far off; no warning).
        Returns a float for scalar input, else an array of the broadcast shape.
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
        ia, ta = _linear_weights(LB, self.L_over_B, "L_over_B", extrapolate)
        ib, tb = _linear_weights(Bd, self.B_over_d, "B_over_d", extrapolate)
        xq = _x_of_h(hd, col.scheme)
        vals = _hermite(xq, col.x, col.y, col.m, extrapolate=True)  # (nq, nLB, nBd)
        q = np.arange(xq.size)
        nL, nB = self.L_over_B.size, self.B_over_d.size
        ia1 = np.minimum(ia + 1, nL - 1)
        ib1 = np.minimum(ib + 1, nB - 1)
        v00, v10 = vals[q, ia, ib], vals[q, ia1, ib]
        v01, v11 = vals[q, ia, ib1], vals[q, ia1, ib1]
        # written as a + t (b - a) with the exact end value at t = 1 so nodes are exact;
        # a corner of weight 0 is not used at all (it may be an undefined cell)
        with np.errstate(invalid="ignore"):
            a0 = np.where(ta == 1.0, v10, np.where(ta == 0.0, v00, v00 + ta * (v10 - v00)))
            a1 = np.where(ta == 1.0, v11, np.where(ta == 0.0, v01, v01 + ta * (v11 - v01)))
            a1 = np.where(tb == 0.0, a0, a1)
            out = np.where(tb == 1.0, a1, np.where(tb == 0.0, a0, a0 + tb * (a1 - a0)))
        bad = ~np.isfinite(out)
        if np.any(bad):
            q0 = int(np.flatnonzero(bad)[0])
            self._refuse_undefined(col, limit, mode, LB[q0], Bd[q0], hd[q0], ia[q0], ta[q0], ib[q0], tb[q0])
        _refuse_nonpositive(out, mode, limit, LB, Bd, hd)
        out = out.reshape(shape)
        return float(out) if scalar else out

    def _refuse_undefined(self, col, limit, mode, lb, bd, hd, ia, ta, ib, tb):
        nL, nB = self.L_over_B.size, self.B_over_d.size
        ias = [int(ia)] + ([min(int(ia) + 1, nL - 1)] if ta != 0.0 else [])
        ibs = [int(ib)] + ([min(int(ib) + 1, nB - 1)] if tb != 0.0 else [])
        near = col.cells_near(ias, ibs, float(hd)) or \
            [tuple(int(v) for v in c) for c in np.argwhere(col.undefined)][:1]
        text = "; ".join(
            f"(L/B {self.L_over_B[a]:g}, B/d {self.B_over_d[b]:g}, h/d {col.h_nodes[h]:g})"
            + (f": {col.reasons[a, b, h]}" if col.reasons is not None and col.reasons[a, b, h] else "")
            for a, b, h in near)
        raise InputError(f"k{normalize_pair(mode)} at limit {limit!r}, L/B = {lb:g}, B/d = {bd:g}, h/d = {hd:g} "
                         f"needs table cells that have no value: {text}. The table does not interpolate across "
                         f"an undefined cell; query away from it (KTable.undefined_cells lists them) or "
                         f"regenerate the table")

    def _check_positive_column(self, col, y, m, mode, limit, lb, bd):
        """InputError unless the depth interpolant of one (L/B, B/d) column stays > 0 for
        every h/d in [1, inf] (checked on 2001 points of its abscissa plus the nodes, the
        continuation below the first node included): the symbolic function cannot raise
        at run time, so a factor <= 0 is refused here, before a model is built."""
        pair = normalize_pair(mode)
        if pair[0] != pair[1]:
            return
        ends = [_x_of_h(1.0, col.scheme), _x_of_h(math.inf, col.scheme)]
        xq = np.unique(np.concatenate([np.linspace(min(ends), max(ends), 2001), col.x]))
        v = _hermite(xq, col.x, y, m, extrapolate=True)
        if np.all(v > 0.0):
            return
        q = int(np.argmin(v))
        x = float(xq[q])
        s = x if col.scheme != "pchip-u" else 1.0 - x * x
        h = math.inf if s <= 0.0 else 1.0 / s
        raise InputError(f"k{pair} at limit {limit!r}, L/B = {lb:g}, B/d = {bd:g} reaches {float(v[q]):.4g} <= 0 "
                         f"at h/d = {h:.4g} (extrapolated beyond the table); a shallow-water factor of a "
                         "diagonal added mass is > 0, and a model must not run with it: use a table that "
                         "covers this ship's L/B and B/d")

    def undefined_cells(self, limit, mode):
        """[(L_over_B, B_over_d, h_over_d, reason)] of the cells of a defined entry that
        have no value (marked in the file's cell_reason); a lookup next to one raises."""
        col = self._column(limit, mode)
        return [(float(self.L_over_B[a]), float(self.B_over_d[b]), float(col.h_nodes[h]),
                 "" if col.reasons is None else str(col.reasons[a, b, h]))
                for a, b, h in np.argwhere(col.undefined)]

    def _k_scalar(self, col, mode, limit, lb, bd, hd, extrapolate):
        """Same arithmetic as the vectorised path, in plain Python for one point."""
        for name, v in (("L_over_B", lb), ("B_over_d", bd), ("h_over_d", hd)):
            if math.isnan(v):
                raise InputError(f"{name} is NaN; expected a number")
        if hd <= 0 or (not extrapolate and hd < col.h_min):
            raise InputError(f"h_over_d = {hd:g} is outside the table range [{col.h_min:g}, inf] for "
                             f"k{normalize_pair(mode)} at limit {limit!r}; pass extrapolate=True for a linear extrapolation")
        ia, ta = _scalar_weight(lb, self._LB_list, "L_over_B", extrapolate)
        ib, tb = _scalar_weight(bd, self._Bd_list, "B_over_d", extrapolate)
        xq = _x_of_h(hd, col.scheme)
        x, y, m = col.x_list, col.y_list, col.m_list
        n = len(x)
        i = min(max(bisect.bisect_right(x, xq) - 1, 0), n - 2)
        x0, x1 = x[i], x[i + 1]
        dx = x1 - x0
        t = (xq - x0) / dx
        nL, nB = len(self._LB_list), len(self._Bd_list)
        ia1, ib1 = min(ia + 1, nL - 1), min(ib + 1, nB - 1)

        def at(a, b):
            if xq > x[-1] or xq < x[0]:  # linear continuation with the end slope
                j, jn = (n - 1, n - 2) if xq > x[-1] else (0, 1)
                slope = (y[j][a][b] - y[jn][a][b]) / (x[j] - x[jn]) if m is None else m[j][a][b]
                return y[j][a][b] + slope * (xq - x[j])
            y0, y1 = y[i][a][b], y[i + 1][a][b]
            if m is None:
                return y1 if t == 1.0 else y0 + t * (y1 - y0)
            t2 = t * t
            t3 = t2 * t
            return ((2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * dx * m[i][a][b]
                    + (-2 * t3 + 3 * t2) * y1 + (t3 - t2) * dx * m[i + 1][a][b])

        v00 = at(ia, ib)
        a0 = v00 if ta == 0.0 else (at(ia1, ib) if ta == 1.0 else v00 + ta * (at(ia1, ib) - v00))
        if tb == 0.0:
            out = a0
        else:
            v01 = at(ia, ib1)
            a1 = v01 if ta == 0.0 else (at(ia1, ib1) if ta == 1.0 else v01 + ta * (at(ia1, ib1) - v01))
            out = a1 if tb == 1.0 else a0 + tb * (a1 - a0)
        if not math.isfinite(out):
            self._refuse_undefined(col, limit, mode, lb, bd, hd, ia, ta, ib, tb)
        if out <= 0.0:
            _refuse_nonpositive(np.array([out]), mode, limit, [lb], [bd], [hd])
        return out

    def mu_deep(self, limit, mode, L_over_B, B_over_d, *, extrapolate=False):
        """Deep-water coefficient mu_ij of the d = c = 1 m ellipsoid, bilinear in L/B, B/d.

        mu11, mu22, mu33 are dimensionless; mu66 is in m^2 for this 1 m draft and scales
        with the square of the body size. Raises InputError outside the table unless
        ``extrapolate``.
        """
        limit = _check_limit(limit)
        pair = normalize_pair(mode)
        if pair not in self.pairs:
            raise InputError(f"mode = {pair!r} is not in this table; it has {list(self.pairs)}")
        LB, Bd = np.broadcast_arrays(np.asarray(L_over_B, dtype=float), np.asarray(B_over_d, dtype=float))
        shape = LB.shape
        LB, Bd = np.atleast_1d(LB).ravel(), np.atleast_1d(Bd).ravel()
        ia, ta = _linear_weights(LB, self.L_over_B, "L_over_B", extrapolate)
        ib, tb = _linear_weights(Bd, self.B_over_d, "B_over_d", extrapolate)
        mu = self._ds["mu_deep"].sel(limit=limit, pair=pair).values
        ia1 = np.minimum(ia + 1, self.L_over_B.size - 1)
        ib1 = np.minimum(ib + 1, self.B_over_d.size - 1)
        a0 = mu[ia, ib] + ta * (mu[ia1, ib] - mu[ia, ib])
        a1 = mu[ia, ib1] + ta * (mu[ia1, ib1] - mu[ia, ib1])
        out = (a0 + tb * (a1 - a0)).reshape(shape)
        return float(out) if out.ndim == 0 else out

    def casadi_function(self, limit, modes=("11", "22", "66"), L_over_B=None, B_over_d=None, *,
                        extrapolate=False, of="h_over_d"):
        """casadi.Function ``k_of_h_over_d``: h_over_d [-] -> column of k for ``modes``
        (``of="d_over_h"``: ``k_of_d_over_h``, taking s = d/h [-] itself, 0 = deep water:
        the coordinate of the maneuver model, no 1/x on the way).

        L/B and B/d [-] are fixed here (bilinear weights of the table columns). The
        depth interpolant is the same piecewise cubic Hermite in s = d/h as
        :meth:`k` (identical to rounding), written with if_else so it works with SX
        and MX symbols and has exact derivatives; h_over_d = inf gives s = 0, k = 1.
        Below the table's first node (h/d < h_min) it continues linearly in s with
        the end slope (a symbolic function cannot raise): callers that must stay in
        range should bound h/d themselves.
        """
        import casadi

        if L_over_B is None or B_over_d is None:
            raise InputError("casadi_function needs L_over_B and B_over_d (the ship's ratios)")
        LB = np.atleast_1d(float(L_over_B))
        Bd = np.atleast_1d(float(B_over_d))
        ia, ta = _linear_weights(LB, self.L_over_B, "L_over_B", extrapolate)
        ib, tb = _linear_weights(Bd, self.B_over_d, "B_over_d", extrapolate)
        ia, ta, ib, tb = int(ia[0]), float(ta[0]), int(ib[0]), float(tb[0])
        ia1 = min(ia + 1, self.L_over_B.size - 1)
        ib1 = min(ib + 1, self.B_over_d.size - 1)
        # a list, not a dict literal: on a single-node axis corners coincide and a dict
        # literal would keep only the last (zero) weight; _merge sums them
        weights = [((ia, ib), (1 - ta) * (1 - tb)), ((ia1, ib), ta * (1 - tb)),
                   ((ia, ib1), (1 - ta) * tb), ((ia1, ib1), ta * tb)]
        if of not in ("h_over_d", "d_over_h"):
            raise InputError(f"of = {of!r} is not valid; expected 'h_over_d' or 'd_over_h'")
        h = casadi.SX.sym(of)
        x_of = _x_of_h if of == "h_over_d" else _x_of_s
        outs = []
        used = {key: w for key, w in _merge(weights).items() if w != 0.0}
        for mode in modes:
            col = self._column(limit, mode)
            y = sum(w * col.y[:, i, j] for (i, j), w in used.items())
            m = None if col.m is None else sum(w * col.m[:, i, j] for (i, j), w in used.items())
            if not (np.all(np.isfinite(y)) and (m is None or np.all(np.isfinite(m)))):
                near = [(a, b, hh) for a, b in used for hh in range(col.h_nodes.size) if col.undefined[a, b, hh]]
                text = "; ".join(f"(L/B {self.L_over_B[a]:g}, B/d {self.B_over_d[b]:g}, h/d {col.h_nodes[hh]:g})"
                                 for a, b, hh in near)
                raise InputError(f"k{normalize_pair(mode)} at limit {limit!r}, L/B = {float(L_over_B):g}, "
                                 f"B/d = {float(B_over_d):g}: the depth interpolant needs every depth node, "
                                 f"and these cells have no value: {text}; use a table without undefined "
                                 f"cells for this ship")
            self._check_positive_column(col, y, m, mode, limit, float(L_over_B), float(B_over_d))
            outs.append(_casadi_hermite(casadi, x_of(h, col.scheme), col.x, y, m))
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


def _merge(weights):
    """Sum the bilinear weights of coinciding corners (single-node axes)."""
    out = {}
    for key, w in weights:
        out[key] = out.get(key, 0.0) + w
    return out


def _casadi_hermite(casadi, xs, x, y, m):
    """Symbolic piecewise cubic Hermite (linear if m is None) in xs, linear beyond the ends."""
    n = x.size
    if m is None:
        m = np.empty(n)
        m[:-1] = np.diff(y) / np.diff(x)
        m[-1] = m[-2]
        pieces = [float(y[i]) + (float(y[i + 1]) - float(y[i])) * (xs - float(x[i])) / float(x[i + 1] - x[i])
                  for i in range(n - 1)]
        lo_slope, hi_slope = m[0], m[-1]
    else:
        pieces = []
        for i in range(n - 1):
            dx = float(x[i + 1] - x[i])
            t = (xs - float(x[i])) / dx
            t2, t3 = t * t, t * t * t
            pieces.append((2 * t3 - 3 * t2 + 1) * float(y[i]) + (t3 - 2 * t2 + t) * dx * float(m[i])
                          + (-2 * t3 + 3 * t2) * float(y[i + 1]) + (t3 - t2) * dx * float(m[i + 1]))
        lo_slope, hi_slope = m[0], m[-1]
    expr = float(y[-1]) + float(hi_slope) * (xs - float(x[-1]))  # beyond the last node
    for i in range(n - 2, -1, -1):
        expr = casadi.if_else(xs < float(x[i + 1]), pieces[i], expr)
    lo = float(y[0]) + float(lo_slope) * (xs - float(x[0]))
    return casadi.if_else(xs < float(x[0]), lo, expr)


# ------------------------------------------------------------- leave-one-out study
def leave_one_out_h(table: KTable, h_scheme: str):
    """Leave-one-out errors of the depth interpolation: for each interior h/d node (and
    the last one, predicted from deep water), drop it, interpolate with ``h_scheme`` and
    compare with the dropped value. Returns a list of dicts (limit, pair, h_over_d,
    max_abs, max_rel over all L/B, B/d). The first node (keel contact) is not
    predictable by interpolation and is skipped."""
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
    """Leave-one-out errors of the linear interpolation along ``axis`` ("L_over_B" or
    "B_over_d"): each interior node predicted from its neighbours at every h/d node.
    Returns a list of dicts (limit, pair, node, max_abs, max_rel)."""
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
