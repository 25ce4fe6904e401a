// Tests of triangulate(): CDT, holes and regions, conforming Delaunay, quality refinement and
// its termination on hard inputs, every mesh checked by check_mesh2d.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mesh2d/mesh2d_test_util.hpp"

namespace delmesh::mesh2d {
namespace {

using testing::even_odd_area;
using testing::expect_bound_accounted;
using testing::expect_valid;

Pslg square_with_hole() {
  Pslg s;
  s.add_point(0, 0);
  s.add_point(1, 0);
  s.add_point(1, 1);
  s.add_point(0, 1);
  s.add_point(0.4, 0.4);
  s.add_point(0.6, 0.4);
  s.add_point(0.6, 0.6);
  s.add_point(0.4, 0.6);
  for (Index i = 0; i < 4; ++i) {
    s.add_segment(i, (i + 1) % 4, 1);
    s.add_segment(4 + i, 4 + (i + 1) % 4, 2);
  }
  s.holes = {0.5, 0.5};
  return s;
}

Options2D quality(double angle) {
  Options2D o;
  o.quality = true;
  o.min_angle_degrees = angle;
  return o;
}

TEST(Triangulate, DelaunayOfRandomPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  Pslg p;
  for (int i = 0; i < 3000; ++i) p.add_point(u(rng), u(rng));
  const Mesh2D m = triangulate(p);
  expect_valid(m, p, "random");
  // Euler: 2n - 2 - h triangles for n points with h on the hull.
  std::size_t hull = 0;
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    for (int i = 0; i < 3; ++i) hull += m.neighbors[3 * t + i] == kNone;
  }
  EXPECT_EQ(m.num_triangles(), 2 * 3000 - 2 - hull);
}

TEST(Triangulate, GridIsCocircularEverywhere) {
  Pslg p;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) p.add_point(i, j);
  }
  const Mesh2D m = triangulate(p);
  expect_valid(m, p, "grid");
  EXPECT_EQ(m.num_triangles(), 2u * 19 * 19);
  EXPECT_NEAR(m.report.min_angle_degrees, 45, 1e-9);
}

TEST(Triangulate, DuplicatesAreMerged) {
  Pslg p;
  for (int k = 0; k < 3; ++k) {
    p.add_point(0, 0);
    p.add_point(1, 0);
    p.add_point(0, 1);
  }
  p.add_point(1, 1);
  const Mesh2D m = triangulate(p);
  expect_valid(m, p, "duplicates");
  EXPECT_EQ(m.report.duplicate_vertices, 6u);
  EXPECT_EQ(m.num_triangles(), 2u);
}

TEST(Triangulate, CollinearInputIsRejected) {
  Pslg p;
  for (int i = 0; i < 10; ++i) p.add_point(i, 2 * i);
  EXPECT_THROW(triangulate(p), Input2DError);
}

TEST(Triangulate, HoleIsRemovedAndAreasMatch) {
  const Pslg s = square_with_hole();
  const Mesh2D m = triangulate(s);
  const auto r = expect_valid(m, s, "hole");
  EXPECT_NEAR(r.area, 0.96, 1e-12);
  EXPECT_NEAR(even_odd_area(s), 0.96, 1e-12);
  for (const double angle : {20.7, 30.0, 33.0}) {
    const Mesh2D q = triangulate(s, quality(angle));
    const auto rq = expect_valid(q, s, "hole q" + std::to_string(angle));
    EXPECT_NEAR(rq.area, 0.96, 1e-12);
    EXPECT_GE(q.report.min_angle_degrees, angle);
  }
}

TEST(Triangulate, RegionsCarryAttributesAndAreaBounds) {
  Pslg s = square_with_hole();
  s.holes.clear();
  s.regions.push_back({0.1, 0.1, 7.0, 0.01});
  s.regions.push_back({0.5, 0.5, 9.0, 0.0005});
  Options2D o = quality(25);
  o.region_areas = true;
  const Mesh2D m = triangulate(s, o);
  const auto r = expect_valid(m, s, "regions");
  EXPECT_NEAR(r.region_area[0], 0.96, 1e-12);
  EXPECT_NEAR(r.region_area[1], 0.04, 1e-12);
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    const Index* v = &m.triangles[3 * t];
    const double* a = &m.points[2 * v[0]];
    const double* b = &m.points[2 * v[1]];
    const double* c = &m.points[2 * v[2]];
    const double area = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    ASSERT_GE(m.triangle_regions[t], 0);
    EXPECT_EQ(m.triangle_attributes[t], m.triangle_regions[t] == 0 ? 7.0 : 9.0);
    EXPECT_LE(area, m.triangle_regions[t] == 0 ? 0.01 : 0.0005);
  }
}

TEST(Triangulate, MaxAreaAndSizes) {
  const Pslg s = square_with_hole();
  Options2D o;
  o.max_area = 0.001;
  const Mesh2D m = triangulate(s, o);
  expect_valid(m, s, "max area");
  EXPECT_LE(quality2d(m).max_area, 0.001);
  Options2D z;
  z.vertex_sizes.assign(s.num_points(), 0.2);
  for (int i = 4; i < 8; ++i) z.vertex_sizes[i] = 0.02;
  const Mesh2D ms = triangulate(s, z);
  expect_valid(ms, s, "sizes");
  EXPECT_GT(ms.num_triangles(), m.num_triangles() / 10);
  Options2D f;
  f.size = [](double x, double) { return 0.01 + 0.1 * x; };
  const Mesh2D mf = triangulate(s, f);
  expect_valid(mf, s, "size function");
  EXPECT_LE(quality2d(mf).longest_edge, 0.111);
}

TEST(Triangulate, ConformingDelaunay) {
  Pslg s = square_with_hole();
  // A thin sliver region makes the CDT non-Delaunay across segments.
  s.add_point(0.2, 0.0);
  s.add_point(0.21, 0.95);
  s.add_segment(8, 9, 3);
  Options2D o;
  o.conforming_delaunay = true;
  const Mesh2D m = triangulate(s, o);
  expect_valid(m, s, "conforming", true);
  EXPECT_GT(m.report.steiner_points, 0u);
}

TEST(Triangulate, CrossingSegmentsAreSplit) {
  Pslg p;
  p.add_point(0, 0);
  p.add_point(1, 0);
  p.add_point(1, 1);
  p.add_point(0, 1);
  for (Index i = 0; i < 4; ++i) p.add_segment(i, (i + 1) % 4, 1);
  p.add_segment(0, 2, 5);
  p.add_segment(1, 3, 6);
  p.add_point(0.05, 0.3);
  p.add_point(0.95, 0.3);
  p.add_segment(4, 5, 7);  // crosses both diagonals at 45 degrees
  const Mesh2D m = triangulate(p, quality(30));
  expect_valid(m, p, "crossing");
  EXPECT_EQ(m.report.segment_intersections, 3u);
  expect_bound_accounted(m, 30, "crossing");
}

TEST(Triangulate, VertexOnSegmentSplitsIt) {
  Pslg p;
  for (int i = 0; i <= 10; ++i) p.add_point(i, 0);  // a collinear run
  p.add_point(10, 5);
  p.add_point(0, 5);
  p.add_segment(0, 10, 4);  // passes through nine vertices
  p.add_segment(10, 11, 1);
  p.add_segment(11, 12, 1);
  p.add_segment(12, 0, 1);
  const Mesh2D m = triangulate(p, quality(33));
  const auto r = expect_valid(m, p, "collinear run");
  EXPECT_NEAR(r.area, 50, 1e-9);
  EXPECT_GE(m.report.min_angle_degrees, 33);
}

/// A fan of segments from the origin at `degrees` apart, closed by an arc polygon.
Pslg fan(double degrees, int spokes) {
  Pslg p;
  p.add_point(0, 0);
  const double r = 1;
  for (int k = 0; k < spokes; ++k) {
    const double a = k * degrees * M_PI / 180;
    p.add_point(r * std::cos(a), r * std::sin(a));
    p.add_segment(0, static_cast<Index>(k + 1), 2);
    if (k > 0) p.add_segment(static_cast<Index>(k), static_cast<Index>(k + 1), 1);
  }
  return p;
}

TEST(Triangulate, TinyInputAnglesTerminateAndAreReported) {
  for (const double deg : {5.0, 1.0, 0.1}) {
    const Pslg p = fan(deg, 4);
    for (const double bound : {20.7, 30.0, 33.0}) {
      const Mesh2D m = triangulate(p, quality(bound));
      const std::string what = "fan " + std::to_string(deg) + " q" + std::to_string(bound);
      expect_valid(m, p, what);
      expect_bound_accounted(m, bound, what);
      EXPECT_EQ(m.report.bad_steiner_limit, 0u) << what;
      EXPECT_GT(m.report.bad_small_input_angle, 0u) << what;
      EXPECT_LT(m.num_triangles(), 20000u) << what;
      EXPECT_NEAR(m.report.smallest_input_angle_degrees, deg, 1e-6);
    }
  }
}

TEST(Triangulate, NestedHolesAndIslands) {
  Pslg p;
  // Squares of half-widths 4, 3, 2, 1 around the origin: domain, hole, island, hole.
  for (int k = 4; k >= 1; --k) {
    const Index b = static_cast<Index>(p.num_points());
    p.add_point(-k, -k);
    p.add_point(k, -k);
    p.add_point(k, k);
    p.add_point(-k, k);
    for (Index i = 0; i < 4; ++i) p.add_segment(b + i, b + (i + 1) % 4, k);
  }
  p.holes = {0, 2.5, 0, 0};
  p.regions.push_back({0, 1.5, 2.0, -1});
  const Mesh2D m = triangulate(p, quality(30));
  const auto r = expect_valid(m, p, "nested");
  const double expected = 64 - 36 + 16 - 4;
  EXPECT_NEAR(r.area, expected, 1e-9);
  EXPECT_NEAR(even_odd_area(p), expected, 1e-9);
  EXPECT_NEAR(r.region_area[0], 12, 1e-9);
  EXPECT_GE(m.report.min_angle_degrees, 30);
}

TEST(Triangulate, SegmentsNearlyTouching) {
  Pslg p;
  p.add_point(0, 0);
  p.add_point(4, 0);
  p.add_point(4, 4);
  p.add_point(0, 4);
  for (Index i = 0; i < 4; ++i) p.add_segment(i, (i + 1) % 4, 1);
  // Two interior segments, their ends 1e-9 apart, and one passing 1e-9 from a vertex.
  p.add_point(1, 2);
  p.add_point(2, 2);
  p.add_point(2 + 1e-9, 2);
  p.add_point(3, 2);
  p.add_segment(4, 5, 2);
  p.add_segment(6, 7, 3);
  p.add_point(1.5, 1);
  p.add_point(1.5, 2 - 1e-9);
  p.add_segment(8, 9, 4);
  for (const double bound : {20.7, 30.0}) {
    const Mesh2D m = triangulate(p, quality(bound));
    expect_valid(m, p, "nearly touching");
    expect_bound_accounted(m, bound, "nearly touching");
    EXPECT_EQ(m.report.bad_steiner_limit, 0u);
  }
}

TEST(Triangulate, ScaleInvariantAtExtremeMagnitudes) {
  const Pslg base = fan(10, 6);
  const Mesh2D m = triangulate(base, quality(30));
  expect_valid(m, base, "fan 10");
  for (const double scale : {0x1p-120, 0x1p+120}) {
    Pslg p = base;
    for (double& x : p.points) x *= scale;
    const Mesh2D s = triangulate(p, quality(30));
    expect_valid(s, p, "scaled");
    EXPECT_EQ(s.num_triangles(), m.num_triangles()) << scale;
    EXPECT_EQ(s.num_points(), m.num_points()) << scale;
  }
  // And a translation far from the origin (huge coordinates, small extent).
  Pslg far = base;
  for (std::size_t i = 0; i < far.points.size(); i += 2) far.points[i] += 1e6;
  const Mesh2D f = triangulate(far, quality(30));
  expect_valid(f, far, "translated");
  expect_bound_accounted(f, 30, "translated");
}

TEST(Triangulate, OptionsAreValidated) {
  const Pslg s = square_with_hole();
  EXPECT_THROW(triangulate(s, quality(61)), Input2DError);
  Pslg bad = s;
  bad.segments.push_back(3);
  bad.segments.push_back(99);
  EXPECT_THROW(triangulate(bad), Input2DError);
}

TEST(Triangulate, SteinerLimitIsReported) {
  const Pslg s = square_with_hole();
  Options2D o = quality(33);
  o.max_area = 1e-5;
  o.max_steiner = 50;
  const Mesh2D m = triangulate(s, o);
  expect_valid(m, s, "limited");
  EXPECT_EQ(m.report.steiner_points, 50u);
}

}  // namespace
}  // namespace delmesh::mesh2d
