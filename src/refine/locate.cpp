// Location: tets at an edge or a surface triangle, the visibility walk towards a point.

#include "refine/refiner.hpp"

namespace delmesh::refine_detail {

TetId Refiner::find_edge_tet(VertexId a, VertexId b) const {
  const TetId start = m_.vertex_tet[a];
  if (start == kNone || m_.is_deleted(start)) return kNone;
  auto has = [this](TetId t, VertexId v) {
    for (int i = 0; i < 4; ++i)
      if (m_.vertex(t, i) == v) return true;
    return false;
  };
  // Around a: cross the faces of tets of a that contain a.
  return search(
      start, [&](TetId t) { return has(t, b); },
      [&](TetId t, int f) { return has(t, a) && m_.vertex(t, f) != a ? Step::Cross : Step::Skip; });
}

TetId Refiner::find_triangle_tet(std::uint32_t ti) const {
  const std::uint32_t* tv = sf_.vertices(ti);
  const VertexId a = tv[0], b = tv[1], c = tv[2];
  const TetId t0 = find_edge_tet(a, b);
  if (t0 == kNone) return kNone;
  // Around the edge ab: cross the faces that contain it.
  return search(
      t0,
      [&](TetId t) {
        for (int i = 0; i < 4; ++i)
          if (m_.vertex(t, i) == c) return true;
        return false;
      },
      [&](TetId t, int f) {
        const VertexId opp = m_.vertex(t, f);
        return opp == a || opp == b ? Step::Skip : Step::Cross;
      });
}

std::array<FaceId, 2> Refiner::triangle_faces(std::uint32_t ti) const {
  const TetId t = find_triangle_tet(ti);
  if (t == kNone) return {kNone, kNone};
  const std::uint32_t* v = sf_.vertices(ti);
  for (int f = 0; f < 4; ++f) {
    const VertexId o = m_.vertex(t, f);
    if (o != v[0] && o != v[1] && o != v[2])
      return {4 * t + static_cast<FaceId>(f), m_.adjacent(t, f)};
  }
  return {kNone, kNone};
}

TetId Refiner::walk(TetId t, const double* p, bool free, FaceId* hit) const {
  *hit = kNone;
  if (m_.is_ghost(t)) {
    const FaceId in = m_.adjacent(t, 3);
    if (in == kNone) return kNone;
    t = in >> 2;
  }
  std::uint64_t seed = 0x9E3779B97F4A7C15ull ^ t;
  for (std::size_t steps = 0; steps < 1000000; ++steps) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    const int first = static_cast<int>(seed >> 62);
    int next = -1;
    for (int j = 0; j < 4 && next < 0; ++j) {
      const int f = (first + j) & 3;
      const auto& fv = kFaceVertex[f];
      if (geom::orient3d(pt(m_.vertex(t, fv[0])), pt(m_.vertex(t, fv[1])), pt(m_.vertex(t, fv[2])),
                         p) == Sign::Positive)
        next = f;
    }
    if (next < 0) return t;
    const FaceId fid = 4 * t + static_cast<FaceId>(next);
    const FaceId adj = m_.adjacent(t, next);
    if (adj == kNone || (!free && is_surface(fid))) {
      *hit = fid;
      // A free walk that leaves the hull stops at the hull face: the point lies beyond it by
      // rounding (a split point on the outer surface), inside that tet's circumsphere.
      return free && adj == kNone ? t : kNone;
    }
    if (m_.is_ghost(adj >> 2)) {
      // Beyond a hull face: its ghost is in conflict with p.
      *hit = fid;
      return free ? adj >> 2 : kNone;
    }
    t = adj >> 2;
  }
  return kNone;
}

TetId Refiner::tet_near(std::uint32_t ti) const {
  const std::uint32_t* v = sf_.vertices(ti);
  for (int k = 0; k < 3; ++k) {
    const TetId t = m_.vertex_tet[v[k]];
    if (t != kNone && t < m_.num_tet_slots() && !m_.is_deleted(t) && !m_.is_ghost(t)) return t;
  }
  return kNone;
}

}  // namespace delmesh::refine_detail
