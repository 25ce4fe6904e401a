#pragma once
/// \file
/// Completing a TetMesh read from a file (vertices and tets only): flags, vertex hints and face
/// adjacency matched by sorted vertex triples. Faces on the boundary keep kNone.

#include "delmesh/io/mesh_writers.hpp"
#include "delmesh/mesh/tet_mesh.hpp"

namespace delmesh::io::detail {

/// Fills tet_flags, vertex_tet and tet_adjacent from coords and tet_vertices.
void finish_read_mesh(TetMesh& mesh);

/// Sets faces.face[i] to the handle 4t+f of a tet face with the vertices of triangle i (kNone
/// when no tet has it), for boundary triangles read from a file.
void match_boundary_faces(const TetMesh& mesh, BoundaryFaces& faces);

}  // namespace delmesh::io::detail
