// Tests of split_nonplanar_polygons (include/delmesh/surface/split_nonplanar.hpp): which
// polygons are split, how (own vertices, orientation kept, valid in projection, best diagonal),
// and what is left alone.

#include "delmesh/surface/split_nonplanar.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "delmesh/surface/plc_check.hpp"

namespace {

using delmesh::Plc;
using Vec = std::array<double, 3>;

Vec normal_of(const Plc& plc, std::size_t q) {
  auto loop = plc.polygon(q);
  Vec n{0, 0, 0};
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const double* p = plc.point(loop[i]);
    const double* r = plc.point(loop[(i + 1) % loop.size()]);
    n[0] += (p[1] - r[1]) * (p[2] + r[2]);
    n[1] += (p[2] - r[2]) * (p[0] + r[0]);
    n[2] += (p[0] - r[0]) * (p[1] + r[1]);
  }
  return n;
}

/// Area of the polygons of facets [first, last) as vectors summed (the Newell normals, halved).
Vec area_vector(const Plc& plc, std::size_t first, std::size_t last) {
  Vec a{0, 0, 0};
  for (std::size_t f = first; f < last; ++f) {
    const Vec n = normal_of(plc, plc.facet_first_polygon(f));
    for (int k = 0; k < 3; ++k) a[k] += n[k] / 2;
  }
  return a;
}

}  // namespace

TEST(SplitNonplanar, QuadTakesTheDiagonalWithTheBetterTriangles) {
  // A kite 0 (0,0), 1 (4,0), 2 (5,2), 3 (0,1) with corner 2 lifted by 1e-7: diagonal 0-2 gives
  // triangles (0,1,2), (0,2,3); diagonal 1-3 gives (0,1,3), (1,2,3). The second pair has the
  // better smallest angle (the first has a sliver-like (0,2,3)).
  Plc plc;
  plc.add_point(0, 0, 0);
  plc.add_point(4, 0, 0);
  plc.add_point(5, 2, 1e-7);
  plc.add_point(0, 1, 0);
  plc.add_facet({0, 1, 2, 3}, 7);
  const Vec before = normal_of(plc, 0);
  delmesh::SplitNonplanarReport r = delmesh::split_nonplanar_polygons(plc);
  plc.validate_indices();
  EXPECT_EQ(r.polygons_split, 1u);
  EXPECT_EQ(r.triangles_added, 1u);
  ASSERT_EQ(plc.num_facets(), 2u);
  ASSERT_EQ(r.source_facet.size(), 1u);
  EXPECT_EQ(r.source_facet[0], 0u);
  EXPECT_EQ(plc.facet_markers[1], 7);
  // The diagonal is 1-3: both triangles hold vertices 1 and 3.
  for (std::size_t f = 0; f < 2; ++f) {
    auto t = plc.polygon(plc.facet_first_polygon(f));
    ASSERT_EQ(t.size(), 3u);
    int has = 0;
    for (std::uint32_t v : t) has += v == 1 || v == 3;
    EXPECT_EQ(has, 2) << f;
    const Vec n = normal_of(plc, plc.facet_first_polygon(f));
    EXPECT_GT(n[0] * before[0] + n[1] * before[1] + n[2] * before[2], 0) << f;
  }
  delmesh::PlcCheckOptions o;
  o.require_closed = false;
  EXPECT_EQ(
      delmesh::check_plc(plc, o).counts[static_cast<int>(delmesh::PlcProblemKind::NonPlanarFacet)],
      0u);
}

TEST(SplitNonplanar, NonConvexPolygonByEars) {
  // An L-shaped hexagon, slightly twisted: 4 triangles covering exactly its area.
  Plc plc;
  const double p[6][3] = {{0, 0, 0}, {2, 0, 0}, {2, 1, 3e-7}, {1, 1, 0}, {1, 2, -2e-7}, {0, 2, 0}};
  for (const auto& q : p) plc.add_point(q[0], q[1], q[2]);
  plc.add_triangle(0, 1, 5);  // an unrelated facet before it keeps its index and polygon
  plc.add_facet({0, 1, 2, 3, 4, 5}, 3);
  const Vec before = area_vector(plc, 1, 2);
  delmesh::SplitNonplanarReport r = delmesh::split_nonplanar_polygons(plc);
  plc.validate_indices();
  EXPECT_EQ(r.polygons_split, 1u);
  ASSERT_EQ(plc.num_facets(), 5u);
  EXPECT_EQ(plc.polygon(0).size(), 3u);
  EXPECT_EQ(plc.polygon(0)[2], 5u);
  Vec after = area_vector(plc, 1, 5);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(after[k], before[k], 1e-12) << k;
  EXPECT_NEAR(after[2], 3.0, 1e-6);
  for (std::size_t f = 1; f < 5; ++f) {
    // Every piece is counterclockwise seen from +z, as the hexagon is.
    EXPECT_GT(normal_of(plc, plc.facet_first_polygon(f))[2], 0) << f;
  }
}

TEST(SplitNonplanar, LeavesPlanarHoledAndSelfOverlappingPolygonsAlone) {
  Plc plc;
  // An exactly planar quad at z = 0.1 (not representable, but the same double everywhere).
  plc.add_point(0, 0, 0.1);
  plc.add_point(1, 0, 0.1);
  plc.add_point(1, 1, 0.1);
  plc.add_point(0, 1, 0.1);
  plc.add_facet({0, 1, 2, 3});
  // A non-planar quad with a facet hole (TetGen style): left for check_plc to refuse.
  plc.add_point(0, 0, 1);
  plc.add_point(1, 0, 1);
  plc.add_point(1, 1, 1.001);
  plc.add_point(0, 1, 1);
  plc.begin_facet(0);
  plc.add_polygon({4, 5, 6, 7});
  plc.add_facet_hole(0.5, 0.5, 1);
  // A non-planar bowtie: no triangulation of its vertices is valid in projection.
  plc.add_point(0, 0, 2);
  plc.add_point(1, 1, 2);
  plc.add_point(1, 0, 2.001);
  plc.add_point(0, 1, 2);
  plc.add_facet({8, 9, 10, 11});
  const Plc original = plc;
  delmesh::SplitNonplanarReport r = delmesh::split_nonplanar_polygons(plc);
  EXPECT_EQ(r.polygons_split, 0u);
  EXPECT_EQ(r.not_triangulable, 1u);
  EXPECT_EQ(plc.polygon_vertices, original.polygon_vertices);
  EXPECT_EQ(plc.num_facets(), 3u);
}
