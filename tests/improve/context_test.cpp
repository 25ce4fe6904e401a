// The improve layer's context (improve_context.cpp): vertex freedoms of a refined box, vertex
// stars against a brute-force scan, the dihedral measure against geom::tet_quality, face_marker
// upkeep.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "delmesh/geom/measures.hpp"
#include "delmesh/mesh/check.hpp"
#include "delmesh/refine/refine.hpp"
#include "delmesh/volume/check_mesh.hpp"
#include "delmesh/volume/mesh.hpp"
#include "improve/improve_detail.hpp"
#include "volume/volume_test_util.hpp"

namespace delmesh {
namespace {

using improve_detail::Freedom;

MeshResult refined_unit_cube(Plc& plc) {
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  test::add_box(plc, lo, hi, 1);
  MeshResult r = mesh(plc);
  RefineOptions ro;
  ro.radius_edge_bound = 1.414;
  ro.max_volume = 0.002;
  refine(r, ro);
  const CheckResult c = check(r.mesh, CheckLevel::Geometry);
  EXPECT_TRUE(c.ok()) << c.message();
  return r;
}

TEST(ImproveContext, FreedomOfARefinedCube) {
  Plc plc;
  MeshResult r = refined_unit_cube(plc);
  improve_detail::Context ctx = improve_detail::make_context(r);
  const TetMesh& m = r.mesh;
  ASSERT_EQ(ctx.freedom.size(), m.num_vertices());
  std::size_t count[4] = {0, 0, 0, 0};
  for (VertexId v = 0; v < m.num_vertices(); ++v) {
    const double* p = m.point(v);
    int on_wall = 0;  // coordinates exactly 0 or 1
    for (int k = 0; k < 3; ++k) on_wall += p[k] == 0 || p[k] == 1;
    const bool input =
        std::find(r.input_vertex.begin(), r.input_vertex.end(), v) != r.input_vertex.end();
    Freedom expect = Freedom::Free;
    if (input || on_wall == 3)
      expect = Freedom::Fixed;
    else if (on_wall == 2)
      expect = Freedom::Segment;
    else if (on_wall == 1)
      expect = Freedom::Facet;
    ASSERT_EQ(ctx.freedom[v], expect)
        << "vertex " << v << " at " << p[0] << " " << p[1] << " " << p[2];
    ++count[static_cast<int>(expect)];
    if (expect == Freedom::Facet || expect == Freedom::Segment) {
      // Axis-aligned: the normal (facet) or direction (segment) is exactly a coordinate axis.
      int ones = 0, zeros = 0;
      for (int k = 0; k < 3; ++k) {
        ones += std::abs(ctx.axis[v][k]) == 1;
        zeros += ctx.axis[v][k] == 0;
      }
      EXPECT_EQ(ones, 1) << v;
      EXPECT_EQ(zeros, 2) << v;
      for (int k = 0; k < 3; ++k) {
        const bool wall = p[k] == 0 || p[k] == 1;
        EXPECT_EQ(ctx.axis[v][k] != 0, expect == Freedom::Facet ? wall : !wall) << v;
      }
    }
    if (expect == Freedom::Segment) {
      // The neighbours are the closest vertices on the same cube edge, one on each side.
      const auto [a, b] = ctx.segment_neighbors[v];
      ASSERT_LT(a, m.num_vertices());
      ASSERT_LT(b, m.num_vertices());
      int k = 0;
      while (ctx.axis[v][k] == 0) ++k;
      const double lo = std::min(m.point(a)[k], m.point(b)[k]);
      const double hi = std::max(m.point(a)[k], m.point(b)[k]);
      EXPECT_LT(lo, p[k]);
      EXPECT_LT(p[k], hi);
      for (VertexId w = 0; w < m.num_vertices(); ++w) {
        const double* q = m.point(w);
        bool same_line = true;
        for (int j = 0; j < 3; ++j)
          if (j != k && q[j] != p[j]) same_line = false;
        EXPECT_FALSE(same_line && q[k] > lo && q[k] < hi && w != v) << v << " " << w;
      }
    } else {
      EXPECT_EQ(ctx.segment_neighbors[v][0], kNone);
    }
  }
  // The refinement put Steiner points of every kind.
  EXPECT_GT(count[static_cast<int>(Freedom::Free)], 10u);
  EXPECT_GT(count[static_cast<int>(Freedom::Facet)], 10u);
  EXPECT_GT(count[static_cast<int>(Freedom::Segment)], 4u);
  EXPECT_EQ(ctx.freedom_of(static_cast<VertexId>(m.num_vertices())), Freedom::Fixed);
}

TEST(ImproveContext, TiltedFacetAndKinkedSegment) {
  // A tetrahedron with no axis-aligned face: facet points get that face's normal (within
  // rounding), segment points the direction of their edge.
  Plc plc;
  plc.add_point(0, 0, 0);
  plc.add_point(1, 0.1, 0.2);
  plc.add_point(0.3, 1, 0.1);
  plc.add_point(0.2, 0.3, 1);
  plc.add_facet({0, 2, 1}, 1);
  plc.add_facet({0, 1, 3}, 2);
  plc.add_facet({1, 2, 3}, 3);
  plc.add_facet({0, 3, 2}, 4);
  MeshResult r = mesh(plc);
  RefineOptions ro;
  ro.radius_edge_bound = 1.414;
  ro.max_volume = 0.001;
  refine(r, ro);
  const CheckResult c = check(r.mesh, CheckLevel::Geometry);
  ASSERT_TRUE(c.ok()) << c.message();
  improve_detail::Context ctx = improve_detail::make_context(r);
  std::size_t facets = 0, segments = 0;
  for (VertexId v = 0; v < r.mesh.num_vertices(); ++v) {
    if (ctx.freedom[v] == Freedom::Facet) {
      ++facets;
      // The normal is perpendicular to every incident surface triangle.
      for (std::size_t i = 0; i < r.surface_triangles.size(); i += 3) {
        const VertexId* t = &r.surface_triangles[i];
        if (t[0] != v && t[1] != v && t[2] != v) continue;
        const geom::Vec3 n =
            geom::triangle_area_vector(r.mesh.point(t[0]), r.mesh.point(t[1]), r.mesh.point(t[2]));
        const double cosine = std::abs(geom::dot(n, ctx.axis[v])) / geom::norm(n);
        EXPECT_NEAR(cosine, 1, 1e-9) << v;
      }
    }
    if (ctx.freedom[v] == Freedom::Segment) {
      ++segments;
      const auto [a, b] = ctx.segment_neighbors[v];
      const geom::Vec3 d = geom::sub(r.mesh.point(b), r.mesh.point(a));
      EXPECT_NEAR(std::abs(geom::dot(d, ctx.axis[v])) / geom::norm(d), 1, 1e-12) << v;
    }
  }
  EXPECT_GT(facets, 0u);
  EXPECT_GT(segments, 0u);
  for (VertexId v = 0; v < 4; ++v) EXPECT_EQ(ctx.freedom[v], Freedom::Fixed);
}

TEST(ImproveContext, VertexStarMatchesBruteForce) {
  Plc plc;
  MeshResult r = refined_unit_cube(plc);
  const TetMesh& m = r.mesh;
  std::vector<std::vector<TetId>> brute(m.num_vertices());
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t)) continue;
    for (int i = 0; i < 4; ++i) brute[m.vertex(t, i)].push_back(t);
  }
  std::vector<TetId> star;
  for (VertexId v = 0; v < m.num_vertices(); ++v) {
    vertex_star(m, v, star);
    std::sort(star.begin(), star.end());
    ASSERT_EQ(star, brute[v]) << "vertex " << v;
  }
}

TEST(ImproveContext, VertexStarOfAStaleHintIsEmpty) {
  Plc plc;
  MeshResult r = refined_unit_cube(plc);
  TetMesh& m = r.mesh;
  // a tet not holding vertex 0
  TetId other = 0;
  while (m.vertex(other, 0) == 0 || m.vertex(other, 1) == 0 || m.vertex(other, 2) == 0 ||
         m.vertex(other, 3) == 0)
    ++other;
  m.vertex_tet[0] = other;
  std::vector<TetId> star{1, 2, 3};
  vertex_star(m, 0, star);
  EXPECT_TRUE(star.empty());
  m.vertex_tet[0] = kNone;
  vertex_star(m, 0, star);
  EXPECT_TRUE(star.empty());
}

TEST(ImproveContext, MinDihedralMatchesTetQuality) {
  Plc plc;
  MeshResult r = refined_unit_cube(plc);
  const TetMesh& m = r.mesh;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    const double* p[4];
    for (int i = 0; i < 4; ++i) p[i] = m.point(m.vertex(t, i));
    const double q = geom::tet_quality(p[0], p[1], p[2], p[3]).min_dihedral;
    EXPECT_NEAR(improve_detail::min_dihedral(m, t), q, 1e-9) << t;
    EXPECT_NEAR(improve_detail::min_dihedral(p[0], p[1], p[2], p[3]), q, 1e-9) << t;
    // Inverted (odd permutation) and flat tets measure 0.
    EXPECT_EQ(improve_detail::min_dihedral(p[1], p[0], p[2], p[3]), 0) << t;
  }
  const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0}, d[3] = {0.3, 0.3, 0};
  EXPECT_EQ(improve_detail::min_dihedral(a, b, c, d), 0);
  const double e[3] = {0, 0, 1};
  EXPECT_NEAR(improve_detail::min_dihedral(a, b, c, e), 54.735610317245346, 1e-9);
}

TEST(ImproveContext, KillTetResetsMarkers) {
  Plc plc;
  MeshResult r = refined_unit_cube(plc);
  improve_detail::Context ctx = improve_detail::make_context(r);
  TetId with_marker = kNone;
  for (TetId t = 0; t < r.mesh.num_tet_slots() && with_marker == kNone; ++t)
    for (int f = 0; f < 4; ++f)
      if (r.face_marker[4 * t + f] != kNoFaceMarker) with_marker = t;
  ASSERT_NE(with_marker, kNone);
  EXPECT_TRUE(ctx.is_surface_face(with_marker, 0) || ctx.is_surface_face(with_marker, 1) ||
              ctx.is_surface_face(with_marker, 2) || ctx.is_surface_face(with_marker, 3));
  improve_detail::kill_tet(ctx, with_marker);
  EXPECT_TRUE(r.mesh.is_deleted(with_marker));
  for (int f = 0; f < 4; ++f) EXPECT_EQ(r.face_marker[4 * with_marker + f], kNoFaceMarker);
  const std::size_t slots = r.mesh.num_tet_slots();
  const TetId t = r.mesh.new_tet(0, 1, 2, 3);  // reuses the slot
  EXPECT_EQ(t, with_marker);
  const TetId u = r.mesh.new_tet(0, 1, 2, 3);  // a new slot
  EXPECT_EQ(u, slots);
  improve_detail::grow_face_marker(ctx);
  ASSERT_EQ(r.face_marker.size(), 4 * r.mesh.num_tet_slots());
  for (int f = 0; f < 4; ++f) EXPECT_EQ(r.face_marker[4 * u + f], kNoFaceMarker);
}

}  // namespace
}  // namespace delmesh
