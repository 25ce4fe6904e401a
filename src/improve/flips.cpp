/// \file
/// The elementary flips, as the smallest cases of the two general operations:
///   - 2-3: the two tets on either side of a face become three around the edge joining their
///     apexes (multi-face removal of one face, multi_face_removal.cpp);
///   - 3-2: the three tets around an edge become two on the triangle of the edge's ring
///     (edge removal with a ring of three, edge_removal.cpp);
///   - 4-4: the four tets around an edge are rebuilt around the other diagonal of its ring
///     quadrilateral (edge removal with a ring of four).
/// All follow the conventions of improve_detail.hpp through replace_tets.
#include <vector>

#include "improve/topology.hpp"

namespace delmesh::improve_detail {

bool flip23(Context& ctx, TetId t, int f, std::vector<TetId>& changed) {
  const TetMesh& m = ctx.mesh();
  if (t >= m.num_tet_slots() || m.is_deleted(t) || f < 0 || f > 3) return false;
  return multi_face_of(ctx, t, f, 3, 1, changed);
}

bool flip32(Context& ctx, VertexId a, VertexId b, std::vector<TetId>& changed) {
  TetId t = kNone;
  int ia = -1, ib = -1;
  if (!find_edge_tet(ctx.mesh(), a, b, t, ia, ib)) return false;
  return remove_edge_of(ctx, t, ia, ib, 3, 3, changed);
}

bool flip44(Context& ctx, VertexId a, VertexId b, std::vector<TetId>& changed) {
  TetId t = kNone;
  int ia = -1, ib = -1;
  if (!find_edge_tet(ctx.mesh(), a, b, t, ia, ib)) return false;
  return remove_edge_of(ctx, t, ia, ib, 4, 4, changed);
}

}  // namespace delmesh::improve_detail
