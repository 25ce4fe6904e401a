/// Extension dispatch for the mesh writers and readers.

#include "delmesh/io/mesh_io.hpp"

#include <string>
#include <vector>

#include "delmesh/io/error.hpp"
#include "delmesh/io/mesh_writers.hpp"
#include "io/text.hpp"

namespace delmesh::io {

std::optional<MeshFormat> mesh_format_for(const std::string& path) {
  const std::string ext = detail::extension_of(path);
  if (ext == ".node" || ext == ".ele" || ext == ".face") return MeshFormat::TetGen;
  if (ext == ".vtu") return MeshFormat::Vtu;
  if (ext == ".msh") return MeshFormat::Gmsh;
  if (ext == ".mesh") return MeshFormat::Medit;
  return std::nullopt;
}

namespace {
const char* const kMeshExtensions = "expected .node, .ele, .face, .vtu, .msh or .mesh";

/// "out.face" → "out"; any other path unchanged (read_tetgen strips .node/.ele).
std::string strip_face(const std::string& path) {
  const std::string ext = detail::extension_of(path);
  return ext == ".face" ? path.substr(0, path.size() - ext.size()) : path;
}

}  // namespace

std::vector<std::string> write_mesh(const TetMesh& mesh, const std::string& path,
                                    const BoundaryFaces* faces) {
  std::optional<MeshFormat> format = mesh_format_for(path);
  if (!format) throw WriteError(path, std::string("unknown mesh format; ") + kMeshExtensions);
  switch (*format) {
    case MeshFormat::TetGen: {
      const std::string ext = detail::extension_of(path);
      const std::string base = path.substr(0, path.size() - ext.size());
      write_tetgen(mesh, base);
      if (faces != nullptr || ext == ".face") {
        write_tetgen_face(mesh, base + ".face", faces);
        return {base + ".node", base + ".ele", base + ".face"};
      }
      return {base + ".node", base + ".ele"};
    }
    case MeshFormat::Vtu:
      write_vtu(mesh, path, faces);
      break;
    case MeshFormat::Gmsh:
      write_msh(mesh, path, faces);
      break;
    case MeshFormat::Medit:
      write_medit(mesh, path, faces);
      break;
  }
  return {path};
}

TetMesh read_mesh(const std::string& path, BoundaryFaces* faces) {
  std::optional<MeshFormat> format = mesh_format_for(path);
  if (!format) throw ReadError(path, 0, std::string("unknown mesh format; ") + kMeshExtensions);
  switch (*format) {
    case MeshFormat::TetGen:
      return read_tetgen(strip_face(path), faces);
    case MeshFormat::Vtu:
      return read_vtu(path, faces);
    case MeshFormat::Gmsh:
      return read_msh(path, faces);
    case MeshFormat::Medit:
      return read_medit_mesh(path, faces);
  }
  return {};
}

}  // namespace delmesh::io
