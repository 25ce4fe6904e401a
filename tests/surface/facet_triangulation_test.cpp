// Tests of triangulate_facet(): planar polygons with holes placed in 3D by rotations, checked for
// global indices, consistent orientation with the outer loop, area, adjacency, loop edges.

#include "delmesh/surface/facet_triangulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <vector>

namespace {

using delmesh::surface::FacetError;
using delmesh::surface::FacetErrorKind;
using delmesh::surface::FacetTriangulation;
using delmesh::surface::kNoIndex;
using delmesh::surface::triangulate_facet;

using Vec = std::array<double, 3>;
using Mat = std::array<Vec, 3>;

Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec& a, const Vec& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec sub(const Vec& a, const Vec& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

/// Rotation from Euler angles (z, then y, then z).
Mat rotation(double a, double b, double c) {
  auto rz = [](double t) {
    return Mat{{{std::cos(t), -std::sin(t), 0}, {std::sin(t), std::cos(t), 0}, {0, 0, 1}}};
  };
  auto ry = [](double t) {
    return Mat{{{std::cos(t), 0, std::sin(t)}, {0, 1, 0}, {-std::sin(t), 0, std::cos(t)}}};
  };
  auto mul = [](const Mat& x, const Mat& y) {
    Mat m{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) m[i][j] += x[i][k] * y[k][j];
    return m;
  };
  return mul(rz(a), mul(ry(b), rz(c)));
}
Vec apply(const Mat& m, const Vec& v) {
  return {dot(m[0], v), dot(m[1], v), dot(m[2], v)};
}

/// A facet built in the xy plane, then placed by a rotation and a translation.
struct Facet {
  std::vector<double> points;
  std::vector<std::uint32_t> loop_vertices;
  std::vector<std::uint32_t> loop_offsets{0};
  std::vector<double> holes;
  std::vector<Vec> planar;  ///< the points before placement (z = 0)

  std::uint32_t add_point(double x, double y) {
    planar.push_back({x, y, 0});
    return std::uint32_t(planar.size() - 1);
  }
  void add_loop(const std::vector<std::array<double, 2>>& loop) {
    for (const auto& p : loop) loop_vertices.push_back(add_point(p[0], p[1]));
    loop_offsets.push_back(std::uint32_t(loop_vertices.size()));
  }
  std::vector<Vec> planar_holes;
  void add_hole(double x, double y) { planar_holes.push_back({x, y, 0}); }
  Vec place(const Mat& r, const Vec& t, const Vec& p) const {
    const Vec q = apply(r, p);
    return {q[0] + t[0], q[1] + t[1], q[2] + t[2]};
  }
  void place_all(const Mat& r, const Vec& t) {
    points.clear();
    holes.clear();
    for (const Vec& p : planar) {
      const Vec q = place(r, t, p);
      points.insert(points.end(), q.begin(), q.end());
    }
    for (const Vec& p : planar_holes) {
      const Vec q = place(r, t, p);
      holes.insert(holes.end(), q.begin(), q.end());
    }
  }
  Vec point(std::uint32_t v) const { return {points[3 * v], points[3 * v + 1], points[3 * v + 2]}; }
};

std::vector<std::array<double, 2>> square(double x0, double y0, double x1, double y1, bool ccw) {
  std::vector<std::array<double, 2>> s = {{{x0, y0}}, {{x1, y0}}, {{x1, y1}}, {{x0, y1}}};
  if (!ccw) std::reverse(s.begin(), s.end());
  return s;
}

/// Checks shared by the tests; `up` is the expected orientation (outer loop's normal).
void check_facet(const Facet& f, const FacetTriangulation& r, const Vec& up, double area) {
  const std::size_t nt = r.triangles.size() / 3;
  ASSERT_GT(nt, 0u);
  std::set<std::uint32_t> loop_ids(f.loop_vertices.begin(), f.loop_vertices.end());
  double sum = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const Vec a = f.point(r.triangles[3 * t]), b = f.point(r.triangles[3 * t + 1]),
              c = f.point(r.triangles[3 * t + 2]);
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(loop_ids.count(r.triangles[3 * t + i]));
    const Vec n = cross(sub(b, a), sub(c, a));
    EXPECT_GT(dot(n, up), 0) << "triangle " << t << " is oriented against the outer loop";
    sum += std::sqrt(dot(n, n)) / 2;
  }
  EXPECT_NEAR(sum, area, 1e-9 * area);
  EXPECT_GT(dot(Vec{r.normal[0], r.normal[1], r.normal[2]}, up), 0);
  // Adjacency symmetric and matching the (oriented) triangles; loop edges are real loop edges.
  ASSERT_EQ(r.adjacency.size(), 3 * nt);
  for (std::size_t s = 0; s < 3 * nt; ++s) {
    const std::uint32_t t = std::uint32_t(s / 3), e = std::uint32_t(s % 3);
    const std::uint32_t a = r.triangles[3 * t + (e + 1) % 3], b = r.triangles[3 * t + (e + 2) % 3];
    const std::uint32_t adj = r.adjacency[s];
    if (adj != kNoIndex) {
      EXPECT_EQ(r.adjacency[adj], s);
      EXPECT_EQ(r.triangles[adj - adj % 3 + (adj % 3 + 1) % 3], b);
      EXPECT_EQ(r.triangles[adj - adj % 3 + (adj % 3 + 2) % 3], a);
    } else {
      EXPECT_NE(r.edge_loop_edge[s], kNoIndex) << "open edge not on a loop";
    }
    if (r.edge_loop_edge[s] != kNoIndex) {
      // The loop edge starting at this position joins a and b (either way) when not split.
      const std::uint32_t pos = r.edge_loop_edge[s];
      std::size_t q = 0;
      while (f.loop_offsets[q + 1] <= pos) ++q;
      const std::uint32_t lo = f.loop_offsets[q], hi = f.loop_offsets[q + 1];
      const std::uint32_t u = f.loop_vertices[pos];
      const std::uint32_t w = f.loop_vertices[pos + 1 < hi ? pos + 1 : lo];
      EXPECT_TRUE((u == a && w == b) || (u == b && w == a));
    }
  }
}

Facet square_with_hole(bool outer_ccw, bool hole_ccw, bool hole_first) {
  Facet f;
  if (hole_first) f.add_loop(square(1, 1, 3, 3, hole_ccw));
  f.add_loop(square(0, 0, 4, 4, outer_ccw));
  if (!hole_first) f.add_loop(square(1, 1, 3, 3, hole_ccw));
  f.add_hole(2, 2);
  return f;
}

TEST(FacetTriangulation, RotatedSquaresWithHolesKeepTheOuterOrientation) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ang(0, 2 * std::numbers::pi), off(-100, 100);
  for (int trial = 0; trial < 60; ++trial) {
    const bool outer_ccw = trial % 2 == 0, hole_ccw = trial % 3 == 0, hole_first = trial % 5 == 0;
    Facet f = square_with_hole(outer_ccw, hole_ccw, hole_first);
    const Mat rot = rotation(ang(rng), ang(rng), ang(rng));
    f.place_all(rot, {off(rng), off(rng), off(rng)});
    const FacetTriangulation r =
        triangulate_facet(f.points, f.loop_vertices, f.loop_offsets, f.holes);
    const Vec up = apply(rot, {0, 0, outer_ccw ? 1.0 : -1.0});
    SCOPED_TRACE(trial);
    check_facet(f, r, up, 12);
    EXPECT_EQ(r.triangles.size() / 3, 8u);
    EXPECT_EQ(r.reference_loop, hole_first ? 1u : 0u);
  }
}

TEST(FacetTriangulation, AxisAlignedPlanesBothOrientations) {
  // The facet in the planes x = 3, y = 3, z = 3, each seen from both sides: every dropped axis
  // with both signs of the normal.
  const Mat to_x = {{{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}};  // (x,y,0) -> (0,x,y): normal +x
  const Mat to_y = {{{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}};  // (x,y,0) -> (y,0,x): normal +y
  const Mat to_z = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  int axis = 0;
  for (const Mat& m : {to_x, to_y, to_z}) {
    for (bool ccw : {true, false}) {
      Facet f = square_with_hole(ccw, true, false);
      f.place_all(m, {3, 3, 3});
      const FacetTriangulation r =
          triangulate_facet(f.points, f.loop_vertices, f.loop_offsets, f.holes);
      Vec up{0, 0, 0};
      up[axis] = ccw ? 1 : -1;
      check_facet(f, r, up, 12);
      EXPECT_EQ(r.dropped_axis, axis);
    }
    ++axis;
  }
}

TEST(FacetTriangulation, NonConvexPolygonWithTwoHolesAndScatteredIndices) {
  // An L-shaped facet with two square holes; the global point array has unused points and the
  // loops use indices out of order.
  Facet f;
  for (int i = 0; i < 7; ++i) f.add_point(100 + i, 100);  // unused
  const std::vector<std::array<double, 2>> ell = {{{0, 0}}, {{10, 0}}, {{10, 4}},
                                                  {{4, 4}}, {{4, 10}}, {{0, 10}}};
  f.add_loop(ell);
  f.add_loop(square(1, 1, 3, 3, false));
  f.add_loop(square(6, 1, 8, 3, true));
  f.add_hole(2, 2);
  f.add_hole(7, 2);
  std::reverse(f.loop_vertices.begin(), f.loop_vertices.begin() + 6);  // outer loop clockwise
  f.place_all(rotation(0.3, 1.1, -0.7), {1e3, -2e3, 5e2});
  const FacetTriangulation r =
      triangulate_facet(f.points, f.loop_vertices, f.loop_offsets, f.holes);
  check_facet(f, r, apply(rotation(0.3, 1.1, -0.7), {0, 0, -1}), 64 - 8);
}

TEST(FacetTriangulation, IsolatedPointAndInnerSegment) {
  Facet f;
  f.add_loop(square(0, 0, 4, 4, true));
  f.add_loop({{{1, 2}}});            // isolated point
  f.add_loop({{{2, 1}}, {{3, 3}}});  // a segment inside the facet
  f.place_all(rotation(1, 2, 3), {0, 0, 0});
  const FacetTriangulation r = triangulate_facet(f.points, f.loop_vertices, f.loop_offsets);
  check_facet(f, r, apply(rotation(1, 2, 3), {0, 0, 1}), 16);
  std::set<std::uint32_t> used(r.triangles.begin(), r.triangles.end());
  EXPECT_TRUE(used.count(4));  // the isolated point is a vertex
  bool segment_found = false;
  for (std::size_t s = 0; s < r.edge_loop_edge.size(); ++s) {
    if (r.edge_loop_edge[s] == 5) segment_found = true;
  }
  EXPECT_TRUE(segment_found);
}

TEST(FacetTriangulation, RandomStarPolygonsInRandomPlanes) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> ang(0, 2 * std::numbers::pi), rad(0.5, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<double> a(50);
    for (double& v : a) v = ang(rng);
    std::sort(a.begin(), a.end());
    double gap = a.front() + 2 * std::numbers::pi - a.back();
    for (std::size_t i = 1; i < a.size(); ++i) gap = std::max(gap, a[i] - a[i - 1]);
    if (gap > 0.9 * std::numbers::pi) continue;
    std::vector<std::array<double, 2>> loop;
    for (double t : a) {
      const double r = rad(rng);
      loop.push_back({{r * std::cos(t), r * std::sin(t)}});
    }
    double area = 0;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const auto& p = loop[i];
      const auto& q = loop[(i + 1) % loop.size()];
      area += (p[0] * q[1] - q[0] * p[1]) / 2;
    }
    Facet f;
    f.add_loop(loop);
    f.add_loop(square(-0.2, -0.2, 0.2, 0.2, false));
    f.add_hole(0, 0);
    const Mat rot = rotation(ang(rng), ang(rng), ang(rng));
    f.place_all(rot, {0, 0, 0});
    const FacetTriangulation r =
        triangulate_facet(f.points, f.loop_vertices, f.loop_offsets, f.holes);
    check_facet(f, r, apply(rot, {0, 0, 1}), area - 0.16);
  }
}

TEST(FacetTriangulation, DegenerateFacetsAreReported) {
  Facet f;
  f.add_loop({{{0, 0}}, {{1, 1}}, {{2, 2}}, {{3, 3}}});
  f.place_all(rotation(0.1, 0.2, 0.3), {1, 2, 3});
  try {
    triangulate_facet(f.points, f.loop_vertices, f.loop_offsets);
    FAIL() << "expected an error";
  } catch (const FacetError& e) {
    EXPECT_EQ(e.reason, FacetErrorKind::Degenerate) << e.what();
  }
  Facet g;
  g.add_loop({{{0, 0}}, {{1, 0}}});
  g.place_all(rotation(0, 0, 0), {0, 0, 0});
  EXPECT_THROW(triangulate_facet(g.points, g.loop_vertices, g.loop_offsets), FacetError);
}

TEST(FacetTriangulation, SelfIntersectingLoopsAreReported) {
  // Bow tie: edge 0 (v0 v1) crosses edge 2 (v2 v3).
  Facet f;
  f.add_loop({{{0, 0}}, {{2, 2}}, {{2, 0}}, {{0, 2}}});
  f.place_all(rotation(0.5, 0.5, 0.5), {0, 0, 0});
  try {
    triangulate_facet(f.points, f.loop_vertices, f.loop_offsets);
    FAIL() << "expected an error";
  } catch (const FacetError& e) {
    EXPECT_EQ(e.reason, FacetErrorKind::SelfIntersecting) << e.what();
    EXPECT_EQ(e.loop_a, 0u);
    EXPECT_EQ(e.loop_b, 0u);
    EXPECT_EQ(std::min(e.edge_a, e.edge_b), 0u);
    EXPECT_EQ(std::max(e.edge_a, e.edge_b), 2u);
  }
  // A hole loop crossing the outer loop.
  Facet g;
  g.add_loop(square(0, 0, 4, 4, true));
  g.add_loop(square(3, 1, 5, 3, false));
  g.place_all(rotation(0, 0, 0), {0, 0, 0});
  try {
    triangulate_facet(g.points, g.loop_vertices, g.loop_offsets);
    FAIL() << "expected an error";
  } catch (const FacetError& e) {
    EXPECT_EQ(e.reason, FacetErrorKind::SelfIntersecting) << e.what();
    EXPECT_EQ(e.loop_a, 0u);
    EXPECT_EQ(e.loop_b, 1u);
    EXPECT_NE(std::string(e.what()).find("loop 0 edge"), std::string::npos) << e.what();
  }
}

TEST(FacetTriangulation, DuplicatePointsAndNonPlanarProjection) {
  // Two global points at the same place: merged into the smaller index.
  const std::vector<double> pts = {0, 0, 0, 4, 0, 0, 4, 4, 0, 0, 4, 0, 4, 4, 0};
  const std::vector<std::uint32_t> verts = {0, 1, 4, 3, 1, 2, 4};  // square + a 3-loop on it
  const std::vector<std::uint32_t> offs = {0, 4, 7};
  const FacetTriangulation r = triangulate_facet(pts, verts, offs);
  EXPECT_EQ(r.num_duplicates, 1u);
  for (std::uint32_t v : r.triangles) EXPECT_NE(v, 4u);
  // Two different points that project onto one: the facet is not planar.
  const std::vector<double> bent = {0, 0, 0, 4, 0, 0, 4, 4, 0, 0, 4, 0, 2, 2, 0, 2, 2, 0.5};
  const std::vector<std::uint32_t> bverts = {0, 1, 2, 3, 4, 5};
  const std::vector<std::uint32_t> boffs = {0, 4, 5, 6};
  try {
    triangulate_facet(bent, bverts, boffs);
    FAIL() << "expected an error";
  } catch (const FacetError& e) {
    EXPECT_EQ(e.reason, FacetErrorKind::NonPlanar) << e.what();
    EXPECT_EQ(e.point_a, 4u);
    EXPECT_EQ(e.point_b, 5u);
  }
}

TEST(FacetTriangulation, OffsetsIntoALargerArray) {
  // loop_offsets may start anywhere in loop_vertices (a facet's slice of a PLC's polygons).
  Facet f = square_with_hole(true, false, false);
  std::vector<std::uint32_t> verts = {7, 7, 7};
  verts.insert(verts.end(), f.loop_vertices.begin(), f.loop_vertices.end());
  std::vector<std::uint32_t> offs;
  for (std::uint32_t o : f.loop_offsets) offs.push_back(o + 3);
  f.place_all(rotation(2, 1, 0), {5, 5, 5});
  const FacetTriangulation r = triangulate_facet(f.points, verts, offs, f.holes);
  EXPECT_EQ(r.triangles.size() / 3, 8u);
  for (std::uint32_t e : r.edge_loop_edge) {
    if (e != kNoIndex) {
      EXPECT_GE(e, 3u);
    }
  }
}

TEST(FacetTriangulation, InvalidInputIsReported) {
  const std::vector<double> pts = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::vector<std::uint32_t> verts = {0, 1, 5};
  const std::vector<std::uint32_t> offs = {0, 3};
  EXPECT_THROW(triangulate_facet(pts, verts, offs), FacetError);
  const std::vector<std::uint32_t> bad_offs = {0, 4};
  const std::vector<std::uint32_t> ok_verts = {0, 1, 2};
  EXPECT_THROW(triangulate_facet(pts, ok_verts, bad_offs), FacetError);
  const FacetTriangulation r = triangulate_facet(pts, ok_verts, offs);
  EXPECT_EQ(r.triangles.size(), 3u);
}

// --- TetGen's .poly / .smesh facets ------------------------------------------------------

/// Facets of a TetGen .poly or .smesh file with inline nodes: the reader keeps points, loops in
/// CSR form per facet, and facet holes. Returns false when the file has no inline nodes.
struct TetgenFacets {
  std::vector<double> points;
  std::vector<std::uint32_t> loop_vertices, loop_offsets{0};
  std::vector<std::uint32_t> facet_loops{0};  ///< facet f has loops [facet_loops[f], [f+1])
  std::vector<std::vector<double>> facet_holes;
};

bool read_tetgen_facets(const std::filesystem::path& path, TetgenFacets& out) {
  std::ifstream f(path);
  if (!f) return false;
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(f, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    lines.push_back(line);
  }
  std::size_t at = 0;
  auto next = [&]() { return std::istringstream(lines.at(at++)); };
  std::size_t n = 0, dim = 0;
  next() >> n >> dim;
  if (n == 0 || dim != 3) return false;
  long first_id = 0;
  for (std::size_t i = 0; i < n; ++i) {
    auto s = next();
    long id;
    double x, y, z;
    s >> id >> x >> y >> z;
    if (i == 0) first_id = id;
    out.points.insert(out.points.end(), {x, y, z});
  }
  const bool smesh = path.extension() == ".smesh";
  std::size_t nf = 0;
  next() >> nf;
  auto read_loop = [&](std::istringstream& s) {
    std::size_t k;
    s >> k;
    for (std::size_t j = 0; j < k; ++j) {
      long v;
      s >> v;
      out.loop_vertices.push_back(std::uint32_t(v - first_id));
    }
    out.loop_offsets.push_back(std::uint32_t(out.loop_vertices.size()));
  };
  for (std::size_t fi = 0; fi < nf; ++fi) {
    std::vector<double> holes;
    if (smesh) {
      auto s = next();
      read_loop(s);
    } else {
      auto s = next();
      std::size_t npoly = 0, nholes = 0;
      s >> npoly >> nholes;
      for (std::size_t q = 0; q < npoly; ++q) {
        auto ls = next();
        read_loop(ls);
      }
      for (std::size_t h = 0; h < nholes; ++h) {
        auto hs = next();
        long id;
        double x, y, z;
        hs >> id >> x >> y >> z;
        holes.insert(holes.end(), {x, y, z});
      }
    }
    out.facet_loops.push_back(std::uint32_t(out.loop_offsets.size() - 1));
    out.facet_holes.push_back(holes);
  }
  return true;
}

TEST(FacetTriangulation, TetgenFilesFromSharedData) {
  const std::filesystem::path dir = std::filesystem::path(DELMESH_SHARED_DATA) / "tetgen-tests";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no shared data at " << dir;
  std::size_t files = 0, facets = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    const auto ext = entry.path().extension();
    if (ext != ".poly" && ext != ".smesh") continue;
    TetgenFacets in;
    if (!read_tetgen_facets(entry.path(), in)) continue;
    SCOPED_TRACE(entry.path().filename().string());
    ++files;
    for (std::size_t fi = 0; fi + 1 < in.facet_loops.size(); ++fi) {
      const std::span<const std::uint32_t> offs(in.loop_offsets.data() + in.facet_loops[fi],
                                                in.facet_loops[fi + 1] - in.facet_loops[fi] + 1);
      FacetTriangulation r;
      try {
        r = triangulate_facet(in.points, in.loop_vertices, offs, in.facet_holes[fi]);
      } catch (const FacetError& e) {
        ADD_FAILURE() << "facet " << fi << ": " << e.what();
        continue;
      }
      ++facets;
      const Vec up = {r.normal[0], r.normal[1], r.normal[2]};
      const double ref_area = std::sqrt(dot(up, up)) / 2;
      double sum = 0;
      for (std::size_t t = 0; 3 * t < r.triangles.size(); ++t) {
        auto P = [&](std::uint32_t v) {
          return Vec{in.points[3 * v], in.points[3 * v + 1], in.points[3 * v + 2]};
        };
        const Vec a = P(r.triangles[3 * t]), b = P(r.triangles[3 * t + 1]),
                  c = P(r.triangles[3 * t + 2]);
        const Vec n = cross(sub(b, a), sub(c, a));
        EXPECT_GT(dot(n, up), 0) << "facet " << fi << " triangle " << t;
        sum += std::sqrt(dot(n, n)) / 2;
      }
      if (offs.size() == 2) {
        EXPECT_NEAR(sum, ref_area, 1e-9 * ref_area) << "facet " << fi;
      } else {
        EXPECT_LE(sum, ref_area * (1 + 1e-9)) << "facet " << fi;
      }
    }
  }
  EXPECT_GT(files, 0u);
  RecordProperty("facets", std::to_string(facets));
}

TEST(FacetTriangulation, TetgenExampleFacetWithHole) {
  // Facet 3 of TetGen's example.poly: the face y = 0 of the lower box (2 x 4) with a 1.5 x 0.5
  // rectangular hole marked by a hole point.
  const std::filesystem::path path =
      std::filesystem::path(DELMESH_SHARED_DATA) / "tetgen-tests/tetgen/example.poly";
  TetgenFacets in;
  if (!read_tetgen_facets(path, in)) GTEST_SKIP() << "no " << path;
  const std::size_t fi = 2;
  ASSERT_EQ(in.facet_loops[fi + 1] - in.facet_loops[fi], 2u);
  const std::span<const std::uint32_t> offs(in.loop_offsets.data() + in.facet_loops[fi], 3);
  const FacetTriangulation r =
      triangulate_facet(in.points, in.loop_vertices, offs, in.facet_holes[fi]);
  double sum = 0;
  for (std::size_t t = 0; 3 * t < r.triangles.size(); ++t) {
    auto P = [&](std::uint32_t v) {
      return Vec{in.points[3 * v], in.points[3 * v + 1], in.points[3 * v + 2]};
    };
    const Vec n = cross(sub(P(r.triangles[3 * t + 1]), P(r.triangles[3 * t])),
                        sub(P(r.triangles[3 * t + 2]), P(r.triangles[3 * t])));
    EXPECT_GT(dot(n, Vec{r.normal[0], r.normal[1], r.normal[2]}), 0);
    sum += std::sqrt(dot(n, n)) / 2;
  }
  EXPECT_NEAR(sum, 8 - 0.75, 1e-12);
  EXPECT_EQ(r.dropped_axis, 1);
}

}  // namespace
