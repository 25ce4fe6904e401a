"""Hand a delmesh mesh to meshio and, when installed, to scikit-fem and DOLFINx.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/to_fem.py

meshio gets int64 connectivity and int32 cell data `region` (tets) and `marker` (boundary
triangles); scikit-fem and DOLFINx take the arrays directly.
"""
import numpy as np

import delmesh

mesh = delmesh.tetrahedralize(delmesh.demo_plc(), radius_edge=1.414)

# meshio: any format it writes (XDMF for FEniCS, Abaqus, Exodus, ...).
m = mesh.to_meshio()
print(m)
m.write("mosfet_meshio.vtu")

# scikit-fem: points and cells transposed; subdomains by region id, boundaries by marker.
try:
    import skfem
except ImportError:
    print("scikit-fem not installed; skipped")
else:
    fem = skfem.MeshTet(np.array(mesh.points.T), np.asarray(mesh.tets.T, dtype=np.int64))
    gate = np.flatnonzero(mesh.tet_regions == 5)
    fem = fem.with_subdomains({"gate": gate})
    print(fem)

# DOLFINx: a serial mesh from the arrays, region ids as cell tags.
try:
    from mpi4py import MPI
    import basix.ufl
    import dolfinx
    import ufl
except ImportError:
    print("DOLFINx not installed; skipped")
else:
    cells = np.asarray(mesh.tets, dtype=np.int64)
    element = basix.ufl.element("Lagrange", "tetrahedron", 1, shape=(3,))
    domain = dolfinx.mesh.create_mesh(MPI.COMM_SELF, cells, np.array(mesh.points),
                                      ufl.Mesh(element))
    print(domain.topology.index_map(3).size_local, "cells in DOLFINx")
