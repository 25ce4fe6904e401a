// The cavity and its star (cavity_star.hpp).

#include "improve/cavity_star.hpp"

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
#include "mesh/keys.hpp"

namespace delmesh::improve_detail {
namespace {

/// The area vector of the face of tet p opposite vertex k, as unoriented_signed_cos2 computes
/// it (before it is turned away from vertex k), and its squared length. p[k] is not read.
CavityStar::FixedFace fixed_face(const std::array<const double*, 4>& p, int k) {
  geom::Vec3 n;
  switch (k) {
    case 0:
      n = geom::cross(geom::sub(p[2], p[1]), geom::sub(p[3], p[1]));
      break;
    case 1:
      n = geom::cross(geom::sub(p[2], p[0]), geom::sub(p[3], p[0]));
      break;
    case 2:
      n = geom::cross(geom::sub(p[1], p[0]), geom::sub(p[3], p[0]));
      break;
    default:
      n = geom::cross(geom::sub(p[1], p[0]), geom::sub(p[2], p[0]));
      break;
  }
  const double l2 = geom::norm2(n);
  return {n, l2, 1 / l2};
}

/// The cosine of the smallest dihedral angle of tet p (the largest cosine over its six edges)
/// as c |c| (monotone in c, so it ranks the same), from the outward face area vectors: the
/// angle at the edge shared by the faces opposite k and l has cos = -n_k . n_l / (|n_k| |n_l|).
/// No trigonometry and no square root, so the search can rank many trial points cheaply. The
/// face opposite vertex `apex` (the moving point) is `fixed` (fixed_face, the same values as
/// computed here). The orientation is not looked at (signed_cos2 below does that); 2 when a
/// face has no area.
double unoriented_signed_cos2(const std::array<const double*, 4>& p, int apex,
                              const CavityStar::FixedFace& fixed) {
  if (!(fixed.l2 > 0)) return 2;
  const geom::Vec3 ab = geom::sub(p[1], p[0]), ac = geom::sub(p[2], p[0]),
                   ad = geom::sub(p[3], p[0]), bc = geom::sub(p[2], p[1]),
                   bd = geom::sub(p[3], p[1]);
  // n[k]: the area vector of the face opposite vertex k, turned away from vertex k.
  geom::Vec3 n[4] = {
      apex == 0 ? fixed.n : geom::cross(bc, bd), apex == 1 ? fixed.n : geom::cross(ac, ad),
      apex == 2 ? fixed.n : geom::cross(ab, ad), apex == 3 ? fixed.n : geom::cross(ab, ac)};
  const geom::Vec3 to_opposite[4] = {geom::scale(ab, -1), ab, ac, ad};  // p_k minus its face
  double inv[4];
  for (int k = 0; k < 4; ++k) {
    if (geom::dot(n[k], to_opposite[k]) > 0) n[k] = geom::scale(n[k], -1);
    if (k == apex) {
      inv[k] = fixed.inv;
      continue;
    }
    const double l2 = geom::norm2(n[k]);
    if (!(l2 > 0)) return 2;
    inv[k] = 1 / l2;
  }
  double worst = -1;
  for (int k = 0; k < 4; ++k)
    for (int l = k + 1; l < 4; ++l) {
      const double d = -geom::dot(n[k], n[l]);
      worst = std::max(worst, d * std::abs(d) * inv[k] * inv[l]);
    }
  return worst;
}

/// unoriented_signed_cos2, or 2 when the tet is not positively oriented (exact orient3d).
/// With `cut` < 2 the orientation is tested only when the value is below `cut`: a value at or
/// above it is returned as it is (the caller refuses the point either way).
double signed_cos2(const std::array<const double*, 4>& p, int apex,
                   const CavityStar::FixedFace& fixed, double cut = 2) {
  const double q = unoriented_signed_cos2(p, apex, fixed);
  if (q >= cut) return q;
  return geom::orient3d(p[0], p[1], p[2], p[3]) == Sign::Positive ? q : 2;
}

}  // namespace

void CavityStar::sort_order() const {
  // Worst first. The order only decides which tets a later scan looks at first (a refused
  // point is refused whichever tet shows it, and a point below the cut is scanned whole), so
  // it need not be exact: the last order, nearly right for a nearby point, is mended by
  // insertion sort.
  const std::size_t n = values.size();
  if (order.size() != n) {
    order.resize(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
  }
  for (std::size_t i = 1; i < n; ++i) {
    const std::uint32_t x = order[i];
    const double vx = values[x];
    std::size_t j = i;
    while (j > 0 && values[order[j - 1]] < vx) {
      order[j] = order[j - 1];
      --j;
    }
    order[j] = x;
  }
}

bool grow_cavity(const Context& ctx, CavityStar& c, std::size_t max_tets) {
  const TetMesh& m = ctx.mesh();
  const std::int32_t region = m.tet_region.empty() ? 0 : m.tet_region[c.tets[0]];
  const std::size_t n = c.tets.size();
  for (std::size_t i = 0; i < n; ++i) {
    const TetId t = c.tets[i];
    for (int f = 0; f < 4; ++f) {
      if (ctx.is_surface_face(t, f)) continue;
      const TetId u = m.adjacent(t, f) >> 2;
      if (m.is_ghost(u) || contains(c.tets, u)) continue;
      if (!m.tet_region.empty() && m.tet_region[u] != region) continue;
      if (c.tets.size() >= max_tets) return c.tets.size() > n;
      c.tets.push_back(u);
    }
  }
  return c.tets.size() > n;
}

bool cavity_boundary(const Context& ctx, CavityStar& c, VertexId moving) {
  const TetMesh& m = ctx.mesh();
  c.star.clear();
  c.apex.clear();
  c.owner.clear();
  c.points.clear();
  c.fixed.clear();
  c.hot = 0;
  c.direction_hot.fill(0xFFFFFFFFu);
  c.order.clear();
  // Marks by epoch: a tet slot is in the cavity when in_cavity[t] == epoch; a vertex is one
  // of the cavity's when vertex_seen[v] == epoch and on a boundary face when on_boundary[v]
  // == epoch. The marks of earlier calls are stale, so nothing is cleared.
  static thread_local std::vector<std::uint32_t> in_cavity, vertex_seen, on_boundary;
  static thread_local std::uint32_t epoch = 0;
  if (++epoch == 0) {
    std::fill(in_cavity.begin(), in_cavity.end(), 0);
    std::fill(vertex_seen.begin(), vertex_seen.end(), 0);
    std::fill(on_boundary.begin(), on_boundary.end(), 0);
    epoch = 1;
  }
  if (in_cavity.size() < m.num_tet_slots()) in_cavity.resize(m.num_tet_slots(), 0);
  if (vertex_seen.size() < m.num_vertices()) {
    vertex_seen.resize(m.num_vertices(), 0);
    on_boundary.resize(m.num_vertices(), 0);
  }
  std::size_t vertices = 0, boundary_vertices = 0;
  for (const TetId t : c.tets) {
    in_cavity[t] = epoch;
    for (int k = 0; k < 4; ++k) {
      const VertexId v = m.vertex(t, k);
      if (vertex_seen[v] != epoch && v != moving) {
        vertex_seen[v] = epoch;
        ++vertices;
      }
    }
  }
  for (const TetId t : c.tets) {
    for (int f = 0; f < 4; ++f) {
      const FaceId adj = m.adjacent(t, f);
      if (adj != kNone && in_cavity[adj >> 2] == epoch) {
        if (ctx.is_surface_face(t, f)) return false;
        continue;
      }
      std::array<VertexId, 4> q{m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2), m.vertex(t, 3)};
      for (int k = 0; k < 4; ++k) {
        if (k == f) continue;
        if (q[k] == moving) return false;
        if (on_boundary[q[k]] != epoch) {
          on_boundary[q[k]] = epoch;
          ++boundary_vertices;
        }
      }
      c.star.push_back(q);
      c.apex.push_back(f);
      c.owner.push_back(t);
      std::array<const double*, 4> p{m.point(q[0]), m.point(q[1]), m.point(q[2]), m.point(q[3])};
      p[f] = nullptr;
      c.points.push_back(p);
    }
  }
  // Every vertex on a boundary face is one of the cavity's (and not `moving`), so the counts
  // agree exactly when each of the cavity's vertices but `moving` is on the boundary.
  return boundary_vertices == vertices;
}

bool star_sees(const CavityStar& c, std::size_t i, const geom::Vec3& x) {
  const std::array<const double*, 4> p = c.at(i, x);
  return geom::orient3d(p[0], p[1], p[2], p[3]) == Sign::Positive;
}

bool carve_cavity(const Context& ctx, CavityStar& c, const geom::Vec3& x, VertexId moving,
                  const std::vector<TetId>& kept, std::vector<TetId>& hidden) {
  // Each round removes at least one tet and never a kept one, so it ends within as many
  // rounds as the cavity has tets.
  const std::size_t rounds = c.tets.size();
  for (std::size_t round = 0; round < rounds; ++round) {
    hidden.clear();
    for (std::size_t i = 0; i < c.star.size(); ++i)
      if (!star_sees(c, i, x)) hidden.push_back(c.owner[i]);
    if (hidden.empty()) return true;
    if (std::any_of(hidden.begin(), hidden.end(), [&](TetId u) { return contains(kept, u); }))
      return false;
    std::erase_if(c.tets, [&](TetId u) { return contains(hidden, u); });
    if (!cavity_boundary(ctx, c, moving)) return false;
  }
  return false;
}

void cavity_vertices(const TetMesh& m, const std::vector<TetId>& tets, std::vector<VertexId>& out) {
  out.clear();
  for (const TetId t : tets)
    for (int k = 0; k < 4; ++k) out.push_back(m.vertex(t, k));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

double mean_edge(const TetMesh& m, const std::vector<TetId>& tets) {
  double edge = 0;
  int edges = 0;
  for (const TetId u : tets)
    for (const auto& e : geom::kTetEdges) {
      edge += geom::distance(m.point(m.vertex(u, e[0])), m.point(m.vertex(u, e[1])));
      ++edges;
    }
  return edge / edges;
}

const std::array<double, 6>& TetAngles::of(const TetMesh& m, TetId t) {
  for (std::size_t i = 0; i < tets.size(); ++i)
    if (tets[i] == t) return angles[i];
  tets.push_back(t);
  angles.push_back(geom::tet_dihedral_angles(m.point(m.vertex(t, 0)), m.point(m.vertex(t, 1)),
                                             m.point(m.vertex(t, 2)), m.point(m.vertex(t, 3))));
  return angles.back();
}

double star_angle_bound(const TetMesh& m, const CavityStar& c, TetAngles* known) {
  // The cavity's angle at each edge of its tets: (edge, angle) sorted by edge, then summed.
  struct EdgeAngle {
    std::uint64_t key;
    double angle;
  };
  static thread_local std::vector<EdgeAngle> edges;
  edges.clear();
  for (const TetId t : c.tets) {
    const std::array<VertexId, 4> q{m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2), m.vertex(t, 3)};
    const std::array<double, 6> a = known ? known->of(m, t)
                                          : geom::tet_dihedral_angles(m.point(q[0]), m.point(q[1]),
                                                                      m.point(q[2]), m.point(q[3]));
    for (int e = 0; e < 6; ++e)
      edges.push_back({edge_key(q[geom::kTetEdges[e][0]], q[geom::kTetEdges[e][1]]), a[e]});
  }
  std::sort(edges.begin(), edges.end(),
            [](const EdgeAngle& x, const EdgeAngle& y) { return x.key < y.key; });
  std::size_t n = 0;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (n > 0 && edges[n - 1].key == edges[i].key) {
      edges[n - 1].angle += edges[i].angle;
    } else {
      edges[n++] = edges[i];
    }
  }
  edges.resize(n);
  double bound = 180;
  for (std::size_t i = 0; i < c.star.size(); ++i) {
    const int f = c.apex[i];
    const auto& fv = kFaceVertex[f];
    for (int j = 0; j < 3; ++j) {
      const std::uint64_t k = edge_key(c.star[i][fv[j]], c.star[i][fv[(j + 1) % 3]]);
      const auto it =
          std::lower_bound(edges.begin(), edges.end(), k,
                           [](const EdgeAngle& x, std::uint64_t y) { return x.key < y; });
      if (it != edges.end() && it->key == k) bound = std::min(bound, it->angle / 2);
    }
  }
  return bound;
}

double star_worst(const CavityStar& c, const geom::Vec3& x, double target, std::size_t* below) {
  double worst = 180;
  std::size_t n = 0;
  for (std::size_t i = 0; i < c.star.size(); ++i) {
    const std::array<const double*, 4> p = c.at(i, x);
    const double a = min_dihedral(p[0], p[1], p[2], p[3]);
    if (a <= 0) return 0;
    worst = std::min(worst, a);
    n += a < target;
  }
  if (below) *below = n;
  return worst;
}

double star_worst_from_hot(const CavityStar& c, const geom::Vec3& x, double cut) {
  double worst = 180;
  const std::size_t n = c.star.size();
  const std::size_t first = c.hot < n ? c.hot : 0;
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t i = first + j < n ? first + j : first + j - n;
    const std::array<const double*, 4> p = c.at(i, x);
    const double a = min_dihedral(p[0], p[1], p[2], p[3]);
    if (a <= 0) {
      c.hot = i;
      return 0;
    }
    worst = std::min(worst, a);
    if (worst <= cut) {
      c.hot = i;
      return worst;
    }
  }
  return worst;
}

void prepare_star(CavityStar& c) {
  c.fixed.clear();
  for (std::size_t i = 0; i < c.star.size(); ++i)
    c.fixed.push_back(fixed_face(c.points[i], c.apex[i]));
}

double star_worst_cos2(const CavityStar& c, const geom::Vec3& x, double cut, int direction) {
  auto cosine = [&](std::size_t i, double limit) {
    return signed_cos2(c.at(i, x), c.apex[i], c.fixed[i], limit);
  };
  const std::size_t n = c.star.size();
  if (cut < 2) {
    // First the tet that stopped the last trial in this direction, then the last stopper.
    std::size_t first[2] = {direction >= 0 ? c.direction_hot[direction] : n, c.hot};
    if (first[1] == first[0]) first[1] = n;
    double first_q[2] = {-2, -2};
    auto stopped = [&](std::size_t i) {
      c.hot = i;
      if (direction >= 0) c.direction_hot[direction] = static_cast<std::uint32_t>(i);
    };
    for (int j = 0; j < 2; ++j) {
      if (first[j] >= n) continue;
      first_q[j] = cosine(first[j], cut);
      if (first_q[j] >= cut) {
        stopped(first[j]);
        return first_q[j];
      }
    }
    if (c.order.size() == n) {
      // Every tet is looked at (in the order of the last full scan) until one reaches the cut.
      c.values.resize(n);
      double worst = -1;
      for (const std::uint32_t i : c.order) {
        if (i == first[0] || i == first[1]) continue;
        const double q = cosine(i, cut);
        if (q >= cut) {
          stopped(i);
          return q;
        }
        c.values[i] = q;
        if (q > worst) worst = q;
      }
      // Below the cut: the exact worst, the tets looked at first included.
      for (int j = 0; j < 2; ++j) {
        if (first[j] >= n) continue;
        c.values[first[j]] = first_q[j];
        if (first_q[j] > worst) worst = first_q[j];
      }
      c.sort_order();
      return worst;
    }
  }
  double worst = -1;
  c.values.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double q = cosine(i, cut);
    c.values[i] = q;
    if (q > worst) {
      worst = q;
      if (q > 1 || q >= cut) {
        c.hot = i;
        c.order.clear();
        return q;
      }
    }
  }
  c.sort_order();
  return worst;
}

}  // namespace delmesh::improve_detail
