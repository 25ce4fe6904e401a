// The surface record: each facet its own two-dimensional triangulation, its lookups, the
// circumcircle tests and the walk in a facet.

#include "refine/subfacets.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "delmesh/geom/constructions.hpp"
#include "delmesh/geom/predicates.hpp"
#include "geom/projection.hpp"

namespace delmesh::refine_detail {

using geom::Vec3;

void Subfacets::build_index() {
  const std::size_t nt = size();
  dead.assign(nt, 0);
  index_.reserve(nt + nt / 2);  // room to grow; the slots are written when reserved
  std::uint32_t max_facet = 0;
  for (std::uint32_t i = 0; i < nt; ++i) {
    const std::uint32_t* v = vertices(i);
    index_.emplace(sorted_triple(v[0], v[1], v[2]), i);
    max_facet = std::max(max_facet, facet(i) + 1);
  }
  marker.assign(max_facet, kNoFaceMarker);
}

void Subfacets::build_edges() {
  const std::size_t nt = size();
  missing.assign(nt, 0);
  edges_.clear();
  edges_.reserve(2 * nt);  // about 3nt/2 (edge, facet) pairs
  std::vector<Vec3> normal(marker.size(), Vec3{0, 0, 0});
  for (std::uint32_t i = 0; i < nt; ++i) {
    const std::uint32_t* v = vertices(i);
    const std::uint32_t f = facet(i);
    normal[f] = geom::add(
        normal[f], geom::cross(geom::sub(pt(v[1]), pt(v[0])), geom::sub(pt(v[2]), pt(v[0]))));
    link_edges(v, f, i);
  }
  // Each facet is projected on the coordinate plane most nearly parallel to it.
  axis.assign(normal.size(), 2);
  for (std::size_t f = 0; f < normal.size(); ++f) axis[f] = geom::dominant_axis(normal[f]);
}

void Subfacets::link_edges(const VertexId* v, std::uint32_t facet, std::uint32_t ti) {
  for (int k = 0; k < 3; ++k) {
    std::array<std::uint32_t, 2>& at =
        *edges_.try_emplace(EdgeFacetKey{edge_key(v[k], v[(k + 1) % 3]), facet}, {kNone, kNone})
             .first;
    if (at[0] == kNone)
      at[0] = ti;
    else if (at[1] == kNone)
      at[1] = ti;
    else
      throw std::logic_error("refine: a facet's triangulation has an edge of three triangles");
  }
}

std::uint32_t Subfacets::add(VertexId u, VertexId v, VertexId w, std::uint32_t facet,
                             std::array<std::int32_t, 2> triangle_sides) {
  const auto ti = static_cast<std::uint32_t>(r_.surface_facet.size());
  r_.surface_triangles.insert(r_.surface_triangles.end(), {u, v, w});
  r_.surface_facet.push_back(facet);
  dead.push_back(0);
  missing.push_back(0);
  sides.push_back(triangle_sides);
  index_.emplace(sorted_triple(u, v, w), ti);
  const VertexId vs[3] = {u, v, w};
  link_edges(vs, facet, ti);
  return ti;
}

bool Subfacets::kill(std::uint32_t ti) {
  if (dead[ti]) return false;
  dead[ti] = 1;
  const bool was_missing = missing[ti] != 0;
  missing[ti] = 0;
  const std::uint32_t* v = vertices(ti);
  index_.erase(sorted_triple(v[0], v[1], v[2]));
  const std::uint32_t facet = this->facet(ti);
  for (int k = 0; k < 3; ++k) {
    const EdgeFacetKey key{edge_key(v[k], v[(k + 1) % 3]), facet};
    std::array<std::uint32_t, 2>* at = edges_.find(key);
    if (!at) continue;
    if ((*at)[0] == ti) (*at)[0] = kNone;
    if ((*at)[1] == ti) (*at)[1] = kNone;
    if ((*at)[0] == kNone && (*at)[1] == kNone) edges_.erase(key);
  }
  return was_missing;
}

std::uint32_t Subfacets::neighbor(std::uint32_t ti, VertexId u, VertexId v) const {
  const std::array<std::uint32_t, 2>* at = edges_.find(EdgeFacetKey{edge_key(u, v), facet(ti)});
  if (!at) return kNone;
  if ((*at)[0] == ti) return (*at)[1];
  if ((*at)[1] == ti) return (*at)[0];
  return kNone;
}

namespace {

/// The circumcircle test of a point against a surface triangle, in the triangle's plane: the
/// sign of insphere on the sphere through the triangle and a point off its plane (any sphere
/// through the circle meets the plane in it), oriented so that Positive means inside.
Sign circle_side(const double* a, const double* b, const double* c, const double* p) {
  const Vec3 n = geom::cross(geom::sub(b, a), geom::sub(c, a));
  const double len = std::sqrt(std::sqrt(geom::norm2(n)));
  if (!(len > 0)) return Sign::Zero;
  const Vec3 d = geom::add(Vec3{a[0], a[1], a[2]}, geom::scale(n, 1 / len));
  const Sign o = geom::orient3d(a, b, c, d.data());
  if (o == Sign::Zero) return Sign::Zero;
  const Sign s = geom::insphere(a, b, c, d.data(), p);
  return o == Sign::Positive ? s : static_cast<Sign>(-static_cast<int>(s));
}

}  // namespace

bool Subfacets::on_circumcircle(std::uint32_t ti, const double* p) const {
  const std::uint32_t* v = vertices(ti);
  return circle_side(pt(v[0]), pt(v[1]), pt(v[2]), p) == Sign::Zero;
}

bool Subfacets::in_circumcircle(std::uint32_t ti, const double* p) const {
  const std::uint32_t* v = vertices(ti);
  return circle_side(pt(v[0]), pt(v[1]), pt(v[2]), p) == Sign::Positive;
}

std::uint32_t Subfacets::walk(std::uint32_t ti, const double* p, const Subsegments& segs,
                              std::uint64_t* crossed) const {
  *crossed = 0;
  const int k = axis[facet(ti)];
  const int i0 = (k + 1) % 3, i1 = (k + 2) % 3;
  auto proj = [&](const double* q, double out[2]) {
    out[0] = q[i0];
    out[1] = q[i1];
  };
  double pp[2];
  proj(p, pp);
  std::uint32_t cur = ti;
  for (std::size_t steps = 0; steps < 100000; ++steps) {
    const std::uint32_t* v = vertices(cur);
    double q[3][2];
    for (int j = 0; j < 3; ++j) proj(pt(v[j]), q[j]);
    const int sign = static_cast<int>(geom::orient2d(q[0], q[1], q[2]));
    if (sign == 0) return kNone;
    int out = -1;
    for (int e = 0; e < 3 && out < 0; ++e)
      if (sign * static_cast<int>(geom::orient2d(q[e], q[(e + 1) % 3], pp)) < 0) out = e;
    if (out < 0) return cur;
    const VertexId u = v[out], w = v[(out + 1) % 3];
    const std::uint64_t key = edge_key(u, w);
    if (segs.contains(key)) {
      *crossed = key;
      return kNone;
    }
    const std::uint32_t nb = neighbor(cur, u, w);
    if (nb == kNone) return kNone;
    cur = nb;
  }
  return kNone;
}

}  // namespace delmesh::refine_detail
