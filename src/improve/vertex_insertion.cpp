// Vertex insertion (improve_detail.hpp: insert_vertex).
//
// Some bad tets cannot be mended by flips or by moving their vertices: a flat tet under two
// surface triangles that meet at almost 180 degrees (four nearly cocircular surface points), or
// a sliver whose vertices are all fixed input vertices. Klingner & Shewchuk (2007, "Aggressive
// tetrahedral mesh improvement") insert a new vertex for these: a small cavity around the bad
// tet is emptied and filled with the star of a point placed where that star's worst dihedral
// angle is largest. Here the cavities tried are the bad tet with one, two or three layers of
// its neighbours across faces inside its region, and the bad tet with the tets around its
// edges (plus one layer), never across a surface face. The point is found by a compass
// search that maximises the star's smallest dihedral angle, from three kinds of start: the
// centroid of the cavity's vertices, the centroid of the bad tet, and a point above each of the
// bad tet's surface faces; for each start the cavity is first carved (the tets behind any
// boundary face the start does not see leave it, never the bad tet), so the search begins
// inside the kernel of the star-shaped cavity that is left. Every star tet is tested with exact orientation, and
// the star of a point that sees every boundary face of the cavity from inside fills the cavity
// exactly, so the new tets are a valid triangulation with the old boundary (replace_tets
// checks the face matching once more before anything changes).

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

namespace delmesh::improve_detail {
namespace {

/// Largest cavity (tets) searched; the compass search costs about 300 star evaluations.
constexpr std::size_t kMaxCavity = 24;
/// Compass search: first step as a fraction of the cavity's mean edge length, and the step
/// below which the search stops (as a fraction of the first step).
constexpr double kFirstStep = 0.25;
constexpr double kLastStep = 1.0 / 256;
/// Cavities tried: the bad tet with one, two, ... layers of neighbours.
constexpr int kLayers = 3;

bool contains(const std::vector<TetId>& v, TetId t) {
  return std::find(v.begin(), v.end(), t) != v.end();
}

/// A cavity around a bad tet and its boundary: each boundary face as (tet, face), whose star
/// tet is the cavity tet with the face's opposite vertex replaced by the new point.
struct Cavity {
  std::vector<TetId> tets;
  std::vector<std::array<VertexId, 4>> star;  ///< slot `apex[i]` is the new point's
  std::vector<int> apex;
  std::vector<TetId> owner;  ///< the cavity tet whose face star tet i stands on
  /// Per star tet: its points, nullptr in the new point's slot.
  std::vector<std::array<const double*, 4>> points;
  /// Per star tet: the area vector of its face opposite the new point as
  /// unoriented_signed_cos2 computes it, and 1 / its squared length (the face does not move
  /// with the point); filled by prepare_star before a search.
  struct FixedFace {
    geom::Vec3 n;
    double l2, inv;
  };
  std::vector<FixedFace> fixed;
  /// The star tet that decided the last evaluation (tried first by the next one), and per
  /// direction of the compass search the one that stopped the last trial point that way.
  mutable std::size_t hot = 0;
  mutable std::array<std::uint32_t, 14> direction_hot{};
  /// The star tets by their value at the last fully evaluated point, worst first, and those
  /// values (scratch of star_worst_cos2; the order only speeds up the refusal of points).
  mutable std::vector<std::uint32_t> order;
  mutable std::vector<double> values;
  void sort_order() const {
    order.resize(values.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return values[a] != values[b] ? values[a] > values[b] : a < b;
    });
  }
};

/// Grow `c` by the neighbours of its tets across faces inside the region (not surface faces,
/// not ghosts). False when nothing was added.
bool grow(const Context& ctx, Cavity& c) {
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
      if (c.tets.size() >= kMaxCavity) return c.tets.size() > n;
      c.tets.push_back(u);
    }
  }
  return c.tets.size() > n;
}

/// Add to `c` the tets around each edge of tet t, rotating across faces inside the region
/// until a surface face (or a tet of another region, or a ghost) stops the turn. With them
/// every edge of t lies inside the cavity or between two surface faces, so the cavity's angle
/// at t's edges is the domain's, not the bad tet's.
void add_edge_rings(const Context& ctx, TetId t, Cavity& c) {
  const TetMesh& m = ctx.mesh();
  const std::int32_t region = m.tet_region.empty() ? 0 : m.tet_region[t];
  for (const auto& e : geom::kTetEdges) {
    const VertexId a = m.vertex(t, e[0]), b = m.vertex(t, e[1]);
    // The two faces of t holding the edge are opposite its other two vertices.
    for (int k = 0; k < 4; ++k) {
      if (k == e[0] || k == e[1]) continue;
      TetId u = t;
      int f = k;
      for (std::size_t steps = 0; steps < kMaxCavity; ++steps) {
        if (ctx.is_surface_face(u, f)) break;
        const FaceId adj = m.adjacent(u, f);
        const TetId w = adj >> 2;
        if (w == t || m.is_ghost(w)) break;
        if (!m.tet_region.empty() && m.tet_region[w] != region) break;
        if (!contains(c.tets, w)) {
          if (c.tets.size() >= kMaxCavity) return;
          c.tets.push_back(w);
        }
        // Leave w through its other face holding (a, b): opposite the vertex that is neither
        // a, b nor the apex of the face we came through.
        const int came = static_cast<int>(adj & 3);
        int next = -1;
        for (int q = 0; q < 4; ++q) {
          const VertexId v = m.vertex(w, q);
          if (q != came && v != a && v != b) next = q;
        }
        if (next < 0) break;
        u = w;
        f = next;
      }
    }
  }
}

/// The boundary of the cavity; false when the cavity cannot be replaced by a star: a surface
/// face between two of its tets, or a vertex of its tets on no boundary face (it would be
/// left without tets).
bool boundary(const Context& ctx, Cavity& c) {
  const TetMesh& m = ctx.mesh();
  c.star.clear();
  c.apex.clear();
  c.owner.clear();
  c.points.clear();
  c.fixed.clear();
  c.hot = 0;
  c.direction_hot.fill(0xFFFFFFFFu);
  c.order.clear();
  // The cavity's vertices (sorted, distinct), each flagged once it is seen on a boundary face.
  static thread_local std::vector<VertexId> all;
  static thread_local std::vector<std::uint8_t> on_boundary;
  static thread_local std::vector<TetId> sorted;
  all.clear();
  for (const TetId t : c.tets)
    for (int k = 0; k < 4; ++k) all.push_back(m.vertex(t, k));
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  on_boundary.assign(all.size(), 0);
  sorted.assign(c.tets.begin(), c.tets.end());
  std::sort(sorted.begin(), sorted.end());
  for (const TetId t : c.tets) {
    for (int f = 0; f < 4; ++f) {
      const FaceId adj = m.adjacent(t, f);
      if (adj != kNone && std::binary_search(sorted.begin(), sorted.end(), adj >> 2)) {
        if (ctx.is_surface_face(t, f)) return false;
        continue;
      }
      std::array<VertexId, 4> q{m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2), m.vertex(t, 3)};
      for (int k = 0; k < 4; ++k)
        if (k != f) on_boundary[std::lower_bound(all.begin(), all.end(), q[k]) - all.begin()] = 1;
      c.star.push_back(q);
      c.apex.push_back(f);
      c.owner.push_back(t);
      std::array<const double*, 4> p{m.point(q[0]), m.point(q[1]), m.point(q[2]), m.point(q[3])};
      p[f] = nullptr;
      c.points.push_back(p);
    }
  }
  return std::find(on_boundary.begin(), on_boundary.end(), 0) == on_boundary.end();
}

/// The smallest dihedral angle of star tet i with the new point at x (0 when it is not
/// positively oriented, exact).
double star_tet_angle(const TetMesh& m, const Cavity& c, std::size_t i, const geom::Vec3& x) {
  std::array<const double*, 4> p;
  for (int k = 0; k < 4; ++k) p[k] = k == c.apex[i] ? x.data() : m.point(c.star[i][k]);
  return min_dihedral(p[0], p[1], p[2], p[3]);
}

/// Whether x sees boundary face i of the cavity from inside: star tet i positively oriented
/// (exact).
bool sees(const TetMesh& m, const Cavity& c, std::size_t i, const geom::Vec3& x) {
  std::array<const double*, 4> p;
  for (int k = 0; k < 4; ++k) p[k] = k == c.apex[i] ? x.data() : m.point(c.star[i][k]);
  return geom::orient3d(p[0], p[1], p[2], p[3]) == Sign::Positive;
}

/// Smallest dihedral angle of the star of x over the cavity boundary (0 when a star tet is
/// not positively oriented, exact), and how many star tets are below `target` (the measure of
/// the tets a star replaces; the search itself ranks points by star_worst_cos2).
double star_worst(const TetMesh& m, const Cavity& c, const geom::Vec3& x, double target,
                  std::size_t* below) {
  double worst = 180;
  std::size_t n = 0;
  for (std::size_t i = 0; i < c.star.size(); ++i) {
    const double a = star_tet_angle(m, c, i, x);
    if (a <= 0) return 0;
    worst = std::min(worst, a);
    n += a < target;
  }
  if (below) *below = n;
  return worst;
}

/// The area vector of the face of tet p opposite vertex k, as unoriented_signed_cos2 computes
/// it (before it is turned away from vertex k), and its squared length.
Cavity::FixedFace fixed_face(const std::array<const double*, 4>& p, int k) {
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

/// The fixed faces of c's star tets (Cavity::fixed).
void prepare_star(const TetMesh& m, Cavity& c) {
  c.fixed.clear();
  for (std::size_t i = 0; i < c.star.size(); ++i) {
    std::array<const double*, 4> p = c.points[i];
    p[c.apex[i]] = m.point(c.star[i][c.apex[i]]);
    c.fixed.push_back(fixed_face(p, c.apex[i]));
  }
}

/// The cosine of the smallest dihedral angle of tet p (the largest cosine over its six edges)
/// as c |c| (monotone in c, so it ranks the same), from the outward face area vectors: the
/// angle at the edge shared by the faces opposite k and l has cos = -n_k . n_l / (|n_k| |n_l|).
/// No trigonometry and no square root, so the search below can rank many trial points
/// cheaply. The face opposite vertex `apex` (the moving point) is `fixed` (fixed_face, the
/// same values as computed here). The orientation is not looked at (signed_cos2 below does
/// that); 2 when a face has no area.
double unoriented_signed_cos2(const std::array<const double*, 4>& p, int apex,
                              const Cavity::FixedFace& fixed) {
  if (!(fixed.l2 > 0)) return 2;
  const geom::Vec3 ab = geom::sub(p[1], p[0]), ac = geom::sub(p[2], p[0]),
                   ad = geom::sub(p[3], p[0]), bc = geom::sub(p[2], p[1]),
                   bd = geom::sub(p[3], p[1]);
  // n[k]: the area vector of the face opposite vertex k, turned away from vertex k.
  geom::Vec3 n[4] = {apex == 0 ? fixed.n : geom::cross(bc, bd),
                     apex == 1 ? fixed.n : geom::cross(ac, ad),
                     apex == 2 ? fixed.n : geom::cross(ab, ad),
                     apex == 3 ? fixed.n : geom::cross(ab, ac)};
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
                   const Cavity::FixedFace& fixed, double cut = 2) {
  const double q = unoriented_signed_cos2(p, apex, fixed);
  if (q >= cut) return q;
  return geom::orient3d(p[0], p[1], p[2], p[3]) == Sign::Positive ? q : 2;
}

/// The worst (largest) signed_cos2 over the star of x: the search's measure of a point, lower
/// is better (above 1: a star tet is not positively oriented). The scan stops at the first
/// tet at or above `cut` (enough to tell that x is no better than a point of that value), so
/// any value at or above `cut` means only that; a value below it is the exact worst over the
/// star. The tet that stopped the last scan is tried first, then the tets from the worst at
/// the last fully evaluated point down (the likeliest to stop a trial point near it).
double star_worst_cos2(const Cavity& c, const geom::Vec3& x, double cut = 2, int direction = -1) {
  auto cosine = [&](std::size_t i, double limit) {
    std::array<const double*, 4> p = c.points[i];
    p[c.apex[i]] = x.data();
    return signed_cos2(p, c.apex[i], c.fixed[i], limit);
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

/// Compass search for the point whose star is best, from `x` (its value `value` <= 1, so every
/// trial point where a star tet is not positively oriented, value 2, is refused). The values
/// are star_worst_cos2's (lower is better).
void compass_search(const Cavity& c, double step, geom::Vec3& x,
                    double& value) {
  static constexpr double kDirs[14][3] = {
      {1, 0, 0},   {-1, 0, 0},  {0, 1, 0},   {0, -1, 0},  {0, 0, 1},    {0, 0, -1},
      {1, 1, 1},   {1, 1, -1},  {1, -1, 1},  {1, -1, -1}, {-1, 1, 1},   {-1, 1, -1},
      {-1, -1, 1}, {-1, -1, -1}};
  const double last = step * kLastStep;
  while (step > last) {
    bool moved = false;
    for (int k = 0; k < 14; ++k) {
      const double* d = kDirs[k];
      const double s = step / std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const geom::Vec3 y{x[0] + s * d[0], x[1] + s * d[1], x[2] + s * d[2]};
      const double v = star_worst_cos2(c, y, value, k);
      if (v < value) {
        value = v;
        x = y;
        moved = true;
      }
    }
    if (!moved) step *= 0.5;
  }
}

}  // namespace

bool insert_vertex(Context& ctx, TetId t, std::size_t extra_bad, double target,
                   std::vector<TetId>& changed, std::size_t* cavity_bad,
                   std::vector<VertexId>* looked_at, bool require_gain) {
  TetMesh& m = ctx.mesh();
  if (m.is_deleted(t) || m.is_ghost(t)) return false;
  geom::Vec3 best_x{};
  double best = 0;
  std::vector<TetId> best_tets;
  std::vector<std::array<VertexId, 4>> best_star;
  std::vector<int> best_apex;
  std::size_t best_old_bad = 0;
  // The best star of one cavity, kept when it beats the best so far.
  // The star of the best point of cavity c (its boundary computed), kept when it beats the
  // best so far.
  auto evaluate = [&](Cavity& c, geom::Vec3 x, double step) {
    double old_min = 180;
    std::size_t old_bad = 0;
    for (const TetId u : c.tets) {
      const double a = ctx.tet_angle(u);
      old_min = std::min(old_min, a);
      old_bad += a < target;
    }
    prepare_star(m, c);
    double q = star_worst_cos2(c, x);
    if (!(q <= 1)) return;
    compass_search(c, step, x, q);
    // The point found is judged by the same measure as the tets it replaces.
    std::size_t below = 0;
    const double value = star_worst(m, c, x, target, &below);
    if (!(value > best)) return;
    if (require_gain && (!(value > old_min) || below > old_bad + extra_bad)) return;
    best = value;
    best_x = x;
    best_tets = c.tets;
    best_star = c.star;
    best_apex = c.apex;
    best_old_bad = old_bad;
  };
  Cavity scratch;  // the carved cavity of one start (its vectors reused)
  std::vector<TetId> hidden;
  auto try_cavity = [&](const Cavity& c0) {
    // Starting points: the centroid of the cavity's vertices and of the bad tet.
    std::vector<VertexId> vs;
    double edge = 0;
    int edges = 0;
    for (const TetId u : c0.tets)
      for (int k = 0; k < 4; ++k) vs.push_back(m.vertex(u, k));
    std::sort(vs.begin(), vs.end());
    vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
    if (looked_at) looked_at->insert(looked_at->end(), vs.begin(), vs.end());
    for (const TetId u : c0.tets)
      for (const auto& e : geom::kTetEdges) {
        edge += geom::distance(m.point(m.vertex(u, e[0])), m.point(m.vertex(u, e[1])));
        ++edges;
      }
    edge /= edges;
    std::vector<geom::Vec3> starts(2, geom::Vec3{});
    for (const VertexId v : vs)
      for (int k = 0; k < 3; ++k) starts[0][k] += m.point(v)[k] / double(vs.size());
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) starts[1][k] += m.point(m.vertex(t, i))[k] / 4;
    // Above each surface face of the bad tet, into the domain by a third of its mean edge
    // (where a tet on that face would want its apex).
    for (int f = 0; f < 4; ++f) {
      if (!ctx.is_surface_face(t, f)) continue;
      const auto& fv = kFaceVertex[f];
      const double *a = m.point(m.vertex(t, fv[0])), *b = m.point(m.vertex(t, fv[1])),
                   *d = m.point(m.vertex(t, fv[2])), *o = m.point(m.vertex(t, f));
      geom::Vec3 n = geom::cross(geom::sub(b, a), geom::sub(d, a));
      const double len = geom::norm(n);
      if (!(len > 0)) continue;
      const double side = geom::dot(n, geom::sub(o, a)) > 0 ? 1 : -1;
      double tet_edge = 0;
      for (const auto& e : geom::kTetEdges)
        tet_edge += geom::distance(m.point(m.vertex(t, e[0])), m.point(m.vertex(t, e[1]))) / 6;
      geom::Vec3 x{};
      for (int k = 0; k < 3; ++k)
        x[k] = (a[k] + b[k] + d[k]) / 3 + side * n[k] / len * tet_edge / 3;
      starts.push_back(x);
    }
    for (const geom::Vec3& x : starts) {
      // As it is, and carved until the start point sees every boundary face: the tets behind
      // a face it does not see leave the cavity (never the bad tet itself), so the search
      // starts inside the kernel of what is left.
      Cavity& c = scratch;
      c.tets = c0.tets;
      if (!boundary(ctx, c)) continue;
      for (std::size_t round = 0; round < c0.tets.size(); ++round) {
        hidden.clear();
        for (std::size_t i = 0; i < c.star.size(); ++i)
          if (!sees(m, c, i, x)) hidden.push_back(c.owner[i]);
        if (hidden.empty()) {
          evaluate(c, x, kFirstStep * edge);
          break;
        }
        if (contains(hidden, t)) break;
        std::erase_if(c.tets, [&](TetId u) { return contains(hidden, u); });
        if (!boundary(ctx, c)) break;
      }
    }
  };
  // Cavities: the tet with one, two, three layers of face neighbours; the tet with the tets
  // around its edges, and that with one layer of face neighbours more.
  Cavity c;
  c.tets.push_back(t);
  for (int layer = 0; layer < kLayers && grow(ctx, c); ++layer) try_cavity(c);
  Cavity rings;
  rings.tets.push_back(t);
  add_edge_rings(ctx, t, rings);
  if (rings.tets.size() > 1) {
    try_cavity(rings);
    if (grow(ctx, rings)) try_cavity(rings);
  }
  if (best_tets.empty()) return false;

  const VertexId v = m.add_vertex(best_x.data());
  for (std::size_t i = 0; i < best_star.size(); ++i) best_star[i][best_apex[i]] = v;
  if (ctx.freedom.size() == v) {
    ctx.freedom.push_back(Freedom::Free);
    ctx.axis.push_back({0, 0, 0});
    ctx.segment_neighbors.push_back({kNone, kNone});
  }
  if (!replace_tets(ctx, best_tets, best_star, changed, 0, require_gain)) {
    // Not expected (the star was checked); leave the mesh as it was.
    m.coords.resize(m.coords.size() - 3);
    m.vertex_tet.pop_back();
    if (ctx.freedom.size() > m.num_vertices()) {
      ctx.freedom.pop_back();
      ctx.axis.pop_back();
      ctx.segment_neighbors.pop_back();
    }
    return false;
  }
  if (cavity_bad) *cavity_bad = best_old_bad;
  return true;
}

}  // namespace delmesh::improve_detail
