"""Geometry helpers: face canonicalisation, vertex merging, exact polyhedron volume."""
import numpy as np
import pytest

from shallowmass.mesh import Mesh
from shallowmass.mesh.geometry import canonical_faces, enclosed_volume, merge_close_vertices


def canonical_loop(f):
    """Reference: drop corners equal to the previous one (cyclically); keep >= 3 distinct."""
    ids = [int(x) for k, x in enumerate(f) if x != f[k - 1]]
    if len(set(ids)) < 3:
        return None
    return ids + [ids[-1]] * (4 - len(ids))


def test_canonical_faces_matches_a_per_face_loop():
    rng = np.random.default_rng(1)
    f = rng.integers(0, 4, size=(5000, 4))  # many repeated corners
    out, dropped = canonical_faces(f)
    ref = [canonical_loop(row) for row in f]
    assert dropped == [i for i, r in enumerate(ref) if r is None]
    assert np.array_equal(out, np.array([r for r in ref if r is not None]))
    tri, _ = canonical_faces(np.array([[0, 1, 2]]))
    assert tri.tolist() == [[0, 1, 2, 2]]


def test_merge_close_vertices_is_transitive_and_keeps_the_first():
    v = np.array([[0, 0, 0], [1e-7, 0, 0], [2e-7, 0, 0], [1, 0, 0], [1, 1, 0]], float)
    f = np.array([[0, 3, 4, 4], [2, 3, 4, 4]])
    nv, nf = merge_close_vertices(v, f, 1.5e-7)  # 0–1 and 1–2 close, 0–2 not: one group
    assert len(nv) == 3 and np.array_equal(nv[0], v[0])
    assert np.array_equal(nf[0], nf[1])


def test_enclosed_volume_of_a_unit_tetrahedron_corner():
    # Tetrahedron with three faces in the planes x = 0, y = 0, z = 0 (all through the
    # origin) and the slanted face only stored: volume 1/6 exactly.
    v = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    m = Mesh(vertices=v, faces=np.array([[0, 1, 2]]))
    assert enclosed_volume(m) == pytest.approx(1 / 6, rel=1e-15)
    assert enclosed_volume(Mesh(vertices=v, faces=np.array([[0, 2, 1]]))) == pytest.approx(-1 / 6, rel=1e-15)


def test_mesh_and_green_modules_import_without_cycles():
    # issue 11: mesh.mesh <-> geometry and io <-> offsets <-> tanker were import circles;
    # the shared pieces now live below both (mesh/welding.py, Mesh-level weld/complete,
    # fileio). Every import counts, also those inside functions (a lazy import still
    # ties two modules together).
    import ast
    import pathlib

    import shallowmass

    pkg = pathlib.Path(shallowmass.__file__).parent
    edges = {}
    for sub in ("mesh", "green"):
        for f in (pkg / sub).glob("*.py"):
            if f.name == "__init__.py":
                continue
            mod = f"{sub}.{f.stem}"
            deps = set()
            for node in ast.walk(ast.parse(f.read_text())):
                if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module:
                    deps.add(f"{sub}.{node.module.split('.')[0]}")
                elif isinstance(node, ast.ImportFrom) and node.level == 1:
                    deps.update(f"{sub}.{a.name}" for a in node.names)
            edges[mod] = deps & {f"{sub}.{p.stem}" for p in (pkg / sub).glob("*.py")}

    def reaches(a, b, seen=()):
        return any(n == b or (n not in seen and reaches(n, b, seen + (n,))) for n in edges.get(a, ()))

    cycles = sorted(m for m in edges if reaches(m, m))
    assert cycles == [], cycles
