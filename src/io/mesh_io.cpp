/// Extension dispatch for the mesh writers and readers.

#include "delmesh/io/mesh_io.hpp"

#include <string>

#include "delmesh/io/error.hpp"
#include "io/text.hpp"

namespace delmesh::io {

std::optional<MeshFormat> mesh_format_for(const std::string& path) {
  const std::string ext = detail::extension_of(path);
  if (ext == ".node" || ext == ".ele") return MeshFormat::TetGen;
  if (ext == ".vtu") return MeshFormat::Vtu;
  return std::nullopt;
}

namespace {
const char* const kMeshExtensions = "expected .node, .ele or .vtu";
}

void write_mesh(const TetMesh& mesh, const std::string& path) {
  std::optional<MeshFormat> format = mesh_format_for(path);
  if (!format) throw WriteError(path, std::string("unknown mesh format; ") + kMeshExtensions);
  switch (*format) {
    case MeshFormat::TetGen:
      write_tetgen(mesh, path);
      break;
    case MeshFormat::Vtu:
      write_vtu(mesh, path);
      break;
  }
}

TetMesh read_mesh(const std::string& path) {
  std::optional<MeshFormat> format = mesh_format_for(path);
  if (!format) throw ReadError(path, 0, std::string("unknown mesh format; ") + kMeshExtensions);
  switch (*format) {
    case MeshFormat::TetGen:
      return read_tetgen(path);
    case MeshFormat::Vtu:
      return read_vtu(path);
  }
  return {};
}

}  // namespace delmesh::io
