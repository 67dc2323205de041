"""Squat (sinkage and trim) and the dynamic under-keel clearance of a ship under way.

The ship file's ``[squat]`` section holds the coefficients of the low-speed (double-body)
squat computed by ``shallowmass squat`` on the hull (docs/squat.md), in the form of Tuck
(1966):

    s     = C_s      (V/L²) F_h²/√(1 − F_h²)       sinkage at midship [m], down
    θ     = C_θ      (V/L³) F_h²/√(1 − F_h²)       trim [rad], bow down
    s_bow = s + θ L/2,  s_stern = s − θ L/2          [m], down
    UKC   = h − d − max(s_bow, s_stern)              [m]  (keel flat at the draught d)

with F_h = U/√(g h), U the ship's speed [m/s], h the water depth [m], V the displaced
volume [m³]. C_s, C_θ are read at h/d, linear in d/h between the file's nodes and held at
the end values outside them (Tuck's slender-body theory makes them depth-independent; the
computed KVLCC2 values vary by ±4 % over h/d 1.2-2, +8 % at 3). Assumptions: subcritical
speed (F_h < 1; at F_h ≥ 1 no squat is defined and the ship counts as grounded), no wave
making beyond Tuck's factor, steady flow (the squat follows the speed instantly), and the
squat of straight motion also in a turn (drift and yaw add to it in reality).

Pure functions: :func:`coefficients` (numpy), :func:`squat` (numpy, vectorised),
:func:`squat_casadi` (symbolic, for one CasADi step). A ship without ``[squat]`` data has
no squat (s = θ = 0): the clearance is the static one.
"""
from __future__ import annotations

import math

import numpy as np

from shallowmass.errors import InputError, check_range

G = 9.80665  # [m/s²], as shallowmass.squat
FH2_MAX = 0.999  # the symbolic form evaluates Tuck's factor at min(F_h², FH2_MAX)


def has_squat(ship) -> bool:
    """True when the ship carries squat coefficients (its file's ``[squat]`` or a hull table's).

    Parameters
    ----------
    ship : maneuver.params.Ship
        The ship.

    Returns
    -------
    bool
    """
    return ship.squat_C_s is not None


def coefficients(ship, h_over_d):
    """The squat coefficients C_s, C_θ at a depth ratio.

    Linear in d/h between the ship's nodes, held at the end values outside them.

    Parameters
    ----------
    ship : maneuver.params.Ship
        The ship.
    h_over_d : float or array_like
        Water depth over draught h/d [-]; inf allowed (the deepest node's values).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        C_s [-] and C_θ [-] of the broadcast shape (zeros for a ship without squat data).
    """
    if not has_squat(ship):
        z = np.zeros_like(np.asarray(h_over_d, dtype=float))
        return z, z
    s = np.where(np.isinf(h_over_d), 0.0, 1.0 / np.asarray(h_over_d, dtype=float))
    nodes = 1.0 / np.asarray(ship.squat_h_over_d, dtype=float)[::-1]  # increasing d/h
    cs = np.interp(s, nodes, np.asarray(ship.squat_C_s, dtype=float)[::-1])
    ct = np.interp(s, nodes, np.asarray(ship.squat_C_theta, dtype=float)[::-1])
    return cs, ct


def squat(ship, speed, h_over_d) -> dict:
    """Squat and dynamic under-keel clearance along a run.

    Parameters
    ----------
    ship : maneuver.params.Ship
        The ship (d, L [m], volume [m³], squat coefficients).
    speed : array_like
        Speed U [m/s] at each sample, finite and ≥ 0.
    h_over_d : float or array_like
        Water depth over draught h/d [-], > 1 or inf, scalar or per sample.

    Returns
    -------
    dict
        Arrays of the speed's shape: Fh [-] (depth Froude number), sinkage_m [m],
        trim_rad [rad] (bow down > 0), bow_sinkage_m, stern_sinkage_m [m], ukc_m [m]
        (inf in deep water), static_ukc_m [m], grounded (bool: UKC ≤ 0 or F_h ≥ 1; the
        lengths are NaN where F_h ≥ 1).

    Raises
    ------
    InputError
        A negative or non-finite speed, or an h/d ≤ 1 or NaN.
    """
    U = np.asarray(speed, dtype=float)
    hd = np.broadcast_to(np.asarray(h_over_d, dtype=float), U.shape)
    if np.any(~np.isfinite(U)) or np.any(U < 0):
        raise InputError("speed must be finite and >= 0 [m/s] at every sample")
    if np.any(np.isnan(hd)) or np.any(hd <= 1.0):
        raise InputError("h_over_d must be > 1 (or inf) at every sample")
    return _squat(ship, U, hd)


def _squat(ship, U, hd) -> dict:
    """:func:`squat` for checked arrays U [m/s] and h/d [-] of one shape."""
    d, L = ship.d, ship.L
    h = hd * d
    deep = np.isinf(hd)
    with np.errstate(invalid="ignore", divide="ignore"):
        fh2 = np.where(deep, 0.0, U * U / (G * np.where(deep, 1.0, h)))
        sub = fh2 < 1.0
        scale = np.where(sub, (ship.volume / L**2) * fh2 / np.sqrt(np.where(sub, 1.0 - fh2, 1.0)), np.nan)
    cs, ct = coefficients(ship, hd)
    s = cs * scale
    th = ct * scale / L
    bow, stern = s + 0.5 * L * th, s - 0.5 * L * th
    static = np.where(deep, np.inf, h - d)
    ukc = static - np.maximum(bow, stern)
    grounded = (~sub) | (ukc <= 0.0)
    return {"Fh": np.sqrt(fh2), "sinkage_m": s, "trim_rad": th, "bow_sinkage_m": bow,
            "stern_sinkage_m": stern, "ukc_m": ukc, "static_ukc_m": static, "grounded": grounded}


def squat_casadi(ship, U, h_over_d):
    """Symbolic squat for one CasADi step at a finite depth.

    C_s, C_θ linear in d/h between the nodes (held outside), Tuck's factor at
    min(F_h², FH2_MAX); a ship without squat data gives zeros.

    Parameters
    ----------
    ship : maneuver.params.Ship
        The ship.
    U : casadi.SX
        Speed [m/s].
    h_over_d : float or casadi.SX
        Water depth over draught h/d [-], finite, > 1.

    Returns
    -------
    tuple of casadi.SX
        (sinkage [m], trim [rad], bow sinkage [m], stern sinkage [m]).
    """
    import casadi as ca

    if not has_squat(ship):
        z = ca.SX(0.0)
        return z, z, z, z
    d, L = ship.d, ship.L
    s_dh = 1.0 / h_over_d
    nodes = [1.0 / h for h in ship.squat_h_over_d][::-1]

    def interp(values):
        vals = list(values)[::-1]
        if len(nodes) == 1:
            return ca.SX(vals[0])
        out = ca.SX(vals[0])
        for i in range(len(nodes) - 1):
            w = ca.fmin(ca.fmax((s_dh - nodes[i]) / (nodes[i + 1] - nodes[i]), 0.0), 1.0)
            out = out + w * (vals[i + 1] - vals[i])
        return out

    cs, ct = interp(ship.squat_C_s), interp(ship.squat_C_theta)
    fh2 = ca.fmin(U * U / (G * h_over_d * d), FH2_MAX)
    scale = (ship.volume / L**2) * fh2 / ca.sqrt(1.0 - fh2)
    s = cs * scale
    th = ct * scale / L
    return s, th, s + 0.5 * L * th, s - 0.5 * L * th


def run_summary(ship, speed, h_over_d) -> dict:
    """Largest squat and smallest dynamic under-keel clearance along a run.

    Parameters
    ----------
    ship : maneuver.params.Ship
        The ship.
    speed : array_like
        Speed along the run [m/s].
    h_over_d : float
        Water depth over draught h/d [-], > 1 or inf.

    Returns
    -------
    dict
        max_sinkage_m [m], max_trim_rad [rad], max_bow_sinkage_m, max_stern_sinkage_m [m],
        min_ukc_m [m], min_ukc_over_d [-], squat_grounded (bool); NaN sinkage and inf UKC
        in deep water, NaN sinkage (static UKC) for a ship without squat data.

    Raises
    ------
    InputError
        h/d ≤ 1 or NaN, or a negative or non-finite speed.
    """
    return _run_summary(ship, speed, check_range("h_over_d", h_over_d, 1.0, None, lo_open=True, allow_inf=True))


def _run_summary(ship, speed, h_over_d: float) -> dict:
    """:func:`run_summary` at an h/d [-] checked by the caller's entry point (> 1 or inf)."""
    if math.isinf(h_over_d):
        return {"max_sinkage_m": math.nan, "max_trim_rad": math.nan, "max_bow_sinkage_m": math.nan,
                "max_stern_sinkage_m": math.nan, "min_ukc_m": math.inf, "min_ukc_over_d": math.inf,
                "squat_grounded": False}
    U = np.asarray(speed, dtype=float)
    if np.any(~np.isfinite(U)) or np.any(U < 0):
        raise InputError("speed must be finite and >= 0 [m/s] at every sample")
    r = _squat(ship, U, np.full(U.shape, h_over_d))
    nan = not has_squat(ship)
    return {
        "max_sinkage_m": math.nan if nan else float(np.nanmax(r["sinkage_m"])),
        "max_trim_rad": math.nan if nan else float(np.nanmax(r["trim_rad"])),
        "max_bow_sinkage_m": math.nan if nan else float(np.nanmax(r["bow_sinkage_m"])),
        "max_stern_sinkage_m": math.nan if nan else float(np.nanmax(r["stern_sinkage_m"])),
        "min_ukc_m": float(np.nanmin(r["ukc_m"])),
        "min_ukc_over_d": float(np.nanmin(r["ukc_m"])) / ship.d,
        "squat_grounded": bool(np.any(r["grounded"])),
    }
