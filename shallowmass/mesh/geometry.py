"""Geometric helpers on a Mesh used by checks, readers and tests: edges, volume, area.

The wetted surface is open along the waterline z = 0 and (for a mesh stored with
symmetry) along the planes y = 0 and x = 0. All three planes pass through the origin,
so the signed volume from summing tetrahedra (origin, triangle) over the stored panels
is exactly the volume enclosed by the panels and those planes: the missing closing
faces lie in planes through the origin and their tetrahedra have zero volume.
"""
from __future__ import annotations

import numpy as np

from .mesh import Mesh, complete, weld  # noqa: F401  (re-exported)
from .welding import canonical_faces, merge_close_vertices  # noqa: F401  (re-exported)


def triangles(mesh: Mesh) -> np.ndarray:
    """(nt, 3) vertex indices: every panel split into (0,1,2) and (0,2,3), degenerate
    triangles (a repeated vertex) dropped."""
    f = mesh.faces
    t = np.concatenate([f[:, [0, 1, 2]], f[:, [0, 2, 3]]])
    keep = (t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 0] != t[:, 2])
    return t[keep]


def enclosed_volume(mesh: Mesh) -> float:
    """Volume [m^3] of the complete body (symmetry images included) enclosed by the
    panels and the planes z = 0 (and y = 0, x = 0 when declared in ``mesh.symmetry``).

    Exact for the flat-triangle polyhedron; positive when the normals point out of the
    body into the fluid, negative when the mesh is inverted.
    """
    t = triangles(mesh)
    p = mesh.vertices[t]
    vol = np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0
    return float(vol * 2 ** len(mesh.symmetry))


def wetted_area(mesh: Mesh) -> float:
    """Wetted surface area [m^2] of the complete body (symmetry images included)."""
    return float(mesh.areas.sum() * 2 ** len(mesh.symmetry))


def directed_edges(mesh: Mesh) -> np.ndarray:
    """(ne, 2) directed edges (v_from, v_to) of all panels, in panel order, with the
    zero-length edges of triangles (repeated vertices) removed."""
    f = mesh.faces
    e = np.stack([f, np.roll(f, -1, axis=1)], axis=-1).reshape(-1, 2)
    return e[e[:, 0] != e[:, 1]]


def edge_use(mesh: Mesh):
    """Undirected edges and how they are used.

    Returns (edges (k, 2) sorted pairs, count (k,), net (k,)) where ``count`` is the
    number of panel sides on the edge and ``net`` the sum of +1 for each traversal
    low→high and −1 for high→low (0 for a consistently oriented interior edge).
    """
    e = directed_edges(mesh)
    lo, hi = np.minimum(e[:, 0], e[:, 1]), np.maximum(e[:, 0], e[:, 1])
    sign = np.where(e[:, 0] < e[:, 1], 1, -1)
    key = np.stack([lo, hi], axis=1)
    uniq, inv, count = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    net = np.zeros(len(uniq), dtype=np.int64)
    np.add.at(net, inv.ravel(), sign)
    return uniq, count, net


def mirror(mesh: Mesh, plane: str) -> Mesh:
    """Image of ``mesh`` in the plane y = 0 ("y") or x = 0 ("x"), symmetry ().

    Parameters
    ----------
    mesh : Mesh
    plane : {"y", "x"}

    Returns
    -------
    Mesh
        Exact mirror panels (:meth:`Mesh.mirrored`).

    Raises
    ------
    InputError
        For another ``plane``.
    """
    return mesh.mirrored(plane)
