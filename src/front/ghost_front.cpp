#include <algorithm>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "delmesh/error.hpp"
#include "delmesh/front/advance_front.hpp"

namespace delmesh {

std::vector<FaceId> ghost_front(TetMesh& mesh, std::span<const VertexId> triangles) {
  if (triangles.size() % 3 != 0)
    throw Error(ErrorKind::InvalidArgument, "ghost_front: triangles must hold 3 vertex ids each");
  std::vector<FaceId> front;
  front.reserve(triangles.size() / 3);
  // (edge min, edge max, direction, face handle) for every ghost face holding kGhost; faces
  // are linked only to faces that run along the edge the other way (consistent orientation).
  std::vector<std::tuple<VertexId, VertexId, int, FaceId>> sides;
  sides.reserve(triangles.size());
  for (std::size_t i = 0; i < triangles.size(); i += 3) {
    const VertexId a = triangles[i], b = triangles[i + 1], c = triangles[i + 2];
    for (const VertexId v : {a, b, c})
      if (v >= mesh.num_vertices())
        throw Error(ErrorKind::InvalidArgument,
                    "ghost_front: vertex " + std::to_string(v) + " out of range");
    const TetId g = mesh.new_tet(a, c, b, kGhost);
    front.push_back(4 * g + 3);
    for (int f = 0; f < 3; ++f) {
      // The face's real edge, in the face's cyclic order: the two vertices after kGhost.
      const auto& fv = kFaceVertex[f];
      int gpos = 0;
      while (mesh.vertex(g, fv[gpos]) != kGhost) ++gpos;
      const VertexId x = mesh.vertex(g, fv[(gpos + 1) % 3]), y = mesh.vertex(g, fv[(gpos + 2) % 3]);
      sides.emplace_back(std::min(x, y), std::max(x, y), x < y ? 0 : 1, 4 * g + f);
    }
  }
  std::sort(sides.begin(), sides.end());
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i;
    while (j < sides.size() && std::get<0>(sides[j]) == std::get<0>(sides[i]) &&
           std::get<1>(sides[j]) == std::get<1>(sides[i]))
      ++j;
    // [i, mid) run one way, [mid, j) the other; pair them in order.
    std::size_t mid = i;
    while (mid < j && std::get<2>(sides[mid]) == 0) ++mid;
    for (std::size_t k = 0; i + k < mid && mid + k < j; ++k) {
      const FaceId A = std::get<3>(sides[i + k]), B = std::get<3>(sides[mid + k]);
      mesh.link(A >> 2, static_cast<int>(A & 3), B >> 2, static_cast<int>(B & 3));
    }
    i = j;
  }
  return front;
}

}  // namespace delmesh
