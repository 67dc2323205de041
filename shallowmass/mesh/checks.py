"""Checks that a wetted-hull mesh is usable by the solver, and symmetry detection.

:func:`check_mesh` raises :class:`shallowmass.errors.MeshError` naming the first
problem found (in the order: bad numbers/indices, degenerate panels, panels above the
free surface, body below the bottom, symmetry part, open surface, orientation,
inverted normals) and warns with :class:`shallowmass.errors.AccuracyWarning` when the
panels near the keel are too coarse for the keel–bottom gap.

:func:`detect_symmetry` finds port/starboard (y = 0) and fore/aft (x = 0) mirror
symmetry of a complete mesh and returns the reduced mesh.
"""
from __future__ import annotations

import math
import warnings

import numpy as np

from ..errors import AccuracyWarning, MeshError, check_range
from .geometry import edge_use, enclosed_volume
from .mesh import Mesh

#: Default largest ratio (panel diameter) / (distance from the panel to the bottom) for
#: panels near the keel. The bottom image of a panel lies 2·gap away; panels larger
#: than the gap see their image as a near-field source (see docs/method notes).
KEEL_RATIO = 1.0


def length_scale(mesh: Mesh) -> float:
    """Largest extent of the stored vertices along x, y or z.

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    float
        Extent [m]; 1 for an empty or point mesh.
    """
    v = mesh.vertices
    if len(v) == 0:
        return 1.0
    ext = float(np.max(np.ptp(v, axis=0)))
    return ext if ext > 0 and math.isfinite(ext) else 1.0


def _default_tol(mesh, tol):
    return 1e-9 * length_scale(mesh) if tol is None else check_range("tol", tol, 0.0)


def _fmt_idx(idx, limit=5):
    idx = list(map(int, idx))
    s = ", ".join(map(str, idx[:limit]))
    return s + (f", ... ({len(idx)} in all)" if len(idx) > limit else "")


def check_mesh(mesh: Mesh, *, h: float | None = None, tol: float | None = None,
               keel_ratio: float = KEEL_RATIO) -> Mesh:
    """Raise MeshError if ``mesh`` cannot be used by the solver; return it otherwise.

    Open edges are allowed only on the waterline z = 0 and on the planes y = 0 / x = 0
    declared in ``mesh.symmetry``.

    Parameters
    ----------
    mesh : Mesh
        The wetted surface, solver frame (z down), normals into the fluid.
    h : float, optional
        Water depth [m] (None or inf: deep water, no bottom checks).
    tol : float, optional
        Geometric tolerance [m] (default 1e-9 × the mesh extent): how far a vertex may
        lie above z = 0 or off a symmetry plane.
    keel_ratio : float
        Warn when a panel's diameter exceeds keel_ratio × its distance to the bottom
        (h − its deepest z) [-], > 0.

    Returns
    -------
    Mesh
        ``mesh`` itself.

    Raises
    ------
    MeshError
        Naming the defect: not a Mesh, no panels, NaN/inf vertices, indices out of
        range, zero-area panels, panels above z = 0, a body below the bottom, panels on
        the wrong side of a declared symmetry plane, an open, non-manifold or
        inconsistently oriented surface, or normals into the body.
    InputError
        For a bad ``h``, ``tol`` or ``keel_ratio``.

    Warns
    -----
    AccuracyWarning
        When the panels near the keel are too coarse for the keel–bottom gap (the
        message gives the resolution that would do).
    """
    if not isinstance(mesh, Mesh):
        raise MeshError(f"mesh must be a shallowmass.mesh.Mesh, got {type(mesh).__name__}")
    keel_ratio = check_range("keel_ratio", keel_ratio, 0.0, lo_open=True)
    v, f = mesh.vertices, mesh.faces
    if len(f) == 0:
        raise MeshError(f"mesh {mesh.name!r} has no panels")
    bad = np.flatnonzero(~np.isfinite(v).all(axis=1))
    if len(bad):
        raise MeshError(f"mesh {mesh.name!r}: vertices with NaN or inf coordinates at indices {_fmt_idx(bad)}")
    bad = np.flatnonzero(((f < 0) | (f >= len(v))).any(axis=1))
    if len(bad):
        raise MeshError(f"mesh {mesh.name!r}: panels {_fmt_idx(bad)} have vertex indices outside "
                        f"the valid range [0, {len(v) - 1}]")
    tol = _default_tol(mesh, tol)
    scale = length_scale(mesh)
    # Zero area relative to the mesh size (round-off level), not an absolute number.
    bad = np.flatnonzero(~(mesh.areas > 1e-12 * scale * scale))
    if len(bad):
        raise MeshError(f"mesh {mesh.name!r}: degenerate panels (zero area) {_fmt_idx(bad)}")
    zmin = float(v[np.unique(f)][:, 2].min())
    if zmin < -tol:
        above = np.flatnonzero((v[f][:, :, 2] < -tol).any(axis=1))
        raise MeshError(
            f"mesh {mesh.name!r}: {len(above)} panels reach above the free surface (z down: "
            f"min z = {zmin:.6g} m < 0), e.g. panels {_fmt_idx(above)}; keep only the wetted part "
            f"(shallowmass.mesh.io.clip_to_wetted) or check that the file's z axis points up"
        )
    d = mesh.draft
    if h is not None:
        h = check_range("h", h, 0.0, lo_open=True, allow_inf=True)
        if math.isfinite(h) and d > h + tol:
            raise MeshError(
                f"mesh {mesh.name!r}: the body reaches below the sea bottom: draft d = {d:.6g} m "
                f"> depth h = {h:.6g} m (h/d = {h / d:.4g} < 1)"
            )
    _check_symmetry_part(mesh, tol)
    _check_closed_and_oriented(mesh, tol)
    vol = enclosed_volume(mesh)
    if not vol > 0:
        raise MeshError(
            f"mesh {mesh.name!r}: normals point into the body (enclosed volume {vol:.6g} m^3 <= 0); "
            f"reverse the vertex order of every panel (faces[:, ::-1])"
        )
    if h is not None and math.isfinite(h):
        _warn_keel_gap(mesh, h, keel_ratio)
    return mesh


def _check_symmetry_part(mesh, tol):
    c = mesh.centroids
    for plane, k in (("y", 1), ("x", 0)):
        if plane in mesh.symmetry:
            bad = np.flatnonzero((mesh.vertices[mesh.faces][:, :, k] < -tol).any(axis=1))
            if len(bad):
                raise MeshError(
                    f"mesh {mesh.name!r} declares symmetry {plane!r} but panels {_fmt_idx(bad)} reach "
                    f"{plane} < 0 (min centroid {plane} = {c[bad, k].min():.6g} m); store only {plane} >= 0"
                )


def _check_closed_and_oriented(mesh, tol):
    edges, count, net = edge_use(mesh)
    v = mesh.vertices
    multi = edges[count > 2]
    if len(multi):
        p = v[multi[0]]
        raise MeshError(f"mesh {mesh.name!r}: {len(multi)} edges are shared by more than two panels "
                        f"(non-manifold), e.g. the edge {p[0].tolist()} – {p[1].tolist()}")
    # An interior edge of a consistently oriented surface is traversed once each way.
    flipped = edges[(count == 2) & (net != 0)]
    if len(flipped):
        p = v[flipped[0]]
        raise MeshError(
            f"mesh {mesh.name!r}: inconsistent orientation: {len(flipped)} interior edges are traversed in "
            f"the same direction by both their panels, e.g. the edge {p[0].tolist()} – {p[1].tolist()}"
        )
    open_ = edges[count == 1]
    if len(open_):
        pe = v[open_]  # (k, 2, 3)
        allowed = np.all(np.abs(pe[:, :, 2]) <= tol, axis=1)  # waterline
        if "y" in mesh.symmetry:
            allowed |= np.all(np.abs(pe[:, :, 1]) <= tol, axis=1)
        if "x" in mesh.symmetry:
            allowed |= np.all(np.abs(pe[:, :, 0]) <= tol, axis=1)
        bad = open_[~allowed]
        if len(bad):
            p = v[bad[0]]
            planes = "the waterline z = 0" + "".join(
                f" or the symmetry plane {s} = 0" for s in mesh.symmetry)
            raise MeshError(
                f"mesh {mesh.name!r}: open surface: {len(bad)} edges belong to one panel only and do not lie on "
                f"{planes}, e.g. the edge {p[0].tolist()} – {p[1].tolist()} (a hole or unmerged vertices)"
            )


def keel_gap_ratio(mesh: Mesh, h: float) -> tuple[float, int]:
    """Worst ratio (panel diameter) / (h − deepest z of the panel) and its panel index.

    Parameters
    ----------
    mesh : Mesh
    h : float
        Water depth [m], finite.

    Returns
    -------
    ratio : float
        The largest ratio [-]; inf when a panel touches the bottom (h/d = 1).
    index : int
        The panel where it occurs.
    """
    zmax = mesh.vertices[mesh.faces][:, :, 2].max(axis=1)
    gap = h - zmax
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(gap > 0, mesh.diameters / np.where(gap > 0, gap, 1.0), np.inf)
    i = int(np.argmax(r))
    return float(r[i]), i


def _warn_keel_gap(mesh, h, keel_ratio):
    ratio, i = keel_gap_ratio(mesh, h)
    if ratio <= keel_ratio:
        return
    d = mesh.draft
    size = float(mesh.diameters[i])
    zi = float(mesh.vertices[mesh.faces[i]][:, 2].max())
    if not math.isfinite(ratio):
        msg = (f"mesh {mesh.name!r}: the keel touches the sea bottom (h = d = {h:.6g} m): no panel size "
               f"resolves a zero gap; only surge, sway and yaw are meaningful and they converge slowly "
               f"(use a fine resolution and refine_keel, and a convergence check)")
    else:
        factor = ratio / keel_ratio
        msg = (
            f"mesh {mesh.name!r}: panels near the keel are too coarse for the keel–bottom gap: panel {i} has "
            f"size {size:.4g} m at {h - zi:.4g} m from the bottom (h − d = {h - d:.4g} m), ratio "
            f"{ratio:.3g} > threshold {keel_ratio:g}; the near-bottom panels must shrink by ×{factor:.3g}. "
            f"For an ellipsoid_mesh the keel panel size scales as 1/N: use resolution N ≥ {factor:.3g} × the "
            f"current N (panels × {factor * factor:.3g}) or refine_keel=0.5 (clusters α toward the keel at "
            f"equal panel count); shallowmass.mesh.bodies.keel_resolution(a, b, c, h) gives the N"
        )
    warnings.warn(msg, AccuracyWarning, stacklevel=3)


# ---- symmetry detection ----------------------------------------------------------------
def _mirror_matches(mesh, k, tol, match="panels"):
    """True if the mesh is its own mirror image in the plane x_k = 0 within tol [m].

    match "panels": every panel has a mirror panel (centroid, area, mirrored normal).
    match "vertices": every used vertex has a mirror vertex (the triangulation of the
    two halves may differ, e.g. quads split along different diagonals).
    """
    from scipy.spatial import cKDTree  # here, not at the top: CLI start-up

    if match == "vertices":
        p = mesh.vertices[np.unique(mesh.faces)]
        pm = p.copy()
        pm[:, k] *= -1
        dist, _ = cKDTree(p).query(pm, distance_upper_bound=10 * tol + 1e-300)
        return bool(np.all(np.isfinite(dist)))
    c, n, a = mesh.centroids, mesh.normals, mesh.areas
    cm = c.copy()
    cm[:, k] *= -1
    nm = n.copy()
    nm[:, k] *= -1
    dist, j = cKDTree(c).query(cm, distance_upper_bound=10 * tol + 1e-300)
    if not np.all(np.isfinite(dist)):
        return False
    scale = length_scale(mesh)
    return bool(np.all(np.abs(a[j] - a) <= 10 * tol * scale) and np.all(np.abs(n[j] - nm) < 1e-6))


def detect_symmetry(mesh: Mesh, *, planes=("y", "x"), tol: float | None = None, match: str = "panels") -> Mesh:
    """The mesh reduced by every mirror symmetry it has among ``planes``.

    A plane is used only if the panel set is its own image (centroids, areas, normals)
    and no panel crosses the plane; the panels with y ≥ 0 (x ≥ 0) are kept, vertices
    within tol of the plane are snapped onto it, and ``symmetry`` records the plane.
    Planes already in ``mesh.symmetry`` are kept.

    Parameters
    ----------
    mesh : Mesh
    planes : tuple of str
        Candidates, "y" (port/starboard, the plane y = 0) and/or "x" (fore/aft, the
        plane x = 0 — only about x = 0 of the solver frame, so move the origin to
        midship first).
    tol : float, optional
        Distance [m] within which mirrored panel centroids must coincide (default
        1e-6 × the mesh extent), > 0.
    match : {"panels", "vertices"}
        "panels": the panels themselves must be mirror images, so the reduced mesh
        completes exactly the given one; "vertices": only the vertex set must be
        symmetric, and the reduced mesh completes a body with the same vertices whose
        other half is triangulated as the mirror of the kept half (a change at the
        level of the discretisation error, for meshes whose quads were split along
        non-mirrored diagonals).

    Returns
    -------
    Mesh
        The reduced mesh, or ``mesh`` itself if no plane is found.

    Raises
    ------
    MeshError
        For an unknown ``match`` or plane.
    InputError
        For a bad ``tol``.
    """
    tol = 1e-6 * length_scale(mesh) if tol is None else check_range("tol", tol, 0.0, lo_open=True)
    if match not in ("panels", "vertices"):
        raise MeshError(f"match = {match!r} is not valid; expected 'panels' or 'vertices'")
    for p in planes:
        if p not in ("y", "x"):
            raise MeshError(f"planes entry {p!r} is not valid; expected 'y' or 'x'")
    out = mesh
    for plane in ("y", "x"):
        if plane not in planes or plane in out.symmetry:
            continue
        k = {"y": 1, "x": 0}[plane]
        if out.symmetry:  # compare on the complete body of the planes found so far
            probe = out.full()
        else:
            probe = out
        if not _mirror_matches(probe, k, tol, match):
            continue
        coord = out.vertices[out.faces][:, :, k]
        crossing = (coord.max(axis=1) > tol) & (coord.min(axis=1) < -tol)
        if np.any(crossing):
            continue  # a panel straddles the plane: the half cannot be taken without cutting
        keep = coord.min(axis=1) >= -tol
        v = out.vertices.copy()
        v[np.abs(v[:, k]) <= tol, k] = 0.0
        faces = out.faces[keep]
        used = np.unique(faces)
        remap = np.full(len(v), -1, dtype=np.int64)
        remap[used] = np.arange(len(used))
        out = Mesh(vertices=v[used], faces=remap[faces], symmetry=out.symmetry + (plane,), name=out.name)
    return out
