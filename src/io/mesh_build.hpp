#pragma once
/// \file
/// Completing a TetMesh read from a file (vertices and tets only): flags, vertex hints and face
/// adjacency matched by sorted vertex triples. Faces on the boundary keep kNone.

#include "delmesh/mesh/tet_mesh.hpp"

namespace delmesh::io::detail {

/// Fills tet_flags, vertex_tet and tet_adjacent from coords and tet_vertices.
void finish_read_mesh(TetMesh& mesh);

}  // namespace delmesh::io::detail
