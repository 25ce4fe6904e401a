#pragma once
/// \file
/// Helpers shared by the writers of mesh_writers.hpp.

#include <cstdint>
#include <stdexcept>
#include <string>

#include "delmesh/io/error.hpp"
#include "delmesh/io/mesh_writers.hpp"

namespace delmesh::io::detail {

/// `given` when non-null, else boundary_faces(mesh) stored in `storage`; the extractor's errors
/// and faces with out-of-range vertices become WriteErrors naming `path`.
inline const BoundaryFaces& resolve_faces(const TetMesh& mesh, const BoundaryFaces* given,
                                          BoundaryFaces& storage, const std::string& path) {
  if (given == nullptr) {
    try {
      storage = boundary_faces(mesh);
    } catch (const std::runtime_error& e) {
      throw WriteError(path, e.what());
    }
    given = &storage;
  }
  if (given->tri.size() != 3 * given->marker.size()) {
    throw WriteError(path, "boundary faces: " + std::to_string(given->tri.size()) +
                               " vertex ids for " + std::to_string(given->marker.size()) +
                               " markers");
  }
  for (VertexId v : given->tri) {
    if (v >= mesh.num_vertices()) {
      throw WriteError(path, "boundary face vertex " + std::to_string(v) + " out of range");
    }
  }
  return *given;
}

inline bool is_output_tet(const TetMesh& mesh, TetId t) {
  return !mesh.is_deleted(t) && !mesh.is_ghost(t);
}

/// The region written for tet t: its tag, or 1 when the mesh has no regions. Throws WriteError
/// when tet_region has the wrong size or the tet has a vertex out of range.
inline std::int32_t checked_tet_region(const TetMesh& mesh, TetId t, const std::string& path) {
  for (int i = 0; i < 4; ++i) {
    if (mesh.vertex(t, i) >= mesh.num_vertices()) {
      throw WriteError(path, "tet " + std::to_string(t) + " has vertex " +
                                 std::to_string(mesh.vertex(t, i)) + " out of range");
    }
  }
  if (mesh.tet_region.empty()) return 1;
  if (mesh.tet_region.size() != mesh.num_tet_slots()) {
    throw WriteError(path, "tet_region has " + std::to_string(mesh.tet_region.size()) +
                               " entries for " + std::to_string(mesh.num_tet_slots()) +
                               " tet slots");
  }
  return mesh.tet_region[t];
}

}  // namespace delmesh::io::detail
