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
// inside the kernel of the star-shaped cavity that is left. Every star tet is tested with exact
// orientation, and the star of a point that sees every boundary face of the cavity from inside
// fills the cavity exactly, so the new tets are a valid triangulation with the old boundary
// (replace_tets checks the face matching once more before anything changes).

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

namespace delmesh::improve_detail {
namespace {

/// Largest cavity (tets) searched; the compass search costs about 300 star evaluations.
constexpr std::size_t kMaxCavity = 24;
/// Degrees below the angle a star must beat under which a cavity's star_angle_bound lets its
/// search be skipped.
constexpr double kBoundMargin = 1e-4;
/// Cavities tried: the bad tet with one, two, ... layers of neighbours.
constexpr int kLayers = 3;

/// Add to `c` the tets around each edge of tet t, rotating across faces inside the region
/// until a surface face (or a tet of another region, or a ghost) stops the turn. With them
/// every edge of t lies inside the cavity or between two surface faces, so the cavity's angle
/// at t's edges is the domain's, not the bad tet's.
void add_edge_rings(const Context& ctx, TetId t, CavityStar& c) {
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
  TetAngles known_angles;
  // The star of the best point of cavity c (its boundary computed), kept when it beats the
  // best so far.
  auto evaluate = [&](CavityStar& c, geom::Vec3 x, double step, double* bound) {
    double old_min = 180;
    std::size_t old_bad = 0;
    for (const TetId u : c.tets) {
      const double a = ctx.tet_angle(u);
      old_min = std::min(old_min, a);
      old_bad += a < target;
    }
    // A cavity whose star cannot beat what the star must beat is not searched (the margin
    // covers the rounding of the bound and of the angles, so no decision changes).
    const double need = std::max(best, require_gain ? old_min : 0.0);
    if (need > 0) {
      if (*bound < 0) *bound = star_angle_bound(m, c, &known_angles);
      if (*bound < need - kBoundMargin) return;
    }
    prepare_star(c);
    double q = star_worst_cos2(c, x);
    if (!(q <= 1)) return;
    compass_search(step, x, q, [&](const geom::Vec3& y, double cut, int k) {
      return star_worst_cos2(c, y, cut, k);
    });
    // The point found is judged by the same measure as the tets it replaces.
    std::size_t below = 0;
    const double value = star_worst(c, x, target, &below);
    if (!(value > best)) return;
    if (require_gain && (!(value > old_min) || below > old_bad + extra_bad)) return;
    best = value;
    best_x = x;
    best_tets = c.tets;
    best_star = c.star;
    best_apex = c.apex;
    best_old_bad = old_bad;
  };
  CavityStar base;     // the cavity with its boundary, before carving
  CavityStar scratch;  // the carved cavity of one start (its vectors reused)
  std::vector<TetId> hidden;
  const std::vector<TetId> kept{t};
  std::vector<VertexId> vs;
  auto try_cavity = [&](const CavityStar& c0) {
    // Starting points: the centroid of the cavity's vertices and of the bad tet.
    cavity_vertices(m, c0.tets, vs);
    if (looked_at) looked_at->insert(looked_at->end(), vs.begin(), vs.end());
    const double edge = mean_edge(m, c0.tets);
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
    base.tets = c0.tets;
    if (!cavity_boundary(ctx, base)) return;
    double base_bound = -1;  // star_angle_bound of the cavity not carved, once needed
    for (const geom::Vec3& x : starts) {
      // As it is, and carved until the start point sees every boundary face: the tets behind
      // a face it does not see leave the cavity (never the bad tet itself), so the search
      // starts inside the kernel of what is left.
      CavityStar& c = scratch;
      c = base;
      if (!carve_cavity(ctx, c, x, kNone, kept, hidden)) continue;
      double carved_bound = -1;
      evaluate(c, x, kCompassFirstStep * edge,
               c.tets.size() == base.tets.size() ? &base_bound : &carved_bound);
    }
  };
  // Cavities: the tet with one, two, three layers of face neighbours; the tet with the tets
  // around its edges, and that with one layer of face neighbours more.
  CavityStar c;
  c.tets.push_back(t);
  for (int layer = 0; layer < kLayers && grow_cavity(ctx, c, kMaxCavity); ++layer) try_cavity(c);
  CavityStar rings;
  rings.tets.push_back(t);
  add_edge_rings(ctx, t, rings);
  if (rings.tets.size() > 1) {
    try_cavity(rings);
    if (grow_cavity(ctx, rings, kMaxCavity)) try_cavity(rings);
  }
  if (best_tets.empty()) return false;

  ctx.about_to_change();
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
