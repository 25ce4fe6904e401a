/// TetGen .node + .ele mesh reader (TetGen 1.5 user manual, §5.2.1, §5.2.4).

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "delmesh/io/error.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "delmesh/io/mesh_writers.hpp"
#include "io/mesh_build.hpp"
#include "io/node_file.hpp"
#include "io/text.hpp"

namespace delmesh::io {

namespace {

/// TetGen .face (manual §5.2.5): `count [#markers]`, then `i a b c [marker]`, numbered like the
/// .node file (first index `first`).
void read_face_file(const std::string& path, std::uint64_t first, std::size_t nv,
                    BoundaryFaces& faces) {
  const std::string text = detail::load_file(path);
  detail::LineCursor cursor(text);
  std::vector<std::string_view> tokens;
  std::string_view line;
  if (!cursor.next_data(line))
    throw ReadError(path, 0, "expected a header 'count [1]', got an empty file");
  detail::split(line, tokens);
  std::uint64_t count = 0, markers = 0;
  if (tokens.empty() || tokens.size() > 2 || !detail::parse_uint(tokens[0], count) ||
      (tokens.size() == 2 && (!detail::parse_uint(tokens[1], markers) || markers > 1)))
    throw ReadError(path, cursor.line(), "expected a header 'count [0|1]'");
  if (count > text.size())
    throw ReadError(path, cursor.line(),
                    "face count " + std::to_string(count) + " exceeds what the file can hold");
  faces.tri.reserve(3 * detail::reserve_count(count, text.size(), 8));
  faces.marker.reserve(detail::reserve_count(count, text.size(), 8));
  for (std::uint64_t i = 0; i < count; ++i) {
    if (!cursor.next_data(line))
      throw ReadError(
          path, cursor.line(),
          "expected " + std::to_string(count) + " faces, file ends after " + std::to_string(i));
    detail::split(line, tokens);
    if (tokens.size() != 4 + markers)
      throw ReadError(path, cursor.line(),
                      "expected " + std::to_string(4 + markers) + " numbers (index, 3 nodes" +
                          (markers ? ", marker" : "") + "), got " + std::to_string(tokens.size()));
    for (int k = 1; k <= 3; ++k) {
      std::uint64_t v = 0;
      if (!detail::parse_uint(tokens[k], v) || v < first || v - first >= nv)
        throw ReadError(path, cursor.line(),
                        "expected a point index in " + std::to_string(first) + ".." +
                            std::to_string(first + nv - 1) + ", got " + detail::quote(tokens[k]));
      faces.tri.push_back(static_cast<VertexId>(v - first));
    }
    double m = 0;
    if (markers && (!detail::parse_double(tokens[4], m) || !(std::abs(m) < 2147483648.0) ||
                    m != std::floor(m)))
      throw ReadError(path, cursor.line(),
                      "expected an integer marker, got " + detail::quote(tokens[4]));
    faces.marker.push_back(static_cast<int>(m));
  }
}

}  // namespace

TetMesh read_tetgen(const std::string& path, BoundaryFaces* faces) {
  const std::string ext = detail::extension_of(path);
  const std::string base =
      (ext == ".node" || ext == ".ele") ? path.substr(0, path.size() - ext.size()) : path;
  const std::string ele_path = base + ".ele";

  TetMesh mesh;
  std::uint64_t first = 0;
  mesh.coords = detail::read_node_file(base + ".node", first);
  const std::uint64_t nv = mesh.num_vertices();

  const std::string text = detail::load_file(ele_path);
  detail::LineCursor cursor(text);
  std::vector<std::string_view> tokens;
  std::string_view line;
  if (!cursor.next_data(line)) {
    throw ReadError(ele_path, cursor.line(),
                    "expected a header 'count 4 #attributes', got an empty file");
  }
  detail::split(line, tokens);
  std::uint64_t header[3] = {0, 4, 0};
  if (tokens.empty() || tokens.size() > 3) {
    throw ReadError(ele_path, cursor.line(),
                    "expected a header of 1 to 3 numbers (count nodes-per-tet #attributes), got " +
                        std::to_string(tokens.size()));
  }
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    if (!detail::parse_uint(tokens[i], header[i])) {
      throw ReadError(
          ele_path, cursor.line(),
          "expected a non-negative integer in the header, got " + detail::quote(tokens[i]));
    }
  }
  const std::uint64_t count = header[0], nodes = header[1], attributes = header[2];
  if (nodes != 4 && nodes != 10) {
    throw ReadError(ele_path, cursor.line(),
                    "expected 4 or 10 nodes per tetrahedron, got " + std::to_string(nodes));
  }
  if (count > text.size()) {
    throw ReadError(
        ele_path, cursor.line(),
        "tetrahedron count " + std::to_string(count) + " exceeds what the file can hold");
  }
  const std::size_t fields = 1 + nodes + attributes;
  mesh.tet_vertices.reserve(4 * detail::reserve_count(count, text.size(), 10));
  if (attributes > 0) mesh.tet_region.reserve(detail::reserve_count(count, text.size(), 12));
  std::uint64_t first_tet = 0;
  for (std::uint64_t i = 0; i < count; ++i) {
    if (!cursor.next_data(line)) {
      throw ReadError(ele_path, cursor.line(),
                      "expected " + std::to_string(count) + " tetrahedra, file ends after " +
                          std::to_string(i));
    }
    detail::split(line, tokens);
    if (tokens.size() != fields) {
      throw ReadError(ele_path, cursor.line(),
                      "expected " + std::to_string(fields) + " numbers (index, " +
                          std::to_string(nodes) + " nodes" +
                          (attributes ? ", " + std::to_string(attributes) + " attributes" : "") +
                          "), got " + std::to_string(tokens.size()));
    }
    std::uint64_t index = 0;
    if (!detail::parse_uint(tokens[0], index)) {
      throw ReadError(ele_path, cursor.line(),
                      "expected a tetrahedron index, got " + detail::quote(tokens[0]));
    }
    // TetGen numbers tets from the same base as the points; accept either start as long as the
    // numbering is consecutive.
    if (i == 0) first_tet = index;
    if (index != first_tet + i) {
      throw ReadError(ele_path, cursor.line(),
                      "expected tetrahedron index " + std::to_string(first_tet + i) + ", got " +
                          std::to_string(index));
    }
    // Only the four corners of a 10-node tet are kept.
    for (int k = 1; k <= 4; ++k) {
      std::uint64_t v = 0;
      if (!detail::parse_uint(tokens[k], v) || v < first || v - first >= nv) {
        throw ReadError(ele_path, cursor.line(),
                        "expected a point index in " + std::to_string(first) + ".." +
                            std::to_string(first + nv - 1) + ", got " + detail::quote(tokens[k]));
      }
      mesh.tet_vertices.push_back(static_cast<VertexId>(v - first));
    }
    if (attributes > 0) {
      double a = 0;
      std::string_view tok = tokens[1 + nodes];
      if (!detail::parse_double(tok, a) || !(std::abs(a) < 2147483648.0) || a != std::floor(a)) {
        throw ReadError(ele_path, cursor.line(),
                        "expected an integer region attribute, got " + detail::quote(tok));
      }
      mesh.tet_region.push_back(static_cast<std::int32_t>(a));
    }
  }
  detail::finish_read_mesh(mesh);
  if (faces) {
    *faces = BoundaryFaces{};
    std::error_code ec;
    if (std::filesystem::exists(base + ".face", ec)) {
      read_face_file(base + ".face", first, mesh.num_vertices(), *faces);
      detail::match_boundary_faces(mesh, *faces);
    }
  }
  return mesh;
}

}  // namespace delmesh::io
