#include <algorithm>
#include <vector>

#include "delmesh/front/delaunay_front.hpp"

namespace delmesh {

FrontStats refill_interior(TetMesh& mesh, std::span<const VertexId> duplicate_of,
                           const FrontOptions& options) {
  std::vector<FaceId> front;
  const auto slots = static_cast<TetId>(mesh.num_tet_slots());
  for (TetId t = 0; t < slots; ++t)
    if (!mesh.is_deleted(t) && mesh.is_ghost(t)) front.push_back(4 * t + 3);
  // Delete from the highest slot down, so the fill reuses slots in increasing order.
  for (TetId t = slots; t-- > 0;)
    if (!mesh.is_deleted(t) && !mesh.is_ghost(t)) mesh.delete_tet(t);
  for (const FaceId F : front) mesh.tet_adjacent[F] = kNone;
  std::fill(mesh.vertex_tet.begin(), mesh.vertex_tet.end(), kNone);

  std::vector<VertexId> points;
  points.reserve(mesh.num_vertices());
  for (VertexId v = 0; v < mesh.num_vertices(); ++v)
    if (duplicate_of.empty() || duplicate_of[v] == v) points.push_back(v);
  FrontStats stats = advance_front(mesh, front, points, options);
  // Ghost-only vertices keep a hint too (none exist: every hull vertex is in a real tet).
  return stats;
}

}  // namespace delmesh
