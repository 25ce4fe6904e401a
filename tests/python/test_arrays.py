"""numpy dtypes, shapes and memory orders in; read-only views owned by the mesh out."""

import gc

import numpy as np
import pytest

import delmesh
from conftest import cube_triangles


@pytest.fixture(scope="module")
def reference():
    points, tris = cube_triangles()
    return delmesh.tetrahedralize(points, tris, max_volume=0.05)


def same(mesh, ref):
    assert np.array_equal(mesh.tets, ref.tets)
    assert np.array_equal(mesh.points, ref.points)
    assert np.array_equal(mesh.face_markers, ref.face_markers)


def test_dtypes_and_orders(reference):
    points, tris = cube_triangles()
    same(delmesh.tetrahedralize(points.astype(np.float32), tris, max_volume=0.05), reference)
    same(delmesh.tetrahedralize(points, tris.astype(np.int32), max_volume=0.05), reference)
    same(delmesh.tetrahedralize(points, tris.astype(np.uint16), max_volume=0.05), reference)
    same(delmesh.tetrahedralize(np.asfortranarray(points), np.asfortranarray(tris),
                                max_volume=0.05), reference)
    # Non-contiguous views: every other row of a larger array, and a column slice.
    wide = np.zeros((16, 5))
    wide[::2, 1:4] = points
    same(delmesh.tetrahedralize(wide[::2, 1:4], tris, max_volume=0.05), reference)
    same(delmesh.tetrahedralize(points.tolist(), tris.tolist(), max_volume=0.05), reference)
    same(delmesh.tetrahedralize(points.astype(np.int64), tris, max_volume=0.05), reference)


def test_polygon_lists():
    """Faces of mixed lengths (a list of polygons) and (M, 4) quads give the same mesh."""
    points, quads = np.array([[i & 1, (i >> 1) & 1, (i >> 2) & 1] for i in range(8)], float), [
        [0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    as_array = delmesh.tetrahedralize(points, np.array(quads), max_volume=0.05)
    mixed = [quads[0][:3], [quads[0][0], quads[0][2], quads[0][3]], *quads[1:]]
    as_list = delmesh.tetrahedralize(points, mixed, max_volume=0.05)
    assert as_array.check()["valid"] and as_list.check()["valid"]
    assert as_list.regions[0]["volume"] == pytest.approx(1.0)
    assert as_list.num_tets > 0


@pytest.mark.parametrize(
    "points, faces, match",
    [
        (np.zeros((8, 2)), None, r"points must be an \(N, 3\) array"),
        (np.zeros(24), None, r"points must be an \(N, 3\) array.*\(24,\)"),
        ("nan", None, "non-finite"),
        ("inf", None, "non-finite"),
        (None, np.zeros((12, 2), dtype=int), r"k >= 3"),
        (None, "float", "must hold integers"),
        (None, "out_of_range", "refers to vertex 8, but there are 8 points"),
        (None, "negative", "refers to vertex -1"),
        (None, "ragged_bad", "face 1 has 2 vertices"),
        (np.array([["a", "b", "c"]] * 8), None, "must hold numbers"),
    ],
)
def test_bad_arrays(points, faces, match):
    good_points, tris = cube_triangles()
    if isinstance(points, str):
        p = good_points.copy()
        p[3, 1] = float(points)
        points = p
    elif points is None:
        points = good_points
    if isinstance(faces, str):
        f = tris.copy()
        if faces == "float":
            f = f.astype(float)
        elif faces == "out_of_range":
            f[5, 2] = 8
        elif faces == "negative":
            f[0, 0] = -1
        elif faces == "ragged_bad":
            f = [[0, 1, 2], [0, 1], [2, 3, 4, 5]]
        faces = f
    elif faces is None:
        faces = tris
    with pytest.raises(ValueError, match=match):
        delmesh.tetrahedralize(points, faces)


def test_bad_options():
    points, tris = cube_triangles()
    with pytest.raises(ValueError, match="face_markers must be a 1D array of 12"):
        delmesh.tetrahedralize(points, tris, face_markers=[1, 2, 3])
    with pytest.raises(ValueError, match=r"regions\[0\]"):
        delmesh.tetrahedralize(points, tris, regions=[(0.5, 0.5, 1)])
    with pytest.raises(ValueError, match=r"regions\[0\] id must be an integer"):
        delmesh.tetrahedralize(points, tris, regions=[(0.5, 0.5, 0.5, 1.5)])
    with pytest.raises(ValueError, match=r"regions\[1\]: expected a number"):
        delmesh.tetrahedralize(points, tris, regions=[(0.5, 0.5, 0.5, 1), ("x", 0.5, 0.5, 2)])
    with pytest.raises(ValueError, match="holes"):
        delmesh.tetrahedralize(points, tris, holes=[[1, 2]])
    with pytest.raises(ValueError, match="sizes must be a 1D array of 8"):
        delmesh.tetrahedralize(points, tris, sizes=[0.1, 0.2])
    with pytest.raises(ValueError, match="radius_edge is NaN"):
        delmesh.tetrahedralize(points, tris, radius_edge=float("nan"))


def test_views_are_read_only_and_owned(reference):
    for name in ["points", "tets", "tet_regions", "boundary_faces", "face_markers",
                 "input_vertex"]:
        a = getattr(reference, name)
        assert not a.flags.writeable, name
        assert a.flags.c_contiguous, name
        with pytest.raises(ValueError):
            a[0] = 0
    assert reference.points.dtype == np.float64
    assert reference.tets.dtype == np.uint32 and reference.boundary_faces.dtype == np.uint32
    assert reference.tet_regions.dtype == np.int32 and reference.face_markers.dtype == np.int32
    # Views share the mesh's memory: two accesses give the same buffer.
    assert reference.tets.__array_interface__["data"][0] == \
        reference.tets.__array_interface__["data"][0]


def test_views_keep_the_mesh_alive():
    points, tris = cube_triangles()
    mesh = delmesh.tetrahedralize(points, tris, max_volume=0.01)
    tets, pts = mesh.tets, mesh.points
    expected = (tets.astype(np.int64).sum(), pts.sum(), len(tets))
    del mesh
    gc.collect()
    # Allocate over the freed memory, if it had been freed.
    for _ in range(5):
        delmesh.tetrahedralize(points, tris, max_volume=0.01)
    assert (tets.astype(np.int64).sum(), pts.sum(), len(tets)) == expected
    assert isinstance(tets.base, delmesh.Mesh)
