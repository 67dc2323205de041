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
    """True when the ship file carries squat coefficients."""
    return ship.squat_C_s is not None


def coefficients(ship, h_over_d):
    """(C_s, C_θ) [-] at h/d [-] (array-like; inf allowed: the deepest node's values)."""
    if not has_squat(ship):
        z = np.zeros_like(np.asarray(h_over_d, dtype=float))
        return z, z
    s = np.where(np.isinf(h_over_d), 0.0, 1.0 / np.asarray(h_over_d, dtype=float))
    nodes = 1.0 / np.asarray(ship.squat_h_over_d, dtype=float)[::-1]  # increasing d/h
    cs = np.interp(s, nodes, np.asarray(ship.squat_C_s, dtype=float)[::-1])
    ct = np.interp(s, nodes, np.asarray(ship.squat_C_theta, dtype=float)[::-1])
    return cs, ct


def squat(ship, speed, h_over_d) -> dict:
    """Squat along a run: speed [m/s] (array, ≥ 0), h/d [-] (scalar or array, > 1 or inf).

    Returns a dict of arrays: Fh [-], sinkage_m, trim_rad, bow_sinkage_m, stern_sinkage_m,
    ukc_m (dynamic under-keel clearance [m]; inf in deep water), static_ukc_m, grounded
    (bool: UKC ≤ 0 or F_h ≥ 1; the lengths are NaN where F_h ≥ 1).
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
    """Symbolic (sinkage s [m], trim θ [rad], bow and stern sinkage [m]) for speed U [m/s]
    and a finite h/d [-] (casadi SX): C_s, C_θ linear in d/h between the nodes (held
    outside), Tuck's factor at min(F_h², FH2_MAX). A ship without squat data gives zeros."""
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
    """Largest sinkage, trim and bow/stern sinkage and the smallest dynamic UKC along a run
    (speed [m/s] array) at h/d [-]: max_sinkage_m, max_trim_rad, max_bow_sinkage_m,
    max_stern_sinkage_m, min_ukc_m, min_ukc_over_d, squat_grounded; NaN (UKC: inf) in deep
    water or for a ship without squat data (no squat then: NaN sinkage, static UKC)."""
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
