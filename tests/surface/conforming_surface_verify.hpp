#pragma once
// Independent checks of a ConformingSurface against its Plc, shared by the unit and data tests:
// every triangle is a face and every segment an edge of the returned tetrahedralization (found
// by hashing the mesh's own faces and edges), the mesh passes check(), triangles are oriented
// like their facet and lie in its plane, and the surface areas add up to the input areas.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "delmesh/geom/predicates.hpp"
#include "delmesh/mesh/check.hpp"
#include "delmesh/surface/conforming_surface.hpp"
#include "delmesh/surface/facet_triangulation.hpp"
#include "delmesh/surface/plc.hpp"

namespace conforming_test {

using delmesh::ConformingSurface;
using delmesh::Plc;

inline std::array<double, 3> newell(const Plc& plc, std::size_t q) {
  const auto l = plc.polygon(q);
  std::array<double, 3> n{0, 0, 0};
  const double* o = plc.point(l[0]);
  for (std::size_t i = 0; i < l.size(); ++i) {
    const double* p = plc.point(l[i]);
    const double* r = plc.point(l[(i + 1) % l.size()]);
    const double px = p[0] - o[0], py = p[1] - o[1], pz = p[2] - o[2];
    const double qx = r[0] - o[0], qy = r[1] - o[1], qz = r[2] - o[2];
    n[0] += py * qz - pz * qy;
    n[1] += pz * qx - px * qz;
    n[2] += px * qy - py * qx;
  }
  return n;
}

/// Reference normal of facet f: Newell normal of its loop of largest area.
inline std::array<double, 3> facet_normal(const Plc& plc, std::size_t f) {
  std::array<double, 3> best{0, 0, 0};
  double len = -1;
  for (std::size_t q = plc.facet_first_polygon(f);
       q < plc.facet_first_polygon(f) + plc.facet_num_polygons(f); ++q) {
    const auto n = newell(plc, q);
    const double l = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if (l > len) len = l, best = n;
  }
  return best;
}

inline double facet_area(const Plc& plc, std::size_t f) {
  const std::size_t q = plc.facet_first_polygon(f);
  const auto ft = delmesh::surface::triangulate_facet(
      plc.points, plc.polygon_vertices,
      std::span<const std::uint32_t>(plc.polygon_offsets.data() + q, plc.facet_num_polygons(f) + 1),
      std::span<const double>(plc.facet_holes.data() + 3 * plc.facet_hole_offsets[f],
                              3 * plc.facet_num_holes(f)));
  double a = 0;
  for (std::size_t t = 0; 3 * t < ft.triangles.size(); ++t) {
    const double* p = plc.point(ft.triangles[3 * t]);
    const double* r = plc.point(ft.triangles[3 * t + 1]);
    const double* s = plc.point(ft.triangles[3 * t + 2]);
    const double u[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    const double v[3] = {s[0] - p[0], s[1] - p[1], s[2] - p[2]};
    const double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                         u[0] * v[1] - u[1] * v[0]};
    a += 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  }
  return a;
}

/// Groups of facets whose triangles may mix: joined across shared edges when exactly coplanar
/// with equal markers (a superset of what the surface may join with feature angle 0).
inline std::vector<std::size_t> coplanar_groups(const Plc& plc) {
  const std::size_t nf = plc.num_facets();
  std::vector<std::size_t> parent(nf);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>> edges;
  for (std::size_t f = 0; f < nf; ++f) {
    for (std::size_t q = plc.facet_first_polygon(f);
         q < plc.facet_first_polygon(f) + plc.facet_num_polygons(f); ++q) {
      const auto l = plc.polygon(q);
      if (l.size() < 3) continue;
      for (std::size_t i = 0; i < l.size(); ++i) {
        auto a = l[i], b = l[(i + 1) % l.size()];
        if (a > b) std::swap(a, b);
        edges[{a, b}].push_back(f);
      }
    }
  }
  auto coplanar = [&](std::size_t f, std::size_t g) {
    const auto l = plc.polygon(plc.facet_first_polygon(f));
    // three non-collinear vertices of f
    for (std::size_t i = 2; i < l.size(); ++i) {
      const double* a = plc.point(l[0]);
      const double* b = plc.point(l[1]);
      const double* c = plc.point(l[i]);
      bool flat = true;
      for (int k = 0; k < 3 && flat; ++k) {
        const double pa[2] = {a[(k + 1) % 3], a[(k + 2) % 3]};
        const double pb[2] = {b[(k + 1) % 3], b[(k + 2) % 3]};
        const double pc[2] = {c[(k + 1) % 3], c[(k + 2) % 3]};
        flat = delmesh::geom::orient2d(pa, pb, pc) == delmesh::Sign::Zero;
      }
      if (flat) continue;
      for (std::size_t q = plc.facet_first_polygon(g);
           q < plc.facet_first_polygon(g) + plc.facet_num_polygons(g); ++q) {
        for (auto v : plc.polygon(q)) {
          if (delmesh::geom::orient3d(a, b, c, plc.point(v)) != delmesh::Sign::Zero) return false;
        }
      }
      return true;
    }
    return false;
  };
  for (const auto& [e, fs] : edges) {
    for (std::size_t i = 0; i < fs.size(); ++i) {
      for (std::size_t j = i + 1; j < fs.size(); ++j) {
        if (plc.facet_markers[fs[i]] == plc.facet_markers[fs[j]] && coplanar(fs[i], fs[j])) {
          parent[find(fs[i])] = find(fs[j]);
        }
      }
    }
  }
  std::vector<std::size_t> group(nf);
  for (std::size_t f = 0; f < nf; ++f) group[f] = find(f);
  return group;
}

/// All checks; `plane_tolerance` is relative to the bounding-box diagonal.
inline void verify(const Plc& plc, const ConformingSurface& s, double plane_tolerance = 1e-9,
                   bool check_areas = true) {
  using Key3 = std::array<std::uint32_t, 3>;
  const auto& mesh = s.delaunay.mesh;
  const std::size_t np = s.points.size() / 3;
  ASSERT_EQ(s.point_kind.size(), np);
  ASSERT_EQ(mesh.num_vertices(), np);
  ASSERT_GE(np, plc.num_points());
  for (std::size_t i = 0; i < 3 * plc.num_points(); ++i) ASSERT_EQ(s.points[i], plc.points[i]);
  const auto chk = delmesh::check(mesh, delmesh::CheckLevel::Delaunay);
  ASSERT_TRUE(chk.ok()) << chk.message();
  const auto chk2 = delmesh::check_point_set_triangulation(mesh, s.delaunay.duplicate_of);
  ASSERT_TRUE(chk2.ok()) << chk2.message();

  // faces and edges of the mesh
  std::set<Key3> faces;
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (std::size_t t = 0; t < mesh.num_tet_slots(); ++t) {
    if (mesh.is_deleted(delmesh::TetId(t)) || mesh.is_ghost(delmesh::TetId(t))) continue;
    const auto* v = &mesh.tet_vertices[4 * t];
    for (int f = 0; f < 4; ++f) {
      Key3 k{v[delmesh::kFaceVertex[f][0]], v[delmesh::kFaceVertex[f][1]],
             v[delmesh::kFaceVertex[f][2]]};
      std::sort(k.begin(), k.end());
      faces.insert(k);
    }
    for (int i = 0; i < 4; ++i) {
      for (int j = i + 1; j < 4; ++j) edges.insert({std::min(v[i], v[j]), std::max(v[i], v[j])});
    }
  }
  const std::size_t nt = s.triangles.size() / 3;
  ASSERT_EQ(s.triangle_facet.size(), nt);
  ASSERT_GT(nt, 0u);
  std::set<Key3> seen;
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = s.points[k];
  for (std::size_t i = 0; i < np; ++i) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], s.points[3 * i + k]);
      hi[k] = std::max(hi[k], s.points[3 * i + k]);
    }
  }
  const double diag =
      std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                (hi[2] - lo[2]) * (hi[2] - lo[2]));
  const auto group = coplanar_groups(plc);
  std::map<std::size_t, double> area_out, area_in;
  std::size_t missing = 0, misoriented = 0, off_plane = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    Key3 k{s.triangles[3 * t], s.triangles[3 * t + 1], s.triangles[3 * t + 2]};
    for (auto v : k) ASSERT_LT(v, np);
    std::sort(k.begin(), k.end());
    EXPECT_TRUE(seen.insert(k).second) << "triangle " << t << " repeated";
    if (!faces.count(k)) ++missing;
    // triangle_face: a face of a real tet with these vertices, the one of smaller id.
    ASSERT_EQ(s.triangle_face.size(), nt);
    {
      const std::uint32_t F = s.triangle_face[t];
      ASSERT_LT(F, 4 * mesh.num_tet_slots()) << "triangle " << t;
      const delmesh::TetId ft = F >> 2;
      EXPECT_FALSE(mesh.is_deleted(ft) || mesh.is_ghost(ft)) << "triangle " << t;
      const auto* v = &mesh.tet_vertices[4 * std::size_t(ft)];
      Key3 fk{v[delmesh::kFaceVertex[F & 3][0]], v[delmesh::kFaceVertex[F & 3][1]],
              v[delmesh::kFaceVertex[F & 3][2]]};
      std::sort(fk.begin(), fk.end());
      EXPECT_EQ(fk, k) << "triangle " << t;
      const std::uint32_t G = mesh.tet_adjacent[F];
      if (G != delmesh::kNone && !mesh.is_ghost(G >> 2)) {
        EXPECT_LT(ft, G >> 2) << "triangle " << t << ": not the tet of smaller id";
      }
    }
    const std::uint32_t f = s.triangle_facet[t];
    ASSERT_LT(f, plc.num_facets());
    const double* a = &s.points[3 * std::size_t(s.triangles[3 * t])];
    const double* b = &s.points[3 * std::size_t(s.triangles[3 * t + 1])];
    const double* c = &s.points[3 * std::size_t(s.triangles[3 * t + 2])];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                         u[0] * w[1] - u[1] * w[0]};
    const auto fn = facet_normal(plc, f);
    if (n[0] * fn[0] + n[1] * fn[1] + n[2] * fn[2] <= 0) ++misoriented;
    area_out[group[f]] += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    const double fl = std::sqrt(fn[0] * fn[0] + fn[1] * fn[1] + fn[2] * fn[2]);
    const double* o = plc.point(plc.polygon(plc.facet_first_polygon(f))[0]);
    for (const double* p : {a, b, c}) {
      const double d = ((p[0] - o[0]) * fn[0] + (p[1] - o[1]) * fn[1] + (p[2] - o[2]) * fn[2]) / fl;
      if (std::abs(d) > plane_tolerance * diag) ++off_plane;
    }
  }
  EXPECT_EQ(missing, 0u) << "surface triangles that are no face of the tetrahedralization";
  EXPECT_EQ(misoriented, 0u);
  EXPECT_EQ(off_plane, 0u) << "triangle vertices off their facet's plane";
  if (check_areas) {
    for (std::size_t f = 0; f < plc.num_facets(); ++f) area_in[group[f]] += facet_area(plc, f);
  }
  for (const auto& [g, a] : area_in) {
    EXPECT_NEAR(area_out[g], a, 1e-9 * a) << "facet group of facet " << g;
  }
  // segments
  ASSERT_EQ(s.segments.size() % 2, 0u);
  std::size_t missing_edges = 0;
  for (std::size_t i = 0; 2 * i < s.segments.size(); ++i) {
    const auto a = s.segments[2 * i], b = s.segments[2 * i + 1];
    ASSERT_LT(a, b);
    if (i > 0) {
      ASSERT_TRUE(std::make_pair(s.segments[2 * i - 2], s.segments[2 * i - 1]) <
                  std::make_pair(a, b));
    }
    if (!edges.count({a, b})) ++missing_edges;
  }
  EXPECT_EQ(missing_edges, 0u) << "segments that are no edge of the tetrahedralization";
  // every input segment is covered by output segments (a chain from one end to the other)
  std::map<std::uint32_t, std::vector<std::uint32_t>> nbr;
  for (std::size_t i = 0; 2 * i < s.segments.size(); ++i) {
    nbr[s.segments[2 * i]].push_back(s.segments[2 * i + 1]);
    nbr[s.segments[2 * i + 1]].push_back(s.segments[2 * i]);
  }
  for (std::size_t i = 0; i < plc.num_segments(); ++i) {
    const auto a = plc.segments[2 * i], b = plc.segments[2 * i + 1];
    if (a == b) continue;
    // breadth-first from a through segment Steiner points only
    std::vector<std::uint32_t> queue{a};
    std::set<std::uint32_t> visited{a};
    bool reached = false;
    for (std::size_t h = 0; h < queue.size() && !reached; ++h) {
      for (auto x : nbr[queue[h]]) {
        if (x == b) reached = true;
        if (s.point_kind[x] == delmesh::SurfacePointKind::Segment && visited.insert(x).second) {
          queue.push_back(x);
        }
      }
    }
    EXPECT_TRUE(reached) << "input segment " << i << " not covered";
  }
  // Steiner points: kinds consistent with the counts
  std::size_t nseg = 0, nfac = 0;
  for (std::size_t i = 0; i < np; ++i) {
    if (i < s.num_input_points) {
      EXPECT_EQ(s.point_kind[i], delmesh::SurfacePointKind::Input);
    }
    nseg += s.point_kind[i] == delmesh::SurfacePointKind::Segment;
    nfac += s.point_kind[i] == delmesh::SurfacePointKind::Facet;
  }
  EXPECT_EQ(nseg, s.stats.segment_splits);
  EXPECT_EQ(nfac, s.stats.facet_splits);
  EXPECT_GE(s.stats.rounds, 1u);
}

}  // namespace conforming_test
