// mesh_poly IN.poly OUT.vtu: the library guide's example (docs/library.md).
#include <cstdio>
#include <delmesh/delmesh.hpp>

int main(int argc, char** argv) {
  if (argc != 3) return std::fprintf(stderr, "usage: mesh_poly IN.poly OUT.vtu\n"), 2;
  try {
    const delmesh::Plc plc = delmesh::io::read_plc(argv[1]);
    delmesh::GenerateOptions options;
    options.radius_edge = 1.414;  // TetGen's -q1.414
    const delmesh::Mesh mesh = delmesh::generate(plc, options);
    mesh.write(argv[2]);
    std::printf("%zu tets, smallest dihedral %.2f degrees\n", mesh.num_tets(),
                mesh.quality().min_dihedral);
  } catch (const delmesh::Error& e) {
    return std::fprintf(stderr, "%s\n", e.what()), 1;
  }
}
