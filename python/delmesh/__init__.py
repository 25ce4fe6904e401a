"""delmesh: quality tetrahedral meshes of piecewise linear complexes.

    import delmesh
    mesh = delmesh.tetrahedralize(points, faces, radius_edge=1.414)   # numpy in
    mesh.write("part.vtu")                                             # or mesh.to_meshio()

The meshing runs in C++ (the library behind the `delmesh` program) with the GIL released; the
arrays of a Mesh are read-only numpy views of its own memory. docs/python.md describes the API.
"""

from ._delmesh import (  # noqa: F401
    ArgumentError,
    CancelledError,
    DegenerateError,
    EmptyError,
    Error,
    InputError,
    InternalError,
    Mesh,
    Plc,
    ReadError,
    SurfaceError,
    WriteError,
    __version__,
    delaunay,
    demo_plc,
    quality,
    read,
    read_extra_points,
    read_sizes,
    tetrahedralize,
)

__all__ = [
    "ArgumentError", "CancelledError", "DegenerateError", "EmptyError", "Error", "InputError",
    "InternalError", "Mesh", "Plc", "ReadError", "SurfaceError", "WriteError", "delaunay",
    "demo_plc", "quality", "read", "read_extra_points", "read_sizes", "tetrahedralize",
    "__version__",
]


def _to_meshio(self):
    """The mesh as a meshio.Mesh: a "tetra" cell block and a "triangle" block of the boundary
    faces, with cell data "region" (the tet's region id; 0 on triangles) and "marker" (the
    face's facet marker; 0 on tets) as int32, the layout meshio's VTU, Gmsh and XDMF writers
    take. Connectivity is converted to int64 (meshio and the FEM codes it feeds expect signed
    ids); the points are the mesh's own read-only array."""
    import meshio
    import numpy as np

    tets = np.asarray(self.tets, dtype=np.int64)
    faces = np.asarray(self.boundary_faces, dtype=np.int64)
    regions = np.asarray(self.tet_regions, dtype=np.int32)
    markers = np.asarray(self.face_markers, dtype=np.int32)
    return meshio.Mesh(
        self.points,
        [("tetra", tets), ("triangle", faces)],
        cell_data={
            "region": [regions, np.zeros(len(faces), dtype=np.int32)],
            "marker": [np.zeros(len(tets), dtype=np.int32), markers],
        },
    )


def _to_pyvista(self):
    """The tets as a pyvista.UnstructuredGrid with cell data "region" (needs pyvista)."""
    try:
        import pyvista
    except ImportError as e:  # pragma: no cover - depends on the installation
        raise ImportError("Mesh.to_pyvista() needs pyvista (pip install pyvista)") from e
    import numpy as np

    tets = np.asarray(self.tets, dtype=np.int64)
    cells = np.hstack([np.full((len(tets), 1), 4, dtype=np.int64), tets]).ravel()
    types = np.full(len(tets), pyvista.CellType.TETRA, dtype=np.uint8)
    grid = pyvista.UnstructuredGrid(cells, types, np.array(self.points))
    grid.cell_data["region"] = np.asarray(self.tet_regions)
    return grid


Mesh.to_meshio = _to_meshio
Mesh.to_pyvista = _to_pyvista
