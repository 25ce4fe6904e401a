/// `delmesh convert IN OUT`: rewrite a tetrahedral mesh in another format (e.g. TetGen .node/.ele
/// to .vtu for ParaView).

#include <cstdio>
#include <string>

#include "apps/cli/commands.hpp"
#include "apps/cli/report.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "delmesh/io/mesh_writers.hpp"

namespace delmesh::cli {

int run_convert(const ConvertCommand& command) {
  if (!io::mesh_format_for(command.output)) {
    throw Failure{
        kExitWriteError,
        command.output + ": unknown mesh format; expected .node, .ele, .face, .vtu, .msh or .mesh"};
  }
  // The boundary triangles and markers of the input go to the output as they are; an input
  // without them (.node/.ele alone) gets boundary_faces()' hull and interface faces.
  io::BoundaryFaces faces;
  TetMesh mesh = io::read_mesh(command.input, &faces);
  const bool have_faces = faces.size() > 0;
  io::write_mesh(mesh, command.output, have_faces ? &faces : nullptr);
  std::printf(
      "delmesh convert: %zu vertices, %zu tetrahedra%s%s -> %s\n", mesh.num_vertices(),
      mesh.num_real_tets(), mesh.tet_region.empty() ? "" : " with regions",
      have_faces ? (", " + std::to_string(faces.size()) + " boundary triangles").c_str() : "",
      command.output.c_str());
  return kExitOk;
}

}  // namespace delmesh::cli
