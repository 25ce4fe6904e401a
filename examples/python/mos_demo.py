"""The MOS transistor of `delmesh demo`: five regions sharing interfaces, contacts as facet
markers. Prints the regions and the quality, writes mosfet.vtu.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/mos_demo.py
"""
import delmesh

NAMES = {1: "substrate", 2: "source well", 3: "drain well", 4: "gate oxide", 5: "gate"}

plc = delmesh.demo_plc()
print(plc)
mesh = delmesh.tetrahedralize(plc, radius_edge=1.414)
for r in mesh.regions:
    print(f"{NAMES[r['id']]:>12}: {r['tets']:6d} tets, volume {r['volume']:.5f}")
q = mesh.quality()
print(f"{mesh.num_tets} tets; dihedral angles {q['min_dihedral']:.2f}..{q['max_dihedral']:.2f} deg, "
      f"radius-edge <= {q['max_radius_edge']:.3f}")
print("stages:", {s: round(t, 3) for s, t in mesh.stats["seconds"].items()})
mesh.write("mosfet.vtu")
