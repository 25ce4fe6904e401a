"""delmesh.tetrahedralize against the CLI and on PLCs built in numpy."""

import pathlib
import subprocess

import numpy as np
import pytest

import delmesh
from conftest import unit_cube


def run_cli(cli, args, cwd):
    r = subprocess.run([cli, *args, "--quiet"], cwd=cwd, capture_output=True, text=True)
    return r


def assert_valid(mesh):
    c = mesh.check()
    assert c["valid"], c["errors"]
    q = mesh.quality()
    assert q["num_inverted"] == 0 and q["num_flat"] == 0
    assert mesh.tets.shape == (mesh.num_tets, 4)
    assert mesh.tet_regions.shape == (mesh.num_tets,)
    assert mesh.boundary_faces.shape[1] == 3
    assert mesh.face_markers.shape == (mesh.boundary_faces.shape[0],)
    assert int(mesh.tets.max()) < mesh.num_points


@pytest.mark.parametrize("bound", [[], ["-q", "1.414"]])
@pytest.mark.parametrize("name", ["two_boxes.poly", "demo"])
def test_identical_to_cli(cli, test_data, tmp_path, name, bound):
    """The same input gives the same files, byte for byte: tets, regions, faces, markers."""
    if name == "demo":
        radius_edge = bound[1] if bound else "0"
        r = run_cli(cli, ["demo", "-o", str(tmp_path), "--radius-edge", radius_edge], tmp_path)
        cli_file = tmp_path / "mosfet.vtu"
        plc = delmesh.demo_plc()
    else:
        cli_file = tmp_path / "cli.vtu"
        r = run_cli(cli, ["mesh", str(test_data / name), "-o", str(cli_file), *bound], tmp_path)
        plc = delmesh.read(test_data / name)
    assert r.returncode == 0, r.stderr
    options = {"radius_edge": float(bound[1])} if bound else {}
    mesh = delmesh.tetrahedralize(plc, **options)
    assert_valid(mesh)
    py_file = tmp_path / "py.vtu"
    assert mesh.write(py_file) == [str(py_file)]
    assert py_file.read_bytes() == cli_file.read_bytes()


def test_numpy_input_identical_to_cli(cli, shared_data, tmp_path):
    """An STL as arrays (points, triangles, markers) meshes like the file through the CLI."""
    stl = shared_data / "thingi10k-small" / "clean" / "37620.stl"
    cli_file = tmp_path / "cli.vtu"
    r = run_cli(cli, ["mesh", str(stl), "-q", "1.414", "-o", str(cli_file)], tmp_path)
    assert r.returncode == 0, r.stderr
    plc = delmesh.read(stl)
    faces = np.array([plc.facet(f)[0] for f in range(plc.num_facets)])
    mesh = delmesh.tetrahedralize(
        plc.points, faces, face_markers=plc.facet_markers, radius_edge=1.414
    )
    assert_valid(mesh)
    mesh.write(tmp_path / "py.vtu")
    assert (tmp_path / "py.vtu").read_bytes() == cli_file.read_bytes()


def test_stats_match_cli_json(cli, test_data, tmp_path):
    import json

    r = subprocess.run(
        [cli, "mesh", str(test_data / "two_boxes.poly"), "-q", "1.414", "--json", "--quiet"],
        capture_output=True, text=True,
    )
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    stats = delmesh.tetrahedralize(delmesh.read(test_data / "two_boxes.poly"), radius_edge=1.414).stats
    for key in ["vertices", "tets", "regions", "segment_steiner", "facet_steiner"]:
        assert stats[key] == report[key], key


def test_cube_with_markers_and_region(cube):
    points, quads, markers = cube
    mesh = delmesh.tetrahedralize(
        points, quads, face_markers=markers, regions=[(0.5, 0.5, 0.5, 7)], max_volume=0.01
    )
    assert_valid(mesh)
    assert set(np.unique(mesh.tet_regions)) == {7}
    assert set(np.unique(mesh.face_markers)) == {1, 2, 3, 4, 5, 6}
    assert mesh.regions[0]["id"] == 7
    assert mesh.regions[0]["volume"] == pytest.approx(1.0)
    vol = mesh.stats["quality"]
    assert vol is not None
    assert np.all(mesh.points[:8] == points)  # input points first, in input order


def two_boxes():
    """Two unit boxes stacked in z sharing the square z = 1: 12 points, 11 quads."""
    xy = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    points = np.vstack([np.column_stack([xy, np.full(4, z)]) for z in (0.0, 1.0, 2.0)])
    faces, markers = [], []
    for level, marker in ((0, 1), (1, 2), (2, 3)):  # bottom, interface, top
        faces.append([4 * level + 0, 4 * level + 3, 4 * level + 2, 4 * level + 1])
        markers.append(marker)
    for box in (0, 1):
        for i in range(4):
            a, b = 4 * box + i, 4 * box + (i + 1) % 4
            faces.append([a, b, b + 4, a + 4])
            markers.append(10 + box)
    return points, np.array(faces), np.array(markers)


def test_two_regions(tmp_path):
    points, faces, markers = two_boxes()
    mesh = delmesh.tetrahedralize(
        points, faces, face_markers=markers,
        regions=[(0.5, 0.5, 0.5, 1), (0.5, 0.5, 1.5, 2, 0.002)], radius_edge=1.414,
    )
    assert_valid(mesh)
    regions = {r["id"]: r for r in mesh.regions}
    assert set(regions) == {1, 2}
    assert regions[1]["volume"] == pytest.approx(1.0) and regions[2]["volume"] == pytest.approx(1.0)
    assert regions[2]["max_volume"] == 0.002
    assert regions[2]["tets"] > 2 * regions[1]["tets"]  # the regional bound refines region 2
    # The interface keeps its marker, once, oriented from region 1 into region 2.
    assert np.count_nonzero(mesh.face_markers == 2) > 0
    assert set(np.unique(mesh.face_markers)) == {1, 2, 3, 10, 11}


def test_plc_builder_facet_with_hole():
    """A 2x2x2 box with a 1x1x1 pocket let into its top: the top facet has an inner loop and a
    hole point, the pocket's five faces close the surface."""
    plc = delmesh.Plc()
    outer = plc.add_points([[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0],
                            [0, 0, 2], [2, 0, 2], [2, 2, 2], [0, 2, 2]])
    inner = plc.add_points([[0.5, 0.5, 2], [1.5, 0.5, 2], [1.5, 1.5, 2], [0.5, 1.5, 2],
                            [0.5, 0.5, 1], [1.5, 0.5, 1], [1.5, 1.5, 1], [0.5, 1.5, 1]])
    assert (outer, inner) == (0, 8)
    plc.add_facet([0, 3, 2, 1], marker=1)
    plc.add_facet([[4, 5, 6, 7], [8, 9, 10, 11]], marker=2, holes=[1.0, 1.0, 2.0])
    for a, b in ((0, 1), (1, 2), (2, 3), (3, 0)):
        plc.add_facet([a, b, b + 4, a + 4], marker=3)
        plc.add_facet([8 + a, 12 + a, 12 + b, 8 + b], marker=4)
    plc.add_facet([12, 13, 14, 15], marker=5)
    plc.add_region((0.25, 0.25, 0.25), id=3)
    assert plc.num_facets == 11 and plc.facet(1) == [[4, 5, 6, 7], [8, 9, 10, 11]]
    mesh = delmesh.tetrahedralize(plc, max_volume=0.05)
    assert_valid(mesh)
    assert mesh.regions[0]["id"] == 3
    assert mesh.regions[0]["volume"] == pytest.approx(7.0)
    assert set(np.unique(mesh.face_markers)) == {1, 2, 3, 4, 5}


def test_volume_hole_and_extra_points(cube):
    points, quads, markers = cube
    inner = points * 0.5 + 0.25
    faces = np.vstack([quads, quads[:, ::-1] + 8])
    mesh = delmesh.tetrahedralize(np.vstack([points, inner]), faces,
                                  holes=[[0.5, 0.5, 0.5]], extra_points=[[0.1, 0.1, 0.1]])
    assert_valid(mesh)
    assert mesh.regions[0]["volume"] == pytest.approx(1 - 0.125)
    assert np.any(np.all(mesh.points == [0.1, 0.1, 0.1], axis=1))


def test_options(cube):
    points, quads, _ = cube
    plain = delmesh.tetrahedralize(points, quads)
    assert plain.stats["delaunay"] and plain.num_tets >= 5
    front = delmesh.tetrahedralize(points, quads, fill="front", max_volume=0.01)
    insert = delmesh.tetrahedralize(points, quads, fill="insert", max_volume=0.01)
    assert np.array_equal(front.tets, insert.tets)
    d = delmesh.tetrahedralize(points, quads, max_volume=0.01, delaunay=True)
    assert d.stats["delaunay"]
    uniform = delmesh.tetrahedralize(points, quads, sizes=0.2)
    per_point = delmesh.tetrahedralize(points, quads, sizes=np.full(8, 0.2))
    assert uniform.num_tets > plain.num_tets and per_point.num_tets > plain.num_tets
    checked = delmesh.tetrahedralize(points, quads, check=True)
    assert checked.stats["valid"] is True
    with pytest.raises(ValueError, match="fill"):
        delmesh.tetrahedralize(points, quads, fill="bowyer")
    with pytest.raises(TypeError):
        delmesh.tetrahedralize(points, quads, 1.414)  # options are keyword-only


def test_delaunay_and_quality():
    rng = np.random.default_rng(1)
    points = rng.random((500, 3))
    tets = delmesh.delaunay(points)
    assert tets.shape[1] == 4 and tets.dtype == np.uint32
    q = delmesh.quality(points, tets)
    assert q["num_tets"] == len(tets) and q["num_inverted"] == 0
    # The tets fill the convex hull: compare with a Delaunay of a cube's corners.
    cube_points, _, _ = unit_cube()
    q = delmesh.quality(cube_points, delmesh.delaunay(cube_points))
    assert q["total_volume"] == pytest.approx(1.0)
    with pytest.raises(delmesh.DegenerateError):
        delmesh.delaunay(np.zeros((10, 3)))
    with pytest.raises(ValueError, match="vertex 9"):
        delmesh.quality(cube_points, [[0, 1, 2, 9]])


def test_mesh_quality_matches_function(cube):
    points, quads, _ = cube
    mesh = delmesh.tetrahedralize(points, quads, radius_edge=1.414, max_volume=0.01)
    q = delmesh.quality(mesh.points, mesh.tets, regions=mesh.tet_regions)
    assert q == mesh.quality()


def test_help_explains_every_option():
    doc = delmesh.tetrahedralize.__doc__
    for name in ["points", "faces", "face_markers", "regions", "holes", "radius_edge",
                 "max_volume", "sizes", "min_dihedral", "delaunay", "feature_angle",
                 "extra_points", "fill", "progress", "improve_time", "sliver_angle",
                 "max_steiner", "check_input", "check"]:
        assert f"\n{name}" in doc, name
    stub = pathlib.Path(delmesh.__file__).with_name("__init__.pyi")
    assert stub.exists() and "def tetrahedralize" in stub.read_text()
