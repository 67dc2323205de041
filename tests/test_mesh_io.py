"""Mesh files: GDF / STL / meshio readers and writers, frame conversion, clipping, corrupt files."""
import math
import struct
import sys

import numpy as np
import pytest

from shallowmass.errors import InputError, MeshError
from shallowmass.mesh import Mesh
from shallowmass.mesh.bodies import ellipsoid, ellipsoid_mesh
from shallowmass.mesh.checks import check_mesh
from shallowmass.mesh.geometry import edge_use, enclosed_volume
from shallowmass.mesh.io import (
    clip_to_wetted,
    read_gdf,
    read_mesh,
    read_stl,
    write_gdf,
    write_mesh,
    write_stl,
)

# Half of a box barge L = 2, B = 1, T = 0.3 in the WAMIT frame (z up, y >= 0 stored, ISY = 1),
# vertices counter-clockwise seen from the fluid (worked out by hand: bottom normal −z,
# side +y, ends ±x in the file frame).
BOX_GDF = """box barge half, WAMIT frame
1.0 9.80665
0 1
4
-1 0 -0.3   -1 0.5 -0.3   1 0.5 -0.3   1 0 -0.3
-1 0.5 -0.3   -1 0.5 0   1 0.5 0   1 0.5 -0.3
1 0 -0.3   1 0.5 -0.3   1 0.5 0   1 0 0
-1 0 -0.3   -1 0 0   -1 0.5 0   -1 0.5 -0.3
"""


def sorted_centroids(m):
    c = np.round(m.full().centroids, 9)
    return c[np.lexsort(c.T)]


def test_gdf_frame_conversion_on_a_box(tmp_path):
    p = tmp_path / "box.gdf"
    p.write_text(BOX_GDF)
    m = read_mesh(p)
    # The file's ISY; the box is fore/aft symmetric but its panels span x = 0, so "auto"
    # cannot halve it without cutting panels and keeps ("y",).
    assert m.symmetry == ("y",)
    m = read_gdf(p, symmetry=("y",))
    assert m.symmetry == ("y",) and m.n_panels == 4
    # Solver frame: z down, keel at z = T; stored half on y >= 0 after the mirror.
    assert m.draft == pytest.approx(0.3) and m.vertices[:, 2].min() == 0.0
    assert m.vertices[:, 1].min() == 0.0 and m.vertices[:, 1].max() == pytest.approx(0.5)
    bottom = np.argmax(m.centroids[:, 2])
    assert np.allclose(m.normals[bottom], [0, 0, 1])  # out of the body = into the fluid below
    side = np.argmax(m.centroids[:, 1])
    assert np.allclose(m.normals[side], [0, 1, 0])
    assert enclosed_volume(m) == pytest.approx(2.0 * 1.0 * 0.3, rel=1e-14)  # L·B·T exactly
    full = read_gdf(p, symmetry=())
    assert full.symmetry == () and full.n_panels == 8
    assert enclosed_volume(full) == pytest.approx(0.6, rel=1e-14)
    check_mesh(full)


def test_gdf_waterline_offset_and_clipping(tmp_path):
    # The same box with the keel at z = 0 and the waterline at z = 0.3 (file frame) ...
    shifted = []
    for line in BOX_GDF.splitlines()[4:]:
        t = np.array(line.split(), float).reshape(4, 3)
        t[:, 2] += 0.3
        shifted.append(" ".join(f"{x:g}" for x in t.ravel()))
    p = tmp_path / "keel0.gdf"
    p.write_text("\n".join(BOX_GDF.splitlines()[:4] + shifted) + "\n")
    m = read_gdf(p, waterline=0.3, symmetry=("y",))
    assert m.draft == pytest.approx(0.3) and enclosed_volume(m) == pytest.approx(0.6, rel=1e-12)
    # ... and read with the waterline at 0.2: the part above it is cut off (T = 0.2).
    m = read_gdf(p, waterline=0.2, symmetry=("y",))
    assert m.draft == pytest.approx(0.2) and enclosed_volume(m) == pytest.approx(2 * 1 * 0.2, rel=1e-12)
    assert m.vertices[:, 2].min() == 0.0


@pytest.mark.parametrize("symmetry", [(), ("y",), ("y", "x")])
def test_gdf_round_trip(tmp_path, symmetry):
    m = ellipsoid(5.0, 1.25, 1.0, n_alpha=6, n_beta=10, symmetry=symmetry)
    p = tmp_path / "e.gdf"
    write_gdf(m, p)
    r = read_gdf(p, symmetry=symmetry)
    assert r.symmetry == m.symmetry and r.n_panels == m.n_panels
    # %.17g text: the geometry comes back to round-off.
    assert np.allclose(sorted_centroids(r), sorted_centroids(m), atol=1e-12)
    assert enclosed_volume(r) == pytest.approx(enclosed_volume(m), rel=1e-13)
    text = p.read_text().splitlines()
    assert text[2].split()[:2] == [str(int("x" in symmetry)), str(int("y" in symmetry))]
    z = np.array(" ".join(text[4:]).split(), float).reshape(-1, 3)[:, 2]
    assert z.max() <= 0.0  # WAMIT z up: the wetted body lies below z = 0 in the file


@pytest.mark.parametrize("binary", [True, False])
def test_stl_round_trip(tmp_path, binary):
    m = ellipsoid_mesh(4.0, 1.0, 0.8, 6, symmetry=("y", "x"))
    p = tmp_path / "e.stl"
    write_stl(m, p, binary=binary)
    r = read_mesh(p)  # auto: the mirrored triangulation is detected panel by panel
    assert r.symmetry == ("y", "x")
    nk = _keel_tris(m)
    n_tri = 2 * (m.n_panels - nk) + nk  # each quad split in two, keel triangles kept
    assert r.n_panels == n_tri
    # ascii %.17g: round-off; binary float32: relative 1e-7 per coordinate → volume to 1e-6.
    tol = 1e-6 if binary else 1e-13
    assert enclosed_volume(r) == pytest.approx(enclosed_volume(m), rel=tol)
    if binary:
        data = p.read_bytes()
        (n,) = struct.unpack_from("<I", data, 80)
        xyz = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]),
                            offset=84)["v"].reshape(-1, 3)
        assert n == 4 * n_tri  # complete body written
        assert xyz[:, 2].max() <= 1e-7  # z up in the file


def _keel_tris(m):
    return int(np.sum(m.faces[:, 2] == m.faces[:, 3]))


def test_clip_octahedron_exact():
    # Octahedron |x| + |y| + |z − δ| <= 1 (z down): triangles cross z = 0 anywhere.
    # Exact wetted volume 4/3 − (2/3)(1 − δ)³ (the cap above water is a square pyramid).
    for delta in (0.0, 0.37, 0.81):
        v = np.array([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
        v[:, 2] += delta
        tri = []
        for k in range(4):
            a, b = k, (k + 1) % 4
            tri.append([a, b, 4])  # lower half: normals down/outward
            tri.append([b, a, 5])  # upper half
        m = Mesh(vertices=v, faces=np.array(tri), name="oct")
        assert enclosed_volume(m) == pytest.approx(4 / 3, rel=1e-14)  # orientation check
        w = clip_to_wetted(m)
        exact = 4 / 3 - 2 / 3 * (1 - delta) ** 3
        assert enclosed_volume(w) == pytest.approx(exact, rel=1e-13)
        assert w.vertices[:, 2].min() == 0.0
        check_mesh(w)  # closed except on the new waterline, consistently oriented


def test_clip_sunk_closed_ellipsoid_matches_segment_volume():
    # Closed ellipsoid (wetted half + its mirror in z = 0), sunk by δ: the part below z = 0
    # is the segment of volume πab[c + δ − (c³ + δ³)/(3c²)] (integral of the sections).
    a, b, c, delta = 3.0, 1.0, 1.0, 0.23
    errs = []
    for n in (8, 16):
        low = ellipsoid_mesh(a, b, c, n, symmetry=())
        up = Mesh(vertices=low.vertices * [1, 1, -1], faces=low.faces[:, ::-1])
        v = np.concatenate([low.vertices, up.vertices]) + [0, 0, delta]
        closed = Mesh(vertices=v, faces=np.concatenate([low.faces, up.faces + len(low.vertices)]))
        w = clip_to_wetted(closed)
        exact = math.pi * a * b * (c + delta - (c ** 3 + delta ** 3) / (3 * c * c))
        errs.append(abs(enclosed_volume(w) / exact - 1))
        edges, count, _ = edge_use(w)
        # open edges: the cut waterline (z = 0) and the unwelded seam of the two halves,
        # which now lies at z = δ; nothing else.
        z = w.vertices[edges[count == 1]][:, :, 2]
        assert np.all((z == 0.0) | np.isclose(z, delta))
    # Inscribed polyhedron: second order (measured 1.55 % at N = 8, 0.41 % at N = 16, ratio 3.7);
    # bound 0.5 % at N = 16 and a ratio above 3 (first order would give 2).
    assert errs[1] < 5e-3 and errs[0] / errs[1] > 3.0


@pytest.mark.parametrize("suffix", [".obj", ".vtk"])
def test_meshio_round_trip(tmp_path, suffix):
    pytest.importorskip("meshio")
    m = ellipsoid_mesh(4.0, 1.0, 0.8, 6)  # quads and keel triangles
    p = tmp_path / f"e{suffix}"
    write_mesh(m, p)
    assert sorted(x.name for x in tmp_path.iterdir()) == [p.name]  # no temporary left
    r = read_mesh(p)
    # Planar quads (ellipsoid grid) mirror exactly: "auto" finds fore/aft symmetry too.
    assert r.symmetry == ("y", "x") and 2 * r.n_panels == m.n_panels
    # .obj is text with ~1e-9 relative precision here; .vtk (ascii by default) similar.
    assert enclosed_volume(r) == pytest.approx(enclosed_volume(m), rel=1e-8)


def test_missing_meshio_is_a_clear_error(tmp_path, monkeypatch):
    p = tmp_path / "e.obj"
    p.write_text("v 0 0 0\n")
    monkeypatch.setitem(sys.modules, "meshio", None)  # makes `import meshio` fail
    with pytest.raises(ModuleNotFoundError, match=r"needs meshio: pip install 'shallowmass\[mesh\]'"):
        read_mesh(p)
    with pytest.raises(ModuleNotFoundError, match=r"writing .obj files needs meshio"):
        write_mesh(ellipsoid_mesh(1.0, 1.0, 1.0, 4), p)


def test_corrupt_and_bad_files(tmp_path):
    m = ellipsoid_mesh(4.0, 1.0, 0.8, 4)
    p = tmp_path / "e.stl"
    write_stl(m, p)
    data = p.read_bytes()
    p.write_bytes(data[:-7])
    with pytest.raises(MeshError, match="truncated or corrupt"):
        read_stl(p)
    write_stl(m, p, binary=False)
    text = p.read_text()
    p.write_text(text[: len(text) // 2])
    with pytest.raises(MeshError, match="no 'endsolid'"):
        read_stl(p)
    p.write_text(text.replace("vertex", "vertexx", 1))
    with pytest.raises(MeshError, match="corrupt ascii STL"):
        read_stl(p)
    g = tmp_path / "e.gdf"
    write_gdf(m, g)
    lines = g.read_text().splitlines()
    g.write_text("\n".join(lines[:-1]) + "\n")
    with pytest.raises(MeshError, match=r"NPAN = \d+ needs \d+ coordinates, found"):
        read_gdf(g)
    g.write_text("\n".join(lines[:5] + ["1 2 nan?"] + lines[6:]) + "\n")
    with pytest.raises(MeshError, match="non-numeric"):
        read_gdf(g)
    g.write_text("title\n1 9.81\n0 2\n1\n")
    with pytest.raises(MeshError, match="ISY = 2: each must be 0 or 1"):
        read_gdf(g)
    with pytest.raises(InputError, match="is not an existing file"):
        read_mesh(tmp_path / "missing.gdf")
    with pytest.raises(InputError, match="z_up = False is not valid for .gdf"):
        write_gdf(m, g) or read_mesh(g, z_up=False)
    with pytest.raises(InputError, match="suffix = '.xyz' is not valid"):
        write_mesh(m, tmp_path / "e.xyz")


def test_defects_in_files_are_reported(tmp_path):
    m = ellipsoid_mesh(4.0, 1.0, 0.8, 4, symmetry=())
    holed = Mesh(vertices=m.vertices, faces=np.delete(m.faces, 10, axis=0), name="holed")
    p = tmp_path / "h.gdf"
    write_gdf(holed, p)
    with pytest.raises(MeshError, match="open surface"):
        read_mesh(p)
    assert read_mesh(p, check=False).n_panels == holed.n_panels  # on request, unchecked
    # Asking for a symmetry the body does not have.
    shifted = Mesh(vertices=m.vertices + [0.5, 0, 0], faces=m.faces)
    write_gdf(shifted, p)
    with pytest.raises(MeshError, match=r"symmetry \('x',\) requested but the mesh is not mirror-symmetric"):
        read_mesh(p, symmetry=("x",))


def test_writes_are_atomic(tmp_path):
    m = ellipsoid_mesh(1.0, 1.0, 1.0, 4)
    with pytest.raises(FileNotFoundError):
        write_gdf(m, tmp_path / "no_such_dir" / "e.gdf")
    p = tmp_path / "e.gdf"
    p.write_text("old")
    write_gdf(m, p)
    assert p.read_text() != "old" and sorted(x.name for x in tmp_path.iterdir()) == ["e.gdf"]


def closed_box(L=4.0, B=2.0, z0=-3.0, z1=2.0):
    """Closed box x ∈ [−L/2, L/2], y ∈ [−B/2, B/2], z ∈ [z0, z1] (solver frame), one quad
    per face, counter-clockwise seen from outside."""
    x, y = L / 2, B / 2
    v = np.array([[-x, -y, z0], [x, -y, z0], [x, y, z0], [-x, y, z0],
                  [-x, -y, z1], [x, -y, z1], [x, y, z1], [-x, y, z1]], float)
    f = np.array([[4, 5, 6, 7], [0, 3, 2, 1], [0, 1, 5, 4], [2, 3, 7, 6], [1, 2, 6, 5], [0, 4, 7, 3]])
    m = Mesh(vertices=v, faces=f, name="box")
    assert enclosed_volume(m) > 0  # orientation of the hand-written faces
    return m


@pytest.mark.parametrize("binary", [True, False])
def test_stl_with_above_water_part_is_cut_at_the_waterline(tmp_path, binary):
    m = closed_box()  # 3 m freeboard (z < 0) and 2 m draft
    p = tmp_path / "box.stl"
    write_stl(m, p, binary=binary)
    r = read_mesh(p, symmetry=())
    # The deck is dropped and the sides cut at z = 0: exactly the box below water.
    assert r.draft == pytest.approx(2.0) and r.vertices[:, 2].min() == 0.0
    assert enclosed_volume(r) == pytest.approx(4.0 * 2.0 * 2.0, rel=1e-6)  # float32 in binary
    # The same file, read as if the waterline were 1 m higher (file z up): T = 3 m.
    r = read_mesh(p, symmetry=(), waterline=1.0)
    assert enclosed_volume(r) == pytest.approx(4.0 * 2.0 * 3.0, rel=1e-6)
    # A file numbered clockwise (every panel reversed) is refused, and read with flip_normals.
    flipped = Mesh(vertices=m.vertices, faces=m.faces[:, ::-1])
    write_stl(flipped, p, binary=binary)
    with pytest.raises(MeshError, match="normals point into the body"):
        read_mesh(p, symmetry=())
    r = read_mesh(p, symmetry=(), flip_normals=True)
    assert enclosed_volume(r) == pytest.approx(16.0, rel=1e-6)


def test_binary_stl_with_nan_is_refused(tmp_path):
    m = closed_box()
    p = tmp_path / "nan.stl"
    write_stl(m, p)
    data = bytearray(p.read_bytes())
    data[84 + 12: 84 + 16] = struct.pack("<f", float("nan"))  # first vertex x of facet 0
    p.write_bytes(bytes(data))
    with pytest.raises(MeshError, match=r"NaN or inf coordinates in 1 panels \(panel numbers in the file, from 0: \[0\]\)"):
        read_stl(p)


def test_read_mesh_dispatches_offsets_csv(tmp_path):
    from shallowmass.mesh.offsets import offsets_mesh, write_offsets_csv
    from shallowmass.mesh.tanker import kvlcc2_like

    off = kvlcc2_like(n_stations=21, n_heights=11)
    p = tmp_path / "hull.csv"
    write_offsets_csv(off, p)
    m = read_mesh(p, n_x=20, n_girth=8)
    assert m.symmetry == ("y",)  # the form is not fore/aft symmetric
    ref = offsets_mesh(off, n_x=20, n_girth=8)
    assert enclosed_volume(m) == pytest.approx(enclosed_volume(ref), rel=1e-14)  # same table, same mesh
    full = read_mesh(p, symmetry=(), n_x=20, n_girth=8)
    assert full.symmetry == () and enclosed_volume(full) == pytest.approx(enclosed_volume(ref), rel=1e-12)
    with pytest.raises(InputError, match="not valid for an offsets table"):
        read_mesh(p, z_up=True)
