/// triangulate(): Delaunay triangulation of the vertices, the segments inserted, holes, regions
/// and the exterior classified, refinement, and the Mesh2D result (triangulate.hpp).

#include "delmesh/mesh2d/triangulate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "delmesh/geom/predicates.hpp"
#include "mesh2d/refine2d.hpp"
#include "mesh2d/triangulation.hpp"

namespace delmesh::mesh2d {

using detail::kGhost;
using detail::kNoSegment;
using detail::kOutside;
using detail::Triangulation;
using detail::VertexKind;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Index along the Hilbert curve of order 16 of grid point (x, y) < 2^16 (one quadrant per
/// level, the lower bits rotated into the quadrant's frame).
std::uint32_t hilbert_index(std::uint32_t x, std::uint32_t y) {
  constexpr std::uint32_t n = 1u << 16;
  std::uint32_t d = 0;
  for (std::uint32_t s = n / 2; s > 0; s /= 2) {
    const std::uint32_t rx = (x & s) ? 1 : 0;
    const std::uint32_t ry = (y & s) ? 1 : 0;
    d += s * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = n - 1 - x;
        y = n - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

/// Vertex ids in Hilbert order of their coordinates.
std::vector<Index> hilbert_order(const std::vector<double>& xy) {
  const std::size_t n = xy.size() / 2;
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::min(lo[k], xy[2 * i + k]);
      hi[k] = std::max(hi[k], xy[2 * i + k]);
    }
  }
  const double span = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  const double scale = span > 0 ? 65535.0 / span : 0;
  std::vector<std::uint64_t> keys(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto gx = static_cast<std::uint32_t>((xy[2 * i] - lo[0]) * scale);
    const auto gy = static_cast<std::uint32_t>((xy[2 * i + 1] - lo[1]) * scale);
    keys[i] = (std::uint64_t(hilbert_index(std::min(gx, 65535u), std::min(gy, 65535u))) << 32) | i;
  }
  std::sort(keys.begin(), keys.end());
  std::vector<Index> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<Index>(keys[i] & 0xFFFFFFFFu);
  return order;
}

/// A triangle containing p: the visibility walk, then (on a constrained triangulation where the
/// walk may cycle) a scan.
Index find_triangle(const Triangulation& tr, const double* p) {
  for (Index t = 0; t < tr.num_slots(); ++t) {
    if (!tr.alive(t) || tr.ghost(t)) continue;
    bool inside = true;
    for (Index i = 0; i < 3 && inside; ++i) {
      if (geom::orient2d(tr.pt(tr.org(3 * t + i)), tr.pt(tr.dst(3 * t + i)), p) == Sign::Negative) {
        inside = false;
      }
    }
    if (inside) return t;
  }
  return kNone;
}

/// Set the tag of every triangle reachable from t0 without crossing a constrained edge.
void flood(Triangulation& tr, Index t0, int new_tag, std::vector<Index>& stack) {
  if (tr.tag[t0] == new_tag) return;
  const int old_tag = tr.tag[t0];
  stack.assign(1, t0);
  tr.tag[t0] = new_tag;
  while (!stack.empty()) {
    const Index t = stack.back();
    stack.pop_back();
    for (Index i = 0; i < 3; ++i) {
      const Index h = 3 * t + i;
      if (tr.seg[h] != kNoSegment) continue;
      const Index n = tr.adj[h] / 3;
      if (tr.tag[n] != old_tag || tr.ghost(n)) continue;
      tr.tag[n] = new_tag;
      stack.push_back(n);
    }
  }
}

void check_input(const Pslg& pslg, const Options2D& options) {
  const std::size_t n = pslg.num_points();
  if (pslg.points.size() % 2 != 0) throw Input2DError("triangulate: odd coordinate count");
  for (std::size_t i = 0; i < pslg.points.size(); ++i) {
    if (!geom::coordinate_in_range(pslg.points[i])) {
      throw Input2DError("triangulate: vertex " + std::to_string(i / 2) +
                         " has a coordinate that is not finite or outside the exact range");
    }
  }
  for (std::size_t s = 0; s < pslg.num_segments(); ++s) {
    if (pslg.segments[2 * s] >= n || pslg.segments[2 * s + 1] >= n) {
      throw Input2DError("triangulate: segment " + std::to_string(s) + " names a missing vertex");
    }
  }
  if (options.quality && !(options.min_angle_degrees >= 0 && options.min_angle_degrees < 60)) {
    throw Input2DError("triangulate: the minimum angle must be in [0, 60) degrees",
                       ErrorKind::InvalidArgument);
  }
  if (!options.vertex_sizes.empty() && options.vertex_sizes.size() != n) {
    throw Input2DError("triangulate: vertex_sizes must have one entry per vertex",
                       ErrorKind::InvalidArgument);
  }
}

/// Smallest angle between input segments at each vertex (180 where fewer than two meet).
std::vector<double> input_angles(const Triangulation& tr, const std::vector<Index>& ends,
                                 std::size_t num_input_segments) {
  const std::size_t nv = tr.num_vertices();
  std::vector<std::vector<double>> dirs(nv);
  for (std::size_t s = 0; s < num_input_segments; ++s) {
    const Index a = ends[2 * s], b = ends[2 * s + 1];
    if (a == kNone || a == b) continue;
    const double dx = tr.pt(b)[0] - tr.pt(a)[0], dy = tr.pt(b)[1] - tr.pt(a)[1];
    dirs[a].push_back(std::atan2(dy, dx));
    dirs[b].push_back(std::atan2(-dy, -dx));
  }
  std::vector<double> angle(nv, 180);
  for (std::size_t v = 0; v < nv; ++v) {
    auto& d = dirs[v];
    if (d.size() < 2) continue;
    std::sort(d.begin(), d.end());
    double best = 2 * M_PI - (d.back() - d.front());
    for (std::size_t k = 1; k < d.size(); ++k) best = std::min(best, d[k] - d[k - 1]);
    angle[v] = best * 180 / M_PI;
  }
  return angle;
}

Mesh2D extract(const Triangulation& tr, const Pslg& pslg, const std::vector<int>& seg_marker,
               const std::vector<double>& region_attr) {
  Mesh2D out;
  const std::size_t nv = tr.num_vertices();
  out.points = tr.xy;
  out.point_markers.assign(nv, 0);
  for (std::size_t v = 0; v < pslg.point_markers.size() && v < nv; ++v) {
    out.point_markers[v] = pslg.point_markers[v];
  }
  std::vector<Index> id(tr.num_slots(), kNone);
  Index nt = 0;
  for (Index t = 0; t < tr.num_slots(); ++t) {
    if (tr.alive(t) && tr.tag[t] >= 0 && !tr.ghost(t)) id[t] = nt++;
  }
  out.triangles.resize(3 * std::size_t(nt));
  out.neighbors.resize(3 * std::size_t(nt));
  out.triangle_attributes.resize(nt);
  out.triangle_regions.resize(nt);
  for (Index t = 0; t < tr.num_slots(); ++t) {
    if (id[t] == kNone) continue;
    const Index o = id[t];
    for (Index i = 0; i < 3; ++i) {
      out.triangles[3 * o + i] = tr.tv[3 * t + i];
      out.neighbors[3 * o + i] = id[tr.adj[3 * t + i] / 3];
    }
    const int tg = tr.tag[t];
    out.triangle_regions[o] = tg - 1;
    out.triangle_attributes[o] = tg < static_cast<int>(region_attr.size()) ? region_attr[tg] : 0;
  }
  for (Index t = 0; t < tr.num_slots(); ++t) {
    if (!tr.alive(t) || tr.ghost(t)) continue;
    for (Index i = 0; i < 3; ++i) {
      const Index h = 3 * t + i;
      if (tr.seg[h] == kNoSegment) continue;
      const Index n = tr.adj[h] / 3;
      const bool here = id[t] != kNone;
      const bool there = id[n] != kNone;
      if (!here && !there) continue;
      // Once per edge: from the domain side, or from the lower half-edge when both are.
      if (!here || (there && tr.adj[h] < h)) continue;
      const Index a = tr.org(h), b = tr.dst(h);
      out.segments.push_back(a);
      out.segments.push_back(b);
      const int sg = tr.seg[h];
      const int marker = sg >= 0 && sg < static_cast<int>(seg_marker.size()) ? seg_marker[sg] : 1;
      out.segment_markers.push_back(marker);
      for (const Index v : {a, b}) {
        if (out.point_markers[v] == 0) out.point_markers[v] = marker;
      }
    }
  }
  out.holes = pslg.holes;
  return out;
}

/// Smallest and largest angle over the mesh: the smallest angle of a triangle is opposite its
/// shortest edge (sin = 2A / (b c)), the largest opposite its longest (law of cosines); the
/// extremes of sin^2 and cos are kept and converted once.
void measure(Mesh2D& mesh) {
  double min_sin2 = 1, min_cos = 1;
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const double* p[3];
    for (int i = 0; i < 3; ++i) p[i] = &mesh.points[2 * mesh.triangles[3 * t + i]];
    double l[3];
    for (int i = 0; i < 3; ++i) {
      const double dx = p[(i + 1) % 3][0] - p[(i + 2) % 3][0];
      const double dy = p[(i + 1) % 3][1] - p[(i + 2) % 3][1];
      l[i] = dx * dx + dy * dy;
    }
    const double area2 =
        (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
    const int s = l[0] <= l[1] && l[0] <= l[2] ? 0 : (l[1] <= l[2] ? 1 : 2);
    const int g = l[0] >= l[1] && l[0] >= l[2] ? 0 : (l[1] >= l[2] ? 1 : 2);
    // sin^2(min) = area2^2 / (b^2 c^2) with b, c the edges around the smallest angle.
    const double bc_s = l[(s + 1) % 3] * l[(s + 2) % 3];
    min_sin2 = std::min(min_sin2, area2 * area2 / bc_s);
    const double bc_g = std::sqrt(l[(g + 1) % 3] * l[(g + 2) % 3]);
    min_cos = std::min(min_cos, (l[(g + 1) % 3] + l[(g + 2) % 3] - l[g]) / (2 * bc_g));
  }
  mesh.report.triangles = mesh.num_triangles();
  mesh.report.min_angle_degrees =
      mesh.num_triangles() ? std::asin(std::sqrt(std::min(1.0, min_sin2))) * 180 / M_PI : 0;
  mesh.report.max_angle_degrees =
      mesh.num_triangles() ? std::acos(std::max(-1.0, std::min(1.0, min_cos))) * 180 / M_PI : 0;
}

}  // namespace

Mesh2D triangulate(const Pslg& pslg, const Options2D& options) {
  const auto t0 = std::chrono::steady_clock::now();
  check_input(pslg, options);
  Report2D report;
  const std::size_t n = pslg.num_points();
  report.input_vertices = n;
  report.input_segments = pslg.num_segments();
  Triangulation tr;
  tr.xy.reserve(2 * n + 16);
  tr.vtri.reserve(n + 16);
  tr.vkind.reserve(n + 16);
  tr.vseg.reserve(n + 16);
  for (std::size_t i = 0; i < n; ++i) {
    tr.add_vertex(pslg.points[2 * i], pslg.points[2 * i + 1], VertexKind::Input);
  }
  std::vector<Index> dup;
  tr.build_delaunay(hilbert_order(tr.xy), dup);
  auto rep = [&](Index v) { return dup[v] != kNone ? dup[v] : v; };
  for (std::size_t v = 0; v < n; ++v) report.duplicate_vertices += dup[v] != kNone;

  // Segments, with their endpoints for the refinement rules.
  const std::size_t ns = pslg.num_segments();
  std::vector<int> seg_marker(ns, 1);
  std::vector<Index> seg_ends(2 * ns, kNone);
  for (std::size_t s = 0; s < ns; ++s) {
    if (s < pslg.segment_markers.size()) seg_marker[s] = pslg.segment_markers[s];
    const Index a = rep(pslg.segments[2 * s]), b = rep(pslg.segments[2 * s + 1]);
    if (a == b) continue;
    seg_ends[2 * s] = a;
    seg_ends[2 * s + 1] = b;
    tr.insert_segment(a, b, static_cast<int>(s), report.segment_intersections);
  }
  // The convex hull's edges become segments (marker 1) when there are no segments or -c.
  const bool hull = ns == 0 || options.convex_hull;
  // Each hull edge is a segment of its own, so that refinement splits it along its own line.
  for (Index t = 0; t < tr.num_slots(); ++t) {
    if (!tr.alive(t)) continue;
    if (tr.ghost(t)) {
      tr.tag[t] = kOutside;
      if (!hull) continue;
      for (Index i = 0; i < 3; ++i) {
        const Index h = 3 * t + i;
        if (tr.apex(h) == kGhost && tr.seg[h] == kNoSegment) {
          const int hull_id = static_cast<int>(seg_marker.size());
          seg_marker.push_back(1);
          seg_ends.push_back(tr.org(h));
          seg_ends.push_back(tr.dst(h));
          tr.seg[h] = hull_id;
          tr.seg[tr.adj[h]] = hull_id;
        }
      }
    } else {
      tr.tag[t] = 0;
    }
  }
  // Exterior: everything reachable from the hull without crossing a segment.
  std::vector<Index> stack;
  if (!hull) {
    for (Index t = 0; t < tr.num_slots(); ++t) {
      if (!tr.alive(t) || !tr.ghost(t)) continue;
      for (Index i = 0; i < 3; ++i) {
        const Index h = 3 * t + i;
        if (tr.apex(h) != kGhost) continue;
        const Index n2 = tr.adj[h] / 3;
        if (tr.seg[h] == kNoSegment && tr.tag[n2] == 0) flood(tr, n2, kOutside, stack);
      }
    }
  }
  for (std::size_t k = 0; k + 1 < pslg.holes.size(); k += 2) {
    const Index t = find_triangle(tr, &pslg.holes[k]);
    if (t != kNone && tr.tag[t] >= 0) flood(tr, t, kOutside, stack);
  }
  std::vector<double> region_attr(1, 0), region_area(1, -1);
  for (std::size_t r = 0; r < pslg.regions.size(); ++r) {
    region_attr.push_back(pslg.regions[r].attribute);
    region_area.push_back(options.region_areas ? pslg.regions[r].max_area : -1);
    const double p[2] = {pslg.regions[r].x, pslg.regions[r].y};
    const Index t = find_triangle(tr, p);
    if (t != kNone && tr.tag[t] >= 0) flood(tr, t, static_cast<int>(r + 1), stack);
  }
  report.seconds_cdt = seconds_since(t0);

  const std::vector<double> angles =
      ns > 0 ? input_angles(tr, seg_ends, ns) : std::vector<double>();
  for (const double a : angles)
    report.smallest_input_angle_degrees = std::min(report.smallest_input_angle_degrees, a);

  const bool refining = options.quality || options.max_area > 0 || options.region_areas ||
                        !options.vertex_sizes.empty() || options.size ||
                        options.conforming_delaunay;
  detail::RefineSetup setup;
  if (refining) {
    const auto t1 = std::chrono::steady_clock::now();
    setup.options = &options;
    setup.segment_ends = seg_ends;
    setup.joint.assign(tr.num_vertices(), 0);
    std::vector<int> degree(tr.num_vertices(), 0);
    for (std::size_t s = 0; s < ns; ++s) {
      if (seg_ends[2 * s] == kNone) continue;
      ++degree[seg_ends[2 * s]];
      ++degree[seg_ends[2 * s + 1]];
    }
    for (std::size_t v = 0; v < tr.num_vertices(); ++v) {
      setup.joint[v] = degree[v] >= 2 || (v >= n && tr.vkind[v] == VertexKind::Input);
    }
    setup.region_max_area = region_area;
    if (!options.vertex_sizes.empty()) {
      setup.vertex_size = options.vertex_sizes;
      setup.vertex_size.resize(tr.num_vertices(), 0);
    }
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (std::size_t i = 0; i < tr.num_vertices(); ++i) {
      for (int k = 0; k < 2; ++k) {
        lo[k] = std::min(lo[k], tr.xy[2 * i + k]);
        hi[k] = std::max(hi[k], tr.xy[2 * i + k]);
      }
    }
    setup.min_length = 1e-13 * std::hypot(hi[0] - lo[0], hi[1] - lo[1]);
    detail::refine(tr, setup, report);
    report.seconds_refine = seconds_since(t1);
  }

  Mesh2D mesh = extract(tr, pslg, seg_marker, region_attr);
  // Vertices on segments take the segment's marker (Triangle's convention); already done for
  // segment endpoints in extract().
  if (options.quality && options.min_angle_degrees > 0) {
    const double bound = options.min_angle_degrees;
    for (Index t = 0; t < tr.num_slots(); ++t) {
      if (!tr.alive(t) || tr.tag[t] < 0 || tr.ghost(t)) continue;
      if (detail::min_angle_degrees(tr, t) >= bound - 1e-9) continue;
      bool small = detail::in_small_input_angle(tr, setup, t);
      for (Index i = 0; i < 3 && !small; ++i) {
        const Index v = tr.tv[3 * t + i];
        if (v < angles.size() && angles[v] < bound) small = true;
      }
      if (small) {
        ++report.bad_small_input_angle;
      } else if (setup.steiner_limit_hit) {
        ++report.bad_steiner_limit;
      } else {
        ++report.bad_precision;
      }
    }
  }
  mesh.report = report;
  measure(mesh);
  return mesh;
}

Mesh2D delaunay(const std::vector<double>& points) {
  Pslg pslg;
  pslg.points = points;
  return triangulate(pslg, Options2D{});
}

}  // namespace delmesh::mesh2d
