"""STL files, ascii and binary: own reader and writer (frame: shallowmass.mesh.io)."""
from __future__ import annotations

import re
import struct
from pathlib import Path

import numpy as np

from ..errors import InputError, MeshError, check_range
from ._pipeline import atomic_write, file_to_solver, finish, solver_to_file
from .geometry import complete, triangles
from .mesh import Mesh


_VERTEX = re.compile(rb"vertex\s+(\S+)\s+(\S+)\s+(\S+)")


def _read_stl_triangles(path) -> np.ndarray:
    """(nt, 3, 3) triangle corners of an ascii or binary STL, in the file's frame."""
    data = Path(path).read_bytes()
    src = str(path)
    if len(data) >= 84:
        (n,) = struct.unpack_from("<I", data, 80)
        if len(data) == 84 + 50 * n and n > 0:
            rec = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]),
                                count=n, offset=84)
            return rec["v"].astype(float)
    if not data.lstrip().startswith(b"solid"):
        n = struct.unpack_from("<I", data, 80)[0] if len(data) >= 84 else None
        raise MeshError(f"{src}: not an STL file: not ascii (no 'solid') and a binary STL with "
                        f"{n} triangles would have {84 + 50 * n if n is not None else '>= 84'} bytes, "
                        f"the file has {len(data)} (truncated or corrupt)")
    verts = _VERTEX.findall(data)
    n_facet = len(re.findall(rb"\bendfacet\b", data))
    n_loop = len(re.findall(rb"\bouter\s+loop\b", data))
    if not re.search(rb"\bendsolid\b", data):
        raise MeshError(f"{src}: corrupt ascii STL: no 'endsolid' (truncated file)")
    if n_facet == 0 or len(verts) != 3 * n_facet or n_loop != n_facet:
        raise MeshError(f"{src}: corrupt ascii STL: {n_facet} facets, {n_loop} loops and {len(verts)} vertices "
                        f"(each facet needs one loop of exactly 3 vertices)")
    try:
        xyz = np.array(verts, dtype=float)
    except ValueError as exc:
        raise MeshError(f"{src}: corrupt ascii STL: non-numeric vertex coordinate ({exc})") from None
    return xyz.reshape(-1, 3, 3)


def read_stl(path, *, z_up: bool = True, waterline: float = 0.0, symmetry="auto", wetted_only: bool = True,
             merge_tol: float | None = None, check: bool = True, flip_normals: bool = False) -> Mesh:
    """Read an ascii or binary STL file (own reader, no extra dependency).

    Duplicate vertices are merged (STL repeats every corner). Triangles are kept as
    triangles. Facet normals in the file are ignored; the vertex order
    (counter-clockwise seen from outside) defines the orientation.

    Parameters
    ----------
    path : str or pathlib.Path
        The .stl file.
    z_up : bool
        True if the file's z axis points up (converted as in shallowmass.mesh.io);
        False if the file is already in the solver frame (z down, y starboard), then
        only ``waterline`` is subtracted from z.
    waterline : float
        Height of the waterline in the file's frame [m] (0 for WAMIT and most
        hydrodynamic meshes; the draft when the file puts the keel at z = 0).
    symmetry : "auto", tuple of str or ()
        "auto": keep the file's own symmetry flags, else detect port/starboard and
        fore/aft mirror symmetry and reduce; () the complete body; a tuple of planes
        (subset of ("y", "x")) that must be present.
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
    tri = _read_stl_triangles(path)
    pts = tri.reshape(-1, 3)
    pts = file_to_solver(pts, waterline) if z_up else pts - np.array([0.0, 0.0, waterline])
    faces = np.arange(len(pts)).reshape(-1, 3)
    return finish(pts, faces, symmetry=symmetry, wetted_only=wetted_only, merge_tol=merge_tol, check=check,
                   flip_normals=flip_normals, name=path.stem, source=str(path))


def write_stl(mesh: Mesh, path, *, binary: bool = True, z_up: bool = True) -> None:
    """Write the complete body as triangles, atomically (STL has no symmetry).

    Parameters
    ----------
    mesh : Mesh
        Symmetry images are included in the file.
    path : str or pathlib.Path
        Destination (replaced atomically).
    binary : bool
        Binary STL (float32 coordinates) or ascii (17 significant digits).
    z_up : bool
        Write z up (the file convention) or in the solver frame.

    Raises
    ------
    InputError
        When ``mesh`` is not a Mesh.
    """
    if not isinstance(mesh, Mesh):
        raise InputError(f"mesh must be a shallowmass.mesh.Mesh, got {type(mesh).__name__}")
    # Triangulate the stored part first, then add the images: the images then have
    # mirrored diagonals and a reader can detect the symmetry panel by panel.
    tri = triangles(mesh)
    m = Mesh(vertices=mesh.vertices, faces=tri, symmetry=mesh.symmetry, name=mesh.name)
    m = complete(m) if m.symmetry else m
    t = triangles(m)  # one non-degenerate triangle per face
    p = solver_to_file(m.vertices) if z_up else m.vertices
    c = p[t]  # (nt, 3, 3)
    nrm = np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])
    nrm /= np.linalg.norm(nrm, axis=1)[:, None]
    if binary:
        rec = np.zeros(len(t), dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]))
        rec["n"], rec["v"] = nrm, c
        header = f"shallowmass {mesh.name}".encode()[:80].ljust(80, b" ")
        data = header + struct.pack("<I", len(t)) + rec.tobytes()
    else:
        name = re.sub(r"\s+", "_", mesh.name)
        out = [f"solid {name}"]
        for n_, tri in zip(nrm, c):
            out.append(f"  facet normal {n_[0]:.9e} {n_[1]:.9e} {n_[2]:.9e}")
            out.append("    outer loop")
            for q in tri:
                out.append(f"      vertex {q[0]:.17g} {q[1]:.17g} {q[2]:.17g}")
            out.append("    endloop")
            out.append("  endfacet")
        out.append(f"endsolid {name}")
        data = ("\n".join(out) + "\n").encode()
    atomic_write(path, data)
