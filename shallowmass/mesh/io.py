"""Reading and writing hull panel meshes: WAMIT ``.gdf`` (:mod:`.gdf`), STL ascii and
binary (:mod:`.stl`), tables of offsets ``.csv`` (:mod:`.offsets`), and other formats
through the optional ``meshio`` (extra ``shallowmass[mesh]``); the shared pipeline is in
:mod:`._pipeline`, the cut at the waterline in :mod:`.clip`. Everything is re-exported
here.

Frames
------
Mesh files use z **upward** (WAMIT by definition, almost every STL and CAD export).
The solver frame has z downward with x forward and y to starboard, so a point of the
file becomes::

    (x, y, z)_file  →  (x, −y, −(z − waterline))_solver

a rotation by π about the x axis (determinant +1), which keeps the frame right-handed
and the vertex order (hence the normal direction) of every panel. ``waterline`` is the
height of the waterline in the file's frame (0 for WAMIT and for most hydrodynamic
meshes; the draft T when the file puts the keel at z = 0). Coordinates are taken as
metres.

Orientation: WAMIT and STL both number a panel's vertices counter-clockwise seen from
outside the body (from the fluid), the convention of :class:`Mesh`; the facet normals
stored in STL files are ignored (many exporters write zeros).

Keywords common to the readers: ``waterline``; ``wetted_only`` (default True: cut
off what lies above the waterline); ``merge_tol`` [m]; ``check`` (default True: run
check_mesh); ``flip_normals`` (default False: reverse every panel, for files numbered
clockwise seen from the fluid — check_mesh reports such a file as "normals point
into the body").

Pipeline of every reader: convert the frame → merge coincident vertices (within
``merge_tol``) → complete the file's own symmetry (GDF ISX/ISY) → keep the wetted part
(:func:`clip_to_wetted`, unless ``wetted_only=False``) → apply ``symmetry`` →
:func:`shallowmass.mesh.checks.check_mesh` (unless ``check=False``).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError, MeshError, MissingDependencyError, check_range
from ._pipeline import (  # noqa: F401  (re-exported)
    GRAVITY,
    atomic_write,
    file_to_solver,
    finish,
    parse_symmetry,
    solver_to_file,
    apply_symmetry,
)
from .checks import check_mesh
from .clip import clip_to_wetted  # noqa: F401  (re-exported)
from .geometry import complete
from .gdf import read_gdf, write_gdf
from .geometry import merge_close_vertices  # noqa: F401  (re-exported)
from .mesh import Mesh
from ..fileio import atomic_path
from .stl import read_stl, write_stl


# ---- meshio -----------------------------------------------------------------------------
def read_meshio(path, *, z_up: bool = True, waterline: float = 0.0, symmetry="auto", wetted_only: bool = True,
                merge_tol: float | None = None, check: bool = True, flip_normals: bool = False) -> Mesh:
    """Read any surface mesh format meshio knows (.obj, .ply, .off, .vtk, .vtu, .msh, ...).

    Its triangle and quad cells are used; requires the optional extra
    ``shallowmass[mesh]``.

    Parameters
    ----------
    path : str or pathlib.Path
        The mesh file.
    z_up : bool
        True if the file's z axis points up; False if it is already in the solver
        frame (then only ``waterline`` is subtracted from z).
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
    MissingDependencyError
        When meshio is not installed.
    MeshError
        When meshio cannot read the file, it holds a volume mesh or no surface cells,
        its points are 2-D, or the mesh fails :func:`check_mesh`.
    InputError
        For a bad keyword value.
    """
    try:
        import meshio  # optional: imported only when a non-native format is read
    except ImportError:
        raise MissingDependencyError(
            f"reading {Path(path).suffix or 'this'} files needs meshio: pip install 'shallowmass[mesh]' "
            f"(.gdf and .stl need nothing extra)") from None
    path = Path(path)
    waterline = check_range("waterline", waterline)
    try:
        m = meshio.read(path)
    except Exception as exc:  # meshio raises many types for unreadable files
        raise MeshError(f"{path}: meshio could not read the file: {exc}") from None
    volume_types = {"tetra", "hexahedron", "wedge", "pyramid", "tetra10", "hexahedron20"}
    faces = []
    for block in m.cells:
        if block.type in volume_types:
            raise MeshError(f"{path}: holds a volume mesh ({block.type} cells); a surface mesh of the hull is needed")
        if block.type == "triangle":
            faces.append(np.concatenate([block.data, block.data[:, 2:3]], axis=1))
        elif block.type == "quad":
            faces.append(block.data)
    if not faces:
        raise MeshError(f"{path}: no triangle or quad cells (found {[b.type for b in m.cells]})")
    pts = np.asarray(m.points, float)
    if pts.shape[1] == 2:
        raise MeshError(f"{path}: 2-D points; a 3-D surface mesh is needed")
    pts = file_to_solver(pts, waterline) if z_up else pts - np.array([0.0, 0.0, waterline])
    return finish(pts, np.concatenate(faces), symmetry=symmetry, wetted_only=wetted_only, merge_tol=merge_tol,
                   check=check, flip_normals=flip_normals, name=path.stem, source=str(path))


# ---- dispatch ---------------------------------------------------------------------------
def read_mesh(path, *, symmetry="auto", **kwargs) -> Mesh:
    """Read a hull mesh, choosing the reader by the file's suffix.

    .gdf → :func:`read_gdf`, .stl → :func:`read_stl`, .csv → a table of offsets meshed
    by :func:`shallowmass.mesh.offsets.offsets_mesh` (keywords draft, n_x, n_girth,
    grading_x, grading_girth), anything else → :func:`read_meshio`.

    Parameters
    ----------
    path : str or pathlib.Path
        An existing file.
    symmetry : "auto", tuple of str or ()
        "auto" (use the file's symmetry flags, else detect port/starboard and fore/aft
        mirror symmetry panel by panel and reduce), () for the complete body, or a
        tuple of planes that must be present (checked on the vertex set only, so a
        mesh split into triangles along non-mirrored diagonals is still reduced: the
        kept half and its image replace the other half).
    **kwargs
        Passed to the reader (waterline [m], z_up, wetted_only, merge_tol [m], check,
        flip_normals; for .csv draft [m], n_x, n_girth, grading_x, grading_girth).

    Returns
    -------
    Mesh
        The hull in the solver frame (z down).

    Raises
    ------
    InputError
        When ``path`` is not an existing file, or ``z_up=False`` for a .gdf.
    MeshError
        From the reader, for a corrupt file or an unusable mesh.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"path = {str(path)!r} is not an existing file")
    suffix = path.suffix.lower()
    if suffix == ".gdf":
        if "z_up" in kwargs:
            if not kwargs.pop("z_up"):
                raise InputError("z_up = False is not valid for .gdf: WAMIT files are z up by definition")
        return read_gdf(path, symmetry=symmetry, **kwargs)
    if suffix == ".stl":
        return read_stl(path, symmetry=symmetry, **kwargs)
    if suffix == ".csv":
        return _read_offsets_mesh(path, symmetry=symmetry, **kwargs)
    return read_meshio(path, symmetry=symmetry, **kwargs)


def _read_offsets_mesh(path, *, symmetry="auto", draft=None, n_x=40, n_girth=16, check=True, **mesh_kw):
    """A table of offsets (.csv, layout of shallowmass.mesh.offsets.read_offsets_csv)
    meshed by offsets_mesh: starboard half, symmetry ("y",).

    Raises
    ------
    InputError
        For keywords offsets tables do not take.
    """
    from .offsets import offsets_mesh, read_offsets_csv

    bad = set(mesh_kw) - {"grading_x", "grading_girth"}
    if bad:
        raise InputError(f"keywords {sorted(bad)} are not valid for an offsets table (.csv); expected draft, "
                         f"n_x, n_girth, grading_x, grading_girth, symmetry, check")
    mesh = offsets_mesh(read_offsets_csv(path, draft=draft), n_x=n_x, n_girth=n_girth, **mesh_kw)
    mesh = apply_symmetry(mesh, parse_symmetry(symmetry), path)
    if check:
        check_mesh(mesh)
    return mesh


def write_mesh(mesh: Mesh, path, **kwargs) -> None:
    """Write ``mesh``, choosing the writer by the suffix of ``path``.

    .gdf → :func:`write_gdf`, .stl → :func:`write_stl`, anything else →
    :func:`write_meshio` (needs the extra ``shallowmass[mesh]``).

    Parameters
    ----------
    mesh : Mesh
    path : str or pathlib.Path
        Destination (replaced atomically).
    **kwargs
        Passed to the writer (e.g. binary, z_up, ulen [m], grav [m/s²], title).

    Returns
    -------
    None

    Raises
    ------
    InputError
        When ``path`` has no suffix, or from the writer.
    """
    suffix = Path(path).suffix.lower()
    if suffix == ".gdf":
        return write_gdf(mesh, path, **kwargs)
    if suffix == ".stl":
        return write_stl(mesh, path, **kwargs)
    if not suffix:
        raise InputError(f"path = {str(path)!r} has no suffix; expected '.gdf', '.stl' or a meshio format")
    return write_meshio(mesh, path, **kwargs)


def write_meshio(mesh: Mesh, path, *, z_up: bool = True) -> None:
    """Write the complete body in any format meshio writes, chosen by the suffix.

    (.obj, .ply, .vtk, .vtu, .off, ...), atomically (meshio writes a temporary file in
    the same directory, then os.replace). Quads are written as quad cells, triangles
    (a repeated corner) as triangle cells; symmetry images are included.

    Parameters
    ----------
    mesh : Mesh
    path : str or pathlib.Path
        Destination (replaced atomically).
    z_up : bool
        Write z up (the file convention) or in the solver frame.

    Raises
    ------
    MissingDependencyError
        When meshio is not installed.
    InputError
        When ``mesh`` is not a Mesh or meshio cannot write the suffix.
    """
    try:
        import meshio
    except ImportError:
        raise MissingDependencyError(
            f"writing {Path(path).suffix} files needs meshio: pip install 'shallowmass[mesh]' "
            f"(.gdf and .stl need nothing extra)") from None

    if not isinstance(mesh, Mesh):
        raise InputError(f"mesh must be a shallowmass.mesh.Mesh, got {type(mesh).__name__}")
    suffix = Path(path).suffix.lower()
    known = getattr(meshio, "extension_to_filetypes", None)
    if known is not None and suffix not in known:
        raise InputError(f"path suffix = {suffix!r} is not valid for writing; expected '.gdf', '.stl' or one "
                         f"of meshio's {sorted(known)}")
    m = complete(mesh) if mesh.symmetry else mesh
    pts = solver_to_file(m.vertices) if z_up else m.vertices
    tri = m.faces[:, 2] == m.faces[:, 3]
    cells = [c for c in (("quad", m.faces[~tri]), ("triangle", m.faces[tri][:, :3])) if len(c[1])]
    with atomic_path(path) as tmp:
        meshio.write_points_cells(tmp, pts, cells)


__all__ = [
    "read_mesh", "write_mesh", "write_meshio", "read_gdf", "write_gdf", "read_stl", "write_stl", "read_meshio",
    "clip_to_wetted", "file_to_solver", "solver_to_file", "atomic_write", "merge_close_vertices", "GRAVITY",
]

