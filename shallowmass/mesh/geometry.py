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
    """Every panel split into the triangles (0,1,2) and (0,2,3), degenerate ones dropped.

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    numpy.ndarray of int
        (nt, 3) vertex indices (triangles with a repeated vertex left out).
    """
    f = mesh.faces
    t = np.concatenate([f[:, [0, 1, 2]], f[:, [0, 2, 3]]])
    keep = (t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 0] != t[:, 2])
    return t[keep]


def enclosed_volume(mesh: Mesh) -> float:
    """Volume of the complete body enclosed by the panels and the planes z = 0, y = 0, x = 0.

    The planes y = 0 and x = 0 close the surface only when declared in
    ``mesh.symmetry``; symmetry images are included. Exact for the flat-triangle
    polyhedron.

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    float
        Volume [m³]: positive when the normals point out of the body into the fluid,
        negative when the mesh is inverted.
    """
    t = triangles(mesh)
    p = mesh.vertices[t]
    vol = np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0
    return float(vol * 2 ** len(mesh.symmetry))


def wetted_area(mesh: Mesh) -> float:
    """Wetted surface area of the complete body (symmetry images included).

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    float
        Area [m²].
    """
    return float(mesh.areas.sum() * 2 ** len(mesh.symmetry))


def directed_edges(mesh: Mesh) -> np.ndarray:
    """Directed edges (v_from, v_to) of all panels, in panel order.

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    numpy.ndarray of int
        (ne, 2) vertex indices; the zero-length edges of triangles (repeated
        vertices) removed.
    """
    f = mesh.faces
    e = np.stack([f, np.roll(f, -1, axis=1)], axis=-1).reshape(-1, 2)
    return e[e[:, 0] != e[:, 1]]


def edge_use(mesh: Mesh):
    """Undirected edges and how they are used.

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    edges : numpy.ndarray of int
        (k, 2) vertex pairs, each sorted (low, high).
    count : numpy.ndarray of int
        (k,) number of panel sides on the edge (2 for an interior edge).
    net : numpy.ndarray of int
        (k,) sum of +1 for each traversal low→high and −1 for high→low (0 for a
        consistently oriented interior edge).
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
