"""Squat: sinkage and trim of a hull moving steadily in shallow water, from the K = 0 solver.

At K = 0 the free surface is a rigid wall, so the steady flow past a hull moving ahead at
speed U in water of depth h is, in the ship frame, the onset flow −U x̂ plus U ∇φ₁, with
φ₁ the surge potential per unit velocity that :func:`shallowmass.bem.solve` computes
(surge has no net flux, so φ₁ exists in finite depth: the double-body flow between the
rigid lid and the sea bottom). From it:

1. **Surface velocity** (:func:`surface_velocity`): the relative velocity on the hull is
   tangential, v/U = ∇_s φ₁ − (x̂ − n_x n). The surface gradient ∇_s φ₁ of the panel
   potentials is taken on the *double body* (the stored panels, their mirror images with
   the parities of surge, and the image in the lid z = 0, across which the K = 0 flow is
   smooth): (i) a value at every mesh vertex from a linear least-squares fit, in the
   tangent plane, of the centroid values of the panels around it (the vertex's dual
   cell, which surrounds it in every direction however stretched the panels are);
   (ii) on each flat panel the Green–Gauss gradient of those corner values,
   ∇_s φ = (1/A) Σ_edges ½(φ_a + φ_b)(e × n), exact for a linear φ. The scheme is second
   order on smooth meshes (sphere and stretched ellipsoid: tests/test_squat.py,
   docs/squat.md). Plain least-squares fits of a gradient to nearest-centroid stencils
   are not used: on stretched panels the nearest centroids lie along one grid line and
   the fit is ill-conditioned.
2. **Pressure** of the steady double-body flow (Bernoulli, ship frame):
   p − p∞ = ½ρU²(1 − |v/U|²), constant per panel.
3. **Vertical force and pitch moment** (solver frame: x forward, z down, origin on the
   lid): F_z = −∫ p n_z dS [N] (positive down), M_y = −∫ p (z n_x − x n_z) dS [N m]
   (positive bow up), n out of the hull into the fluid.
4. **Sinkage and trim** from the hydrostatics of the same mesh
   (:func:`hydrostatics`: waterplane area A_w, its first and second moments about
   x = 0, longitudinal metacentric radius BM_L): with ζ the sinkage at x = 0 (down) and
   ϑ the rotation about y (bow up), the vertical displacement of the hull at x is
   s(x) = ζ − x ϑ and equilibrium is

       ρg [A_w, −S_w; −S_w, I_w + ∇(KB − KG)] [ζ; ϑ] = [F_z; M_y],

   S_w = ∫ x dA, I_w = ∫ x² dA (waterplane). Without KG the ∇(KB − KG) term (BG ≪ BM_L:
   about 2 % of I_w for a tanker) is left out, i.e. GM_L = BM_L.
5. **Finite Froude number**: the double-body result is the limit F_h = U/√(gh) → 0;
   Tuck's (1966) shallow-water theory multiplies it by 1/√(1 − F_h²) (the outer flow
   obeys (1 − F_h²)φ_xx + φ_yy = 0). Assumptions: subcritical speed (F_h < 1; above
   FH_WARN = 0.7 the linear theory loses accuracy, a warning says so), laterally
   unrestricted water of constant depth, no wave making beyond that factor, no
   propeller, no viscous effects.

Results: sinkage at midship (positive down), trim (positive bow down), bow and stern
sinkage, the dynamic under-keel clearance and the coefficients C_s, C_θ of

    s = C_s (∇/L²) F_h²/√(1 − F_h²),   trim = C_θ (∇/L³) F_h²/√(1 − F_h²)  [rad],

L the length of the wetted hull (x_fore − x_aft), midship at its middle, so that
bow sinkage = (C_s + C_θ/2)(∇/L²) F_h²/√(1 − F_h²). Frames and signs:
docs/conventions.md; method and measured accuracy: docs/squat.md.
"""
from __future__ import annotations

import dataclasses
import math
import time
import warnings

import numpy as np

from .errors import AccuracyWarning, InputError, check_range

#: Standard gravity [m/s²].
G = 9.80665
#: Above this depth Froude number the linear shallow-water theory (Tuck 1966) loses
#: accuracy (trans-critical effects grow as F_h → 1); squat() warns.
FH_WARN = 0.7
#: Parity of the surge potential under the mirrors y → −y and x → −x (and the K = 0 lid).
_SURGE_PARITY = {"y": 1.0, "x": -1.0, "z": 1.0}
_AXIS = {"x": 0, "y": 1, "z": 2}


# ------------------------------------------------------------------------- double body
def _double_body(mesh, phi, parity=_SURGE_PARITY):
    """The double body: the stored panels first, then their images in the mesh's mirror
    planes and in the lid z = 0, with the potential's parities; flat-panel geometry
    (corners projected, normals, centroids, areas) mirrored with them. The stored mesh
    is welded first (a mesh read from a file may repeat seam vertices), then only the
    vertices on the mirror planes can coincide with an image and are welded.
    Returns (faces, phi, corners, normals, centroids, areas, vertices)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    from .bem.images import flat_panels
    from .mesh.geometry import merge_close_vertices

    v = np.asarray(mesh.vertices, float)
    tol = 1e-9 * float(np.max(np.ptp(v, axis=0)))
    v, f = merge_close_vertices(v, np.asarray(mesh.faces), tol)
    corners, normals, cents, areas, _ = flat_panels(mesh)
    part = [f, np.asarray(phi, float), corners, normals, cents, areas, v]
    planes = tuple(mesh.symmetry) + ("z",)
    for s in planes:
        k = _AXIS[s]
        f, ph, co, no, ce, ar, vv = part
        flip = np.ones(3)
        flip[k] = -1.0
        part = [np.concatenate([f, f[:, [0, 3, 2, 1]] + len(vv)]), np.concatenate([ph, parity[s] * ph]),
                np.concatenate([co, co[:, [0, 3, 2, 1]] * flip]), np.concatenate([no, no * flip]),
                np.concatenate([ce, ce * flip]), np.concatenate([ar, ar]), np.concatenate([vv, vv * flip])]
    f, ph, co, no, ce, ar, vv = part
    near = np.zeros(len(vv), bool)
    for s in planes:
        near |= np.abs(vv[:, _AXIS[s]]) <= tol
    idx = np.flatnonzero(near)
    label = np.arange(len(vv))
    if len(idx) > 1:
        from scipy.spatial import cKDTree

        pairs = cKDTree(vv[idx]).query_pairs(tol, output_type="ndarray")
        if len(pairs):
            g = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(idx), len(idx)))
            _, lab = connected_components(g, directed=False)
            rep = np.full(lab.max() + 1, len(vv), dtype=np.int64)
            np.minimum.at(rep, lab, idx)
            label[idx] = rep[lab]
    return label[f], ph, co, no, ce, ar, vv


def _tangent_basis(n):
    """Unit tangents t1, t2 (n, 3) with (t1, t2, n) right-handed."""
    ax = np.eye(3)[np.argmin(np.abs(n), axis=1)]
    t1 = np.cross(n, ax)
    t1 /= np.linalg.norm(t1, axis=1)[:, None]
    return t1, np.cross(n, t1)


def vertex_values(vertices, faces, values, normals, centroids, areas, only=None):
    """Interpolate values at the panel centroids to the mesh vertices.

    Per vertex, a linear least-squares fit a + g·ξ in its tangent plane (normal: the
    area-weighted mean of the panel normals) over the panels that share it (its dual
    cell, which surrounds it in every direction however stretched the panels are); the
    value is a. The offsets ξ are scaled per vertex, so the fit is scale-free. Where
    the fit is degenerate (fewer than three panels, or their centroids on one line)
    the mean of the panel values is used.

    Parameters
    ----------
    vertices : ndarray, shape (n_vertices, 3)
        Vertex coordinates [m].
    faces : ndarray of int, shape (n_panels, 4)
        Vertex indices of each panel (a triangle repeats a corner; it counts once).
    values : ndarray, shape (n_panels,)
        Value at each panel centroid [any unit u, e.g. m for the potential φ₁].
    normals : ndarray, shape (n_panels, 3)
        Unit panel normals [-].
    centroids : ndarray, shape (n_panels, 3)
        Panel centroids [m].
    areas : ndarray, shape (n_panels,)
        Panel areas [m²] (weights of the mean normal).
    only : ndarray of bool, shape (n_vertices,), optional
        Vertices wanted; the others are skipped and come out NaN. Default: all.

    Returns
    -------
    ndarray, shape (n_vertices,)
        Value at each vertex [u]; NaN for a vertex of no (wanted) panel.
    """
    nv = len(vertices)
    keep = (faces != np.roll(faces, 1, axis=1)).ravel()  # a triangle repeats a corner: once
    if only is not None:
        keep &= only[faces.ravel()]
    p = np.repeat(np.arange(len(faces)), 4)[keep]
    v = faces.ravel()[keep]

    def acc(w):
        return np.bincount(v, weights=w, minlength=nv)

    vn = np.stack([acc(normals[p, k] * areas[p]) for k in range(3)], axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        vn /= np.linalg.norm(vn, axis=1)[:, None]
    vn[~np.isfinite(vn)] = 1.0  # vertices not wanted: any basis
    t1, t2 = _tangent_basis(vn)
    d = centroids[p] - vertices[v]
    xi, eta = np.einsum("kd,kd->k", d, t1[v]), np.einsum("kd,kd->k", d, t2[v])
    cnt = np.bincount(v, minlength=nv).astype(float)
    sc = np.sqrt(np.maximum(acc(xi * xi + eta * eta) / np.maximum(cnt, 1.0), 1e-300))[v]  # scale-free
    xi, eta = xi / sc, eta / sc
    phi = values[p]
    M = np.empty((nv, 3, 3))
    M[:, 0, 0] = cnt
    M[:, 0, 1] = M[:, 1, 0] = acc(xi)
    M[:, 0, 2] = M[:, 2, 0] = acc(eta)
    M[:, 1, 1] = acc(xi * xi)
    M[:, 1, 2] = M[:, 2, 1] = acc(xi * eta)
    M[:, 2, 2] = acc(eta * eta)
    rhs = np.stack([acc(phi), acc(phi * xi), acc(phi * eta)], axis=1)
    out = np.where(cnt > 0, rhs[:, 0] / np.maximum(cnt, 1.0), np.nan)
    ok = (cnt >= 3) & (np.linalg.det(M) > 1e-8 * np.maximum(cnt, 1.0) ** 3)
    if ok.any():
        out[ok] = np.linalg.solve(M[ok], rhs[ok][:, :, None])[:, 0, 0]
    return out


def green_gauss_gradient(corners, normals, areas, corner_values):
    """Surface gradient on flat panels from values at their corners (Green–Gauss).

    ∇_s φ = (1/A) Σ_edges ½(φ_a + φ_b)(e × n), with e the edge from corner a to b and
    e × n its outward in-plane normal times its length; exact for a linear φ. A
    repeated corner of a triangle gives a zero-length edge and no contribution.

    Parameters
    ----------
    corners : ndarray, shape (n_panels, 4, 3)
        Corners of the flat panels [m], in the order that makes ``normals`` point out
        of the body.
    normals : ndarray, shape (n_panels, 3)
        Unit panel normals [-].
    areas : ndarray, shape (n_panels,)
        Panel areas [m²], > 0.
    corner_values : ndarray, shape (n_panels, 4)
        Value at each corner [any unit u].

    Returns
    -------
    ndarray, shape (n_panels, 3)
        Tangential gradient on each panel [u/m].
    """
    e = np.roll(corners, -1, axis=1) - corners  # edge k: corner k → k+1
    avg = 0.5 * (corner_values + np.roll(corner_values, -1, axis=1))
    m = np.cross(e, normals[:, None, :])  # outward in-plane edge normal × edge length
    return np.einsum("pk,pkd->pd", avg, m) / areas[:, None]


def ring_gradient(faces, values, normals, centroids, rows):
    """Surface gradient at panel centroids by a quadratic least-squares fit over the one-ring.

    The fit is made in each panel's tangent plane to the centroid values of its
    one-ring (the panels that share a vertex with it, itself included). The in-plane
    offsets are whitened per panel (their 2×2 second-moment matrix mapped to the
    identity) before the quadratic basis 1, u, w, u², uw, w² is formed, so a stencil
    of panels stretched 10:1 is as well conditioned as a square one; the value of the
    gradient does not depend on that linear change of coordinates. Truncation error
    O(h²) for any stencil that determines the fit; where it does not (fewer than
    seven panels, one more than the six coefficients, or a Jacobi-scaled condition
    number above 1e8, e.g. collinear centroids) a linear fit is used. This is the
    independent cross-check of the default vertex scheme
    (``surface_velocity(..., scheme="ring")``).

    Parameters
    ----------
    faces : ndarray of int, shape (n_panels, 4)
        Vertex indices of each panel (welded: shared vertices have one index).
    values : ndarray, shape (n_panels,)
        Value at each panel centroid [any unit u].
    normals : ndarray, shape (n_panels, 3)
        Unit panel normals [-].
    centroids : ndarray, shape (n_panels, 3)
        Panel centroids [m].
    rows : array_like of int, shape (m,)
        Indices of the panels at which the gradient is wanted.

    Returns
    -------
    ndarray, shape (m, 3)
        Tangential gradient at the centroid of each panel of ``rows`` [u/m].

    Raises
    ------
    InputError
        If some panel has no stencil that determines even the linear fit (isolated
        or degenerate panels); the message gives their number.
    """
    import scipy.sparse as sp

    nf, nv = len(faces), int(faces.max()) + 1
    inc = sp.csr_matrix((np.ones(faces.size), (np.repeat(np.arange(nf), 4), faces.ravel())), shape=(nf, nv))
    inc.data[:] = 1.0
    adj = (inc[rows] @ inc.T).tocoo()
    i, j = adj.row, adj.col
    own = np.asarray(rows)[i]
    t1, t2 = _tangent_basis(normals[rows])
    d = centroids[j] - centroids[own]
    xi, eta = np.einsum("kd,kd->k", d, t1[i]), np.einsum("kd,kd->k", d, t2[i])
    m = len(rows)
    cnt = np.bincount(i, minlength=m).astype(float)
    cov = np.zeros((m, 2, 2))
    q = np.stack([xi, eta], axis=1)
    np.add.at(cov, i, q[:, :, None] * q[:, None, :])
    cov /= cnt[:, None, None]
    lam, vec = np.linalg.eigh(cov)
    lam = np.maximum(lam, 1e-30 * np.maximum(lam[:, 1:], 1e-300))
    W = np.einsum("mij,mkj->mik", vec / np.sqrt(lam)[:, None, :], vec)  # cov^(-1/2), symmetric
    uw = np.einsum("kab,kb->ka", W[i], q)
    u, w = uw[:, 0], uw[:, 1]
    phi = values[j]
    out = np.zeros((m, 2))
    for basis in (np.stack([np.ones_like(u), u, w, u * u, u * w, w * w], axis=1),
                  np.stack([np.ones_like(u), u, w], axis=1)):
        nb_ = basis.shape[1]
        M = np.zeros((m, nb_, nb_))
        np.add.at(M, i, basis[:, :, None] * basis[:, None, :])
        r = np.zeros((m, nb_))
        np.add.at(r, i, basis * phi[:, None])
        sc = np.sqrt(np.einsum("mii->mi", M))  # Jacobi scaling before the condition test
        Ms = M / (sc[:, :, None] * sc[:, None, :])
        ok = (cnt >= nb_ + (nb_ == 6)) & (np.linalg.cond(Ms) < 1e8)
        todo = ok & ~np.any(out != 0.0, axis=1) if nb_ == 3 else ok
        if todo.any():
            coef = np.linalg.solve(M[todo], r[todo][:, :, None])[:, :, 0]
            out[todo] = coef[:, 1:3]
        if nb_ == 6:
            done6 = ok
        else:
            bad = ~(done6 | ok)
            if bad.any():
                raise InputError(f"{int(bad.sum())} panels have no usable neighbour stencil for the surface "
                                 "gradient (isolated or degenerate panels); check the mesh")
    gxi = np.einsum("mba,mb->ma", W, out)  # ∇_(ξ,η) = Wᵀ ∇_(u,w)
    return gxi[:, :1] * t1 + gxi[:, 1:] * t2


@dataclasses.dataclass(frozen=True, kw_only=True, eq=False)
class SurfaceFlow:
    """Steady double-body flow on the stored panels of a hull, per unit speed U = 1 m/s.

    The result of :func:`surface_velocity`; its fields are its attributes. Only the
    stored panels are held: the images in the mesh's mirror planes follow by
    symmetry (|v| and p are even).

    Parameters
    ----------
    centroids : ndarray, shape (n, 3)
        Centroids of the flat panels [m] (solver frame: x forward, z down).
    normals : ndarray, shape (n, 3)
        Unit normals of the flat panels, out of the hull into the fluid [-].
    areas : ndarray, shape (n,)
        Areas of the flat panels [m²].
    velocity : ndarray, shape (n, 3)
        Relative (ship-frame) velocity over U [-], tangential to the hull.
    cp : ndarray, shape (n,)
        Pressure coefficient (p − p∞)/(½ρU²) = 1 − |v/U|² [-] (Bernoulli).
    potential : ndarray, shape (n,)
        Surge potential φ₁ per unit velocity at the centroids [m].
    symmetry : tuple of str
        The mesh's mirror planes (``"y"``, ``"x"``).
    corners : ndarray, shape (n, 4, 3)
        The mesh's panel corners as stored (not flattened) [m].

    Attributes
    ----------
    speed : ndarray, shape (n,)
        |v|/U per panel [-] (property).
    """

    centroids: np.ndarray
    normals: np.ndarray
    areas: np.ndarray
    velocity: np.ndarray
    cp: np.ndarray
    potential: np.ndarray
    symmetry: tuple
    corners: np.ndarray

    @property
    def speed(self) -> np.ndarray:
        """Relative flow speed over the ship speed, |v|/U [-], per panel (shape (n,))."""
        return np.linalg.norm(self.velocity, axis=1)


def surface_velocity(mesh, potential, *, scheme="vertex") -> SurfaceFlow:
    """Relative velocity and pressure coefficient on a hull moving ahead at unit speed.

    The steady flow past ``mesh`` moving ahead (+x) at U = 1 m/s, from its K = 0
    surge potential φ₁: v/U = ∇_s φ₁ − (x̂ − n_x n), tangential because ∂φ₁/∂n = n_x.
    ∇_s φ₁ is taken on the double body (the stored panels, their images in the mesh's
    mirror planes with the parities of surge, and the image in the lid z = 0, across
    which the K = 0 flow is smooth); see the module docstring for the two steps of the
    default scheme and why nearest-centroid least squares are not used.

    Parameters
    ----------
    mesh : shallowmass.mesh.Mesh
        The mesh the potential was solved on (any symmetry).
    potential : array_like, shape (n_panels,)
        The surge potential φ₁ per unit velocity at the stored panels [m], finite, e.g.
        ``solve(mesh, limits=("zero",), return_potentials=True)["potential"]
        .sel(limit="zero", mode=1)``.
    scheme : {"vertex", "ring"}, optional
        Surface gradient: ``"vertex"`` (default; vertex values by
        :func:`vertex_values`, then :func:`green_gauss_gradient`, second order on
        smooth meshes) or ``"ring"`` (:func:`ring_gradient`, the cross-check).

    Returns
    -------
    SurfaceFlow
        Velocity, pressure coefficient and panel geometry on the stored panels.

    Raises
    ------
    InputError
        If ``potential`` does not have one value per stored panel or is not finite,
        if ``scheme`` is not one of the two, or (``"ring"``) if a panel has no usable
        stencil.
    """
    phi = np.asarray(potential, float)
    if phi.shape != (mesh.n_panels,):
        raise InputError(f"potential has shape {phi.shape}; expected ({mesh.n_panels},), one value per stored panel")
    if not np.all(np.isfinite(phi)):
        raise InputError("potential has NaN or inf values; expected the K = 0 surge potential (finite)")
    if scheme not in ("vertex", "ring"):
        raise InputError(f"scheme = {scheme!r} is not valid; expected 'ring' or 'vertex'")
    f, p, corners, normals, cents, areas, v = _double_body(mesh, phi)
    n = mesh.n_panels
    if scheme == "ring":
        grad = ring_gradient(f, p, normals, cents, np.arange(n))
    else:
        only = np.zeros(len(v), bool)
        only[f[:n].ravel()] = True
        at_v = vertex_values(v, f, p, normals, cents, areas, only=only)
        grad = green_gauss_gradient(corners[:n], normals[:n], areas[:n], at_v[f[:n]])
    nw = normals[:n]
    onset_t = np.array([1.0, 0.0, 0.0]) - nw[:, :1] * nw  # x̂ minus its normal part
    vel = grad - onset_t
    cp = 1.0 - np.einsum("pd,pd->p", vel, vel)
    return SurfaceFlow(centroids=cents[:n], normals=nw, areas=areas[:n], velocity=vel, cp=cp, potential=p[:n],
                       symmetry=tuple(mesh.symmetry), corners=np.asarray(mesh.corners, float))


PRESSURES = ("bernoulli", "linear")


def pressure_coefficient(flow: SurfaceFlow, pressure="bernoulli"):
    """Pressure coefficient (p − p∞)/(½ρU²) per panel, Bernoulli or linearised.

    ``"bernoulli"``: 1 − |v/U|², the exact pressure of the steady double-body flow.
    ``"linear"``: 2 ∂φ₁/∂x, Tuck's linearisation p = ρU u with u the perturbation
    velocity. It drops the quadratic term ½ρU²|∇φ₁|², which is singular at sharp
    edges of a hull such as a stem or forefoot, where the full Bernoulli force then
    grows under refinement.

    Parameters
    ----------
    flow : SurfaceFlow
        The flow from :func:`surface_velocity`.
    pressure : {"bernoulli", "linear"}, optional
        Which pressure (see above). Default ``"bernoulli"``.

    Returns
    -------
    ndarray, shape (n,)
        Pressure coefficient per stored panel [-].

    Raises
    ------
    InputError
        If ``pressure`` is not one of :data:`PRESSURES`.
    """
    if pressure == "bernoulli":
        return flow.cp
    if pressure == "linear":
        # ∂φ/∂x = (∇_s φ)_x + n_x ∂φ/∂n with ∂φ/∂n = n_x, and v = ∇_s φ − (x̂ − n_x n)
        return 2.0 * (flow.velocity[:, 0] + 1.0)
    raise InputError(f"pressure = {pressure!r} is not valid; expected one of {PRESSURES}")


def pressure_loads(flow: SurfaceFlow, pressure="bernoulli"):
    """Vertical force and pitch moment of the flow's pressure, per ρU².

    The pressure ½ρU² cp over the complete wetted hull (the stored panels and their
    images, by parity: p and n_z are even in both mirrors, z n_x − x n_z odd in
    x = 0), centroid rule: F_z = −∫ p n_z dS (positive down), M_y = −∫ p (z n_x −
    x n_z) dS (positive bow up), solver frame (x forward, z down, origin on the lid).

    Parameters
    ----------
    flow : SurfaceFlow
        The flow from :func:`surface_velocity`.
    pressure : {"bernoulli", "linear"}, optional
        Which pressure, as in :func:`pressure_coefficient`. Default ``"bernoulli"``.

    Returns
    -------
    force : float
        F_z/(ρU²) [m²], positive down.
    moment : float
        M_y/(ρU²) [m³], positive bow up.

    Raises
    ------
    InputError
        If ``pressure`` is not valid (from :func:`pressure_coefficient`).
    """
    x, _, z = flow.centroids.T
    nx, _, nz = flow.normals.T
    w = -0.5 * pressure_coefficient(flow, pressure) * flow.areas
    # p and n_z are even in both mirrors, z n_x − x n_z is odd in x = 0
    even = 2.0 ** len(flow.symmetry)
    odd_x = 0.0 if "x" in flow.symmetry else (2.0 if "y" in flow.symmetry else 1.0)
    return float(even * np.sum(w * nz)), float(odd_x * np.sum(w * (z * nx - x * nz)))


# ------------------------------------------------------------------------- hydrostatics
@dataclasses.dataclass(frozen=True, kw_only=True)
class Hydrostatics:
    """Hydrostatics of a wetted hull mesh at its waterline z = 0.

    The result of :func:`hydrostatics`; its fields are its attributes. Solver frame
    (x forward, z down, origin on the waterline), moments about x = 0 unless stated.

    Parameters
    ----------
    volume : float
        Displaced volume ∇ [m³].
    waterplane_area : float
        Waterplane area A_w [m²].
    waterplane_moment : float
        First moment S_w = ∫ x dA of the waterplane about x = 0 [m³].
    waterplane_inertia : float
        Second moment I_w = ∫ x² dA of the waterplane about x = 0 [m⁴].
    lcf : float
        Longitudinal centre of flotation x_F = S_w/A_w [m].
    inertia_cf : float
        I_L = I_w − A_w x_F², the second moment about the centre of flotation [m⁴].
    bm_l : float
        Longitudinal metacentric radius BM_L = I_L/∇ [m].
    kb : float
        Height of the centre of buoyancy above the keel KB [m].
    lcb : float
        Longitudinal centre of buoyancy [m].
    draft : float
        Draft d [m] (the deepest corner).
    x_aft, x_fore : float
        Ends of the wetted hull [m].

    Attributes
    ----------
    length : float
        Wetted length L = x_fore − x_aft [m] (property).
    x_mid : float
        Middle of the wetted length, (x_fore + x_aft)/2 [m] (property).
    """

    volume: float
    waterplane_area: float
    waterplane_moment: float
    waterplane_inertia: float
    lcf: float
    inertia_cf: float
    bm_l: float
    kb: float
    lcb: float
    draft: float
    x_aft: float
    x_fore: float

    @property
    def length(self) -> float:
        """Wetted length L = x_fore − x_aft [m]."""
        return self.x_fore - self.x_aft

    @property
    def x_mid(self) -> float:
        """Midship, the middle (x_fore + x_aft)/2 of the wetted length [m]."""
        return 0.5 * (self.x_fore + self.x_aft)


def _projected_moments(corners):
    """Signed ∫ dA, ∫ x dA, ∫ x² dA of each panel's projection on the plane z = 0
    (Green's theorem on its corner polygon): = ∫ (1, x, x²) n_z dS over the panel."""
    x, y = corners[..., 0], corners[..., 1]
    x1, y1 = np.roll(x, -1, axis=1), np.roll(y, -1, axis=1)
    cr = x * y1 - x1 * y
    return (0.5 * cr.sum(1), ((x + x1) * cr).sum(1) / 6.0, ((x * x + x * x1 + x1 * x1) * cr).sum(1) / 12.0)


def hydrostatics(mesh) -> Hydrostatics:
    """Waterplane, centre of flotation, BM_L, volume and centre of buoyancy of a hull mesh.

    The waterplane integrals are those of the mesh's own waterline polygon, exactly:
    ∫_S f(x) n_z dS = ∫_waterplane f dA for the closed surface hull + waterplane, summed
    panel by panel as the moments of each panel's projection on z = 0 (Green's
    theorem on its corner polygon). Volume, KB and LCB are exact for flat panels (the
    divergence theorem on two triangles per panel, edge-midpoint rule). Moments even
    in a mirror plane are doubled, odd ones are zero.

    Parameters
    ----------
    mesh : shallowmass.mesh.Mesh
        Wetted hull, waterline at z = 0, normals out of the body (any symmetry).

    Returns
    -------
    Hydrostatics
        Volume, waterplane moments, centres, BM_L, draft and the ends of the hull.

    Raises
    ------
    InputError
        If the waterplane area or the volume is not positive (not a wetted hull with
        outward normals and its waterline at z = 0); the message names the mesh.
    """
    return _hydrostatics(np.asarray(mesh.corners, float), mesh.name, mesh.symmetry)


def _hydrostatics(c, name, symmetry=()) -> Hydrostatics:
    """Hydrostatics from the corners (n, 4, 3) of the stored panels of a mesh with the
    mirror planes ``symmetry`` (moments even in a mirror doubled, odd ones zero)."""
    even = 2.0 ** len(symmetry)
    odd_x = 0.0 if "x" in symmetry else (2.0 if "y" in symmetry else 1.0)
    a, sx, ixx = (float(np.sum(q)) * w for q, w in zip(_projected_moments(c), (even, odd_x, even)))
    vol = 0.0
    mz = 0.0
    mx = 0.0
    # ∫ dV = ∫ z n_z dS, ∫ z dV = ∫ ½ z² n_z dS, ∫ x dV = ∫ ½ x² n_x dS: exact on the two
    # triangles (0,1,2), (0,2,3) of each panel (edge-midpoint rule, exact for quadratics)
    for tri in ((0, 1, 2), (0, 2, 3)):
        p = c[:, tri, :]
        va = 0.5 * np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])  # vector area
        mids = 0.5 * (p + np.roll(p, -1, axis=1))
        vol += float(np.sum(va[:, 2] * np.mean(p[..., 2], axis=1)))
        mz += float(np.sum(va[:, 2] * np.mean(0.5 * mids[..., 2] ** 2, axis=1)))
        mx += float(np.sum(va[:, 0] * np.mean(0.5 * mids[..., 0] ** 2, axis=1)))
    vol, mz, mx = vol * even, mz * even, mx * odd_x
    if not (a > 0 and vol > 0):
        raise InputError(f"mesh {name!r}: waterplane area {a:g} m^2 and volume {vol:g} m^3 must be positive "
                         "(a wetted hull, normals out of the body, waterline at z = 0)")
    d = float(c[..., 2].max())
    xf = sx / a
    i_cf = ixx - a * xf * xf
    xs = c[..., 0]
    x_fore = float(np.abs(xs).max()) if "x" in symmetry else float(xs.max())
    x_aft = -x_fore if "x" in symmetry else float(xs.min())
    return Hydrostatics(volume=vol, waterplane_area=a, waterplane_moment=sx, waterplane_inertia=ixx, lcf=xf,
                        inertia_cf=i_cf, bm_l=i_cf / vol, kb=d - mz / vol, lcb=mx / vol, draft=d,
                        x_aft=x_aft, x_fore=x_fore)


# ------------------------------------------------------------------------- squat
@dataclasses.dataclass(frozen=True, kw_only=True, eq=False)
class SquatCoefficients:
    """Speed-independent squat of one hull at one depth (low-speed double-body flow).

    The result of :func:`squat_coefficients`; its fields are its attributes.
    :func:`evaluate`, :func:`squat_series` and :func:`casadi_function` turn it into
    squat at a speed.

    Parameters
    ----------
    h_over_d : float
        Water depth over draft h/d [-], > 1 or inf (deep water).
    h : float
        Water depth [m] (inf in deep water).
    force : float
        F_z/(ρU²) [m²], positive down.
    moment : float
        M_y/(ρU²) [m³], positive bow up.
    sinkage_u2 : float
        Midship sinkage per U² at F_h → 0 [m/(m/s)²], positive down.
    trim_u2 : float
        Trim per U² at F_h → 0 [rad/(m/s)²], positive bow down.
    C_s, C_theta : float
        Sinkage and trim coefficients of the module docstring [-] (NaN in deep water).
    hydro : Hydrostatics
        Hydrostatics of the same mesh.
    keel_x, keel_z : ndarray
        Lower envelope of the complete hull's vertices [m]: per distinct x the
        deepest z (for the under-keel clearance).
    kg : float or None
        Centre of gravity above the keel [m], None if not given (GM_L = BM_L).
    pressure : str
        ``"bernoulli"`` or ``"linear"``.
    panels : int
        Number of panels of the complete hull (images included) [-].
    seconds : dict
        Wall times [s] under ``"solve"`` and ``"squat"``.

    Attributes
    ----------
    C_bow, C_stern : float
        Bow and stern sinkage coefficients C_s ± C_θ/2 [-] (properties).
    """

    h_over_d: float
    h: float
    force: float
    moment: float
    sinkage_u2: float
    trim_u2: float
    C_s: float
    C_theta: float
    hydro: Hydrostatics
    keel_x: np.ndarray
    keel_z: np.ndarray
    kg: float | None
    pressure: str
    panels: int
    seconds: dict

    @property
    def C_bow(self) -> float:
        """Bow sinkage coefficient C_s + C_θ/2 [-] (NaN in deep water)."""
        return self.C_s + 0.5 * self.C_theta

    @property
    def C_stern(self) -> float:
        """Stern sinkage coefficient C_s − C_θ/2 [-] (NaN in deep water)."""
        return self.C_s - 0.5 * self.C_theta


def _keel_points(corners, symmetry=()):
    """Lower envelope (x, max z) of the hull's corners (n, 4, 3) (and their images in
    x = 0 with symmetry "x"): per distinct x the deepest point (the clearance
    h − z − s(x) is smallest there)."""
    v = corners.reshape(-1, 3)
    if "x" in symmetry:
        v = np.concatenate([v, v * np.array([-1.0, 1.0, 1.0])])
    x = np.round(v[:, 0], 9)
    ux, inv = np.unique(x, return_inverse=True)
    zmax = np.full(len(ux), -np.inf)
    np.maximum.at(zmax, inv, v[:, 2])
    return ux, zmax


def squat_coefficients(mesh, *, h_over_d, kg=None, pressure="bernoulli", solve_result=None,
                       **solve_kw) -> SquatCoefficients:
    """Low-speed squat of ``mesh`` at depth h = h_over_d·d from one K = 0 solve.

    Surface velocity (:func:`surface_velocity`), pressure loads
    (:func:`pressure_loads`) and the heave–pitch equilibrium with the hydrostatics of
    the same mesh, ρg [A_w, −S_w; −S_w, I_w + ∇(KB − KG)] [ζ; ϑ] = [F_z; M_y]
    (module docstring), per U², in the limit F_h → 0.

    Parameters
    ----------
    mesh : shallowmass.mesh.Mesh
        Wetted hull (solver frame, z down, d = draft).
    h_over_d : float
        Water depth over draft h/d [-], > 1, or inf (deep water: C_s, C_θ are NaN;
        the per-U² sinkage and trim are still given).
    kg : float, optional
        Height of the centre of gravity above the keel [m], > 0. None (default):
        GM_L = BM_L, the ∇(KB − KG) pitch stiffness left out (BG ≪ BM_L: about 2 % of
        I_w for a tanker).
    pressure : {"bernoulli", "linear"}, optional
        The steady double-body pressure (default) or Tuck's linearisation; see
        :func:`pressure_coefficient`.
    solve_result : xarray.Dataset, optional
        A ``solve(mesh, h_over_d=h_over_d, limits=(... "zero" ...),
        return_potentials=True)`` result to reuse. None (default): solved here with
        ``limits=("zero",), deep_reference=False`` and ``solve_kw``.
    **solve_kw
        Further keyword arguments of :func:`shallowmass.bem.solve` (e.g.
        ``green``, ``regular_rule``) when it is solved here.

    Returns
    -------
    SquatCoefficients
        Loads, per-U² sinkage and trim, C_s, C_θ, hydrostatics and keel points.

    Raises
    ------
    InputError
        If ``h_over_d`` is not > 1 (nor inf), ``pressure`` is not valid, ``kg`` is
        not > 0 or makes the longitudinal metacentric height negative (unstable in
        pitch), or ``solve_result`` lacks the K = 0 potential or is for another
        h/d; from the solver for a bad mesh or option.
    """
    from .bem import solve

    hd = check_range("h_over_d", h_over_d, 1.0, lo_open=True, allow_inf=True)
    if pressure not in PRESSURES:
        raise InputError(f"pressure = {pressure!r} is not valid; expected one of {PRESSURES}")
    t0 = time.perf_counter()
    if solve_result is None:
        solve_result = solve(mesh, h_over_d=hd, limits=("zero",), deep_reference=False, return_potentials=True,
                             **solve_kw)
    elif "potential" not in solve_result or "zero" not in solve_result.limit.values:
        raise InputError("solve_result must come from solve(..., limits including 'zero', return_potentials=True)")
    elif float(solve_result.attrs["h_over_d"]) != hd:
        raise InputError(f"solve_result is for h_over_d = {solve_result.attrs['h_over_d']:g}, not {hd:g}")
    t1 = time.perf_counter()
    phi = solve_result["potential"].sel(limit="zero", mode=1).values
    flow = surface_velocity(mesh, phi)
    fz, my = pressure_loads(flow, pressure)
    hs = _hydrostatics(flow.corners, mesh.name, mesh.symmetry)
    c55 = hs.waterplane_inertia
    if kg is not None:
        kg = check_range("kg", kg, 0.0, lo_open=True)
        c55 = c55 + hs.volume * (hs.kb - kg)
    k = np.array([[hs.waterplane_area, -hs.waterplane_moment], [-hs.waterplane_moment, c55]])
    if not np.linalg.det(k) > 0:
        if kg is None:  # no kg: the waterplane alone is degenerate (e.g. no waterline panels)
            raise InputError(f"the waterplane of mesh {mesh.name!r} has no positive pitch stiffness "
                             f"(area {hs.waterplane_area:g} m², inertia {c55:g} m⁴); check that the mesh "
                             "reaches the free surface z = 0")
        raise InputError(f"kg = {kg:g} m makes the longitudinal metacentric height negative (unstable in pitch)")
    zeta, theta = np.linalg.solve(k, np.array([fz, my]) / G)  # per U², at x = 0
    s_mid = zeta - hs.x_mid * theta
    trim = 0.0 - theta  # (not -theta: no negative zero for fore-aft symmetric meshes)
    h = math.inf if math.isinf(hd) else hd * hs.draft
    L, vol = hs.length, hs.volume
    cs = s_mid * G * h * L * L / vol if math.isfinite(h) else math.nan
    ct = trim * G * h * L ** 3 / vol if math.isfinite(h) else math.nan
    kx, kz = _keel_points(flow.corners, mesh.symmetry)
    t2 = time.perf_counter()
    return SquatCoefficients(h_over_d=hd, h=h, force=fz, moment=my, sinkage_u2=float(s_mid), trim_u2=float(trim),
                             C_s=float(cs), C_theta=float(ct), hydro=hs, keel_x=kx, keel_z=kz, kg=kg,
                             pressure=pressure, panels=int(mesh.n_panels_full), seconds={"solve": t1 - t0, "squat": t2 - t1})


@dataclasses.dataclass(frozen=True, kw_only=True)
class SquatResult:
    """Squat at one speed: sinkage, trim and dynamic under-keel clearance.

    The result of :func:`evaluate` and :func:`squat`; its fields are its attributes.
    Lengths [m], trim [rad] (positive bow down), speed [m/s]. When ``grounded`` (the
    squat would take the keel below the sea bottom) sinkage, trim and the dynamic
    clearances are NaN: no number is given.

    Parameters
    ----------
    sinkage_m : float
        Midship sinkage [m], positive down (NaN when grounded).
    trim_rad : float
        Trim [rad], positive bow down (NaN when grounded).
    bow_sinkage_m, stern_sinkage_m : float
        Sinkage at the fore and aft ends of the wetted hull [m] (NaN when grounded).
    ukc_m : float
        Dynamic under-keel clearance [m]: the smallest h − z − s(x) over the hull's
        keel points (NaN when grounded).
    static_ukc_m : float
        Static under-keel clearance h − d [m] (always given).
    grounded : bool
        True if the dynamic clearance is ≤ 0.
    Fh : float
        Depth Froude number U/√(gh) [-], in [0, 1).
    speed : float
        Ship speed U [m/s].
    h_over_d : float
        Water depth over draft [-].
    h : float
        Water depth [m].
    C_s, C_theta, C_bow, C_stern : float
        Sinkage, trim, bow and stern coefficients of the module docstring [-].
    tuck_factor : float
        1/√(1 − F_h²) [-], Tuck's (1966) finite-Froude factor.
    grounding_Fh : float
        Depth Froude number at which the clearance reaches zero [-] (NaN if it never
        does below F_h = 1).
    grounding_speed : float
        The speed of ``grounding_Fh`` [m/s] (NaN likewise).
    """

    sinkage_m: float
    trim_rad: float
    bow_sinkage_m: float
    stern_sinkage_m: float
    ukc_m: float
    static_ukc_m: float
    grounded: bool
    Fh: float
    speed: float
    h_over_d: float
    h: float
    C_s: float
    C_theta: float
    C_bow: float
    C_stern: float
    tuck_factor: float
    grounding_Fh: float
    grounding_speed: float

    def to_dict(self) -> dict:
        """The result as a JSON-ready dict.

        Returns
        -------
        dict
            Field name -> value, with non-finite floats (NaN, inf) as None.
        """
        out = {}
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            out[f.name] = None if isinstance(v, float) and not math.isfinite(v) else v
        return out


def _check_speed(Fh, speed, h):
    if (Fh is None) == (speed is None):
        raise InputError("give exactly one of Fh (depth Froude number U/sqrt(g h)) and speed [m/s]")
    if speed is not None:
        u = check_range("speed", speed, 0.0)
        fh = u / math.sqrt(G * h)
        if fh >= 1.0:
            raise InputError(f"speed = {u:g} m/s gives Fh = U/sqrt(g h) = {fh:.4g}, outside the valid range [0, 1) "
                             f"(supercritical; h = {h:g} m): the shallow-water squat theory does not apply")
    else:
        fh = check_range("Fh", Fh, 0.0, 1.0, hi_open=True)
        u = fh * math.sqrt(G * h)
    if fh > FH_WARN:
        warnings.warn(f"Fh = {fh:.3g} is above {FH_WARN:g}: the linear shallow-water factor 1/sqrt(1 - Fh^2) "
                      "(Tuck 1966) loses accuracy toward the critical speed Fh = 1; treat the squat as a rough "
                      "estimate or reduce the speed", AccuracyWarning, stacklevel=3)
    return fh, u


def evaluate(coef: SquatCoefficients, *, Fh=None, speed=None) -> SquatResult:
    """Squat at one speed from the low-speed coefficients and Tuck's factor 1/√(1 − F_h²).

    s(x) = (sinkage_u2 + (x − x_mid) trim_u2) U²/√(1 − F_h²). The grounding Froude
    number solves F_h²/√(1 − F_h²) = a exactly (F_h⁴ + a² F_h² − a² = 0), with
    a = q/(g h) and q [m²/s²] the smallest ratio, over the keel points that sink, of
    the static clearance h − z to the sinkage per U²/√(1 − F_h²).

    Parameters
    ----------
    coef : SquatCoefficients
        Coefficients at a finite depth, from :func:`squat_coefficients`.
    Fh : float, optional
        Depth Froude number U/√(gh) [-], in [0, 1).
    speed : float, optional
        Ship speed U [m/s], ≥ 0, giving F_h < 1. Exactly one of ``Fh`` and ``speed``.

    Returns
    -------
    SquatResult
        Sinkage, trim, clearances (NaN when grounded) and the grounding speed.

    Raises
    ------
    InputError
        If ``coef`` is not a :class:`SquatCoefficients` or is for deep water, if not
        exactly one of ``Fh`` and ``speed`` is given, if ``speed`` < 0, or if
        F_h ≥ 1 (supercritical: the shallow-water theory does not apply).

    Warns
    -----
    AccuracyWarning
        If F_h > :data:`FH_WARN` (0.7): the linear factor loses accuracy toward the
        critical speed.

    References
    ----------
    .. [1] Tuck, E. O. (1966). Shallow-water flows past slender bodies. Journal of
       Fluid Mechanics 26(1), 81-95.
    """
    if not isinstance(coef, SquatCoefficients):
        raise InputError(f"coef must be SquatCoefficients, got {type(coef).__name__}")
    if math.isinf(coef.h):
        raise InputError("h_over_d = inf: squat needs a finite depth (the depth Froude number is 0 in deep water)")
    fh, u = _check_speed(Fh, speed, coef.h)
    beta = math.sqrt(1.0 - fh * fh)
    hs = coef.hydro
    s_mid = coef.sinkage_u2 * u * u / beta
    trim = coef.trim_u2 * u * u / beta

    def sink(x):
        return s_mid + (np.asarray(x) - hs.x_mid) * trim

    s_bow, s_stern = float(sink(hs.x_fore)), float(sink(hs.x_aft))
    clear0 = coef.h - coef.keel_z
    ukc = float(np.min(clear0 - sink(coef.keel_x)))
    static = coef.h - hs.draft
    # the squat grows like Fh²/√(1 − Fh²): grounding where the clearance reaches zero
    per = coef.sinkage_u2 + (coef.keel_x - hs.x_mid) * coef.trim_u2  # sinkage per U²/β
    with np.errstate(divide="ignore", invalid="ignore"):
        need = np.where(per > 0, clear0 / per, np.inf)  # U²/β at which point k touches
    q = float(np.min(need))  # U²/√(1 − U²/(g h)) = q
    fg = math.nan
    if math.isfinite(q):
        a = q / (G * coef.h)  # Fh²/√(1 − Fh²) = a → Fh⁴ + a² Fh² − a² = 0
        fg = math.sqrt(0.5 * (-a * a + math.sqrt(a ** 4 + 4 * a * a)))
    grounded = ukc <= 0.0
    nan = math.nan
    return SquatResult(
        sinkage_m=nan if grounded else float(s_mid), trim_rad=nan if grounded else float(trim),
        bow_sinkage_m=nan if grounded else s_bow, stern_sinkage_m=nan if grounded else s_stern,
        ukc_m=nan if grounded else ukc, static_ukc_m=static, grounded=bool(grounded), Fh=fh, speed=u,
        h_over_d=coef.h_over_d, h=coef.h, C_s=coef.C_s, C_theta=coef.C_theta, C_bow=coef.C_bow,
        C_stern=coef.C_stern, tuck_factor=1.0 / beta, grounding_Fh=fg,
        grounding_speed=fg * math.sqrt(G * coef.h) if math.isfinite(fg) else nan)


def squat(mesh, *, h_over_d, Fh=None, speed=None, kg=None, pressure="bernoulli", **solve_kw) -> SquatResult:
    """Sinkage, trim and dynamic under-keel clearance of a hull moving ahead in shallow water.

    :func:`squat_coefficients` (one K = 0 solve) followed by :func:`evaluate`. The
    speed is checked before the solve, so a supercritical request fails at once.

    Parameters
    ----------
    mesh : shallowmass.mesh.Mesh
        Wetted hull (solver frame, z down, d = draft).
    h_over_d : float
        Water depth over draft h/d [-], > 1 (finite: squat needs a finite depth).
    Fh : float, optional
        Depth Froude number U/√(gh) [-], in [0, 1).
    speed : float, optional
        Ship speed U [m/s], ≥ 0, giving F_h < 1. Exactly one of ``Fh`` and ``speed``.
    kg : float, optional
        Centre of gravity above the keel [m], > 0 (see :func:`squat_coefficients`).
    pressure : {"bernoulli", "linear"}, optional
        Pressure of the double-body flow (see :func:`pressure_coefficient`).
    **solve_kw
        Further keyword arguments of :func:`shallowmass.bem.solve`.

    Returns
    -------
    SquatResult
        Sinkage, trim, clearances (NaN when grounded) and the grounding speed.

    Raises
    ------
    InputError
        If h/d ≤ 1 or is inf, F_h ≥ 1 (or a speed giving it), ``speed`` < 0, not
        exactly one of ``Fh`` and ``speed``, or an invalid ``kg``/``pressure``.

    Warns
    -----
    AccuracyWarning
        If F_h > :data:`FH_WARN`.

    Examples
    --------
    >>> from shallowmass.bem.ellipsoid import ellipsoid_body       # doctest: +SKIP
    >>> r = squat(ellipsoid_body(5.0, 1.0, 0.4, 8, h_over_d=1.2),  # doctest: +SKIP
    ...           h_over_d=1.2, Fh=0.3)
    >>> r.sinkage_m, r.trim_rad, r.ukc_m                           # doctest: +SKIP
    """
    hd = check_range("h_over_d", h_over_d, 1.0, lo_open=True)
    if Fh is not None or speed is not None:  # check the speed before the solve
        _check_speed(Fh, speed, hd * mesh.draft) if Fh is None else check_range("Fh", Fh, 0.0, 1.0, hi_open=True)
    coef = squat_coefficients(mesh, h_over_d=hd, kg=kg, pressure=pressure, **solve_kw)
    return evaluate(coef, Fh=Fh, speed=speed)


# ------------------------------------------------------------------------- references
def tuck_coefficients(x, area, beam):
    """Slender-body shallow-water squat coefficients (C_s, C_θ) of a hull, after Tuck (1966).

    The independent reference for the BEM squat. Outer flow: the hull as sources
    −U S'(ξ)/h over the depth, u(x) = −U/(2πhβ) ⨍ S'(ξ)/(x − ξ) dξ (the principal
    value in closed form for S piecewise linear: Σ_k S'_k ln|(x − ξ_k)/(x − ξ_{k+1})|);
    pressure p = ρUu on the sections; F_z = −∫ p B dx, M_y = ∫ p x B dx (8-point
    Gauss–Legendre per interval); sinkage and trim from the waterplane of B(x) as in
    :func:`squat_coefficients`. The result does not depend on h.

    Parameters
    ----------
    x : array_like, shape (n,)
        Stations [m], strictly increasing, n ≥ 3; S is piecewise linear between them.
    area : array_like, shape (n,)
        Sectional area S(x) [m²] at the stations.
    beam : array_like, shape (n,)
        Waterline beam B(x) [m] at the stations.

    Returns
    -------
    C_s : float
        Sinkage coefficient [-] of the module docstring, with L = x[-1] − x[0],
        ∇ = ∫ S dx and midship at the middle of the stations.
    C_theta : float
        Trim coefficient [-] (positive bow down), same definitions.

    Raises
    ------
    InputError
        If ``x``, ``area``, ``beam`` are not 1-D arrays of equal length ≥ 3 with ``x``
        strictly increasing.

    Notes
    -----
    Every ellipsoid gives C_s = 4/π and C_θ = 0 (:data:`TUCK_ELLIPSOID_CS`),
    independent of L/B, B/d and h/d.

    References
    ----------
    .. [1] Tuck, E. O. (1966). Shallow-water flows past slender bodies. Journal of
       Fluid Mechanics 26(1), 81-95.
    """
    x = np.asarray(x, float)
    s = np.asarray(area, float)
    b = np.asarray(beam, float)
    if x.ndim != 1 or len(x) < 3 or np.any(np.diff(x) <= 0) or s.shape != x.shape or b.shape != x.shape:
        raise InputError("x, area, beam must be 1-D arrays of equal length >= 3 with x increasing")
    slope = np.diff(s) / np.diff(x)
    tq, wq = np.polynomial.legendre.leggauss(8)
    xa, xb = x[:-1, None], x[1:, None]
    xq = (0.5 * (xb - xa) * (tq + 1) + xa).ravel()
    wx = (0.5 * (xb - xa) * wq).ravel()
    bq = np.interp(xq, x, b)
    # ⨍ S'(ξ)/(x − ξ) dξ = Σ_k S'_k ln|(x − ξ_k)/(x − ξ_{k+1})|
    hilb = np.sum(slope[None, :] * np.log(np.abs((xq[:, None] - x[None, :-1]) / (xq[:, None] - x[None, 1:]))),
                  axis=1)
    w = hilb / (2.0 * np.pi)  # u = −U w/(hβ)
    fz = np.sum(wx * bq * w)  # F_z h β/(ρU²)
    my = -np.sum(wx * xq * bq * w)
    a, sx, ixx = np.sum(wx * bq), np.sum(wx * xq * bq), np.sum(wx * xq * xq * bq)
    zeta, theta = np.linalg.solve(np.array([[a, -sx], [-sx, ixx]]), np.array([fz, my]))  # × U²/(g h β)
    xm, L = 0.5 * (x[0] + x[-1]), x[-1] - x[0]
    vol = float(np.sum(wx * np.interp(xq, x, s)))
    return float((zeta - xm * theta) * L * L / vol), float(-theta * L ** 3 / vol)


#: Tuck's (1966) slender-body sinkage coefficient of every ellipsoid, C_s = 4/π (S(x) and
#: B(x) ∝ elliptic: ⨍ S'/(x − ξ) dξ in closed form; trim 0): independent of L/B, B/d, h/d.
TUCK_ELLIPSOID_CS = 4.0 / math.pi


def icorels_bow_squat(volume, L, Fh):
    """ICORELS (1980) bow squat, 2.4 (∇/L²) F_h²/√(1 − F_h²).

    An empirical reference: a bow coefficient C_bow = 2.4 for every hull (the form of
    the module docstring), as given by PIANC (1997); valid for h/T ≈ 1.1–1.5.

    Parameters
    ----------
    volume : float
        Displaced volume ∇ [m³].
    L : float
        Length between perpendiculars L_pp [m], > 0.
    Fh : float or array_like
        Depth Froude number U/√(gh) [-], in [0, 1) (not checked: F_h ≥ 1 gives inf
        or NaN).

    Returns
    -------
    float or ndarray
        Bow squat [m], positive down, the shape of ``Fh``.

    References
    ----------
    .. [1] ICORELS (1980), International Commission for the Reception of Large Ships,
       as quoted in PIANC (1997). Approach channels: a guide for design. Report of
       PIANC-IAPH Working Group II-30.
    """
    fh = np.asarray(Fh, float)
    return 2.4 * volume / L ** 2 * fh * fh / np.sqrt(1.0 - fh * fh)


def barrass_max_squat(Cb, speed):
    """Open-water maximum squat after Barrass (2004), C_b V_k²/100 with V_k in knots.

    An empirical reference for open water (blockage below 0.1; h/T ≈ 1.1–1.5); the
    maximum is at the bow for C_b > 0.7 and at the stern for finer hulls.

    Parameters
    ----------
    Cb : float
        Block coefficient C_b [-].
    speed : float or array_like
        Ship speed [m/s] (converted to knots with 1 kn = 0.514444 m/s).

    Returns
    -------
    float or ndarray
        Maximum squat [m], the shape of ``speed``.

    References
    ----------
    .. [1] Barrass, C. B. (2004). Ship Design and Performance for Masters and Mates.
       Elsevier Butterworth-Heinemann.
    """
    vk = np.asarray(speed, float) / 0.514444
    return Cb * vk * vk / 100.0


# ------------------------------------------------------------------------- tables
def _table_values(co: SquatCoefficients):
    """(C_s, C_θ, deep_s, deep_θ) of one solve for a table cell: the coefficients at
    finite depth, the deep-water limits of C·d/h (s g L² d/(U²∇), θ g L³ d/(U²∇)) in deep
    water (the other pair NaN)."""
    hs = co.hydro
    if math.isinf(co.h):
        f = G * hs.length ** 2 * hs.draft / hs.volume
        return math.nan, math.nan, co.sinkage_u2 * f, co.trim_u2 * f * hs.length
    return co.C_s, co.C_theta, math.nan, math.nan


def ellipsoid_cell_squat(a, b, c, *, h_over_d, fine, n_fine, coarse=None, n_coarse=None, pressure="bernoulli"):
    """Squat coefficients of one table cell from the solves the sweep already made.

    No new solve: the K = 0 potentials of the sweep's own solves are post-processed.
    With a coarse solve the values are Richardson-extrapolated, X_R = X_f + (X_f −
    X_c)/3, with the error estimate |X_f − X_R|, as for k.

    Parameters
    ----------
    a, b, c : float
        Half-length, half-beam and draft of the half ellipsoid [m], > 0.
    h_over_d : float
        Water depth over draft h/d [-], ≥ 1 or inf. At h/d = 1 (keel on the bottom)
        there is no squat and every entry is None.
    fine : xarray.Dataset
        ``solve_ellipsoid(a, b, c, ..., return_potentials=True)`` result on
        ``ellipsoid_body(a, b, c, n_fine, h_over_d=h_over_d)``.
    n_fine : int
        Resolution N of ``fine`` [-].
    coarse : xarray.Dataset, optional
        The same on the coarser mesh of a Richardson resolution; None (default):
        no extrapolation and no error estimate.
    n_coarse : int, optional
        Resolution N of ``coarse`` [-] (required with ``coarse``).
    pressure : {"bernoulli", "linear"}, optional
        Pressure of the double-body flow (see :func:`pressure_coefficient`).

    Returns
    -------
    dict
        JSON-ready: ``C_s``, ``C_theta`` [-] (finite depth), ``deep_s``,
        ``deep_theta`` [-] (deep water: the limits of C·d/h, i.e.
        s g L² d/(U²∇) and θ g L³ d/(U²∇)) and each one's ``<key>_error``; None
        where unknown or undefined (the finite-depth pair in deep water and vice
        versa).

    Raises
    ------
    InputError
        From :func:`squat_coefficients`, e.g. if a result lacks the K = 0 potential
        or is for another h/d.
    """
    from .bem.ellipsoid import ellipsoid_body

    keys = ("C_s", "C_theta", "deep_s", "deep_theta")
    if h_over_d <= 1.0:
        return {k: None for k in keys} | {f"{k}_error": None for k in keys}
    vals = []
    for ds, n in ((fine, n_fine), (coarse, n_coarse)):
        if ds is None:
            vals.append(None)
            continue
        co = squat_coefficients(ellipsoid_body(a, b, c, n, h_over_d=h_over_d), h_over_d=h_over_d,
                                pressure=pressure, solve_result=ds)
        vals.append(np.array(_table_values(co)))
    f, cc = vals
    if cc is None:
        x, err = f, np.full(4, np.nan)
    else:
        from .resolution import richardson

        x, err = richardson(cc, f)

    def clean(v):
        return None if not math.isfinite(v) else float(v)
    return {k: clean(x[i]) for i, k in enumerate(keys)} | {f"{k}_error": clean(err[i]) for i, k in enumerate(keys)}


# ------------------------------------------------------------------------- along a run
def squat_series(coef: SquatCoefficients, speed, *, h=None):
    """Sinkage, trim and dynamic under-keel clearance along a run (vectorised :func:`evaluate`).

    C_s and C_θ are defined with h, s = C_s (∇/L²) U²/(g h β); at the coefficients'
    own depth this equals sinkage_u2 U²/β, so both paths give the same numbers to
    round-off (tests/test_squat.py). No warning is issued above :data:`FH_WARN`.

    Parameters
    ----------
    coef : SquatCoefficients
        Coefficients at a finite depth, from :func:`squat_coefficients`.
    speed : array_like
        Ship speeds U [m/s], finite and ≥ 0, e.g. √(u² + v²) of a manoeuvre.
    h : array_like, optional
        Water depth [m] per sample, finite and > the draft, broadcast with
        ``speed``; default the coefficients' own depth. The coefficients stay those
        of ``coef.h_over_d``; to follow a varying depth, interpolate C_s, C_θ from a
        table (shallowmass.tables.squat) instead.

    Returns
    -------
    dict of ndarray
        ``Fh`` [-], ``sinkage_m`` [m] (midship, down), ``trim_rad`` [rad] (bow
        down), ``bow_sinkage_m``, ``stern_sinkage_m``, ``ukc_m`` [m] and
        ``grounded`` (bool), each the shape of ``speed``. Where F_h ≥ 1 or the
        clearance is ≤ 0 the lengths are NaN and ``grounded`` is True (F_h ≥ 1
        counts as grounded: no subcritical squat exists there).

    Raises
    ------
    InputError
        If a speed is negative or not finite, or a depth is not finite or not
        greater than the draft.
    """
    u = np.asarray(speed, dtype=float)
    if np.any(u < 0) or np.any(~np.isfinite(u)):
        raise InputError("speed must be finite and >= 0 [m/s] at every sample")
    hh = np.broadcast_to(np.asarray(coef.h if h is None else h, dtype=float), u.shape)
    if np.any(~np.isfinite(hh)) or np.any(hh <= coef.hydro.draft):
        raise InputError(f"h must be finite and > the draft {coef.hydro.draft:g} m at every sample")
    fh = u / np.sqrt(G * hh)
    sub = fh < 1.0
    with np.errstate(invalid="ignore", divide="ignore"):
        beta = np.sqrt(np.where(sub, 1.0 - fh * fh, np.nan))
        # C_s, C_θ are defined with h: s = C_s (∇/L²) U²/(g h β); at the coefficients'
        # own depth this equals sinkage_u2 U²/β
        hs = coef.hydro
        scale = (hs.volume / hs.length ** 2) * u * u / (G * hh * beta)
        s_mid = coef.C_s * scale
        trim = coef.C_theta * scale / hs.length
        sk = s_mid[..., None] + (coef.keel_x - hs.x_mid) * trim[..., None]
        ukc = np.min(hh[..., None] - coef.keel_z - sk, axis=-1)
    grounded = ~sub | ~(ukc > 0)
    nan = np.where(grounded, np.nan, 1.0)
    return {"Fh": fh, "sinkage_m": s_mid * nan, "trim_rad": trim * nan,
            "bow_sinkage_m": (s_mid + (hs.x_fore - hs.x_mid) * trim) * nan,
            "stern_sinkage_m": (s_mid + (hs.x_aft - hs.x_mid) * trim) * nan, "ukc_m": ukc * nan,
            "grounded": grounded}


def casadi_function(coef: SquatCoefficients):
    """The squat of a hull as a CasADi Function of speed and depth.

    For use inside one CasADi step (no Python branches on symbols). C_s, C_θ are
    taken as depth-independent. ukc is the smallest h − z − s(x) over the hull's keel
    points, as in :func:`evaluate`; since s is linear in x, that minimum is attained
    at a vertex of the convex hull of the keel points (x, z), so the Function takes
    the exact minimum over those few affine expressions. Beyond F_h → 1 the factor
    1/√(1 − F_h²) is evaluated at min(F_h², 0.999): callers stop at F_h ≥ 1, which
    :func:`squat_series` reports as grounded.

    Parameters
    ----------
    coef : SquatCoefficients
        Coefficients at a finite depth, from :func:`squat_coefficients`.

    Returns
    -------
    casadi.Function
        ``squat(U [m/s], h [m]) -> (sinkage [m], trim [rad], ukc [m])``, inputs
        named ``U``, ``h`` and outputs ``sinkage`` (midship, down), ``trim`` (bow
        down), ``ukc``.
    """
    import casadi

    hs = coef.hydro
    U = casadi.SX.sym("U")
    h = casadi.SX.sym("h")
    fh2 = casadi.fmin(U * U / (G * h), 0.999)
    scale = (hs.volume / hs.length ** 2) * U * U / (G * h * casadi.sqrt(1.0 - fh2))
    s_mid = coef.C_s * scale
    trim = coef.C_theta * scale / hs.length
    # h − z − s(x) with s linear in x is smallest at a vertex of the convex hull of the
    # keel points (x, z): the min over those few affine expressions is exact
    kx, kz = coef.keel_x, coef.keel_z
    try:
        from scipy.spatial import ConvexHull

        idx = ConvexHull(np.stack([kx, kz], axis=1)).vertices
    except (ValueError, RuntimeError):  # degenerate (collinear) point sets (QhullError): all points
        idx = np.arange(len(kx))
    cl = [h - float(kz[i]) - (s_mid + float(kx[i] - hs.x_mid) * trim) for i in idx]
    ukc = cl[0]
    for c in cl[1:]:
        ukc = casadi.fmin(ukc, c)
    return casadi.Function("squat", [U, h], [s_mid, trim, ukc], ["U", "h"], ["sinkage", "trim", "ukc"])
