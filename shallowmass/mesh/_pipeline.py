"""What every mesh reader shares: frame conversion, atomic writes, and the pipeline
merge → file symmetry → clip → requested symmetry → check (see shallowmass.mesh.io)."""
from __future__ import annotations

import warnings

import numpy as np

from ..errors import InputError, MeshError, check_range
from .checks import check_mesh, detect_symmetry, length_scale
from .clip import clip_to_wetted
from .geometry import canonical_faces, complete, merge_close_vertices, mirror
from .mesh import Mesh
from ..fileio import write_bytes_atomic as atomic_write  # noqa: F401  (re-exported by io)

GRAVITY = 9.80665  # [m/s^2], written into GDF headers (WAMIT's GRAV)


def file_to_solver(points, waterline=0.0) -> np.ndarray:
    """Points of a file frame (z up) in the solver frame: (x, −y, −(z − waterline)).

    Parameters
    ----------
    points : array_like
        (..., 3) coordinates [m], z up.
    waterline : float
        Height of the waterline in the file's frame [m].

    Returns
    -------
    numpy.ndarray
        (n, 3) coordinates [m], z down from the waterline, y to starboard.
    """
    p = np.array(points, dtype=float, copy=True).reshape(-1, 3)
    p[:, 1] *= -1.0
    p[:, 2] = -(p[:, 2] - waterline)
    return p


def solver_to_file(points, waterline=0.0) -> np.ndarray:
    """Points of the solver frame in a file frame (z up): inverse of :func:`file_to_solver`.

    Parameters
    ----------
    points : array_like
        (..., 3) solver-frame coordinates [m].
    waterline : float
        Height of the waterline in the file's frame [m].

    Returns
    -------
    numpy.ndarray
        (n, 3) coordinates [m], z up.
    """
    p = np.array(points, dtype=float, copy=True).reshape(-1, 3)
    p[:, 1] *= -1.0
    p[:, 2] = waterline - p[:, 2]
    return p


def parse_symmetry(symmetry):
    """The ``symmetry`` keyword of the readers in canonical form.

    Parameters
    ----------
    symmetry : "auto", str, tuple of str or None
        "auto", None / "none" / "" (no symmetry), a plane "y" or "x", or a tuple of them.

    Returns
    -------
    "auto" or tuple of str
        "auto", or the planes in the order ("y", "x").

    Raises
    ------
    InputError
        For anything else (naming the value and the valid choices).
    """
    if symmetry is None:
        return ()
    if isinstance(symmetry, str):
        if symmetry == "auto":
            return "auto"
        if symmetry in ("none", ""):
            return ()
        symmetry = (symmetry,)
    sym = tuple(symmetry)
    if not set(sym) <= {"y", "x"} or len(set(sym)) != len(sym):
        raise InputError(f"symmetry = {symmetry!r} is not valid; expected 'auto', () or a subset of ('y', 'x')")
    return tuple(s for s in ("y", "x") if s in sym)


def finish(vertices, faces, *, file_symmetry=(), symmetry="auto", wetted_only=True, merge_tol=None,
            check=True, flip_normals=False, name="mesh", source="file"):
    """The readers' shared pipeline: merge → file symmetry → clip → symmetry → check.

    Parameters
    ----------
    vertices : array_like
        (nv, 3) solver-frame coordinates [m] as read.
    faces : array_like of int
        (nf, 3 or 4) vertex indices as read.
    file_symmetry : tuple of str
        Planes the file declares (its stored half is completed or put on y ≥ 0, x ≥ 0).
    symmetry : "auto", tuple of str or ()
        The symmetry the caller asked for (:func:`parse_symmetry`).
    wetted_only : bool
        Cut at the waterline (:func:`clip_to_wetted`).
    merge_tol : float, optional
        Merge distance [m] (default 1e-6 × the extent).
    check : bool
        Run check_mesh on the result.
    flip_normals : bool
        Reverse every panel first.
    name : str
        Name of the Mesh.
    source : str
        The file, named in messages.

    Returns
    -------
    Mesh

    Raises
    ------
    MeshError
        For no panels, non-finite coordinates, only degenerate panels, or from the
        symmetry steps and check_mesh.

    Warns
    -----
    UserWarning
        When panels collapse after merging and are dropped.
    """
    v = np.asarray(vertices, float)
    if flip_normals:  # the file numbers its vertices clockwise seen from the fluid
        faces = np.asarray(faces)[:, ::-1]
    if len(faces) == 0:
        raise MeshError(f"{source}: no panels")
    if not np.all(np.isfinite(v)):
        bad = np.flatnonzero(~np.isfinite(v[np.asarray(faces)]).all(axis=(1, 2)))
        raise MeshError(f"{source}: NaN or inf coordinates in {len(bad)} panels (panel numbers in the file, "
                        f"from 0: {bad[:5].tolist()})")
    scale = float(np.max(np.ptp(v, axis=0))) or 1.0
    tol = 1e-6 * scale if merge_tol is None else check_range("merge_tol", merge_tol, 0.0)
    v, f = merge_close_vertices(v, faces, tol)
    f, dropped = canonical_faces(f)
    if dropped:
        warnings.warn(f"{source}: {len(dropped)} panels collapse to fewer than 3 distinct corners after merging "
                      f"vertices within {tol:.3g} m and were dropped (first: {dropped[:5]})", UserWarning,
                      stacklevel=3)
    if len(f) == 0:
        raise MeshError(f"{source}: every panel is degenerate")
    mesh = Mesh(vertices=v, faces=f, name=name)
    mesh = _apply_file_symmetry(mesh, file_symmetry, source)
    if wetted_only:
        mesh = clip_to_wetted(mesh)
    mesh = apply_symmetry(mesh, parse_symmetry(symmetry), source)
    if check:
        check_mesh(mesh)
    return mesh


def apply_symmetry(mesh, sym, source):
    """The mesh stored with the symmetry the caller asked for.

    Parameters
    ----------
    mesh : Mesh
    sym : "auto" or tuple of str
        "auto" detects it; a tuple of planes completes the body (exact mirror panels,
        welded seams) if it was stored with other planes, then reduces it to those
        planes; () gives the complete body.
    source : str
        The file, named in messages.

    Returns
    -------
    Mesh

    Raises
    ------
    MeshError
        Naming the plane in which the body is not mirror-symmetric.
    """
    if sym == "auto":
        return detect_symmetry(mesh)
    if mesh.symmetry and tuple(mesh.symmetry) != sym:
        mesh = complete(mesh)
    if sym and mesh.symmetry != sym:
        red = detect_symmetry(mesh, planes=sym, match="vertices")
        if red.symmetry != sym:
            raise MeshError(f"{source}: symmetry {sym} requested but the mesh is not mirror-symmetric in "
                            f"{[s + ' = 0' for s in sym if s not in red.symmetry]} (or panels cross that plane)")
        mesh = red
    return mesh


def _apply_file_symmetry(mesh, file_symmetry, source):
    """Put the stored half on y >= 0 (x >= 0) as Mesh expects and declare the planes.

    WAMIT stores y_file >= 0, i.e. solver y <= 0 after the frame rotation: that half is
    mirrored. A file that stores the other half is accepted too."""
    if not file_symmetry:
        return mesh
    tol = 1e-9 * length_scale(mesh)
    for plane, k in (("y", 1), ("x", 0)):
        if plane not in file_symmetry:
            continue
        c = mesh.vertices[:, k]
        if c.max() <= tol and c.min() < -tol:
            mesh = mirror(mesh, plane)
        elif c.min() < -tol:
            raise MeshError(f"{source}: the file declares the symmetry plane {plane} = 0 but its panels lie on "
                            f"both sides of it ({plane} from {c.min():.6g} to {c.max():.6g} m)")
    v = mesh.vertices.copy()
    for plane, k in (("y", 1), ("x", 0)):
        if plane in file_symmetry:
            v[np.abs(v[:, k]) <= tol, k] = 0.0
    return Mesh(vertices=v, faces=mesh.faces, symmetry=tuple(file_symmetry), name=mesh.name)
