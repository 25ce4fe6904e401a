"""Mesh a surface file (STL, OFF, PLY, OBJ, .poly, .smesh, Medit .mesh) and write a .vtu.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/mesh_file.py \
        ../shared/data/tetgen-tests/testingdrafts/stanfordbunny.smesh bunny.vtu

The same as `delmesh mesh IN -q 1.414 -o OUT`, in the same time (no files in between).
"""
import sys
import time

import delmesh

source, output = sys.argv[1], sys.argv[2]
start = time.perf_counter()
mesh = delmesh.tetrahedralize(delmesh.read(source), radius_edge=1.414)
mesh.write(output)
q = mesh.quality()
print(f"{source}: {mesh.num_points} points, {mesh.num_tets} tets, smallest dihedral "
      f"{q['min_dihedral']:.2f} deg, {time.perf_counter() - start:.2f} s -> {output}")
