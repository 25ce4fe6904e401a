"""A two-region PLC built in numpy: two boxes stacked in z that share one interface facet, each
face with a marker, region 2 with its own volume bound. Writes two_regions.vtu and .msh.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/two_regions.py
"""
import numpy as np

import delmesh

# 12 points: the square [0,1]^2 at z = 0, 1, 2.
square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
points = np.vstack([np.column_stack([square, np.full(4, z)]) for z in (0.0, 1.0, 2.0)])

BOTTOM, INTERFACE, TOP, LOWER_SIDE, UPPER_SIDE = 1, 2, 3, 10, 11
faces = [[0, 3, 2, 1], [4, 5, 6, 7], [8, 9, 10, 11]]  # bottom (outwards: -z), interface, top
markers = [BOTTOM, INTERFACE, TOP]
for box, marker in ((0, LOWER_SIDE), (1, UPPER_SIDE)):
    for i in range(4):
        a, b = 4 * box + i, 4 * box + (i + 1) % 4
        faces.append([a, b, b + 4, a + 4])
        markers.append(marker)

mesh = delmesh.tetrahedralize(
    points, np.array(faces), face_markers=markers,
    regions=[(0.5, 0.5, 0.5, 1), (0.5, 0.5, 1.5, 2, 0.001)],  # (x, y, z, id[, max_volume])
    radius_edge=1.414)

for r in mesh.regions:
    print(f"region {r['id']}: {r['tets']} tets, volume {r['volume']:.6f}")
on_interface = mesh.boundary_faces[mesh.face_markers == INTERFACE]
print(f"{len(on_interface)} triangles on the interface; valid: {mesh.check()['valid']}")
print("wrote", mesh.write("two_regions.vtu") + mesh.write("two_regions.msh"))
