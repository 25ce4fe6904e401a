// Traversal of a TetMesh by adjacency (traversal.hpp).

#include "delmesh/mesh/traversal.hpp"

#include <algorithm>

namespace delmesh {

void vertex_star(const TetMesh& mesh, VertexId v, std::vector<TetId>& out) {
  out.clear();
  if (v >= mesh.vertex_tet.size()) return;
  const TetId start = mesh.vertex_tet[v];
  if (start == kNone || start >= mesh.num_tet_slots() || mesh.is_deleted(start)) return;
  // A stale hint (a caller's bug) gives an empty star rather than the star of another vertex.
  if (local_index(mesh, start, v) < 0) return;
  // Over the faces holding v; `out` doubles as the visited list (stars are small, so a linear
  // membership test beats any set, and no scratch flag is needed).
  out.push_back(start);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const TetId t = out[i];
    for (int f = 0; f < 4; ++f) {
      if (mesh.vertex(t, f) == v) continue;  // the face opposite v does not hold v
      const FaceId adj = mesh.adjacent(t, f);
      if (adj == kNone) continue;
      const TetId n = adj >> 2;
      if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
    }
  }
}

std::vector<TetId> vertex_star(const TetMesh& mesh, VertexId v) {
  std::vector<TetId> star;
  vertex_star(mesh, v, star);
  return star;
}

bool find_edge_tet(const TetMesh& mesh, VertexId a, VertexId b, TetId& t, int& ia, int& ib) {
  if (a >= mesh.num_vertices() || b >= mesh.num_vertices() || a == b) return false;
  if (mesh.vertex_tet[a] == kNone) return false;
  static thread_local std::vector<TetId> star;
  vertex_star(mesh, a, star);
  for (const TetId s : star) {
    const int j = local_index(mesh, s, b);
    if (j < 0) continue;
    t = s;
    ia = local_index(mesh, s, a);
    ib = j;
    return true;
  }
  return false;
}

}  // namespace delmesh
