// Sizing: the size floor (local spacing and small input angles), vertex size targets, tet
// badness against the bounds.

#include <cstdio>

#include "refine/refiner.hpp"

namespace delmesh::refine_detail {

void Refiner::init_sizes() {
  size_.assign(m_.num_vertices(), std::numeric_limits<double>::infinity());
  if (!opt_.vertex_size.empty()) {
    if (opt_.vertex_size.size() != m_.num_vertices())
      throw std::invalid_argument(
          "refine: vertex_size has " + std::to_string(opt_.vertex_size.size()) +
          " entries for a mesh of " + std::to_string(m_.num_vertices()) + " vertices");
    for (std::size_t v = 0; v < size_.size(); ++v) {
      const double sz = opt_.vertex_size[v];
      if (sz > 0 && std::isfinite(sz)) {
        size_[v] = sz;
        sized_ = true;
      }
    }
  }
}

void Refiner::compute_floors() {
  const std::size_t n = m_.num_vertices();
  // Squared lengths first, one square root per vertex at the end (the root is monotone, so
  // the minimum is the same).
  h_.assign(n, std::numeric_limits<double>::infinity());
  for (TetId t = 0; t < m_.num_tet_slots(); ++t) {
    if (m_.is_deleted(t)) continue;
    for (const auto& e : geom::kTetEdges) {
      const VertexId a = m_.vertex(t, e[0]), b = m_.vertex(t, e[1]);
      const double d2 = geom::norm2(geom::sub(pt(a), pt(b)));
      h_[a] = std::min(h_[a], d2);
      h_[b] = std::min(h_[b], d2);
    }
  }
  for (double& h : h_) h = std::isfinite(h) ? std::sqrt(h) : 0;
}

/// Smallest angle between input features at each initial vertex: between two subsegments
/// incident to it, and between two surface triangles of different facets sharing an edge at it
/// (the angle between their half-planes). Angles below kSmallAngle are listed for the reports,
/// and their apexes tagged for the size floor (apex_).
void Refiner::compute_input_angles() {
  const std::size_t n = m_.num_vertices();
  input_angle_.assign(n, 180.0);
  apex_.assign(n, -1);
  // An apex is tagged with the small angle of the longest reach among those at it.
  auto tag_apex = [&](VertexId v, double reach) {
    const std::int32_t k = apex_[v];
    if (k < 0 || small_angles_[static_cast<std::size_t>(k)].reach < reach)
      apex_[v] = static_cast<std::int32_t>(small_angles_.size());
  };
  std::vector<std::vector<VertexId>> seg_nb(n);
  for (std::size_t i = 0; i + 1 < r_.segments.size(); i += 2) {
    seg_nb[r_.segments[i]].push_back(r_.segments[i + 1]);
    seg_nb[r_.segments[i + 1]].push_back(r_.segments[i]);
  }
  for (VertexId v = 0; v < n; ++v) {
    const auto& nb = seg_nb[v];
    for (std::size_t i = 0; i < nb.size(); ++i)
      for (std::size_t j = i + 1; j < nb.size(); ++j) {
        const Vec3 a = geom::sub(pt(nb[i]), pt(v)), b = geom::sub(pt(nb[j]), pt(v));
        const double c = geom::dot(a, b) / (geom::norm(a) * geom::norm(b));
        const double ang = std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI;
        input_angle_[v] = std::min(input_angle_[v], ang);
        if (ang < kSmallAngle) {
          const double reach = std::min(geom::norm(a), geom::norm(b));
          tag_apex(v, reach);
          small_angles_.push_back({v, v, ang, reach});
        }
      }
  }
  // Facet pairs along surface edges: edge -> (triangle, apex) list.
  std::unordered_map<std::uint64_t, std::vector<std::pair<std::uint32_t, VertexId>>> edges;
  for (std::uint32_t i = 0; i < sf_.size(); ++i) {
    const std::uint32_t* v = sf_.vertices(i);
    for (int k = 0; k < 3; ++k)
      edges[edge_key(v[k], v[(k + 1) % 3])].push_back({i, v[(k + 2) % 3]});
  }
  for (const auto& [key, list] : edges) {
    for (std::size_t i = 0; i < list.size(); ++i)
      for (std::size_t j = i + 1; j < list.size(); ++j) {
        if (sf_.facet(list[i].first) == sf_.facet(list[j].first)) continue;
        const VertexId a = edge_key_lo(key), b = edge_key_hi(key);
        const Vec3 e = geom::sub(pt(b), pt(a));
        const double ee = geom::dot(e, e);
        Vec3 u = geom::sub(pt(list[i].second), pt(a)), w = geom::sub(pt(list[j].second), pt(a));
        u = geom::sub(u, geom::scale(e, geom::dot(u, e) / ee));
        w = geom::sub(w, geom::scale(e, geom::dot(w, e) / ee));
        const double c = geom::dot(u, w) / (geom::norm(u) * geom::norm(w));
        const double ang = std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI;
        input_angle_[a] = std::min(input_angle_[a], ang);
        input_angle_[b] = std::min(input_angle_[b], ang);
        if (ang < kSmallAngle) {
          const double reach = std::sqrt(ee);
          tag_apex(a, reach);
          tag_apex(b, reach);
          small_angles_.push_back({a, b, ang, reach});
        }
      }
  }
}

double Refiner::max_volume_of(TetId t) const {
  double mv = opt_.max_volume > 0 ? opt_.max_volume : -1;
  if (!region_max_volume_.empty() && !m_.tet_region.empty()) {
    auto it = region_max_volume_.find(m_.tet_region[t]);
    if (it != region_max_volume_.end() && (mv < 0 || it->second < mv)) mv = it->second;
  }
  return mv;
}

double Refiner::badness(TetId t, double* ratio_out) const {
  const double *a = pt(m_.vertex(t, 0)), *b = pt(m_.vertex(t, 1)), *c = pt(m_.vertex(t, 2)),
               *d = pt(m_.vertex(t, 3));
  double bad = 0;
  const double ratio = geom::tet_radius_edge_ratio(a, b, c, d);
  if (ratio_out) *ratio_out = ratio;
  if (opt_.radius_edge_bound > 0) bad = ratio / opt_.radius_edge_bound;
  const double mv = max_volume_of(t);
  if (mv > 0) bad = std::max(bad, geom::tet_signed_volume(a, b, c, d) / mv);
  if (sized_) {
    // Longest edge against the mean target size of the tet's vertices.
    double sum = 0;
    int n = 0;
    for (int i = 0; i < 4; ++i) {
      const double sz = size_[m_.vertex(t, i)];
      if (std::isfinite(sz)) sum += sz, ++n;
    }
    if (n > 0) {
      double longest = 0;
      const double* q[4] = {a, b, c, d};
      for (const auto& e : geom::kTetEdges)
        longest = std::max(longest, geom::distance(q[e[0]], q[e[1]]));
      bad = std::max(bad, longest / (sum / n));
    }
  }
  return bad;
}

/// The largest inherited spacing of a set of vertices, capped by the edge of a regular tet of
/// the region's volume bound and by the size targets.
double Refiner::point_spacing(std::initializer_list<VertexId> vs, std::int32_t region) const {
  double h = 0;
  for (VertexId v : vs) h = std::max(h, h_[v]);
  if (sized_) {
    double sz = std::numeric_limits<double>::infinity();
    for (VertexId v : vs) sz = std::min(sz, size_[v]);
    if (std::isfinite(sz)) h = std::min(h, sz);
  }
  double mv = opt_.max_volume > 0 ? opt_.max_volume : -1;
  auto it = region_max_volume_.find(region);
  if (it != region_max_volume_.end() && (mv < 0 || it->second < mv)) mv = it->second;
  if (mv > 0) h = std::min(h, std::cbrt(6.0 * std::sqrt(2.0) * mv));
  return h;
}

/// The size floor near a set of vertices: a fraction of their spacing, a larger one when one of
/// them lies near a small input angle. A fixed positive function of the initial mesh and the
/// options, so the packing argument bounds the number of points.
double Refiner::point_floor(std::initializer_list<VertexId> vs, std::int32_t region) const {
  bool apex = false;
  for (VertexId v : vs) apex = apex || apex_[v] >= 0;
  return (apex ? kApexFloorFraction : kFloorFraction) * point_spacing(vs, region);
}

double Refiner::apex_distance(const SmallAngle& sa, const double* p) const {
  const Vec3 ab = geom::sub(pt(sa.b), pt(sa.a)), ap = geom::sub(p, pt(sa.a));
  const double l2 = geom::norm2(ab);
  const double t = l2 > 0 ? std::clamp(geom::dot(ap, ab) / l2, 0.0, 1.0) : 0.0;
  return geom::norm(geom::sub(ap, geom::scale(ab, t)));
}

std::int32_t Refiner::apex_near(const double* p, std::initializer_list<VertexId> vs) const {
  for (VertexId v : vs) {
    const std::int32_t k = apex_[v];
    if (k >= 0) {
      const SmallAngle& sa = small_angles_[static_cast<std::size_t>(k)];
      if (apex_distance(sa, p) <= sa.reach) return k;
    }
  }
  return -1;
}

double Refiner::tet_floor(TetId t) const {
  const std::int32_t region = m_.tet_region.empty() ? 0 : m_.tet_region[t];
  return point_floor({m_.vertex(t, 0), m_.vertex(t, 1), m_.vertex(t, 2), m_.vertex(t, 3)}, region);
}

std::string Refiner::angle_note(const double* p) const {
  const SmallAngle* best = nullptr;
  double bd = std::numeric_limits<double>::infinity();
  for (const SmallAngle& sa : small_angles_) {
    const double d = apex_distance(sa, p);
    if (d < bd) {
      bd = d;
      best = &sa;
    }
  }
  if (!best) return " (no small input angle)";
  char buf[200];
  if (best->a == best->b)
    std::snprintf(buf, sizeof buf,
                  " (small input angle at vertex %u: %.1f degrees between subsegments; "
                  "distance %.3g)",
                  best->a, best->degrees, bd);
  else
    std::snprintf(buf, sizeof buf,
                  " (small input angle at vertex %u: %.1f degrees between facets along edge "
                  "(%u,%u); distance %.3g)",
                  best->a, best->degrees, best->a, best->b, bd);
  return buf;
}

}  // namespace delmesh::refine_detail
