// Vertex relocation (improve_detail.hpp: relocate_vertex).
//
// Smoothing moves a vertex but keeps its tets; where the star's connectivity is what holds
// the worst angle (a free vertex squeezed against a surface triangle, its star tied to the
// vertices around it), no position helps. Relocation removes an interior vertex v together
// with a cavity around it (v's star, the bad tet and one or two layers of face neighbours
// inside the region, never across a surface face) and fills the cavity with the star of v at
// a new position: the point of the cavity's kernel whose star has the largest smallest
// dihedral angle (compass search from v's old position, the bad tet's centroid and the
// cavity's centroid). v keeps its index, so nothing else refers to a vertex that left; the
// vertices of the cavity other than v must all lie on its boundary. With the new star a
// vertex of the cavity's boundary is joined to v where the old triangulation joined it to
// other vertices, so this is smoothing with a topological change (Klingner & Shewchuk 2007
// combine vertex moves with retriangulation; a contraction of v into a neighbour is the
// limiting case where the new position reaches that neighbour).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "delmesh/geom/constructions.hpp"
#include "delmesh/geom/measures.hpp"
#include "delmesh/geom/predicates.hpp"
#include "improve/cavity_star.hpp"
#include "improve/improve_detail.hpp"
#include "improve/topology.hpp"
#include "improve/vertex_move.hpp"

namespace delmesh::improve_detail {
namespace {

/// Largest cavity (tets).
constexpr std::size_t kMaxRelocationCavity = 40;

bool holds(const std::vector<TetId>& v, TetId t) {
  return std::find(v.begin(), v.end(), t) != v.end();
}

}  // namespace

bool relocate_vertex(Context& ctx, VertexId v, TetId t, std::vector<TetId>& changed, double target,
                     std::size_t* cavity_bad, bool require_gain) {
  TetMesh& m = ctx.mesh();
  if (ctx.freedom_of(v) != Freedom::Free || m.is_deleted(t) || m.is_ghost(t)) return false;
  std::vector<TetId> star;
  vertex_star(m, v, star);
  if (star.empty() || star.size() > kMaxRelocationCavity) return false;
  const std::int32_t region = m.tet_region.empty() ? 0 : m.tet_region[t];
  for (const TetId u : star)
    if (m.is_ghost(u) || (!m.tet_region.empty() && m.tet_region[u] != region)) return false;
  CavityStar h;
  h.tets = star;
  if (!holds(h.tets, t)) h.tets.push_back(t);
  const geom::Vec3 old_x{m.point(v)[0], m.point(v)[1], m.point(v)[2]};
  double old_min = 180;
  for (const TetId u : h.tets) old_min = std::min(old_min, min_dihedral(m, u));

  double best = 0;
  geom::Vec3 best_x{};
  CavityStar best_h;
  // The tets that may not leave the cavity when it is carved: v's star and t.
  std::vector<TetId> kept = star;
  kept.push_back(t);
  std::vector<TetId> hidden;
  std::vector<VertexId> vs;
  auto try_hole = [&](const CavityStar& h0) {
    const double edge = mean_edge(m, h0.tets);
    cavity_vertices(m, h0.tets, vs);
    std::array<geom::Vec3, 3> starts{old_x, geom::Vec3{}, geom::Vec3{}};
    for (const VertexId u : vs)
      if (u != v)
        for (int k = 0; k < 3; ++k) starts[1][k] += m.point(u)[k] / double(vs.size() - 1);
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) starts[2][k] += m.point(m.vertex(t, i))[k] / 4;
    CavityStar base;
    base.tets = h0.tets;
    if (!cavity_boundary(ctx, base, v)) return;
    for (const geom::Vec3& x0 : starts) {
      // Carve: the tets outside v's star behind a boundary face x0 does not see leave.
      CavityStar c = base;
      if (!carve_cavity(ctx, c, x0, v, kept, hidden)) continue;
      geom::Vec3 x = x0;
      const double value = star_worst_from_hot(c, x);
      if (!(value > 0)) continue;
      // The search minimises, so it is handed the angle with its sign turned (exact).
      double neg = -value;
      compass_search(kCompassFirstStep * edge, x, neg, [&](const geom::Vec3& y, double cut, int) {
        return -star_worst_from_hot(c, y, -cut);
      });
      if (-neg > best) {
        best = -neg;
        best_x = x;
        best_h = c;
      }
    }
  };
  try_hole(h);
  if (grow_cavity(ctx, h, kMaxRelocationCavity)) try_hole(h);
  if (best_h.tets.empty()) return false;
  if (require_gain && !(best > old_min)) return false;

  std::size_t old_bad = 0;
  for (const TetId u : best_h.tets) old_bad += min_dihedral(m, u) < target;
  // v's star (all of it is in the hole) moves with v: its kept angles are forgotten.
  ctx.about_to_change();
  for (int k = 0; k < 3; ++k) m.coords[3 * std::size_t(v) + k] = best_x[k];
  for (const TetId u : star) ctx.forget_angle(u);
  for (std::size_t i = 0; i < best_h.star.size(); ++i) best_h.star[i][best_h.apex[i]] = v;
  if (!replace_tets(ctx, best_h.tets, best_h.star, changed, 0, false)) {
    for (int k = 0; k < 3; ++k) m.coords[3 * std::size_t(v) + k] = old_x[k];
    for (const TetId u : star) ctx.forget_angle(u);
    return false;
  }
  if (cavity_bad) *cavity_bad = old_bad;
  return true;
}

bool slide_vertex(Context& ctx, VertexId v, double s, std::vector<TetId>& changed) {
  if (ctx.freedom_of(v) != Freedom::Segment || !(s > 0 && s < 1)) return false;
  std::vector<TetId> star;
  vertex_star(ctx.mesh(), v, star);
  VertexMove move;
  if (!setup_move(ctx, v, star, move) || move.dim != 1) return false;
  const double y[3] = {move.lo + s * (move.hi - move.lo), 0, 0};
  if (!move.admissible(y)) return false;
  const geom::Vec3 x = move.position(y);
  if (!(move.worst_at(x) > 0)) return false;  // a star tet would not be positive
  ctx.about_to_change();
  apply_move(ctx, move, x, star, changed);
  return true;
}

}  // namespace delmesh::improve_detail
