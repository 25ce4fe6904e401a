/// \file
/// Edge removal (Shewchuk 2002, "Two discrete optimization algorithms for the topological
/// improvement of tetrahedral meshes"; HXT's hxt_edgeRemoval.c does the same): the n tets
/// around an interior edge ab are replaced by the 2(n-2) tets that join a and b to a
/// triangulation of the ring polygon p_0 .. p_{n-1}, the triangulation chosen by dynamic
/// programming to maximise the smallest dihedral angle of the new tets.
///
///            a                      Ring: tet i is (a, b, p_i, p_{i+1}), positively oriented.
///          / | \                    A triangle (p_i, p_j, p_k), i < j < k, of the ring
///        p_i-+--p_{i+1}             polygon gives the new tets (p_j, p_i, p_k, a) and
///          \ | /                    (p_i, p_j, p_k, b): seen from a the ring turns clockwise.
///            b
///
/// best(i, k), the best worst-angle of a triangulation of the sub-polygon p_i .. p_k, is
/// max over i < j < k of min(best(i, j), best(j, k), q(i, j, k)), with best(i, i+1) = +inf
/// and q(i, j, k) the worser of the two tets of triangle ijk; the answer is best(0, n-1).
/// O(n^3) for n <= kMaxEdgeRing; q(i, j, k) is computed only when min(best(i, j), best(j, k))
/// beats the best split of (i, k) found so far (otherwise it cannot change the choice). The 3-2
/// flip (n = 3) and the 4-4 flip (n = 4) are its smallest cases.
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "delmesh/mesh/traversal.hpp"
#include "improve/topology.hpp"

namespace delmesh::improve_detail {

bool edge_ring(const Context& ctx, TetId t, int ia, int ib, std::size_t max_n,
               std::vector<TetId>& tets, std::vector<VertexId>& ring) {
  const TetMesh& m = ctx.mesh();
  const std::int32_t region = m.tet_region.empty() ? 0 : m.tet_region[t];
  // Across no surface face (nor a face without neighbour), into no tet of another region.
  return delmesh::edge_ring(m, t, ia, ib, max_n, tets, ring, [&](TetId cur, int f) {
    return !ctx.is_surface_face(cur, f) &&
           (m.tet_region.empty() || m.tet_region[m.adjacent(cur, f) >> 2] == region);
  });
}

bool remove_edge_of(Context& ctx, TetId t, int ia, int ib, std::size_t min_n, std::size_t max_n,
                    std::vector<TetId>& changed, double target) {
  static thread_local std::vector<TetId> tets;
  static thread_local std::vector<VertexId> ring;
  const TetMesh& m = ctx.mesh();
  if (!edge_ring(ctx, t, ia, ib, std::min(max_n, kMaxEdgeRing), tets, ring)) return false;
  const std::size_t n = ring.size();
  if (n < min_n) return false;
  const VertexId a = m.vertex(t, ia), b = m.vertex(t, ib);
  double old_min = 180;
  for (const TetId x : tets) old_min = std::min(old_min, ctx.tet_angle(x));

  // q(i, j, k) of every triangle; a triangle no better than the old worst is unusable.
  constexpr double kUnusable = -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr std::size_t N = kMaxEdgeRing;
  static thread_local std::array<double, N * N * N> q;
  static thread_local std::array<double, N * N> best;
  static thread_local std::array<std::uint8_t, N * N> split;
  const double* pa = m.point(a);
  const double* pb = m.point(b);
  // q of a triangle is computed when first needed: only where the sub-polygons beside it
  // could still beat the best split found so far.
  constexpr double kUnknown = -2;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) q[(i * N + j) * N + k] = kUnknown;
  auto triangle = [&](std::size_t i, std::size_t j, std::size_t k) {
    double& slot = q[(i * N + j) * N + k];
    if (slot == kUnknown) {
      const double* pi = m.point(ring[i]);
      const double* pj = m.point(ring[j]);
      const double* pk = m.point(ring[k]);
      double v = min_dihedral(pj, pi, pk, pa);
      if (v > old_min) v = std::min(v, min_dihedral(pi, pj, pk, pb));
      slot = v > old_min ? v : kUnusable;
    }
    return slot;
  };
  for (std::size_t i = 0; i + 1 < n; ++i) best[i * N + i + 1] = kInf;
  for (std::size_t len = 2; len < n; ++len)
    for (std::size_t i = 0; i + len < n; ++i) {
      const std::size_t k = i + len;
      double bv = kUnusable;
      std::uint8_t bj = 0;
      for (std::size_t j = i + 1; j < k; ++j) {
        // min(sides, q) > bv needs sides > bv: otherwise q does not matter.
        const double sides = std::min(best[i * N + j], best[j * N + k]);
        if (!(sides > bv)) continue;
        const double v = std::min(sides, triangle(i, j, k));
        if (v > bv) {
          bv = v;
          bj = static_cast<std::uint8_t>(j);
        }
      }
      best[i * N + k] = bv;
      split[i * N + k] = bj;
    }
  if (!(best[n - 1] > old_min)) return false;

  // The chosen triangles, by unwinding the splits.
  std::vector<std::array<VertexId, 4>> fresh;
  fresh.reserve(2 * (n - 2));
  std::array<std::array<std::size_t, 2>, N> stack;
  std::size_t top = 0;
  stack[top++] = {0, n - 1};
  while (top > 0) {
    const auto [i, k] = stack[--top];
    if (k - i < 2) continue;
    const std::size_t j = split[i * N + k];
    fresh.push_back({ring[j], ring[i], ring[k], a});
    fresh.push_back({ring[i], ring[j], ring[k], b});
    stack[top++] = {i, j};
    stack[top++] = {j, k};
  }
  return replace_tets(ctx, tets, fresh, changed, target);
}

bool remove_edge(Context& ctx, VertexId a, VertexId b, std::vector<TetId>& changed) {
  TetId t = kNone;
  int ia = -1, ib = -1;
  if (!find_edge_tet(ctx.mesh(), a, b, t, ia, ib)) return false;
  return remove_edge_of(ctx, t, ia, ib, 3, kMaxEdgeRing, changed);
}

}  // namespace delmesh::improve_detail
