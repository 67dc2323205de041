"""Keep the wetted part of a mesh: cut the panels that cross the free surface z = 0."""
from __future__ import annotations

import numpy as np

from ..errors import MeshError, check_range
from .checks import length_scale
from .mesh import Mesh


def clip_to_wetted(mesh: Mesh, *, tol: float | None = None) -> Mesh:
    """Keep the part of the mesh below the free surface (z >= 0, z down).

    Panels wholly above z = 0 (or lying in it, such as a deck lid at the waterline)
    are dropped; panels crossing z = 0 are cut along it (a new vertex per cut edge,
    shared by both neighbours so the surface stays closed) and re-split into quads
    and triangles. Vertices within ``tol`` [m] of z = 0 (default 1e-9 × mesh extent) are
    snapped onto it. Symmetry is kept.

    Parameters
    ----------
    mesh : Mesh
        Solver frame (z down).
    tol : float, optional
        Snap distance [m] to z = 0 (default 1e-9 × the mesh extent), ≥ 0.

    Returns
    -------
    Mesh
        The wetted part, same symmetry and name.

    Raises
    ------
    MeshError
        When nothing of the mesh lies below the free surface.
    InputError
        For a negative or non-finite ``tol``.
    """
    tol = 1e-9 * length_scale(mesh) if tol is None else check_range("tol", tol, 0.0)
    v = mesh.vertices.copy()
    v[np.abs(v[:, 2]) <= tol, 2] = 0.0
    z = v[:, 2]
    wet = z > 0.0
    dry = z < 0.0
    fz = wet[mesh.faces]
    fd = dry[mesh.faces]
    if not fd.any():
        return Mesh(vertices=v, faces=mesh.faces[fz.any(axis=1)], symmetry=mesh.symmetry, name=mesh.name)
    new_v = [v]
    n_v = len(v)
    cut = {}  # (lo, hi) vertex pair → index of the vertex where that edge meets z = 0

    def cut_vertex(p, q):
        nonlocal n_v
        key = (min(p, q), max(p, q))
        if key not in cut:
            a, b = v[key[0]], v[key[1]]
            t = a[2] / (a[2] - b[2])
            x = a + t * (b - a)
            x[2] = 0.0
            new_v.append(x[None, :])
            cut[key] = n_v
            n_v += 1
        return cut[key]

    out = []
    for i in range(len(mesh.faces)):
        if not fz[i].any():
            continue  # nothing strictly under water
        f = mesh.faces[i]
        if not fd[i].any():
            out.append(f)
            continue
        ids = [int(x) for k, x in enumerate(f) if x != f[k - 1]]
        poly = []
        for k in range(len(ids)):  # Sutherland–Hodgman against the half-space z >= 0
            p, q = ids[k], ids[(k + 1) % len(ids)]
            if not dry[p]:
                poly.append(p)
            if (wet[p] and dry[q]) or (dry[p] and wet[q]):
                poly.append(cut_vertex(p, q))
        poly = [x for k, x in enumerate(poly) if x != poly[k - 1]]
        if len(set(poly)) < 3:
            continue
        # Fan into quads (and a last triangle) from the first corner.
        k = 1
        while k + 1 < len(poly):
            piece = poly[0:1] + poly[k:k + 3]
            if len(piece) == 3:
                piece.append(piece[-1])
            out.append(piece)
            k += 2
    verts = np.concatenate(new_v)
    faces = np.array(out, dtype=np.int64).reshape(-1, 4)
    if len(faces) == 0:
        raise MeshError(f"mesh {mesh.name!r}: no panel lies below the free surface z = 0 (z down); "
                        f"check the waterline height and the direction of the file's z axis")
    used = np.unique(faces)
    remap = np.full(len(verts), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    return Mesh(vertices=verts[used], faces=remap[faces], symmetry=mesh.symmetry, name=mesh.name)
