/// Non-planar polygon facets split into triangles of their vertices (split_nonplanar.hpp).

#include "delmesh/surface/split_nonplanar.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

#include "delmesh/geom/predicates.hpp"

namespace delmesh {

namespace {

using Vec = std::array<double, 3>;

Vec sub(const double* a, const double* b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec& a, const Vec& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// Whether every vertex of `loop` lies exactly in one plane. The reference triangle is the
/// first vertex with the pair that spans the largest area with it, so a nearly collinear first
/// three vertices cannot make the test ill-posed; all collinear counts as planar (check_plc
/// reports such a facet as degenerate).
bool exactly_planar(const Plc& plc, std::span<const std::uint32_t> loop) {
  const double* a = plc.point(loop[0]);
  std::size_t bi = 0, ci = 0;
  double best = 0;
  for (std::size_t i = 1; i < loop.size(); ++i)
    for (std::size_t j = i + 1; j < loop.size(); ++j) {
      const Vec n = cross(sub(plc.point(loop[i]), a), sub(plc.point(loop[j]), a));
      const double area2 = dot(n, n);
      if (area2 > best) best = area2, bi = i, ci = j;
    }
  if (best == 0) return true;
  const double* b = plc.point(loop[bi]);
  const double* c = plc.point(loop[ci]);
  for (std::uint32_t v : loop)
    if (geom::orient3d(a, b, c, plc.point(v)) != Sign::Zero) return false;
  return true;
}

/// Smallest angle (radians) of the 2D triangle a, b, c.
double min_angle(const double* a, const double* b, const double* c) {
  const double* p[3] = {a, b, c};
  double worst = std::numbers::pi;
  for (int i = 0; i < 3; ++i) {
    const double* o = p[i];
    const double* u = p[(i + 1) % 3];
    const double* w = p[(i + 2) % 3];
    const double ux = u[0] - o[0], uy = u[1] - o[1], wx = w[0] - o[0], wy = w[1] - o[1];
    worst = std::min(worst, std::atan2(std::fabs(ux * wy - uy * wx), ux * wx + uy * wy));
  }
  return worst;
}

/// Triangles of the counterclockwise 2D polygon `xy` (n points) as indices into it, or empty
/// when there is no valid one (the polygon overlaps itself). A quad takes the diagonal whose
/// worse triangle has the larger smallest angle; larger polygons are clipped ear by ear, each
/// step taking the ear with the largest smallest angle; an ear is a convex corner whose triangle
/// contains no other remaining vertex, boundary included (exact orient2d on the projected
/// coordinates).
std::vector<std::array<std::size_t, 3>> clip_ears(const std::vector<double>& xy) {
  const std::size_t n = xy.size() / 2;
  std::vector<std::size_t> left(n);
  for (std::size_t i = 0; i < n; ++i) left[i] = i;
  std::vector<std::array<std::size_t, 3>> tris;
  auto pt = [&](std::size_t i) { return xy.data() + 2 * i; };
  if (n == 4) {
    // Both diagonals: the one whose worse triangle is better, among the valid ones.
    double best = -1;
    for (std::size_t d = 0; d < 2; ++d) {
      const std::array<std::size_t, 3> t1{d, d + 1, d + 2}, t2{d, d + 2, (d + 3) % 4};
      if (geom::orient2d(pt(t1[0]), pt(t1[1]), pt(t1[2])) != Sign::Positive ||
          geom::orient2d(pt(t2[0]), pt(t2[1]), pt(t2[2])) != Sign::Positive)
        continue;
      const double q = std::min(min_angle(pt(t1[0]), pt(t1[1]), pt(t1[2])),
                                min_angle(pt(t2[0]), pt(t2[1]), pt(t2[2])));
      if (q > best) best = q, tris = {t1, t2};
    }
    return tris;
  }
  while (left.size() > 3) {
    const std::size_t m = left.size();
    double best = -1;
    std::size_t best_k = m;
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t a = left[(k + m - 1) % m], b = left[k], c = left[(k + 1) % m];
      if (geom::orient2d(pt(a), pt(b), pt(c)) != Sign::Positive) continue;
      bool empty = true;
      for (std::size_t j = 0; j < m && empty; ++j) {
        const std::size_t v = left[j];
        if (v == a || v == b || v == c) continue;
        // Equal coordinates (a vertex repeated in the loop) count as inside.
        empty = geom::orient2d(pt(a), pt(b), pt(v)) == Sign::Negative ||
                geom::orient2d(pt(b), pt(c), pt(v)) == Sign::Negative ||
                geom::orient2d(pt(c), pt(a), pt(v)) == Sign::Negative;
      }
      if (!empty) continue;
      const double q = min_angle(pt(a), pt(b), pt(c));
      if (q > best) best = q, best_k = k;
    }
    if (best_k == m) return {};
    tris.push_back({left[(best_k + m - 1) % m], left[best_k], left[(best_k + 1) % m]});
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(best_k));
  }
  if (geom::orient2d(pt(left[0]), pt(left[1]), pt(left[2])) != Sign::Positive) return {};
  tris.push_back({left[0], left[1], left[2]});
  return tris;
}

/// Whether every vertex of `loop` is within kMaxDeviation x the loop's bounding-box diagonal of
/// the plane through its centroid with normal `n` (length `len`). Far from any plane (a twisted
/// or self-overlapping loop, whose Newell normal means little), there is no plane to
/// triangulate in; such polygons are left to check_plc.
constexpr double kMaxDeviation = 1e-2;
bool near_plane(const Plc& plc, std::span<const std::uint32_t> loop, const Vec& n, double len) {
  double c[3] = {0, 0, 0}, lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = plc.point(loop[0])[k];
  for (std::uint32_t v : loop)
    for (int k = 0; k < 3; ++k) {
      c[k] += plc.point(v)[k] / static_cast<double>(loop.size());
      lo[k] = std::min(lo[k], plc.point(v)[k]);
      hi[k] = std::max(hi[k], plc.point(v)[k]);
    }
  const double diam = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  for (std::uint32_t v : loop) {
    const double* p = plc.point(v);
    const double d = (p[0] - c[0]) * n[0] + (p[1] - c[1]) * n[1] + (p[2] - c[2]) * n[2];
    if (std::fabs(d) / len > kMaxDeviation * diam) return false;
  }
  return true;
}

}  // namespace

SplitNonplanarReport split_nonplanar_polygons(Plc& plc) {
  SplitNonplanarReport report;
  const std::size_t num_facets = plc.num_facets();
  // Facet f's polygon is rewritten in place (its first triangle has fewer vertices, so the
  // loops are compacted into a new array) and the other triangles appended afterwards.
  std::vector<std::uint32_t> vertices;
  std::vector<std::uint32_t> offsets{0};
  vertices.reserve(plc.polygon_vertices.size());
  struct Extra {
    std::array<std::uint32_t, 3> tri;
    int marker;
    std::size_t source;
  };
  std::vector<Extra> extra;
  std::vector<double> xy;
  for (std::size_t f = 0; f < num_facets; ++f) {
    const std::size_t q0 = plc.facet_first_polygon(f), nq = plc.facet_num_polygons(f);
    bool split = false;
    if (nq == 1 && plc.facet_num_holes(f) == 0) {
      auto loop = plc.polygon(q0);
      if (loop.size() >= 4 && !exactly_planar(plc, loop)) {
        // Newell's normal, and a basis (u, v) of the plane it is normal to, so that the
        // projected loop is counterclockwise.
        Vec nrm{0, 0, 0};
        for (std::size_t i = 0; i < loop.size(); ++i) {
          const double* p = plc.point(loop[i]);
          const double* r = plc.point(loop[(i + 1) % loop.size()]);
          nrm[0] += (p[1] - r[1]) * (p[2] + r[2]);
          nrm[1] += (p[2] - r[2]) * (p[0] + r[0]);
          nrm[2] += (p[0] - r[0]) * (p[1] + r[1]);
        }
        const double len = std::sqrt(dot(nrm, nrm));
        std::vector<std::array<std::size_t, 3>> tris;
        if (len > 0 && near_plane(plc, loop, nrm, len)) {
          for (double& x : nrm) x /= len;
          const int axis = std::fabs(nrm[0]) < 0.6 ? 0 : std::fabs(nrm[1]) < 0.6 ? 1 : 2;
          Vec e{0, 0, 0};
          e[axis] = 1;
          Vec u = cross(nrm, e);
          const double ul = std::sqrt(dot(u, u));
          for (double& x : u) x /= ul;
          const Vec v = cross(nrm, u);
          const double* o = plc.point(loop[0]);
          xy.clear();
          for (std::uint32_t w : loop) {
            const Vec d = sub(plc.point(w), o);
            xy.push_back(dot(d, u));
            xy.push_back(dot(d, v));
          }
          tris = clip_ears(xy);
        }
        if (tris.empty()) {
          ++report.not_triangulable;
        } else {
          split = true;
          ++report.polygons_split;
          for (std::size_t k = 0; k < tris.size(); ++k) {
            std::array<std::uint32_t, 3> t{loop[tris[k][0]], loop[tris[k][1]], loop[tris[k][2]]};
            if (k == 0) {
              vertices.insert(vertices.end(), t.begin(), t.end());
              offsets.push_back(static_cast<std::uint32_t>(vertices.size()));
            } else {
              extra.push_back({t, plc.facet_markers[f], f});
            }
          }
        }
      }
    }
    if (!split) {
      for (std::size_t q = q0; q < q0 + nq; ++q) {
        auto loop = plc.polygon(q);
        vertices.insert(vertices.end(), loop.begin(), loop.end());
        offsets.push_back(static_cast<std::uint32_t>(vertices.size()));
      }
    }
  }
  if (report.polygons_split == 0) return report;
  // Facet f keeps its polygon count (1) or its polygons, so facet_polygon_offsets is unchanged
  // for the first num_facets facets.
  plc.polygon_vertices = std::move(vertices);
  plc.polygon_offsets = std::move(offsets);
  for (const Extra& e : extra) {
    plc.add_facet(std::span<const std::uint32_t>(e.tri.data(), 3), e.marker);
    report.source_facet.push_back(e.source);
  }
  report.triangles_added = extra.size();
  return report;
}

}  // namespace delmesh
