// Tests of check_plc and merge_duplicate_vertices (include/delmesh/surface/plc_check.hpp) on
// small hand-made inputs, one per problem kind, and a timing run on 10^5 triangles.

#include "delmesh/surface/plc_check.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>

#include "surface/plc_check_intersect.hpp"

using delmesh::check_plc;
using delmesh::Plc;
using delmesh::PlcCheckOptions;
using delmesh::PlcCheckReport;
using K = delmesh::PlcProblemKind;

namespace {

/// Unit cube [0,1]^3 (offset by `o` along x) as 6 quads, outward loops.
Plc cube_quads(double o = 0) {
  Plc plc;
  for (int i = 0; i < 8; ++i) plc.add_point(o + (i & 1), (i >> 1) & 1, (i >> 2) & 1);
  plc.add_facet({0, 2, 3, 1}, 1);  // z = 0
  plc.add_facet({4, 5, 7, 6}, 2);  // z = 1
  plc.add_facet({0, 1, 5, 4}, 3);  // y = 0
  plc.add_facet({2, 6, 7, 3}, 4);  // y = 1
  plc.add_facet({0, 4, 6, 2}, 5);  // x = 0
  plc.add_facet({1, 3, 7, 5}, 6);  // x = 1
  return plc;
}

/// The same cube as 12 triangles.
Plc cube_triangles() {
  Plc quads = cube_quads();
  Plc plc;
  plc.points = quads.points;
  for (std::size_t f = 0; f < quads.num_facets(); ++f) {
    auto q = quads.polygon(f);
    plc.add_triangle(q[0], q[1], q[2], quads.facet_markers[f]);
    plc.add_triangle(q[0], q[2], q[3], quads.facet_markers[f]);
  }
  return plc;
}

/// Closed tetrahedron on points a..d (indices into plc), outward for positive orientation.
void add_tet(Plc& plc, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  plc.add_triangle(a, c, b);
  plc.add_triangle(a, b, d);
  plc.add_triangle(b, c, d);
  plc.add_triangle(c, a, d);
}

std::string dump(const PlcCheckReport& r) {
  return r.summary();
}

}  // namespace

TEST(PlcCheck, CleanCubesPass) {
  for (const Plc& plc : {cube_quads(), cube_triangles()}) {
    PlcCheckReport r = check_plc(plc);
    EXPECT_TRUE(r.problems.empty()) << dump(r);
    EXPECT_FALSE(r.has_errors());
    EXPECT_EQ(r.num_triangles_tested, 12u);
    EXPECT_NO_THROW(delmesh::require_valid_plc(plc));
  }
}

TEST(PlcCheck, InvalidInputStopsEarly) {
  Plc plc = cube_quads();
  plc.polygon_vertices[0] = 99;
  PlcCheckReport r = check_plc(plc);
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].kind, K::InvalidInput);
  plc = cube_quads();
  plc.points[4] = std::nan("");
  r = check_plc(plc);
  EXPECT_EQ(r.count(K::InvalidInput), 1u);
  EXPECT_THROW(delmesh::merge_duplicate_vertices(plc), delmesh::Error);
}

TEST(PlcCheck, DuplicateVerticesMergedAndReported) {
  Plc plc = cube_triangles();
  // A second copy of vertex 7 used by the two triangles of the x = 1 face.
  const std::uint32_t copy = plc.add_point(1, 1, 1);
  for (std::size_t q = 10; q < 12; ++q)
    for (std::uint32_t i = plc.polygon_offsets[q]; i < plc.polygon_offsets[q + 1]; ++i)
      if (plc.polygon_vertices[i] == 7) plc.polygon_vertices[i] = copy;
  PlcCheckReport r = check_plc(plc);
  EXPECT_EQ(r.count(K::DuplicateVertex), 1u);
  EXPECT_FALSE(r.has_errors()) << dump(r);  // comparisons use the merged vertices: still closed
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].vertices[1], copy);
  EXPECT_NE(r.problems[0].message.find("vertex 8 duplicates vertex 7 (1, 1, 1)"), std::string::npos)
      << r.problems[0].message;

  delmesh::MergedPlc m = delmesh::merge_duplicate_vertices(plc);
  EXPECT_EQ(m.num_merged, 1u);
  EXPECT_EQ(m.plc.num_points(), 8u);
  ASSERT_EQ(m.old_to_new.size(), 9u);
  EXPECT_EQ(m.old_to_new[copy], 7u);
  EXPECT_EQ(m.old_to_new[3], 3u);
  for (std::uint32_t v : m.plc.polygon_vertices) EXPECT_LT(v, 8u);
  EXPECT_TRUE(check_plc(m.plc).problems.empty());
}

TEST(PlcCheck, MergeKeepsFirstCopyAndRenumbers) {
  Plc plc;
  plc.add_point(1, 0, 0);
  plc.add_point(0, 0, 0);
  plc.add_point(-0.0, 0, 0);  // equal to point 1
  plc.add_point(1, 0, 0);     // equal to point 0
  plc.add_point(0, 1, 0);
  plc.point_markers = {10, 11, 12, 13, 14};
  plc.add_triangle(3, 2, 4);
  plc.segments = {2, 3};
  delmesh::MergedPlc m = delmesh::merge_duplicate_vertices(plc);
  EXPECT_EQ(m.num_merged, 2u);
  EXPECT_EQ((std::vector<std::uint32_t>{0, 1, 1, 0, 2}), m.old_to_new);
  EXPECT_EQ((std::vector<int>{10, 11, 14}), m.plc.point_markers);
  EXPECT_EQ((std::vector<std::uint32_t>{0, 1, 2}), m.plc.polygon_vertices);
  EXPECT_EQ((std::vector<std::uint32_t>{1, 0}), m.plc.segments);
}

TEST(PlcCheck, DegenerateFacets) {
  Plc plc = cube_triangles();
  plc.add_triangle(0, 1, 1, 9);  // repeated vertex
  const std::uint32_t m = plc.add_point(0.5, 0, 0);
  plc.add_triangle(0, m, 1, 9);  // collinear: zero area
  plc.begin_facet(9);
  plc.add_polygon({0, 1});  // only a segment
  PlcCheckOptions opt;
  opt.require_closed = false;
  PlcCheckReport r = check_plc(plc, opt);
  EXPECT_EQ(r.count(K::DegenerateFacet), 3u) << dump(r);
  EXPECT_TRUE(r.has_errors());
  bool saw_line = false, saw_few = false;
  for (const auto& p : r.problems) {
    if (p.kind != K::DegenerateFacet) continue;
    saw_few |=
        p.message.find("facet 12, polygon 0: fewer than 3 distinct vertices") != std::string::npos;
    saw_line |=
        p.message.find("facet 13, polygon 0: all vertices on one line") != std::string::npos;
  }
  EXPECT_TRUE(saw_few && saw_line) << dump(r);
}

TEST(PlcCheck, NonPlanarFacet) {
  Plc plc = cube_quads();
  plc.points[3 * 7 + 2] = 1.01;  // lift vertex 7 off the face z = 1 (it stays in x=1, y=1)
  PlcCheckReport r = check_plc(plc);
  ASSERT_EQ(r.count(K::NonPlanarFacet), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].facets[0], 1u);
  for (const auto& p : r.problems)
    if (p.kind == K::NonPlanarFacet) {
      EXPECT_GT(p.value, 1e-3);
    }
  // Within the tolerance: accepted.
  plc.points[3 * 7 + 2] = 1 + 1e-9;
  r = check_plc(plc);
  EXPECT_EQ(r.count(K::NonPlanarFacet), 0u) << dump(r);
  PlcCheckOptions strict;
  strict.planarity_tolerance = 1e-12;
  EXPECT_EQ(check_plc(plc, strict).count(K::NonPlanarFacet), 1u);
}

TEST(PlcCheck, OpenBoundaryListsEdges) {
  Plc quads = cube_quads();
  Plc plc;
  plc.points = quads.points;
  for (std::size_t f = 1; f < 6; ++f) plc.add_facet(quads.polygon(f), quads.facet_markers[f]);
  PlcCheckReport r = check_plc(plc);
  ASSERT_EQ(r.count(K::OpenEdge), 4u) << dump(r);
  std::set<std::pair<std::uint32_t, std::uint32_t>> open;
  for (const auto& p : r.problems)
    if (p.kind == K::OpenEdge) open.insert({p.vertices[0], p.vertices[1]});
  EXPECT_EQ((std::set<std::pair<std::uint32_t, std::uint32_t>>{{0, 1}, {0, 2}, {1, 3}, {2, 3}}),
            open);
  EXPECT_NE(dump(r).find("open edge 0 (0, 0, 0) - 1 (1, 0, 0) is used only by facet"),
            std::string::npos)
      << dump(r);
  PlcCheckOptions opt;
  opt.require_closed = false;
  EXPECT_FALSE(check_plc(plc, opt).has_errors());
  try {
    delmesh::require_valid_plc(plc);
    FAIL() << "no PlcError";
  } catch (const delmesh::PlcError& e) {
    EXPECT_EQ(e.report().count(K::OpenEdge), 4u);
    EXPECT_NE(std::string(e.what()).find("4 open edges (error)"), std::string::npos) << e.what();
  }
}

TEST(PlcCheck, TwoRegionsSharingAFaceAreValid) {
  // Two unit cubes side by side; the shared face x = 1 is one facet used by both regions.
  Plc plc = cube_quads();
  for (int i = 0; i < 8; ++i)
    if (i & 1) plc.add_point(2, (i >> 1) & 1, (i >> 2) & 1);
  // New points 8..11 are (2,0,0) (2,1,0) (2,0,1) (2,1,1).
  plc.add_facet({1, 8, 9, 3}, 11);
  plc.add_facet({5, 7, 11, 10}, 12);
  plc.add_facet({1, 5, 10, 8}, 13);
  plc.add_facet({3, 9, 11, 7}, 14);
  plc.add_facet({8, 10, 11, 9}, 15);
  PlcCheckReport r = check_plc(plc);
  EXPECT_FALSE(r.has_errors()) << dump(r);
  // The four edges of the shared face are triple lines (three facets, three wedges: the two
  // cubes and the outside), counted and not warned about.
  EXPECT_EQ(r.count(K::NonManifoldEdge), 0u) << dump(r);
  EXPECT_EQ(r.triple_lines, 4u) << dump(r);
}

TEST(PlcCheck, OnlyFacetsFoldedAtAnEdgeMakeItNonManifold) {
  // A unit cube and one more triangle on its edge 0-1 (shared by z = 0 and y = 0), open
  // elsewhere. Inside the cube, or in the plane z = 0 outside it, the triangle leaves the edge
  // in its own direction (a triple line); in the plane z = 0 inside the cube it lies on the
  // facet z = 0 (the wedge between them is empty): a non-manifold edge.
  PlcCheckOptions options;
  options.require_closed = false;
  options.check_intersections = false;
  struct Case {
    double x, y, z;
    std::size_t non_manifold, triple;
  };
  for (const Case c : {Case{0.5, 0.5, 0.5, 0, 1}, Case{0.5, -0.5, 0, 0, 1}, Case{0.5, 0.5, 0, 1, 0},
                       Case{0.5, 0, -0.5, 0, 1}, Case{0.5, 0, 0.5, 1, 0}}) {
    SCOPED_TRACE(testing::Message() << c.x << " " << c.y << " " << c.z);
    Plc plc = cube_quads();
    plc.add_point(c.x, c.y, c.z);
    plc.add_triangle(0, 1, 8, 7);
    PlcCheckReport r = check_plc(plc, options);
    EXPECT_EQ(r.count(K::NonManifoldEdge), c.non_manifold) << dump(r);
    EXPECT_EQ(r.triple_lines, c.triple) << dump(r);
    // Either way, the triangle's direction along the edge does not matter.
    Plc flipped = cube_quads();
    flipped.add_point(c.x, c.y, c.z);
    flipped.add_triangle(1, 0, 8, 7);
    PlcCheckReport rf = check_plc(flipped, options);
    EXPECT_EQ(rf.count(K::NonManifoldEdge), c.non_manifold) << dump(rf);
  }
}

TEST(PlcCheck, InterpenetratingTetrahedra) {
  Plc plc;
  plc.add_point(0, 0, 0), plc.add_point(2, 0, 0), plc.add_point(0, 2, 0), plc.add_point(0, 0, 2);
  plc.add_point(0.5, 0.5, 0.5), plc.add_point(3, 0.5, 0.5), plc.add_point(0.5, 3, 0.5),
      plc.add_point(0.5, 0.5, 3);
  add_tet(plc, 0, 1, 2, 3);
  add_tet(plc, 4, 5, 6, 7);
  PlcCheckReport r = check_plc(plc);
  EXPECT_GT(r.count(K::IntersectingFacets), 0u) << dump(r);
  EXPECT_EQ(r.count(K::OpenEdge), 0u);
  for (const auto& p : r.problems) {
    ASSERT_EQ(p.kind, K::IntersectingFacets);
    EXPECT_LT(p.facets[0], 4u);
    EXPECT_GE(p.facets[1], 4u);
  }
  // Translated apart: clean.
  for (std::size_t i = 12; i < 24; i += 3) plc.points[i] += 10;
  EXPECT_TRUE(check_plc(plc).problems.empty()) << dump(check_plc(plc));
}

TEST(PlcCheck, FacetWithHoleIsNotCoveredByItsHole) {
  // A square z=0 facet with a square hole, and a second facet filling exactly the hole:
  // they share the hole's edges and must not be reported as overlapping.
  Plc plc;
  const double outer[4][2] = {{0, 0}, {3, 0}, {3, 3}, {0, 3}};
  const double inner[4][2] = {{1, 1}, {2, 1}, {2, 2}, {1, 2}};
  for (auto& p : outer) plc.add_point(p[0], p[1], 0);
  for (auto& p : inner) plc.add_point(p[0], p[1], 0);
  plc.begin_facet(1);
  plc.add_polygon({0, 1, 2, 3});
  plc.add_polygon({4, 5, 6, 7});
  plc.add_facet_hole(1.5, 1.5, 0);
  plc.add_facet({4, 5, 6, 7}, 2);
  PlcCheckOptions opt;
  opt.require_closed = false;
  PlcCheckReport r = check_plc(plc, opt);
  EXPECT_EQ(r.count(K::IntersectingFacets), 0u) << dump(r);
  // Without the hole point the first facet covers the second.
  plc.facet_holes.clear();
  plc.facet_hole_offsets = {0, 0, 0};
  r = check_plc(plc, opt);
  EXPECT_EQ(r.count(K::IntersectingFacets), 1u) << dump(r);
}

TEST(PlcCheck, CrossingLoopsAreAnInvalidFacet) {
  Plc plc;
  plc.add_point(0, 0, 0), plc.add_point(1, 1, 0), plc.add_point(1, 0, 0), plc.add_point(0, 1, 0);
  plc.add_facet({0, 1, 2, 3});  // a bow tie
  PlcCheckOptions opt;
  opt.require_closed = false;
  PlcCheckReport r = check_plc(plc, opt);
  EXPECT_EQ(r.count(K::InvalidFacet), 1u) << dump(r);
}

namespace {

bool improper(const std::vector<double>& pts, std::array<std::uint32_t, 3> a,
              std::array<std::uint32_t, 3> b) {
  return delmesh::plc_check_detail::triangles_intersect_improperly(pts.data(), a.data(), b.data());
}

}  // namespace

TEST(PlcCheckTriangles, SharedVertexAndEdgeRules) {
  // 0..2: triangle in z=0; 3: above; 4: below; 5: in plane, other side of edge 0-1;
  // 6: in plane, same side as 2; 7: inside edge 0-1; 8: above; 9, 10: far away.
  std::vector<double> p = {0, 0, 0, 2, 0, 0, 0, 2, 0,  0.5, 0.5, 1, 0.5, 0.5, -1, 1, -1,
                           0, 1, 1, 0, 1, 0, 0, 1, -1, 1,   5,   5, 0,   5,   6,  1};
  EXPECT_FALSE(improper(p, {0, 1, 2}, {0, 1, 3}));   // shared edge, not coplanar
  EXPECT_FALSE(improper(p, {0, 1, 2}, {0, 1, 5}));   // shared edge, coplanar, opposite sides
  EXPECT_TRUE(improper(p, {0, 1, 2}, {0, 1, 6}));    // folded onto each other
  EXPECT_TRUE(improper(p, {0, 1, 2}, {2, 1, 0}));    // the same triangle twice
  EXPECT_FALSE(improper(p, {0, 1, 2}, {0, 3, 8}));   // shared vertex only
  EXPECT_TRUE(improper(p, {0, 1, 2}, {0, 3, 4}));    // shared vertex 0, 3-4 pierces 0-1-2
  EXPECT_TRUE(improper(p, {0, 1, 2}, {1, 3, 4}));    // shared vertex 1, likewise
  EXPECT_TRUE(improper(p, {0, 1, 2}, {7, 3, 8}));    // touches edge 0-1 at a non-shared point
  EXPECT_FALSE(improper(p, {0, 1, 2}, {3, 9, 10}));  // apart
  EXPECT_TRUE(improper(p, {0, 1, 2}, {7, 6, 5}));    // coplanar overlap, no shared vertex
  EXPECT_TRUE(improper(p, {0, 1, 2}, {3, 4, 9}));    // pierced by the edge 3-4
  EXPECT_FALSE(improper(p, {0, 1, 2}, {8, 9, 10}));  // vertex 9 in the plane but outside
}

namespace {

/// A closed torus of n x m quads split into triangles (2nm triangles), no defects.
Plc torus(int n, int m) {
  Plc plc;
  const double kPi = 3.14159265358979323846;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * kPi * i / n, v = 2 * kPi * j / m;
      plc.add_point((3 + std::cos(v)) * std::cos(u), (3 + std::cos(v)) * std::sin(u), std::sin(v));
    }
  auto id = [&](int i, int j) {
    return static_cast<std::uint32_t>(((i + n) % n) * m + (j + m) % m);
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      plc.add_triangle(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      plc.add_triangle(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return plc;
}

}  // namespace

TEST(PlcCheck, HundredThousandTrianglesInAboutASecond) {
  Plc plc = torus(400, 125);  // 100000 triangles
  const auto t0 = std::chrono::steady_clock::now();
  PlcCheckReport r = check_plc(plc);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(r.problems.empty()) << dump(r);
  EXPECT_EQ(r.num_triangles_tested, 100000u);
  std::printf("check_plc: %zu triangles, %zu exact pair tests, %.3f s\n", r.num_triangles_tested,
              r.num_pairs_tested, s);
  EXPECT_LT(s, 10.0);
  // One vertex pushed through the opposite side of the tube: intersections are found.
  plc.points[2] = -2.0;
  plc.points[0] = 3.0;
  r = check_plc(plc);
  EXPECT_GT(r.count(K::IntersectingFacets), 0u);
}

TEST(PlcCheck, PolygonsOfOneFacetSharingAnEdgeAreInterior) {
  // The cube's bottom face given as one facet of two polygons that share the edge 0-3, plus a
  // segment and an isolated point inside that facet.
  Plc plc = cube_quads();
  const std::uint32_t mid = plc.add_point(0.5, 0.25, 0);
  Plc split;
  split.points = plc.points;
  split.begin_facet(1);
  split.add_polygon({0, 2, 3});
  split.add_polygon({0, 3, 1});
  split.add_polygon({0, mid});
  split.add_polygon({mid});
  for (std::size_t f = 1; f < 6; ++f) split.add_facet(plc.polygon(f), plc.facet_markers[f]);
  PlcCheckReport r = check_plc(split);
  EXPECT_TRUE(r.problems.empty()) << dump(r);
}
