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
#include "improve/improve_detail.hpp"
#include "improve/topology.hpp"
#include "improve/vertex_move.hpp"

namespace delmesh::improve_detail {
namespace {

/// Largest cavity (tets).
constexpr std::size_t kMaxRelocationCavity = 40;
/// Compass search: first step as a fraction of the cavity's mean edge, last as a fraction of
/// the first.
constexpr double kRelocFirstStep = 0.25;
constexpr double kRelocLastStep = 1.0 / 256;

bool holds(const std::vector<TetId>& v, TetId t) {
  return std::find(v.begin(), v.end(), t) != v.end();
}

/// A cavity and the faces of its boundary as tets with v in slot apex[i].
struct Hole {
  std::vector<TetId> tets;
  std::vector<std::array<VertexId, 4>> star;
  std::vector<int> apex;
  std::vector<TetId> owner;
  mutable std::size_t hot = 0;  ///< the star tet that stopped the last scan of hole_worst
};

/// The boundary of `h` with v as every star tet's apex; false when v lies on a boundary face
/// (the cavity does not hold v's whole star), a surface face lies between two cavity tets,
/// or a vertex other than v is on no boundary face.
bool hole_boundary(const Context& ctx, VertexId v, Hole& h) {
  const TetMesh& m = ctx.mesh();
  h.star.clear();
  h.apex.clear();
  h.owner.clear();
  std::vector<VertexId> on_boundary, all;
  for (const TetId t : h.tets) {
    for (int f = 0; f < 4; ++f) {
      all.push_back(m.vertex(t, f));
      const FaceId adj = m.adjacent(t, f);
      if (adj != kNone && holds(h.tets, adj >> 2)) {
        if (ctx.is_surface_face(t, f)) return false;
        continue;
      }
      std::array<VertexId, 4> q{m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2), m.vertex(t, 3)};
      for (int k = 0; k < 4; ++k)
        if (k != f) {
          if (q[k] == v) return false;
          on_boundary.push_back(q[k]);
        }
      h.star.push_back(q);
      h.apex.push_back(f);
      h.owner.push_back(t);
    }
  }
  std::sort(on_boundary.begin(), on_boundary.end());
  for (const VertexId u : all)
    if (u != v && !std::binary_search(on_boundary.begin(), on_boundary.end(), u)) return false;
  return true;
}

/// The star's smallest dihedral angle with v at x (0 when a star tet is not positively
/// oriented, exact). The scan stops at the first tet at or below `cut` (x is then no better
/// than a point of value `cut`; a value above `cut` is exact), starting at the tet that
/// stopped the last scan.
double hole_worst(const TetMesh& m, const Hole& h, const geom::Vec3& x, double cut = 0) {
  double worst = 180;
  const std::size_t n = h.star.size();
  const std::size_t first = h.hot < n ? h.hot : 0;
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t i = first + j < n ? first + j : first + j - n;
    std::array<const double*, 4> p;
    for (int k = 0; k < 4; ++k) p[k] = k == h.apex[i] ? x.data() : m.point(h.star[i][k]);
    const double a = min_dihedral(p[0], p[1], p[2], p[3]);
    if (a <= 0) {
      h.hot = i;
      return 0;
    }
    worst = std::min(worst, a);
    if (worst <= cut) {
      h.hot = i;
      return worst;
    }
  }
  return worst;
}

bool hole_sees(const TetMesh& m, const Hole& h, std::size_t i, const geom::Vec3& x) {
  std::array<const double*, 4> p;
  for (int k = 0; k < 4; ++k) p[k] = k == h.apex[i] ? x.data() : m.point(h.star[i][k]);
  return geom::orient3d(p[0], p[1], p[2], p[3]) == Sign::Positive;
}

void hole_search(const TetMesh& m, const Hole& h, double step, geom::Vec3& x, double& value) {
  static constexpr double kDirs[14][3] = {
      {1, 0, 0},   {-1, 0, 0},  {0, 1, 0},   {0, -1, 0},  {0, 0, 1},    {0, 0, -1},
      {1, 1, 1},   {1, 1, -1},  {1, -1, 1},  {1, -1, -1}, {-1, 1, 1},   {-1, 1, -1},
      {-1, -1, 1}, {-1, -1, -1}};
  const double last = step * kRelocLastStep;
  while (step > last) {
    bool moved = false;
    for (const auto& d : kDirs) {
      const double s = step / std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const geom::Vec3 y{x[0] + s * d[0], x[1] + s * d[1], x[2] + s * d[2]};
      const double w = hole_worst(m, h, y, value);
      if (w > value) {
        value = w;
        x = y;
        moved = true;
      }
    }
    if (!moved) step *= 0.5;
  }
}

/// Grow by the face neighbours inside the region; false when nothing was added.
bool hole_grow(const Context& ctx, Hole& h) {
  const TetMesh& m = ctx.mesh();
  const std::int32_t region = m.tet_region.empty() ? 0 : m.tet_region[h.tets[0]];
  const std::size_t n = h.tets.size();
  for (std::size_t i = 0; i < n; ++i)
    for (int f = 0; f < 4; ++f) {
      const TetId t = h.tets[i];
      if (ctx.is_surface_face(t, f)) continue;
      const TetId u = m.adjacent(t, f) >> 2;
      if (m.is_ghost(u) || holds(h.tets, u)) continue;
      if (!m.tet_region.empty() && m.tet_region[u] != region) continue;
      if (h.tets.size() >= kMaxRelocationCavity) return h.tets.size() > n;
      h.tets.push_back(u);
    }
  return h.tets.size() > n;
}

}  // namespace

bool relocate_vertex(Context& ctx, VertexId v, TetId t, std::vector<TetId>& changed,
                     double target, std::size_t* cavity_bad, bool require_gain) {
  TetMesh& m = ctx.mesh();
  if (ctx.freedom_of(v) != Freedom::Free || m.is_deleted(t) || m.is_ghost(t)) return false;
  std::vector<TetId> star;
  vertex_star(m, v, star);
  if (star.empty() || star.size() > kMaxRelocationCavity) return false;
  const std::int32_t region = m.tet_region.empty() ? 0 : m.tet_region[t];
  for (const TetId u : star)
    if (m.is_ghost(u) || (!m.tet_region.empty() && m.tet_region[u] != region)) return false;
  Hole h;
  h.tets = star;
  if (!holds(h.tets, t)) h.tets.push_back(t);
  const geom::Vec3 old_x{m.point(v)[0], m.point(v)[1], m.point(v)[2]};
  double old_min = 180;
  for (const TetId u : h.tets) old_min = std::min(old_min, min_dihedral(m, u));

  double best = 0;
  geom::Vec3 best_x{};
  Hole best_h;
  auto try_hole = [&](const Hole& h0) {
    double edge = 0;
    int edges = 0;
    std::vector<VertexId> vs;
    for (const TetId u : h0.tets) {
      for (int k = 0; k < 4; ++k) vs.push_back(m.vertex(u, k));
      for (const auto& e : geom::kTetEdges) {
        edge += geom::distance(m.point(m.vertex(u, e[0])), m.point(m.vertex(u, e[1])));
        ++edges;
      }
    }
    edge /= edges;
    std::sort(vs.begin(), vs.end());
    vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
    std::array<geom::Vec3, 3> starts{old_x, geom::Vec3{}, geom::Vec3{}};
    for (const VertexId u : vs)
      if (u != v)
        for (int k = 0; k < 3; ++k) starts[1][k] += m.point(u)[k] / double(vs.size() - 1);
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) starts[2][k] += m.point(m.vertex(t, i))[k] / 4;
    for (const geom::Vec3& x0 : starts) {
      // Carve: the tets outside v's star behind a boundary face x0 does not see leave.
      Hole c;
      c.tets = h0.tets;
      for (std::size_t round = 0; round <= h0.tets.size(); ++round) {
        if (!hole_boundary(ctx, v, c)) break;
        std::vector<TetId> hidden;
        for (std::size_t i = 0; i < c.star.size(); ++i)
          if (!hole_sees(m, c, i, x0)) hidden.push_back(c.owner[i]);
        if (hidden.empty()) {
          geom::Vec3 x = x0;
          double value = hole_worst(m, c, x);
          if (!(value > 0)) break;
          hole_search(m, c, kRelocFirstStep * edge, x, value);
          if (value > best) {
            best = value;
            best_x = x;
            best_h = c;
          }
          break;
        }
        if (std::any_of(hidden.begin(), hidden.end(),
                        [&](TetId u) { return u == t || holds(star, u); }))
          break;
        std::erase_if(c.tets, [&](TetId u) { return holds(hidden, u); });
      }
    }
  };
  try_hole(h);
  if (hole_grow(ctx, h)) try_hole(h);
  if (best_h.tets.empty()) return false;
  if (require_gain && !(best > old_min)) return false;

  std::size_t old_bad = 0;
  for (const TetId u : best_h.tets) old_bad += min_dihedral(m, u) < target;
  // v's star (all of it is in the hole) moves with v: its kept angles are forgotten.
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
  apply_move(ctx, move, x, star, changed);
  return true;
}

}  // namespace delmesh::improve_detail
