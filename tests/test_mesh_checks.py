"""check_mesh: every defect raises MeshError naming it; keel-gap warning; symmetry detection."""
import warnings

import numpy as np
import pytest

from shallowmass.errors import AccuracyWarning, InputError, MeshError
from shallowmass.mesh import Mesh
from shallowmass.mesh.bodies import ellipsoid, ellipsoid_mesh, keel_resolution
from shallowmass.mesh.checks import check_mesh, detect_symmetry, keel_gap_ratio
from shallowmass.mesh.geometry import enclosed_volume


def body(symmetry=()):
    return ellipsoid(4.0, 1.0, 0.8, n_alpha=6, n_beta=12, symmetry=symmetry)


def replace(m, vertices=None, faces=None, symmetry=None):
    return Mesh(vertices=m.vertices if vertices is None else vertices,
                faces=m.faces if faces is None else faces,
                symmetry=m.symmetry if symmetry is None else symmetry, name="t")


@pytest.mark.parametrize("symmetry", [(), ("y",), ("y", "x"), ("x",)])
def test_generated_meshes_pass(symmetry):
    m = body(symmetry)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert check_mesh(m, h=100.0) is m
        check_mesh(m)


def test_nan_vertex():
    v = body().vertices.copy()
    v[5, 1] = np.nan
    with pytest.raises(MeshError, match="NaN or inf coordinates at indices 5"):
        check_mesh(replace(body(), vertices=v))


def test_index_out_of_range():
    m = body()
    f = m.faces.copy()
    f[3, 1] = len(m.vertices) + 2
    with pytest.raises(MeshError, match=r"panels 3 have vertex indices outside the valid range"):
        check_mesh(replace(m, faces=f))
    f = f.copy()
    f[3, 1] = -1
    with pytest.raises(MeshError, match="outside the valid range"):
        check_mesh(replace(m, faces=f))


def test_degenerate_panel():
    m = body()
    f = m.faces.copy()
    f[20] = f[20, 0]  # all four corners the same vertex
    with pytest.raises(MeshError, match=r"degenerate panels \(zero area\) 20"):
        check_mesh(replace(m, faces=f))


def test_panel_above_free_surface():
    m = body()
    v = m.vertices.copy()
    v[:, 2] -= 0.05  # lift the body: the waterline ring is now at z = −0.05 (above water)
    with pytest.raises(MeshError, match=r"reach above the free surface .*min z = -0.05"):
        check_mesh(replace(m, vertices=v))


def test_body_below_bottom():
    with pytest.raises(MeshError, match=r"reaches below the sea bottom: draft d = 0.8 m > depth h = 0.7 m"):
        check_mesh(body(), h=0.7)
    with pytest.raises(InputError, match="h = -1 is outside"):
        check_mesh(body(), h=-1.0)


def test_open_surface():
    m = body()
    with pytest.raises(MeshError, match="open surface: 4 edges belong to one panel only"):
        check_mesh(replace(m, faces=np.delete(m.faces, 30, axis=0)))
    # A half body without its declared symmetry is open along y = 0.
    half = body(("y",))
    with pytest.raises(MeshError, match="open surface"):
        check_mesh(replace(half, symmetry=()))


def test_symmetry_part_outside_declared_half():
    with pytest.raises(MeshError, match="declares symmetry 'y' but panels .* reach y < 0"):
        check_mesh(replace(body(), symmetry=("y",)))


def test_inconsistent_orientation():
    m = body()
    f = m.faces.copy()
    f[30] = f[30, ::-1]
    with pytest.raises(MeshError, match="inconsistent orientation: 4 interior edges"):
        check_mesh(replace(m, faces=f))


def test_non_manifold():
    m = body()
    f = np.concatenate([m.faces, m.faces[30:31]])
    with pytest.raises(MeshError, match="shared by more than two panels"):
        check_mesh(replace(m, faces=f))


def test_inverted_normals():
    m = body(("y",))
    with pytest.raises(MeshError, match=r"normals point into the body \(enclosed volume -"):
        check_mesh(replace(m, faces=m.faces[:, ::-1]))


def test_keel_gap_warning_says_what_resolution_does():
    a, b, c, h = 4.0, 1.0, 0.8, 0.88  # h/d = 1.1
    m = ellipsoid_mesh(a, b, c, 8)
    with pytest.warns(AccuracyWarning, match=r"too coarse for the keel–bottom gap.*h − d = 0.08 m.*resolution N ≥"):
        check_mesh(m, h=h)
    h = 1.5 * c  # a wider gap keeps the resolution search cheap
    n = keel_resolution(a, b, c, h)
    ratio, _ = keel_gap_ratio(ellipsoid_mesh(a, b, c, n), h)
    assert ratio <= 1.0 < keel_gap_ratio(ellipsoid_mesh(a, b, c, n - 1), h)[0]  # smallest such N
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_mesh(ellipsoid_mesh(a, b, c, n), h=h)
    with pytest.warns(AccuracyWarning, match="too coarse"):
        check_mesh(ellipsoid_mesh(a, b, c, n - 1), h=h)
    # Refining toward the keel meets the criterion with fewer panels.
    assert keel_resolution(a, b, c, h, refine_keel=0.5) < n
    with pytest.warns(AccuracyWarning, match="keel touches the sea bottom"):
        check_mesh(m, h=c)


def test_detect_symmetry_reduces_full_mesh():
    full = body()
    red = detect_symmetry(full)
    assert red.symmetry == ("y", "x") and red.n_panels * 4 == full.n_panels
    # Same panels: the reduced mesh completes the same volume to round-off.
    assert enclosed_volume(red) == pytest.approx(enclosed_volume(full), rel=1e-12)
    check_mesh(red)
    # Shifted off x = 0: only port/starboard symmetry remains.
    v = full.vertices + np.array([0.3, 0.0, 0.0])
    assert detect_symmetry(replace(full, vertices=v)).symmetry == ("y",)
    # One vertex moved off its mirror position: no symmetry found.
    v = full.vertices.copy()
    v[40] *= 1.01
    assert detect_symmetry(replace(full, vertices=v)).symmetry == ()
    # Already reduced in y: fore/aft found on top of it.
    assert detect_symmetry(body(("y",))).symmetry == ("y", "x")


def test_weld_closes_the_seams_of_full():
    from shallowmass.mesh.geometry import weld

    q = body(("y", "x"))
    check_mesh(q.full())  # Mesh.full() welds its seams: a closed surface
    w = weld(q.full())
    check_mesh(w)
    assert w.n_panels == 4 * q.n_panels and len(w.vertices) == len(body().vertices)
    assert enclosed_volume(w) == pytest.approx(enclosed_volume(q), rel=1e-13)


def test_complete_mirrors_warped_panels_exactly():
    from shallowmass.mesh.geometry import complete
    from shallowmass.mesh import kvlcc2_like, offsets_mesh

    half = offsets_mesh(kvlcc2_like(n_stations=21, n_heights=11), n_x=16, n_girth=6)  # warped quads
    full = complete(half)
    check_mesh(full)  # welded: closed except on the waterline
    assert full.n_panels == 2 * half.n_panels
    # Images keep their diagonal: the same polyhedron, so the volume and the sorted
    # centroid set are the mirror images to round-off.
    assert enclosed_volume(full) == pytest.approx(enclosed_volume(half), rel=1e-13)
    c = full.centroids[full.centroids[:, 1] < 0] * [1, -1, 1]
    key = lambda p: p[np.lexsort(np.round(p, 8).T)]
    assert np.allclose(key(c), key(half.centroids), atol=1e-9)
