// The split of a bad tet at its circumcentre (or the subsegment or subfacet it encroaches).

#include <cstdio>
#include <string>

#include "refine/refiner.hpp"

namespace delmesh::refine_detail {

bool Refiner::split_tet(TetId t, std::string* why, bool sliver) {
  const VertexId a = m_.vertex(t, 0), b = m_.vertex(t, 1), c = m_.vertex(t, 2), d = m_.vertex(t, 3);
  const geom::Sphere s = geom::tet_circumsphere(pt(a), pt(b), pt(c), pt(d));
  const double floor = tet_floor(t);
  if (!std::isfinite(s.radius)) {
    *why = "flat tet";
    return false;
  }
  auto too_close = [&](double nearest) {
    ++st_.rejected;
    char buf[160];
    std::snprintf(buf, sizeof buf, "circumcentre within %.3g of a vertex (size floor %.3g)",
                  nearest, floor);
    *why = buf;
    return false;
  };
  // No vertex is nearer the centre than the tet's own (empty sphere), so a centre at the
  // tet's vertices closer than the floor is refused before any search, and nothing (an
  // encroached subsegment or subfacet) is split on behalf of a tet that small.
  if (s.radius < floor) return sliver ? false : too_close(s.radius);
  FaceId hit = kNone;
  const TetId loc = walk(t, s.center.data(), false, &hit);
  if (sliver) {
    // Only an insertion that needs nothing else: no encroachment, no crossing, the floor.
    if (loc == kNone) return false;
    const ScratchLease lease(*this);
    Cavity& cav = lease.s.cav;
    removed_keys_.clear();
    const VertexId pid = static_cast<VertexId>(m_.num_vertices());
    dig(s.center.data(), pid, loc, Kind::Volume, ~std::uint64_t{0}, cav, {});
    if (cav.failure || cav.nearest < std::max(floor, kTooClose * s.radius)) return false;
    next_size_ = size_at(s.center.data(), {a, b, c, d});
    commit(s.center.data(), Kind::Volume, cav, {}, ~std::uint64_t{0},
           point_spacing({a, b, c, d}, m_.tet_region[t]), apex_near(s.center.data(), {a, b, c, d}));
    ++st_.sliver_points;
    push_new_tets();
    return true;
  }
  if (loc == kNone) {
    ++st_.rejected;
    const std::uint32_t ti = hit == kNone ? kNone : face_triangle(hit);
    if (ti == kNone) {
      *why = "circumcentre walk failed";
      return false;
    }
    return split_facet(ti, floor, 0, why);
  }
  const VertexId pid = static_cast<VertexId>(m_.num_vertices());
  const ScratchLease lease(*this);
  Cavity& cav = lease.s.cav;
  removed_keys_.clear();
  dig(s.center.data(), pid, loc, Kind::Volume, ~std::uint64_t{0}, cav, {});
  if (cav.has_encroached_segment) {
    ++st_.rejected;
    return split_segment(cav.encroached_segment, floor, 0, why);
  }
  if (cav.encroached_face != kNone) {
    ++st_.rejected;
    return split_facet(face_triangle(cav.encroached_face), floor, 0, why);
  }
  if (cav.blocked != kNone) {
    ++st_.rejected;
    const std::uint32_t ti = face_triangle(cav.blocked);
    if (ti != kNone) return split_facet(ti, floor, 0, why);
  }
  if (cav.failure) {
    *why = std::string("circumcentre rejected: ") + cav.failure;
    return false;
  }
  if (cav.nearest < std::max(floor, kTooClose * s.radius)) return too_close(cav.nearest);
  const std::int32_t region = m_.tet_region[t];
  next_size_ = size_at(s.center.data(), {a, b, c, d});
  commit(s.center.data(), Kind::Volume, cav, {}, ~std::uint64_t{0},
         point_spacing({a, b, c, d}, region), apex_near(s.center.data(), {a, b, c, d}));
  push_new_tets();
  return true;
}

}  // namespace delmesh::refine_detail
