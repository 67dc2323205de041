"""Array-level welding of panel meshes: merge coincident vertices, canonicalise panels.

These work on plain (vertices, faces) arrays, below :class:`shallowmass.mesh.Mesh`,
so that the Mesh itself (its completion by symmetry, :meth:`Mesh.full`) and the
readers, generators and checks above it can all use them without importing each other.
"""
from __future__ import annotations

import numpy as np

from ..errors import MeshError


def merge_close_vertices(vertices, faces, tol):
    """Merge vertices closer than ``tol`` (transitively) and drop unused ones.

    Parameters
    ----------
    vertices : array_like
        (nv, 3) vertex coordinates [m].
    faces : array_like of int
        (nf, k) integer vertex indices of the panels.
    tol : float
        Merge distance [m]; 0 merges exact duplicates only.

    Returns
    -------
    vertices : numpy.ndarray
        (nv', 3) the kept vertices [m]; a merged group takes the coordinates of its
        lowest-index member, and the order of first members is kept.
    faces : numpy.ndarray of int
        (nf, k) the panels renumbered to them.
    """
    from scipy.sparse import coo_matrix  # here, not at the top: CLI start-up
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    v = np.asarray(vertices, float)
    faces = np.asarray(faces, dtype=np.int64)
    if tol > 0 and len(v) > 1:
        pairs = cKDTree(v).query_pairs(tol, output_type="ndarray")
    else:
        pairs = np.empty((0, 2), dtype=np.int64)
    if len(pairs) == 0 and tol > 0:
        label = np.arange(len(v))
    elif tol > 0:
        g = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(v), len(v)))
        _, label = connected_components(g, directed=False)
    else:  # exact duplicates only
        _, label = np.unique(v, axis=0, return_inverse=True)
        label = label.ravel()
    # representative: lowest original index of each group
    rep = np.full(label.max() + 1 if len(label) else 0, len(v), dtype=np.int64)
    np.minimum.at(rep, label, np.arange(len(v)))
    new_faces = label[faces]
    used = np.unique(new_faces)
    remap = np.full(len(rep), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    return v[rep[used]], remap[new_faces]


def canonical_faces(faces):
    """Panels with repeated corners removed (cyclically), triangles as (a, b, c, c).

    Parameters
    ----------
    faces : array_like of int
        (nf, 3) or (nf, 4) integer vertex indices.

    Returns
    -------
    faces : numpy.ndarray of int
        (nf', 4) the panels with at least 3 distinct corners, in their order.
    dropped : list of int
        Indices of the input panels with fewer than 3 distinct corners.

    Raises
    ------
    MeshError
        When ``faces`` is not of shape (nf, 3) or (nf, 4).
    """
    f = np.asarray(faces, dtype=np.int64)
    if f.ndim != 2 or f.shape[1] not in (3, 4):
        raise MeshError(f"faces must have shape (nf, 3) or (nf, 4), got {f.shape}")
    if f.shape[1] == 3:
        f = np.concatenate([f, f[:, 2:3]], axis=1)
    dup = f == np.roll(f, 1, axis=1)  # a corner equal to the one before it (cyclically)
    order = np.argsort(dup, axis=1, kind="stable")  # kept corners first, in their order
    kept = np.take_along_axis(f, order, axis=1)
    nk = (~dup).sum(axis=1)
    srt = np.sort(f, axis=1)
    distinct = 1 + (np.diff(srt, axis=1) != 0).sum(axis=1)
    ok = (nk >= 3) & (distinct >= 3)
    out = np.where((nk == 3)[:, None], kept[:, [0, 1, 2, 2]], kept)
    return out[ok], np.flatnonzero(~ok).tolist()
