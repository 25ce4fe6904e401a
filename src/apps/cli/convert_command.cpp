/// `delmesh convert IN OUT`: rewrite a tetrahedral mesh in another format (e.g. TetGen .node/.ele
/// to .vtu for ParaView).

#include <cstdio>

#include "apps/cli/commands.hpp"
#include "apps/cli/report.hpp"
#include "delmesh/io/mesh_io.hpp"

namespace delmesh::cli {

int run_convert(const ConvertCommand& command) {
  if (!io::mesh_format_for(command.output)) {
    throw Failure{kExitWriteError,
                  command.output + ": unknown mesh format; expected .node, .ele, .face, .vtu, .msh or .mesh"};
  }
  TetMesh mesh = io::read_mesh(command.input);
  io::write_mesh(mesh, command.output);
  std::printf("delmesh convert: %zu vertices, %zu tetrahedra%s -> %s\n", mesh.num_vertices(),
              mesh.num_real_tets(), mesh.tet_region.empty() ? "" : " with regions",
              command.output.c_str());
  return kExitOk;
}

}  // namespace delmesh::cli
