"""WAMIT low-order geometry files (.gdf): reader and writer (frame: shallowmass.mesh.io)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError, MeshError, check_range
from ._pipeline import GRAVITY, atomic_write, finish, file_to_solver, solver_to_file
from .geometry import mirror
from .mesh import Mesh


def read_gdf(path, *, symmetry="auto", waterline: float = 0.0, wetted_only: bool = True,
             merge_tol: float | None = None, check: bool = True, flip_normals: bool = False) -> Mesh:
    """Read a WAMIT low-order geometry file (.gdf).

    Layout: line 1 a title; line 2 ULEN GRAV; line 3 ISX ISY; line 4 NPAN; then
    NPAN × 4 vertices (x y z, free format, z up). ULEN and GRAV are read and not used
    (coordinates are taken in metres). ISX = 1 / ISY = 1 declare x = 0 / y = 0 as
    symmetry planes with only x ≥ 0 / y ≥ 0 (file frame) stored; y ≥ 0 in the file is
    y ≤ 0 in the solver frame, so that half is mirrored to the starboard side (the
    stored Mesh then has y ≥ 0 and symmetry "y"). See the module docstring for the
    frame conversion.

    Parameters
    ----------
    path : str or pathlib.Path
        The .gdf file.
    symmetry : "auto", tuple of str or ()
        "auto": keep the file's ISX/ISY flags, or find mirror symmetry when it has
        none; () the complete body; a tuple of planes (subset of ("y", "x")) that
        must be present.
    waterline : float
        Height of the waterline in the file's frame [m] (0 for WAMIT and most
        hydrodynamic meshes; the draft when the file puts the keel at z = 0).
    wetted_only : bool
        Cut off what lies above the waterline (:func:`clip_to_wetted`).
    merge_tol : float, optional
        Distance [m] within which vertices are merged (default 1e-6 × the mesh extent).
    check : bool
        Run :func:`shallowmass.mesh.check_mesh` on the result.
    flip_normals : bool
        Reverse every panel, for files numbered clockwise seen from the fluid.

    Returns
    -------
    Mesh
        The hull in the solver frame (z down), named after the file.

    Raises
    ------
    MeshError
        For an unreadable or corrupt file (naming it and what is wrong), a requested
        symmetry the body does not have, or a mesh that fails :func:`check_mesh`.
    InputError
        For a bad keyword value (e.g. a non-finite ``waterline``).
    """
    path = Path(path)
    waterline = check_range("waterline", waterline)
    try:
        text = path.read_text()
    except UnicodeDecodeError:
        raise MeshError(f"{path}: not a text file, cannot be a WAMIT .gdf") from None
    lines = text.splitlines()
    src = str(path)
    if len(lines) < 4:
        raise MeshError(f"{src}: corrupt GDF: {len(lines)} lines, the header alone needs 4")
    try:
        float(lines[1].split()[0]), float(lines[1].split()[1])  # ULEN, GRAV
        isx, isy = (int(t) for t in lines[2].split()[:2])
        npan = int(lines[3].split()[0])
    except (ValueError, IndexError):
        raise MeshError(f"{src}: corrupt GDF header: expected 'ULEN GRAV', 'ISX ISY', 'NPAN' on lines 2-4") from None
    if isx not in (0, 1) or isy not in (0, 1):
        raise MeshError(f"{src}: GDF ISX = {isx}, ISY = {isy}: each must be 0 or 1")
    if npan < 1:
        raise MeshError(f"{src}: GDF NPAN = {npan}: the file declares no panels")
    tokens = " ".join(lines[4:]).split()
    if len(tokens) != 12 * npan:
        raise MeshError(f"{src}: corrupt GDF: NPAN = {npan} needs {12 * npan} coordinates, found {len(tokens)} "
                        f"(truncated file or wrong NPAN)")
    try:
        xyz = np.array(tokens, dtype=float).reshape(npan * 4, 3)
    except ValueError as exc:
        raise MeshError(f"{src}: corrupt GDF: non-numeric coordinate ({exc})") from None
    faces = np.arange(4 * npan).reshape(npan, 4)
    file_sym = tuple(s for s, flag in (("y", isy), ("x", isx)) if flag)
    return finish(file_to_solver(xyz, waterline), faces, file_symmetry=file_sym, symmetry=symmetry,
                   wetted_only=wetted_only, merge_tol=merge_tol, check=check, flip_normals=flip_normals,
                   name=path.stem, source=src)


def write_gdf(mesh: Mesh, path, *, ulen: float = 1.0, grav: float = GRAVITY, title: str | None = None) -> None:
    """Write ``mesh`` as a WAMIT .gdf (z up; ISX/ISY from ``mesh.symmetry``), atomically.

    With symmetry "y" the stored starboard half (solver y ≥ 0) is written as the file's
    y ≥ 0 half (its mirror image), as WAMIT expects; :func:`read_gdf` inverts this.

    Parameters
    ----------
    mesh : Mesh
    path : str or pathlib.Path
        Destination (replaced atomically).
    ulen : float
        WAMIT's length scale ULEN [m] for the header, > 0.
    grav : float
        WAMIT's gravity GRAV [m/s²] for the header, > 0.
    title : str, optional
        First line (default: the mesh name).

    Raises
    ------
    InputError
        When ``mesh`` is not a Mesh or ``ulen``/``grav`` are not positive.
    """
    if not isinstance(mesh, Mesh):
        raise InputError(f"mesh must be a shallowmass.mesh.Mesh, got {type(mesh).__name__}")
    ulen = check_range("ulen", ulen, 0.0, lo_open=True)
    grav = check_range("grav", grav, 0.0, lo_open=True)
    m = mirror(mesh, "y") if "y" in mesh.symmetry else mesh
    p = solver_to_file(m.vertices)
    isx, isy = int("x" in mesh.symmetry), int("y" in mesh.symmetry)
    title = (title or f"{mesh.name} (shallowmass, z up)").replace("\n", " ")
    out = [title, f"{ulen:.17g} {grav:.17g}   ULEN GRAV", f"{isx} {isy}   ISX ISY", f"{len(m.faces)}   NPAN"]
    for f in m.faces:
        for k in f:
            out.append(" ".join(f"{c:.17g}" for c in p[k]))
    atomic_write(path, ("\n".join(out) + "\n").encode())
