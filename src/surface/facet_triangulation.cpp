/// \file
/// Triangulation of a planar facet in its own plane: Newell normal, exact projection onto the
/// coordinate plane of the largest normal component, 2D constrained Delaunay triangulation,
/// orientation back to the reference loop's. See include/delmesh/surface/facet_triangulation.hpp.

#include "delmesh/surface/facet_triangulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "delmesh/geom/predicates.hpp"
#include "geom/projection.hpp"

namespace delmesh::surface {
namespace {

std::string loop_edge_name(std::uint32_t loop, std::uint32_t edge) {
  return "loop " + std::to_string(loop) + " edge " + std::to_string(edge);
}

}  // namespace

std::array<double, 3> newell_normal(std::span<const double> points,
                                    std::span<const std::uint32_t> loop) {
  std::array<double, 3> n{0, 0, 0};
  if (loop.size() < 3) return n;
  const double* o = &points[3 * std::size_t(loop[0])];
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const double* p = &points[3 * std::size_t(loop[i])];
    const double* q = &points[3 * std::size_t(loop[(i + 1) % loop.size()])];
    const double px = p[0] - o[0], py = p[1] - o[1], pz = p[2] - o[2];
    const double qx = q[0] - o[0], qy = q[1] - o[1], qz = q[2] - o[2];
    n[0] += py * qz - pz * qy;
    n[1] += pz * qx - px * qz;
    n[2] += px * qy - py * qx;
  }
  return n;
}

FacetTriangulation triangulate_facet(std::span<const double> points,
                                     std::span<const std::uint32_t> loop_vertices,
                                     std::span<const std::uint32_t> loop_offsets,
                                     std::span<const double> holes) {
  // --- validate --------------------------------------------------------------------------
  if (points.size() % 3 != 0 || holes.size() % 3 != 0) {
    throw FacetError(FacetErrorKind::InvalidInput,
                     "triangulate_facet: points and holes need 3 coordinates each");
  }
  if (loop_offsets.size() < 2) {
    throw FacetError(FacetErrorKind::InvalidInput, "triangulate_facet: a facet needs a loop");
  }
  const std::size_t num_points = points.size() / 3;
  const std::size_t num_loops = loop_offsets.size() - 1;
  for (std::size_t q = 0; q < num_loops; ++q) {
    if (loop_offsets[q] > loop_offsets[q + 1] || loop_offsets[q + 1] > loop_vertices.size()) {
      throw FacetError(FacetErrorKind::InvalidInput,
                       "triangulate_facet: loop offsets are not increasing within the vertices");
    }
  }
  const std::uint32_t first = loop_offsets[0];
  const std::uint32_t last = loop_offsets[num_loops];
  for (std::uint32_t k = first; k < last; ++k) {
    const std::uint32_t v = loop_vertices[k];
    if (v >= num_points) {
      throw FacetError(FacetErrorKind::InvalidInput, "triangulate_facet: loop vertex " +
                                                         std::to_string(v) + " of " +
                                                         std::to_string(num_points) + " points");
    }
    for (int c = 0; c < 3; ++c) {
      if (!geom::coordinate_in_range(points[3 * std::size_t(v) + c])) {
        throw FacetError(FacetErrorKind::InvalidInput,
                         "triangulate_facet: point " + std::to_string(v) +
                             " is not finite or outside the exact range of the predicates");
      }
    }
  }
  auto loop = [&](std::size_t q) {
    return loop_vertices.subspan(loop_offsets[q], loop_offsets[q + 1] - loop_offsets[q]);
  };

  // --- reference loop and projection -----------------------------------------------------
  FacetTriangulation out;
  double best = -1;
  for (std::size_t q = 0; q < num_loops; ++q) {
    const std::array<double, 3> n = newell_normal(points, loop(q));
    const double len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if (len2 > best) {
      best = len2;
      out.normal = n;
      out.reference_loop = std::uint32_t(q);
    }
  }
  // Zero area up to the rounding of the Newell sum: each of its k terms carries an error of a
  // few ulps of L^2 (L the facet's bounding-box diagonal), so collinear input rotated into a
  // general position is still recognised.
  double lo[3], hi[3];
  for (int c = 0; c < 3; ++c) {
    lo[c] = hi[c] = points[3 * std::size_t(loop_vertices[first]) + c];
  }
  for (std::uint32_t i = first; i < last; ++i) {
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], points[3 * std::size_t(loop_vertices[i]) + c]);
      hi[c] = std::max(hi[c], points[3 * std::size_t(loop_vertices[i]) + c]);
    }
  }
  const double diag2 = (hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                       (hi[2] - lo[2]) * (hi[2] - lo[2]);
  const double ref_size = double(loop(out.reference_loop).size());
  const double tolerance = 8 * ref_size * std::numeric_limits<double>::epsilon() * diag2;
  const bool zero_area = !(best > 0) || std::sqrt(best) <= tolerance;
  // The projection axis: from the Newell normal, or for a zero-area facet (collinear, or loops
  // whose parts cancel like a bow tie) from the widest vertex triangle, so a self-intersection
  // can still be found and named.
  std::array<double, 3> axis_normal = out.normal;
  if (zero_area) {
    const double* o = &points[3 * std::size_t(loop_vertices[first])];
    auto dist2 = [&](const double* p) {
      return (p[0] - o[0]) * (p[0] - o[0]) + (p[1] - o[1]) * (p[1] - o[1]) +
             (p[2] - o[2]) * (p[2] - o[2]);
    };
    const double* far = o;
    for (std::uint32_t i = first; i < last; ++i) {
      const double* p = &points[3 * std::size_t(loop_vertices[i])];
      if (dist2(p) > dist2(far)) far = p;
    }
    double widest = 0;
    for (std::uint32_t i = first; i < last; ++i) {
      const double* p = &points[3 * std::size_t(loop_vertices[i])];
      const double u[3] = {far[0] - o[0], far[1] - o[1], far[2] - o[2]};
      const double v[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]};
      const std::array<double, 3> c = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                                       u[0] * v[1] - u[1] * v[0]};
      const double len2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
      if (len2 > widest) {
        widest = len2;
        axis_normal = c;
      }
    }
    if (!(std::sqrt(widest) > 8 * std::numeric_limits<double>::epsilon() * diag2)) {
      throw FacetError(FacetErrorKind::Degenerate,
                       "triangulate_facet: facet has zero area (its vertices are collinear)");
    }
  }
  const int k = geom::dominant_axis(axis_normal);
  out.dropped_axis = k;
  const int ax = (k + 1) % 3, ay = (k + 2) % 3;
  const bool flip = axis_normal[k] < 0;

  // --- local vertices, projected ------------------------------------------------------------
  std::vector<std::uint32_t> global(loop_vertices.begin() + first, loop_vertices.begin() + last);
  std::sort(global.begin(), global.end());
  global.erase(std::unique(global.begin(), global.end()), global.end());
  auto local = [&](std::uint32_t g) {
    return std::uint32_t(std::lower_bound(global.begin(), global.end(), g) - global.begin());
  };
  std::vector<double> xy(2 * global.size());
  for (std::size_t i = 0; i < global.size(); ++i) {
    xy[2 * i] = points[3 * std::size_t(global[i]) + ax];
    xy[2 * i + 1] = points[3 * std::size_t(global[i]) + ay];
  }
  std::vector<std::uint32_t> segments;
  std::vector<std::uint32_t> segment_position;  // position in loop_vertices of the edge start
  std::vector<std::uint32_t> segment_loop;
  for (std::size_t q = 0; q < num_loops; ++q) {
    const auto l = loop(q);
    const std::size_t edges = l.size() >= 3 ? l.size() : (l.size() == 2 ? 1 : 0);
    for (std::size_t i = 0; i < edges; ++i) {
      segments.push_back(local(l[i]));
      segments.push_back(local(l[(i + 1) % l.size()]));
      segment_position.push_back(loop_offsets[q] + std::uint32_t(i));
      segment_loop.push_back(std::uint32_t(q));
    }
  }
  std::vector<double> hole_xy;
  for (std::size_t h = 0; 3 * h < holes.size(); ++h) {
    for (int c = 0; c < 3; ++c) {
      if (!geom::coordinate_in_range(holes[3 * h + c])) {
        throw FacetError(FacetErrorKind::InvalidInput,
                         "triangulate_facet: hole " + std::to_string(h) +
                             " is not finite or outside the exact range of the predicates");
      }
    }
    hole_xy.push_back(holes[3 * h + ax]);
    hole_xy.push_back(holes[3 * h + ay]);
  }

  // --- triangulate ----------------------------------------------------------------------------
  Cdt2dResult cdt;
  try {
    cdt = cdt2d(xy, segments, hole_xy);
  } catch (const Cdt2dError& e) {
    if (e.reason() != Cdt2dErrorKind::IntersectingSegments) {
      throw FacetError(FacetErrorKind::InvalidInput, std::string("triangulate_facet: ") + e.what());
    }
    const std::uint32_t la = segment_loop[e.segment_a()];
    const std::uint32_t ea = segment_position[e.segment_a()] - loop_offsets[la];
    const std::uint32_t lb = segment_loop[e.segment_b()];
    const std::uint32_t eb = segment_position[e.segment_b()] - loop_offsets[lb];
    FacetError err(FacetErrorKind::SelfIntersecting,
                   "triangulate_facet: " + loop_edge_name(la, ea) + " and " +
                       loop_edge_name(lb, eb) + " intersect");
    err.loop_a = la;
    err.edge_a = ea;
    err.loop_b = lb;
    err.edge_b = eb;
    throw err;
  }
  for (std::size_t i = 0; i < global.size(); ++i) {
    const std::uint32_t r = cdt.representative[i];
    if (r == i) continue;
    const double* p = &points[3 * std::size_t(global[i])];
    const double* q = &points[3 * std::size_t(global[r])];
    if (p[0] != q[0] || p[1] != q[1] || p[2] != q[2]) {
      FacetError err(FacetErrorKind::NonPlanar,
                     "triangulate_facet: points " + std::to_string(global[r]) + " and " +
                         std::to_string(global[i]) +
                         " differ but coincide in the facet's projection (facet not planar)");
      err.point_a = global[r];
      err.point_b = global[i];
      throw err;
    }
    ++out.num_duplicates;
  }
  if (zero_area) {
    throw FacetError(FacetErrorKind::Degenerate,
                     "triangulate_facet: facet has zero area (its loops enclose no area beyond "
                     "rounding)");
  }
  if (cdt.collinear) {
    throw FacetError(FacetErrorKind::Degenerate,
                     "triangulate_facet: facet has zero area (its vertices are collinear in its "
                     "plane)");
  }
  if (cdt.triangles.empty()) {
    throw FacetError(FacetErrorKind::Degenerate,
                     "triangulate_facet: nothing of the facet is left (unclosed boundary, or "
                     "holes covering it)");
  }

  // --- back to global indices and the reference orientation -----------------------------------
  // Flipping swaps local vertices 1 and 2, which swaps edges 1 and 2.
  static constexpr std::uint32_t kFlipEdge[3] = {0, 2, 1};
  const std::size_t nt = cdt.triangles.size() / 3;
  out.triangles.resize(3 * nt);
  out.adjacency.resize(3 * nt);
  out.edge_loop_edge.resize(3 * nt);
  for (std::size_t t = 0; t < nt; ++t) {
    for (std::uint32_t e = 0; e < 3; ++e) {
      const std::uint32_t to = flip ? kFlipEdge[e] : e;
      out.triangles[3 * t + to] = global[cdt.triangles[3 * t + e]];
      const std::uint32_t adj = cdt.adjacency[3 * t + e];
      out.adjacency[3 * t + to] =
          adj == kNoIndex || !flip ? adj : 3 * (adj / 3) + kFlipEdge[adj % 3];
      const std::uint32_t s = cdt.edge_segment[3 * t + e];
      out.edge_loop_edge[3 * t + to] = s == kNoIndex ? kNoIndex : segment_position[s];
    }
  }
  return out;
}

}  // namespace delmesh::surface
