// The split of a subfacet at its circumcentre (or a subsegment it encroaches instead).

#include <cstdio>
#include <string>

#include "refine/refiner.hpp"

namespace delmesh::refine_detail {

bool Refiner::split_facet(std::uint32_t ti, double floor, int depth, std::string* why) {
  if (sf_.dead[ti]) return false;
  const bool lost = sf_.missing[ti] != 0;
  const std::uint32_t* v = sf_.vertices(ti);
  const VertexId a = v[0], b = v[1], c = v[2];
  floor = std::min(floor, point_floor({a, b, c}, 0));  // as for subsegments
  Vec3 cc = geom::triangle_circumcenter(pt(a), pt(b), pt(c));
  const double rad = geom::triangle_circumradius(pt(a), pt(b), pt(c));
  auto give_up = [&](const std::string& reason) {
    if (lost) fail(reason);
    if (why && why->empty()) *why = reason;
    return false;
  };
  if (!std::isfinite(rad)) return give_up("degenerate subfacet");
  // Recovering a lost subfacet may go below the usual floor (and so may the subsegment split
  // it leads to).
  if (lost) floor *= kRecoveryFloorFactor;
  // A subsegment of the triangle that the centre encroaches is split instead.
  for (int k = 0; k < 3; ++k) {
    const std::uint64_t e = edge_key(v[k], v[(k + 1) % 3]);
    if (segs_.contains(e) && seg_encroached_by(e, cc.data(), true))
      return depth < 3 && split_segment(e, floor, depth + 1, why);
  }
  if (rad < floor) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "subfacet (%u,%u,%u) of circumradius %.3g is at the size floor %.3g", a, b, c,
                  rad, floor);
    return give_up(buf);
  }
  // Walk in the facet to the triangle that holds the centre; a subsegment on the way is
  // encroached (the centre lies beyond it) and is split instead (Shewchuk 1998).
  const VertexId pid = static_cast<VertexId>(m_.num_vertices());
  const ScratchLease lease(*this);
  Cavity& cav = lease.s.cav;
  std::vector<std::uint32_t>& removed = lease.s.removed;
  std::vector<TetId>& forced = lease.s.forced;
  std::vector<std::uint32_t>& seeds = lease.s.seeds;
  TetId start = kNone;
  const Vec3 centroid = geom::scale(
      geom::add(geom::add(Vec3{pt(a)[0], pt(a)[1], pt(a)[2]}, Vec3{pt(b)[0], pt(b)[1], pt(b)[2]}),
                Vec3{pt(c)[0], pt(c)[1], pt(c)[2]}),
      1.0 / 3);
  const Vec3 centre = cc;
  for (int attempt = 0;; ++attempt) {
    std::uint64_t crossed = 0;
    const std::uint32_t home = sf_.walk(ti, cc.data(), segs_, &crossed);
    if (home == kNone) {
      if (crossed != 0) return depth < 3 && split_segment(crossed, floor, depth + 1, why);
      return give_up("subfacet circumcentre lies outside its facet");
    }
    start = sf_.missing[home] ? kNone : find_triangle_tet(home);
    if (start == kNone) {
      const TetId near = tet_near(home);
      FaceId hit = kNone;
      if (near != kNone) start = walk(near, cc.data(), true, &hit);
      if (start == kNone) return give_up("subfacet circumcentre not located");
    }
    removed.clear();
    forced.clear();
    seeds.assign(1, home);
    facet_cavity(cc.data(), seeds, removed);
    set_removed_keys(removed);
    force_replaced(removed, forced);
    dig(cc.data(), pid, start, Kind::Facet, ~std::uint64_t{0}, cav, forced);
    removed_keys_.clear();
    if (!cav.not_located || !crossing_ || attempt >= 4) break;
    // The rounded centre lies beyond the hull, in no circumsphere: try points a little
    // towards the centroid (still in the facet, still well inside the circumcircle).
    cc = geom::add(centre, geom::scale(geom::sub(centroid, centre), std::ldexp(1.0, attempt - 7)));
  }
  if (cav.has_encroached_segment)
    return depth < 3 && split_segment(cav.encroached_segment, floor, depth + 1, why);
  if (cav.failure) {
    if (cav.blocked != kNone && !lost) {
      const std::uint32_t tj = face_triangle(cav.blocked);
      if (depth < 2 && tj != kNone && tj != ti && split_facet(tj, floor, depth + 1, why))
        return true;
      if (tj != ti) {
        defer_facet(ti);
        defer_facet(tj);
      }
    }
    return give_up(std::string("subfacet split rejected: ") + cav.failure);
  }
  if (cav.nearest < std::max(floor, kTooClose * rad)) {
    ++st_.rejected;
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "subfacet (%u,%u,%u) split point within %.3g of a vertex (size floor %.3g)", a, b,
                  c, cav.nearest, floor);
    return give_up(buf);
  }
  const std::int32_t region = m_.tet_region[start] == kOutsideRegion ? 0 : m_.tet_region[start];
  next_size_ = size_at(cc.data(), {a, b, c});
  commit(cc.data(), Kind::Facet, cav, removed, ~std::uint64_t{0}, point_spacing({a, b, c}, region),
         apex_near(cc.data(), {a, b, c}));
  push_new_tets();
  return true;
}

}  // namespace delmesh::refine_detail
