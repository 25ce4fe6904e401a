// The split of a subsegment: at its midpoint, or on a concentric shell next to a small angle.

#include <cstdio>
#include <string>

#include "refine/refiner.hpp"

namespace delmesh::refine_detail {

bool Refiner::split_segment(std::uint64_t s, double floor, int depth, std::string* why) {
  const std::uint32_t* sit = segs_.index.find(s);
  if (!sit) return false;
  const std::uint32_t si = *sit;
  const bool lost = segs_.missing[si] != 0;
  const VertexId a = edge_key_lo(s), b = edge_key_hi(s);
  const double len = geom::distance(pt(a), pt(b));
  // The floor of the subsegment's own ends: a split asked for by a tet (whose vertices may have
  // a much larger spacing, e.g. across a thin layer) is held to the local scale.
  floor = std::min(floor, point_floor({a, b}, 0));
  // Concentric shells (Ruppert 1995, Shewchuk 1998): next to an input vertex where features
  // meet at a small angle, split at a power of two from it, so that splits on the segments
  // around it meet at the same radii instead of cascading.
  Vec3 m = geom::midpoint(pt(a), pt(b));
  const bool acute_a = a < initial_vertices_ && input_angle_[a] < 80.0;
  const bool acute_b = b < initial_vertices_ && input_angle_[b] < 80.0;
  if (acute_a != acute_b) {
    const VertexId apex = acute_a ? a : b, other = acute_a ? b : a;
    const double d = std::exp2(std::round(std::log2(0.5 * len)));
    const double t = d / len;
    if (t > 0.25 && t < 0.75) {
      const Vec3 dir = geom::sub(pt(other), pt(apex));
      m = geom::add(Vec3{pt(apex)[0], pt(apex)[1], pt(apex)[2]}, geom::scale(dir, t));
    }
  }
  if (lost) floor *= kRecoveryFloorFactor;
  auto give_up = [&](const std::string& reason) {
    if (lost) fail(reason);
    if (why && why->empty()) *why = reason;
    return false;
  };
  const double r_new = std::min(geom::distance(m.data(), pt(a)), geom::distance(m.data(), pt(b)));
  if (r_new < floor) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "subsegment (%u,%u) of length %.3g is at the size floor %.3g", a,
                  b, len, floor);
    return give_up(buf);
  }
  TetId start = lost ? kNone : find_edge_tet(a, b);
  const ScratchLease lease(*this);
  // The tets around the subsegment, then those of its subfacets.
  std::vector<TetId>& forced = lease.s.forced;
  if (start != kNone && !crossing_) {  // dig() takes no forced tets in the crossing mode
    search(
        start, [](TetId) { return false; },
        [&](TetId t, int f) {
          // face f contains the edge only if the opposite vertex is neither end
          const VertexId opp = m_.vertex(t, f);
          return opp == a || opp == b ? Step::Skip : Step::Cross;
        },
        &forced);
  } else if (start == kNone) {
    const TetId near = m_.vertex_tet[a];
    FaceId hit = kNone;
    if (near != kNone && !m_.is_deleted(near)) start = walk(near, m.data(), true, &hit);
    if (start == kNone) return give_up("subsegment split point not located");
  }
  // The subfacets replaced: on every facet around the subsegment, the triangles at it and
  // those whose circumcircle holds the split point.
  std::vector<std::uint32_t>& removed = lease.s.removed;
  std::vector<std::uint32_t>& seeds = lease.s.seeds;
  const VertexId pid = static_cast<VertexId>(m_.num_vertices());
  Cavity& cav = lease.s.cav;
  const double t0 = geom::distance(m.data(), pt(a)) / len;
  for (int attempt = 0;; ++attempt) {
    removed.clear();
    for (std::uint32_t facet : segs_.facets[si]) {
      seeds.clear();
      const std::array<std::uint32_t, 2>* at = sf_.at_edge(s, facet);
      if (!at) continue;
      for (std::uint32_t ti : *at)
        if (ti != kNone) seeds.push_back(ti);
      facet_cavity(m.data(), seeds, removed);
    }
    set_removed_keys(removed);
    force_replaced(removed, forced);
    dig(m.data(), pid, start, Kind::Segment, s, cav, forced);
    removed_keys_.clear();
    if (!cav.not_located || !crossing_ || attempt >= 6) break;
    // The rounded point lies beyond the hull, in no circumsphere: try nearby points of the
    // subsegment (each rounds differently).
    const double t = t0 + (attempt % 2 ? -1.0 : 1.0) * std::ldexp(1.0, -7 + attempt / 2);
    m = geom::add(Vec3{pt(a)[0], pt(a)[1], pt(a)[2]}, geom::scale(geom::sub(pt(b), pt(a)), t));
  }
  if (cav.failure) {
    if (cav.blocked != kNone && !lost) {
      const std::uint32_t ti = face_triangle(cav.blocked);
      if (depth < 2 && ti != kNone && split_facet(ti, floor, depth + 1, why)) return true;
      if (level_ < kMaxDeferrals) seg_queue_.push_back({s, a, level_ + 1});
      defer_facet(ti);
    }
    return give_up(std::string("subsegment split rejected: ") + cav.failure);
  }
  if (cav.nearest < std::max(floor, kTooClose * r_new)) {
    ++st_.rejected;
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "subsegment (%u,%u) split point within %.3g of a vertex (size floor %.3g)", a, b,
                  cav.nearest, floor);
    return give_up(buf);
  }
  const std::int32_t region = m_.tet_region[start] == kOutsideRegion ? 0 : m_.tet_region[start];
  next_size_ = size_at(m.data(), {a, b});
  commit(m.data(), Kind::Segment, cav, removed, s, point_spacing({a, b}, region),
         apex_near(m.data(), {a, b}));
  push_new_tets();
  return true;
}

}  // namespace delmesh::refine_detail
