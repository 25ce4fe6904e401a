// The 2-3, 3-2 and 4-4 flips on small hand-built configurations: accepted when they raise the
// worst angle, refused on a surface face, across two regions, for an inverted result and
// without gain; the mesh after a flip passes the checker with the same boundary and volume.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "delmesh/mesh/check.hpp"
#include "improve/improve_detail.hpp"
#include "improve/improve_test_util.hpp"
#include "improve/topology.hpp"

namespace delmesh {
namespace {

using improve_detail::Context;

using test::context_of;

/// Triangle (0, 1, 2) in z = 0 around the origin, apexes 3 = (0, 0, h) and 4 = (0, 0, -h).
std::vector<std::array<double, 3>> bipyramid(double h, double apex_x = 0) {
  return {{1, 0, 0},
          {-0.5, 0.8660254037844386, 0},
          {-0.5, -0.8660254037844386, 0},
          {apex_x, 0, h},
          {apex_x, 0, -h}};
}
const std::vector<std::array<VertexId, 4>> kTwo = {{0, 1, 2, 3}, {0, 1, 2, 4}};
const std::vector<std::array<VertexId, 4>> kThree = {{0, 1, 3, 4}, {1, 2, 3, 4}, {2, 0, 3, 4}};

/// The face of tet t opposite vertex v.
int face_opposite(const TetMesh& m, TetId t, VertexId v) {
  for (int i = 0; i < 4; ++i)
    if (m.vertex(t, i) == v) return i;
  return -1;
}

/// Everything a successful operation must keep: a valid mesh (orientation, adjacency both
/// ways, vertex hints), the boundary faces with their markers, the volume; a higher worst
/// angle; face_marker sized to the slots.
void expect_valid_change(const MeshResult& before, const MeshResult& after) {
  const CheckResult c = check(after.mesh, CheckLevel::Geometry);
  EXPECT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(after.face_marker.size(), 4 * after.mesh.num_tet_slots());
  EXPECT_EQ(test::boundary_faces(after), test::boundary_faces(before));
  EXPECT_NEAR(test::total_volume(after.mesh), test::total_volume(before.mesh), 1e-12);
  EXPECT_GT(test::worst_angle(after.mesh), test::worst_angle(before.mesh));
  for (TetId t = 0; t < after.mesh.num_tet_slots(); ++t)
    if (after.mesh.is_deleted(t)) {
      for (int f = 0; f < 4; ++f) EXPECT_EQ(after.face_marker[4 * t + f], kNoFaceMarker);
    }
}

void expect_unchanged(const MeshResult& before, const MeshResult& after) {
  EXPECT_EQ(after.mesh.tet_vertices, before.mesh.tet_vertices);
  EXPECT_EQ(after.mesh.tet_adjacent, before.mesh.tet_adjacent);
  EXPECT_EQ(after.mesh.tet_flags, before.mesh.tet_flags);
  EXPECT_EQ(after.face_marker, before.face_marker);
}

TEST(Flip23, FlatPairBecomesThreeTetsAroundTheApexEdge) {
  // h = 0.3: the two tets have a worst angle of 31 degrees, the three around 3-4 of 62.
  MeshResult r = test::hand_mesh(bipyramid(0.3), kTwo);
  const MeshResult before = r;
  Context c = context_of(r);
  std::vector<TetId> changed;
  ASSERT_TRUE(improve_detail::flip23(c, 0, face_opposite(r.mesh, 0, 3), changed));
  EXPECT_EQ(changed.size(), 3u);
  EXPECT_EQ(r.mesh.num_live_tets(), 3u);
  expect_valid_change(before, r);
  for (const TetId t : changed) {
    EXPECT_NE(face_opposite(r.mesh, t, 3), -1);
    EXPECT_NE(face_opposite(r.mesh, t, 4), -1);
    EXPECT_EQ(r.mesh.tet_region[t], 1);
  }
}

TEST(Flip23, RefusedWithoutGain) {
  // h = 1: two tets of 63 degrees against three of 39.
  MeshResult r = test::hand_mesh(bipyramid(1), kTwo);
  const MeshResult before = r;
  Context c = context_of(r);
  std::vector<TetId> changed;
  EXPECT_FALSE(improve_detail::flip23(c, 0, face_opposite(r.mesh, 0, 3), changed));
  EXPECT_TRUE(changed.empty());
  expect_unchanged(before, r);
}

TEST(Flip23, RefusedOnASurfaceFace) {
  MeshResult r = test::hand_mesh(bipyramid(0.3), kTwo);
  test::mark_face(r, {0, 1, 2}, 7);
  const MeshResult before = r;
  Context c = context_of(r);
  std::vector<TetId> changed;
  EXPECT_FALSE(improve_detail::flip23(c, 0, face_opposite(r.mesh, 0, 3), changed));
  EXPECT_FALSE(improve_detail::multi_face_removal(c, 0, changed));
  expect_unchanged(before, r);
  // A face without a neighbour is refused too.
  EXPECT_FALSE(improve_detail::flip23(c, 0, face_opposite(r.mesh, 0, 0), changed));
}

TEST(Flip23, RefusedAcrossTwoRegions) {
  MeshResult r = test::hand_mesh(bipyramid(0.3), kTwo, {1, 2});
  Context c = context_of(r);
  std::vector<TetId> changed;
  const int f = face_opposite(r.mesh, 0, 3);
  EXPECT_FALSE(improve_detail::flip23(c, 0, f, changed));
  // Even with the interface marker gone, the region tags alone refuse it.
  test::mark_face(r, {0, 1, 2}, kNoFaceMarker);
  const MeshResult before = r;
  EXPECT_FALSE(improve_detail::flip23(c, 0, f, changed));
  expect_unchanged(before, r);
}

TEST(Flip23, RefusedWhenANewTetWouldBeInverted) {
  // The apexes stand beside the triangle: the segment 3-4 misses it, so one of the three new
  // tets would be inverted, although the pair is bad (worst angle below 20 degrees).
  MeshResult r = test::hand_mesh(bipyramid(0.2, 1.3), kTwo);
  ASSERT_LT(test::worst_angle(r.mesh), 20);
  ASSERT_TRUE(check(r.mesh, CheckLevel::Geometry).ok());
  const MeshResult before = r;
  Context c = context_of(r);
  std::vector<TetId> changed;
  EXPECT_FALSE(improve_detail::flip23(c, 0, face_opposite(r.mesh, 0, 3), changed));
  expect_unchanged(before, r);
}

TEST(Flip32, NeedlesBecomeTwoTets) {
  // h = 1: three tets around 3-4 of 39 degrees against two of 63.
  MeshResult r = test::hand_mesh(bipyramid(1), kThree);
  const MeshResult before = r;
  Context c = context_of(r);
  std::vector<TetId> changed;
  ASSERT_TRUE(improve_detail::flip32(c, 3, 4, changed));
  EXPECT_EQ(changed.size(), 2u);
  EXPECT_EQ(r.mesh.num_live_tets(), 2u);
  expect_valid_change(before, r);
  // The edge is gone.
  TetId t;
  int ia, ib;
  EXPECT_FALSE(find_edge_tet(r.mesh, 3, 4, t, ia, ib));
}

TEST(Flip32, RefusedWithoutGainOrOnSurfaceFaceOrNotAnEdge) {
  MeshResult r = test::hand_mesh(bipyramid(0.3), kThree);
  Context c = context_of(r);
  std::vector<TetId> changed;
  MeshResult before = r;
  EXPECT_FALSE(improve_detail::flip32(c, 3, 4, changed));  // 62 degrees already
  EXPECT_FALSE(improve_detail::flip32(c, 0, 1, changed));  // a boundary edge
  EXPECT_FALSE(improve_detail::flip44(c, 3, 4, changed));  // three tets, not four
  expect_unchanged(before, r);

  MeshResult s = test::hand_mesh(bipyramid(1), kThree);
  test::mark_face(s, {0, 3, 4}, 3);
  Context cs = context_of(s);
  before = s;
  EXPECT_FALSE(improve_detail::flip32(cs, 3, 4, changed));
  EXPECT_FALSE(improve_detail::remove_edge(cs, 3, 4, changed));
  expect_unchanged(before, s);

  MeshResult g = test::hand_mesh(bipyramid(1), kThree, {1, 1, 2});
  Context cg = context_of(g);
  EXPECT_FALSE(improve_detail::flip32(cg, 3, 4, changed));
  EXPECT_TRUE(changed.empty());
}

/// An octahedron: 0 = (0,0,1), 1 = (0,0,-1) and the rhombus 2..5 in z = 0 with diagonals of
/// 3 (2-4, along x) and 1.4 (3-5, along y). Its three diagonals 0-1 (length 2), 2-4 and 3-5.
std::vector<std::array<double, 3>> octahedron() {
  return {{0, 0, 1}, {0, 0, -1}, {1.5, 0, 0}, {0, 0.7, 0}, {-1.5, 0, 0}, {0, -0.7, 0}};
}
std::vector<std::array<VertexId, 4>> around(VertexId a, VertexId b, std::array<VertexId, 4> ring) {
  std::vector<std::array<VertexId, 4>> t;
  for (int i = 0; i < 4; ++i) t.push_back({a, b, ring[i], ring[(i + 1) % 4]});
  return t;
}

TEST(Flip44, MovesToTheShortestDiagonal) {
  MeshResult r = test::hand_mesh(octahedron(), around(0, 1, {2, 3, 4, 5}));
  MeshResult shortest = test::hand_mesh(octahedron(), around(3, 5, {0, 2, 1, 4}));
  ASSERT_GT(test::worst_angle(shortest.mesh), test::worst_angle(r.mesh));
  const MeshResult before = r;
  Context c = context_of(r);
  std::vector<TetId> changed;
  ASSERT_TRUE(improve_detail::flip44(c, 0, 1, changed));
  EXPECT_EQ(changed.size(), 4u);
  expect_valid_change(before, r);
  EXPECT_EQ(canonical_tets(r.mesh), canonical_tets(shortest.mesh));
  // From the best diagonal no 4-4 flip gains.
  const MeshResult best = shortest;
  Context cs = context_of(shortest);
  EXPECT_FALSE(improve_detail::flip44(cs, 3, 5, changed));
  expect_unchanged(best, shortest);
}

TEST(Flip44, RefusedOnAnInteriorSurfaceFace) {
  MeshResult r = test::hand_mesh(octahedron(), around(0, 1, {2, 3, 4, 5}));
  test::mark_face(r, {0, 1, 3}, 5);
  const MeshResult before = r;
  Context c = context_of(r);
  std::vector<TetId> changed;
  EXPECT_FALSE(improve_detail::flip44(c, 0, 1, changed));
  expect_unchanged(before, r);
}

}  // namespace
}  // namespace delmesh
