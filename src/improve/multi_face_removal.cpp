/// \file
/// Multi-face removal (Shewchuk 2002, "Two discrete optimization algorithms for the topological
/// improvement of tetrahedral meshes"), the inverse of edge removal. Two vertices u and w on
/// either side of a set S of triangles that each have the tets (u, triangle) and
/// (w, triangle): the 2|S| tets are replaced by the tets around the new edge uw, one per edge
/// of the boundary ring of S. |S| = 1 is the 2-3 flip, |S| = 2 a 4-4 flip.
///
///            u              A triangle (p, q, r) of S is oriented so that orient3d(p, q, r, u)
///          / | \            < 0 (the face of the u-tet as the TetMesh numbering lists it); the
///         p--+--q           triangle across its edge pq is then (q, p, s), so the ring edges
///          \ | /            run p -> q in the same sense, and ring edge (p, q) gives the new
///            w              tet (p, q, u, w).
///
/// S grows greedily from one face: at each step, across the ring edge whose neighbouring
/// sandwiched triangle yields the best worst angle; the best set met (the new tets' worst angle
/// largest, and above that of the tets removed) is applied. Shewchuk finds the optimal S by
/// dynamic programming over the tree of candidate triangles; the greedy growth visits a chain
/// of that tree, which finds the common cases at a fraction of the cost.
#include <algorithm>
#include <vector>

#include "delmesh/mesh/traversal.hpp"
#include "improve/topology.hpp"

namespace delmesh::improve_detail {

namespace {

/// A directed edge of the ring (p to the next edge's p), the third vertex z of its triangle in
/// S and the triangle's two tets; with the candidate triangle across it, if any.
struct RingEdge {
  VertexId p = kNone, z = kNone;
  TetId ut = kNone, wt = kNone;
  double q = 0;  ///< smallest dihedral angle of the new tet (p, next, u, w)
  // candidate: the sandwiched triangle (next, p, s) with tets u2 = (u, ..) and w2 = (w, ..)
  bool evaluated = false, has = false;
  VertexId s = kNone;
  TetId u2 = kNone, w2 = kNone;
  double qa = 0, qb = 0, old2 = 0;  ///< new tets (p, s, u, w), (s, next, u, w); old u2, w2
};

/// The vertex of tet t other than x, y, z (kNone if t does not hold all three).
VertexId fourth_vertex(const TetMesh& m, TetId t, VertexId x, VertexId y, VertexId z) {
  VertexId r = kNone;
  int found = 0;
  for (int i = 0; i < 4; ++i) {
    const VertexId v = m.vertex(t, i);
    if (v == x || v == y || v == z)
      ++found;
    else
      r = v;
  }
  return found == 3 ? r : kNone;
}

}  // namespace

bool multi_face_of(Context& ctx, TetId t, int f, std::size_t min_ring, std::size_t max_faces,
                   std::vector<TetId>& changed, double target) {
  const TetMesh& m = ctx.mesh();
  if (max_faces < 1 || ctx.is_surface_face(t, f)) return false;
  max_faces = std::min(max_faces, kMaxRemovedFaces);
  const FaceId across = m.adjacent(t, f);
  const TetId t2 = across >> 2;
  const std::int32_t region = m.tet_region.empty() ? 0 : m.tet_region[t];
  auto region_ok = [&](TetId x) { return m.tet_region.empty() || m.tet_region[x] == region; };
  if (!region_ok(t2)) return false;
  const VertexId u = m.vertex(t, f);
  const VertexId w = m.vertex(t2, static_cast<int>(across & 3));
  const double* pu = m.point(u);
  const double* pw = m.point(w);
  auto new_q = [&](VertexId p, VertexId q) { return min_dihedral(m.point(p), m.point(q), pu, pw); };

  static thread_local std::vector<RingEdge> ring;
  static thread_local std::vector<TetId> olds;
  static thread_local std::vector<VertexId> best_ring;
  ring.clear();
  olds.clear();
  best_ring.clear();
  const auto& fv = kFaceVertex[f];
  const VertexId x = m.vertex(t, fv[0]), y = m.vertex(t, fv[1]), z = m.vertex(t, fv[2]);
  ring.push_back({x, z, t, t2, new_q(x, y)});
  ring.push_back({y, x, t, t2, new_q(y, z)});
  ring.push_back({z, y, t, t2, new_q(z, x)});
  olds = {t, t2};
  double old_min = std::min(ctx.tet_angle(t), ctx.tet_angle(t2));
  double best_score = old_min;
  std::size_t best_olds = 0;

  auto in_ring = [&](VertexId v) {
    return std::any_of(ring.begin(), ring.end(), [v](const RingEdge& e) { return e.p == v; });
  };
  auto evaluate = [&](std::size_t i) {
    RingEdge& e = ring[i];
    e.evaluated = true;
    e.has = false;
    const VertexId p = e.p, q = ring[(i + 1) % ring.size()].p;
    const int iu = local_index(m, e.ut, e.z), iw = local_index(m, e.wt, e.z);
    if (iu < 0 || iw < 0 || ctx.is_surface_face(e.ut, iu) || ctx.is_surface_face(e.wt, iw)) return;
    const FaceId au = m.adjacent(e.ut, iu);
    const TetId u2 = au >> 2, w2 = m.adjacent(e.wt, iw) >> 2;
    if (u2 == w2 || !region_ok(u2) || !region_ok(w2)) return;
    const VertexId s = fourth_vertex(m, u2, u, p, q);
    if (s == kNone || s == w || s == u || fourth_vertex(m, w2, w, p, q) != s || in_ring(s)) return;
    // The triangle (q, p, s) itself separates u2 from w2 and is not a surface face.
    const int su = local_index(m, u2, u);
    if (ctx.is_surface_face(u2, su) || (m.adjacent(u2, su) >> 2) != w2) return;
    e.has = true;
    e.s = s;
    e.u2 = u2;
    e.w2 = w2;
    e.qa = new_q(p, s);
    e.qb = new_q(s, q);
    e.old2 = std::min(ctx.tet_angle(u2), ctx.tet_angle(w2));
  };

  for (std::size_t faces = 1;; ++faces) {
    double new_min = 180;
    for (const RingEdge& e : ring) new_min = std::min(new_min, e.q);
    if (ring.size() >= min_ring && new_min > old_min && new_min > best_score) {
      best_score = new_min;
      best_olds = olds.size();
      best_ring.clear();
      for (const RingEdge& e : ring) best_ring.push_back(e.p);
    }
    if (faces >= max_faces || ring.size() >= kMaxEdgeRing) break;
    // The candidate with the best worst angle of the new tets after it.
    std::size_t pick = ring.size();
    double pick_score = -1;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      if (!ring[i].evaluated) evaluate(i);
      if (!ring[i].has) continue;
      double v = std::min(ring[i].qa, ring[i].qb);
      for (std::size_t j = 0; j < ring.size() && v > pick_score; ++j)
        if (j != i) v = std::min(v, ring[j].q);
      if (v > pick_score) {
        pick_score = v;
        pick = i;
      }
    }
    if (pick == ring.size()) break;
    const RingEdge e = ring[pick];
    const VertexId q = ring[(pick + 1) % ring.size()].p;
    old_min = std::min(old_min, e.old2);
    olds.push_back(e.u2);
    olds.push_back(e.w2);
    RingEdge first{e.p, q, e.u2, e.w2, e.qa};
    RingEdge second{e.s, e.p, e.u2, e.w2, e.qb};
    ring[pick] = first;
    ring.insert(ring.begin() + static_cast<std::ptrdiff_t>(pick) + 1, second);
    // The ring's vertex set grew: candidates that were refused for s in the ring stay refused,
    // the others may now meet the new vertex, so look again.
    for (RingEdge& r : ring)
      if (r.has && r.s == e.s) r.evaluated = false;
  }
  if (best_olds == 0) return false;

  std::vector<std::array<VertexId, 4>> fresh;
  fresh.reserve(best_ring.size());
  for (std::size_t i = 0; i < best_ring.size(); ++i)
    fresh.push_back({best_ring[i], best_ring[(i + 1) % best_ring.size()], u, w});
  return replace_tets(ctx, std::span<const TetId>(olds.data(), best_olds), fresh, changed, target);
}

bool multi_face_removal(Context& ctx, TetId t, std::vector<TetId>& changed) {
  const TetMesh& m = ctx.mesh();
  if (t >= m.num_tet_slots() || m.is_deleted(t)) return false;
  for (int f = 0; f < 4; ++f)
    if (multi_face_of(ctx, t, f, 3, kMaxRemovedFaces, changed)) return true;
  return false;
}

}  // namespace delmesh::improve_detail
