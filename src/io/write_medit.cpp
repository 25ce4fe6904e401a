/// Medit .mesh ASCII writer (the INRIA Medit / libMeshb keyword format, version 2 = double
/// precision coordinates): Vertices, Triangles (boundary, ref = marker), Tetrahedra (ref = region).

#include <string>

#include "delmesh/io/error.hpp"
#include "delmesh/io/mesh_writers.hpp"
#include "io/atomic_file.hpp"
#include "io/boundary_util.hpp"

namespace delmesh::io {

void write_medit(const TetMesh& mesh, const std::string& path, const BoundaryFaces* given) {
  BoundaryFaces storage;
  const BoundaryFaces& faces = detail::resolve_faces(mesh, given, storage, path);
  const std::size_t nv = mesh.num_vertices();
  std::size_t nt = 0;
  for (TetId t = 0; t < mesh.num_tet_slots(); ++t) {
    if (detail::is_output_tet(mesh, t)) {
      detail::checked_tet_region(mesh, t, path);
      ++nt;
    }
  }

  detail::AtomicFile file(path);
  std::string& b = file.buffer();
  b += "MeshVersionFormatted 2\n\nDimension 3\n\nVertices\n";
  detail::append_uint(b, nv);
  b += '\n';
  for (std::size_t v = 0; v < nv; ++v) {
    for (int k = 0; k < 3; ++k) {
      detail::append_double(b, mesh.coords[3 * v + k]);
      b += ' ';
    }
    b += "0\n";
    file.maybe_flush();
  }
  b += "\nTriangles\n";
  detail::append_uint(b, faces.size());
  b += '\n';
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      detail::append_uint(b, std::uint64_t(faces.tri[3 * f + k]) + 1);
      b += ' ';
    }
    detail::append_int(b, faces.marker[f]);
    b += '\n';
    file.maybe_flush();
  }
  b += "\nTetrahedra\n";
  detail::append_uint(b, nt);
  b += '\n';
  for (TetId t = 0; t < mesh.num_tet_slots(); ++t) {
    if (!detail::is_output_tet(mesh, t)) continue;
    for (int k = 0; k < 4; ++k) {
      detail::append_uint(b, std::uint64_t(mesh.vertex(t, k)) + 1);
      b += ' ';
    }
    detail::append_int(b, detail::checked_tet_region(mesh, t, path));
    b += '\n';
    file.maybe_flush();
  }
  b += "\nEnd\n";
  file.commit();
}

}  // namespace delmesh::io
