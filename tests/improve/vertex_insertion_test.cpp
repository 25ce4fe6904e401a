// Vertex insertion: a flat tet under two boundary faces that meet at almost 180 degrees (the
// surface sliver no flip or vertex move can mend, since every face it could flip is a surface
// face or leads to a worse tet) is replaced by the star of a new vertex; the result is a valid
// mesh with the same boundary faces, markers and volume, and a better worst angle. Where a new
// vertex cannot help (a lone well-shaped tet), nothing changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

#include "delmesh/mesh/check.hpp"
#include "improve/improve_detail.hpp"
#include "improve/improve_test_util.hpp"

namespace delmesh {
namespace {

using improve_detail::Context;

using test::context_of;

/// A roof of two faces (a,b,c) and (b,c,d) bent by `h` over a flat tet (a,b,c,d), with tets
/// below it on the faces (a,b,d) and (a,c,d) and one under the edge (a,d), which closes the
/// ring around that edge. Every face without a neighbour is a boundary face (marker 1).
MeshResult roof(double h) {
  const std::vector<std::array<double, 3>> p = {
      {-1, 0, 0},     // a
      {0, -1, h},     // b
      {0, 1, h},      // c
      {1, 0, 0},      // d
      {0, -0.6, -1},  // P, below (a,b,d)
      {0, 0.6, -1},   // Q, below (a,c,d)
  };
  return test::hand_mesh(p, {{0, 1, 2, 3}, {0, 1, 3, 4}, {0, 2, 3, 5}, {0, 3, 4, 5}});
}

TEST(VertexInsertion, MendsASliverUnderTwoBoundaryFaces) {
  for (double h : {0.01, 0.05, 0.1}) {
    MeshResult r = roof(h);
    const MeshResult before = r;
    const double old_worst = test::worst_angle(r.mesh);
    Context ctx = context_of(r);
    std::vector<TetId> changed;
    std::size_t cavity_bad = 0;
    ASSERT_TRUE(improve_detail::insert_vertex(ctx, 0, 0, 15, changed, &cavity_bad)) << h;
    EXPECT_EQ(r.mesh.num_vertices(), before.mesh.num_vertices() + 1);
    EXPECT_GE(cavity_bad, 1u);
    const CheckResult cr = check(r.mesh, CheckLevel::Geometry);
    EXPECT_TRUE(cr.ok()) << cr.message();
    EXPECT_EQ(test::boundary_faces(r), test::boundary_faces(before));
    EXPECT_NEAR(test::total_volume(r.mesh), test::total_volume(before.mesh), 1e-12);
    EXPECT_GT(test::worst_angle(r.mesh), old_worst + 1) << h;
    // The new vertex is in every new tet, and each boundary face of the cavity is in one.
    const VertexId v = static_cast<VertexId>(r.mesh.num_vertices() - 1);
    for (const TetId t : changed) {
      bool has = false;
      for (int i = 0; i < 4; ++i) has = has || r.mesh.vertex(t, i) == v;
      EXPECT_TRUE(has);
    }
  }
}

TEST(VertexInsertion, TheDriverUsesItWhenNothingElseHelps) {
  MeshResult r = roof(0.02);
  const MeshResult before = r;
  const double old_worst = test::worst_angle(r.mesh);
  ImproveOptions o;
  o.flips = o.edge_removal = o.multi_face_removal = false;
  o.smoothing = o.perturbation = false;
  o.vertex_insertion = false;
  const ImproveStats none = improve(r, o);
  EXPECT_EQ(none.inserted, 0u);
  EXPECT_EQ(r.mesh.num_vertices(), before.mesh.num_vertices());
  o.vertex_insertion = true;
  const ImproveStats s = improve(r, o);
  EXPECT_GE(s.inserted, 1u);
  EXPECT_EQ(r.stats.vertices, r.mesh.num_vertices());
  EXPECT_GT(s.min_dihedral_after, old_worst + 1);
  EXPECT_TRUE(check(r.mesh, CheckLevel::Geometry).ok());
  EXPECT_EQ(test::boundary_faces(r), test::boundary_faces(before));
  EXPECT_NEAR(test::total_volume(r.mesh), test::total_volume(before.mesh), 1e-12);
}

TEST(VertexInsertion, RefusedWhereANewVertexCannotHelp) {
  // A lone regular tet: every star of an inner point is worse.
  const std::vector<std::array<double, 3>> p = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  MeshResult r = test::hand_mesh(p, {{0, 1, 2, 3}});
  const MeshResult before = r;
  Context ctx = context_of(r);
  std::vector<TetId> changed;
  std::size_t cavity_bad = 0;
  EXPECT_FALSE(improve_detail::insert_vertex(ctx, 0, 0, 15, changed, &cavity_bad));
  EXPECT_TRUE(changed.empty());
  EXPECT_EQ(r.mesh.num_vertices(), before.mesh.num_vertices());
  EXPECT_EQ(r.mesh.tet_vertices, before.mesh.tet_vertices);
}

TEST(VertexInsertion, WithoutGainTheBestStarIsInsertedAnyway) {
  // Two well-shaped tets on one triangle: no star of a new vertex beats them (refused with
  // the gain required), but a compound operation may still ask for the best one; the result is
  // a valid triangulation of the same boundary, one tet per boundary face.
  const std::vector<std::array<double, 3>> p = {
      {1, 0, 0}, {-0.5, 0.866, 0}, {-0.5, -0.866, 0}, {0, 0, 1.2}, {0, 0, -1.2}};
  MeshResult r = test::hand_mesh(p, {{0, 1, 2, 3}, {0, 1, 2, 4}});
  const MeshResult before = r;
  Context ctx = context_of(r);
  std::vector<TetId> changed;
  std::size_t cavity_bad = 0;
  EXPECT_FALSE(improve_detail::insert_vertex(ctx, 0, 0, 15, changed, &cavity_bad));
  EXPECT_EQ(r.mesh.num_vertices(), before.mesh.num_vertices());
  std::vector<VertexId> looked_at;
  ASSERT_TRUE(
      improve_detail::insert_vertex(ctx, 0, 0, 15, changed, &cavity_bad, &looked_at, false));
  EXPECT_EQ(changed.size(), 6u);
  EXPECT_EQ(r.mesh.num_vertices(), before.mesh.num_vertices() + 1);
  EXPECT_EQ(r.mesh.num_live_tets(), 6u);
  const CheckResult cr = check(r.mesh, CheckLevel::Geometry);
  EXPECT_TRUE(cr.ok()) << cr.message();
  EXPECT_EQ(test::boundary_faces(r), test::boundary_faces(before));
  EXPECT_NEAR(test::total_volume(r.mesh), test::total_volume(before.mesh), 1e-12);
  // The search looked at the five vertices (the only cavity there is: both tets).
  std::sort(looked_at.begin(), looked_at.end());
  looked_at.erase(std::unique(looked_at.begin(), looked_at.end()), looked_at.end());
  EXPECT_EQ(looked_at, (std::vector<VertexId>{0, 1, 2, 3, 4}));
  // The new vertex is inside: every new tet is positively oriented and none is flat.
  for (const TetId t : changed) EXPECT_GT(improve_detail::min_dihedral(r.mesh, t), 0);
}

}  // namespace
}  // namespace delmesh
