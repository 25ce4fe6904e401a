"""Reading, writing, meshio, errors with their reports, cancellation and memory."""

import os
import subprocess
import threading
import time
import _thread

import numpy as np
import pytest

import delmesh
from conftest import cube_triangles, unit_cube

meshio = pytest.importorskip("meshio")


def test_meshio_round_trip(tmp_path):
    points, quads, markers = unit_cube()
    mesh = delmesh.tetrahedralize(points, quads, face_markers=markers,
                                  regions=[(0.5, 0.5, 0.5, 4)], max_volume=0.02)
    m = mesh.to_meshio()
    assert m.cells_dict["tetra"].dtype == np.int64
    assert np.array_equal(m.cells_dict["tetra"], mesh.tets)
    assert np.array_equal(m.cells_dict["triangle"], mesh.boundary_faces)
    assert np.array_equal(m.cell_data_dict["region"]["tetra"], mesh.tet_regions)
    assert np.array_equal(m.cell_data_dict["marker"]["triangle"], mesh.face_markers)
    path = tmp_path / "m.vtu"
    meshio.write(path, m)
    back = meshio.read(path)
    assert np.array_equal(back.points, mesh.points)
    assert np.array_equal(back.cells_dict["tetra"], mesh.tets)
    assert np.array_equal(back.cell_data_dict["region"]["tetra"], mesh.tet_regions)
    assert np.array_equal(back.cell_data_dict["marker"]["triangle"], mesh.face_markers)
    # delmesh's own Gmsh file, read by meshio: physical groups per region and marker.
    mesh.write(tmp_path / "own.msh")
    msh = meshio.read(tmp_path / "own.msh")
    assert np.array_equal(msh.cells_dict["tetra"], mesh.tets)
    assert np.array_equal(msh.cell_data_dict["gmsh:physical"]["tetra"], mesh.tet_regions)
    # Triangles are grouped by marker there: compare (face, marker) pairs as sets.
    def pairs(tris, markers):
        return sorted((tuple(int(v) for v in t), int(k)) for t, k in zip(tris, markers))
    assert pairs(msh.cells_dict["triangle"], msh.cell_data_dict["gmsh:physical"]["triangle"]) \
        == pairs(mesh.boundary_faces, mesh.face_markers)
    # delmesh's own .vtu, read by meshio.
    mesh.write(tmp_path / "own.vtu")
    own = meshio.read(tmp_path / "own.vtu")
    assert np.array_equal(own.points, mesh.points)
    assert np.array_equal(own.cells_dict["tetra"], mesh.tets)


@pytest.mark.parametrize("ext", [".vtu", ".msh", ".mesh", ".node"])
def test_write_formats(tmp_path, ext):
    points, tris = cube_triangles()
    mesh = delmesh.tetrahedralize(points, tris)
    written = mesh.write(str(tmp_path / f"out{ext}"))
    assert written and all(os.path.exists(f) for f in written)
    if ext == ".node":
        assert sorted(os.path.splitext(f)[1] for f in written) == [".ele", ".face", ".node"]


def test_read_formats(tmp_path, test_data):
    plc = delmesh.read(test_data / "two_boxes.poly")
    assert plc.num_facets > 0 and plc.source.endswith("two_boxes.poly")
    points, tris = cube_triangles()
    off = tmp_path / "cube.off"
    off.write_text("OFF\n8 12 0\n" + "".join(f"{x} {y} {z}\n" for x, y, z in points)
                   + "".join(f"3 {a} {b} {c}\n" for a, b, c in tris))
    read = delmesh.read(off)
    assert read.num_points == 8 and read.num_facets == 12
    assert np.array_equal(read.points, points)
    mesh = delmesh.tetrahedralize(read)
    assert mesh.check()["valid"]


def test_read_error(tmp_path):
    with pytest.raises(delmesh.ReadError, match="missing.poly") as e:
        delmesh.read(tmp_path / "missing.poly")
    assert isinstance(e.value, delmesh.Error) and e.value.kind == "read"
    bad = tmp_path / "bad.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    with pytest.raises(delmesh.ReadError, match=r"bad.off:\d+"):
        delmesh.read(bad)


def test_write_error(tmp_path):
    points, tris = cube_triangles()
    mesh = delmesh.tetrahedralize(points, tris)
    with pytest.raises(delmesh.WriteError):
        mesh.write(tmp_path / "no" / "such" / "dir.vtu")
    with pytest.raises(delmesh.Error):
        mesh.write(tmp_path / "out.unknown")


def test_input_error_carries_the_report(cli, tmp_path):
    """An open surface: the message is the CLI's, the report names the facets."""
    points, quads, _ = unit_cube()
    with pytest.raises(delmesh.InputError) as e:
        delmesh.tetrahedralize(points, quads[:5])
    err = e.value
    assert isinstance(err, ValueError) and err.kind == "invalid input"
    assert err.report and all(p["kind"] == "open edge" for p in err.report)
    assert {f for p in err.report for f in p["facets"]} <= set(range(5))
    assert all(len(p["vertices"]) == 2 for p in err.report)
    # The same input as a file: the CLI prints the message the module raises.
    off = tmp_path / "open.off"
    off.write_text("OFF\n8 5 0\n" + "".join(f"{x} {y} {z}\n" for x, y, z in points)
                   + "".join("4 " + " ".join(map(str, q)) + "\n" for q in quads[:5]))
    r = subprocess.run([cli, "mesh", str(off), "--quiet"], capture_output=True, text=True)
    assert r.returncode != 0
    with pytest.raises(delmesh.InputError) as from_file:
        delmesh.tetrahedralize(delmesh.read(off))
    assert f"delmesh: error: {from_file.value}" in r.stderr
    assert str(from_file.value).startswith(str(off) + ": ")


def test_argument_and_empty_errors():
    points, tris = cube_triangles()
    with pytest.raises(delmesh.ArgumentError, match="radius"):
        delmesh.tetrahedralize(points, tris, radius_edge=0.5)
    with pytest.raises(delmesh.EmptyError):
        delmesh.tetrahedralize(points, tris, holes=[[0.5, 0.5, 0.5]])


def slow_input():
    """The demo refined enough to take a few tenths of a second."""
    return delmesh.demo_plc(), {"radius_edge": 1.2, "max_volume": 0.0005}


def test_progress_reports_and_cancels(tmp_path):
    plc, options = slow_input()
    stages = []

    def record(stage, done, total):
        stages.append(stage)

    delmesh.tetrahedralize(plc, radius_edge=1.414, progress=record)
    for s in ["check", "surface", "classify", "fill", "refine", "improve", "quality"]:
        assert s in stages

    def stop_in_refine(stage, done, total):
        return stage != "refine" or done < 100

    with pytest.raises(delmesh.CancelledError):
        delmesh.tetrahedralize(plc, progress=stop_in_refine, **options)

    def interrupt(stage, done, total):
        if stage == "refine":
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        delmesh.tetrahedralize(plc, progress=interrupt, **options)

    class Boom(Exception):
        pass

    def boom(stage, done, total):
        raise Boom(stage)

    with pytest.raises(Boom, match="check"):
        delmesh.tetrahedralize(plc, progress=boom)
    # The module is usable afterwards.
    assert delmesh.tetrahedralize(plc).check()["valid"]


def test_ctrl_c_stops_a_long_run(tmp_path):
    """SIGINT while meshing (the GIL released) raises KeyboardInterrupt promptly; the script's
    write after the call never runs, so nothing is written."""
    plc, options = slow_input()
    out = tmp_path / "never.vtu"
    returned = []
    timer = threading.Timer(0.05, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            mesh = delmesh.tetrahedralize(plc, **options)
            returned.append(mesh)
            mesh.write(out)
            time.sleep(5)
    finally:
        timer.cancel()
    assert not returned, "the run ended before the interrupt (make the input slower)"
    assert not out.exists()
    assert not any(tmp_path.iterdir())


def test_gil_released_while_meshing():
    plc, options = slow_input()
    ticks = 0
    done = threading.Event()

    def run():
        delmesh.tetrahedralize(plc, **options)
        done.set()

    t = threading.Thread(target=run)
    t.start()
    while not done.is_set():
        ticks += 1
        done.wait(0.001)
    t.join()
    assert ticks > 10


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_memory_is_freed():
    points, quads, markers = unit_cube()
    def run():
        m = delmesh.tetrahedralize(points, quads, face_markers=markers, max_volume=0.002)
        return m.tets.shape, m.stats["tets"]
    # Warm up first: the allocator's arenas and mmap threshold settle over the first runs.
    for _ in range(50):
        run()
    before = rss_bytes()
    for _ in range(200):
        run()
    growth = rss_bytes() - before
    assert growth < 4 << 20, f"RSS grew by {growth} bytes over 200 runs"


def test_cmake_install_gives_an_importable_package(tmp_path):
    """`cmake --install --component python` puts the package where the interpreter of that
    prefix looks (lib/pythonX.Y/...-packages) and it imports from there."""
    import shutil
    import sys

    build = __import__("pathlib").Path(delmesh.__file__).resolve().parents[2]
    if not (build / "CMakeCache.txt").exists() or not shutil.which("cmake"):
        pytest.skip("not imported from a CMake build tree")
    r = subprocess.run(["cmake", "--install", str(build), "--prefix", str(tmp_path),
                        "--component", "python"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    inits = list(tmp_path.glob("lib/python3.*/*-packages/delmesh/__init__.py"))
    assert len(inits) == 1
    site = inits[0].parents[1]
    assert {p.name for p in inits[0].parent.iterdir()} >= {"__init__.py", "__init__.pyi",
                                                             "py.typed"}
    code = "import delmesh; print(delmesh.__file__, delmesh.tetrahedralize(delmesh.demo_plc()).num_tets)"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       env={**os.environ, "PYTHONPATH": str(site)}, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(str(site)) and int(r.stdout.split()[1]) > 0
