// relocate_vertex and slide_vertex (vertex_relocation.cpp): a vertex held by its star's
// connectivity moves into a larger cavity and takes the optimum there; the boundary, the
// volume and the orientation of every tet are kept; fixed vertices never move; subsegment
// vertices stay on their line; on a refined mesh every relocation of an interior vertex of a
// bad tet (applied even without gain) leaves the mesh valid under the conformity checker.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "delmesh/geom/predicates.hpp"
#include "delmesh/mesh/check.hpp"
#include "improve/improve_detail.hpp"
#include "improve/improve_test_util.hpp"

namespace delmesh {
namespace {

using improve_detail::Freedom;
using test::kOctahedronBest;
using test::kStarOffset;

bool all_positive(const TetMesh& m) {
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t)) continue;
    if (geom::orient3d(m.point(m.vertex(t, 0)), m.point(m.vertex(t, 1)), m.point(m.vertex(t, 2)),
                       m.point(m.vertex(t, 3))) != Sign::Positive)
      return false;
  }
  return true;
}

/// The octahedron around kStarOffset (ids 0..5: +x, -x, +y, -y, +z, -z) split by its square
/// z = offset: the upper pyramid as the two tets on the diagonal (0, 1), the lower pyramid as
/// the star of an interior vertex 6 at `below` (below the square), over the lower four faces
/// and the two halves of the square. The best star of 6 inside the lower pyramid is far from
/// the octahedron's optimum (54.7 degrees with 6 at the centre and 8 tets), which only a
/// change of connectivity reaches.
MeshResult split_octahedron(const std::array<double, 3>& below) {
  std::vector<double> p;
  for (int k = 0; k < 3; ++k)
    for (double s : {1.0, -1.0}) {
      std::array<double, 3> q = {kStarOffset[0], kStarOffset[1], kStarOffset[2]};
      q[k] += s;
      p.insert(p.end(), q.begin(), q.end());
    }
  for (int k = 0; k < 3; ++k) p.push_back(kStarOffset[k] + below[k]);
  std::vector<std::array<VertexId, 4>> tets = {{0, 1, 2, 4}, {0, 1, 3, 4}};
  for (VertexId sx = 0; sx < 2; ++sx)
    for (VertexId sy = 0; sy < 2; ++sy) tets.push_back({6, sx, VertexId(2 + sy), 5});
  tets.push_back({6, 0, 1, 2});
  tets.push_back({6, 0, 1, 3});
  MeshResult r = test::make_result(p, tets);
  r.input_vertex = {0, 1, 2, 3, 4, 5};
  return r;
}

void expect_same_boundary_and_volume(const MeshResult& r, const MeshResult& before) {
  const CheckResult c = check(r.mesh, CheckLevel::Geometry);
  EXPECT_TRUE(c.ok()) << c.message();
  EXPECT_TRUE(all_positive(r.mesh));
  EXPECT_EQ(test::boundary_faces(r), test::boundary_faces(before));
  EXPECT_NEAR(test::total_volume(r.mesh), test::total_volume(before.mesh), 1e-12);
  EXPECT_EQ(r.mesh.num_vertices(), before.mesh.num_vertices());
}

TEST(VertexRelocation, ReachesTheOptimumSmoothingCannot) {
  for (const auto& below :
       {std::array<double, 3>{0.05, -0.1, -0.3}, std::array<double, 3>{-0.2, 0.15, -0.5},
        std::array<double, 3>{0, 0, -0.1}}) {
    MeshResult r = split_octahedron(below);
    const MeshResult before = r;
    // Smoothing alone, on a copy: the vertex stays inside the lower pyramid.
    MeshResult s = r;
    improve_detail::Context sc = improve_detail::make_context(s);
    ASSERT_EQ(sc.freedom[6], Freedom::Free);
    std::vector<TetId> changed;
    improve_detail::smooth_vertex(sc, 6, changed);
    const double smoothed = test::worst_angle(s.mesh);
    EXPECT_LT(smoothed, kOctahedronBest - 5);

    improve_detail::Context ctx = improve_detail::make_context(r);
    changed.clear();
    std::size_t cavity_bad = 0;
    // The bad tet given is one of the star's.
    ASSERT_TRUE(improve_detail::relocate_vertex(ctx, 6, 2, changed, 15, &cavity_bad));
    EXPECT_GT(test::worst_angle(r.mesh), smoothed + 5);
    EXPECT_GT(test::worst_angle(r.mesh), kOctahedronBest - 0.1);
    EXPECT_EQ(r.mesh.num_live_tets(), 8u);
    expect_same_boundary_and_volume(r, before);
    for (const TetId t : changed) {
      bool has = false;
      for (int i = 0; i < 4; ++i) has = has || r.mesh.vertex(t, i) == 6;
      EXPECT_TRUE(has);
    }
  }
}

TEST(VertexRelocation, FromATetOutsideTheStar) {
  // The bad tet given is an upper one (not in the star): it joins the cavity.
  MeshResult r = split_octahedron({0.1, 0.1, -0.4});
  const MeshResult before = r;
  improve_detail::Context ctx = improve_detail::make_context(r);
  std::vector<TetId> changed;
  ASSERT_TRUE(improve_detail::relocate_vertex(ctx, 6, 0, changed, 15));
  EXPECT_GT(test::worst_angle(r.mesh), test::worst_angle(before.mesh));
  expect_same_boundary_and_volume(r, before);
}

TEST(VertexRelocation, FixedAndSegmentVerticesAreRefused) {
  MeshResult r = split_octahedron({0, 0, -0.4});  // on the line of the +z and -z vertices
  const MeshResult before = r;
  improve_detail::Context ctx = improve_detail::make_context(r);
  std::vector<TetId> changed;
  for (VertexId v = 0; v < 6; ++v)
    EXPECT_FALSE(improve_detail::relocate_vertex(ctx, v, 0, changed, 15));
  r.segments = {4, 6, 6, 5};
  ctx = improve_detail::make_context(r);
  ASSERT_EQ(ctx.freedom[6], Freedom::Segment);
  EXPECT_FALSE(improve_detail::relocate_vertex(ctx, 6, 0, changed, 15));
  EXPECT_TRUE(changed.empty());
  EXPECT_EQ(r.mesh.coords, before.mesh.coords);
}

TEST(VertexRelocation, NoGainNoChangeUnlessAsked) {
  // At the octahedron's optimum no relocation gains; without the gain test the best star is
  // applied anyway, and it is still valid.
  const double shift[3] = {0, 0, 0};
  MeshResult r = test::octahedron_star(shift);
  const MeshResult before = r;
  improve_detail::Context ctx = improve_detail::make_context(r);
  std::vector<TetId> changed;
  EXPECT_FALSE(improve_detail::relocate_vertex(ctx, 6, 0, changed, 15));
  EXPECT_EQ(r.mesh.coords, before.mesh.coords);
  ASSERT_TRUE(improve_detail::relocate_vertex(ctx, 6, 0, changed, 15, nullptr, false));
  expect_same_boundary_and_volume(r, before);
  EXPECT_GT(test::worst_angle(r.mesh), kOctahedronBest - 0.1);
}

TEST(VertexSlide, StaysOnItsLineBetweenItsNeighbours) {
  const double shift[3] = {0.2, 0, 0};
  MeshResult r = test::octahedron_star(shift);
  r.segments = {1, 6, 0, 6};
  const MeshResult before = r;
  improve_detail::Context ctx = improve_detail::make_context(r);
  ASSERT_EQ(ctx.freedom[6], Freedom::Segment);
  std::vector<TetId> changed;
  EXPECT_FALSE(improve_detail::slide_vertex(ctx, 6, 0, changed));
  EXPECT_FALSE(improve_detail::slide_vertex(ctx, 6, 1, changed));
  for (const double s : {0.2, 0.5, 0.8}) {
    changed.clear();
    ASSERT_TRUE(improve_detail::slide_vertex(ctx, 6, s, changed)) << s;
    const double* x = r.mesh.point(6);
    EXPECT_EQ(x[1], before.mesh.point(6)[1]);
    EXPECT_EQ(x[2], before.mesh.point(6)[2]);
    EXPECT_NEAR(x[0], kStarOffset[0] - 1 + 2 * s, 1e-12) << s;
    EXPECT_EQ(changed.size(), 8u);
    expect_same_boundary_and_volume(r, before);
  }
  // Free and fixed vertices do not slide.
  MeshResult f = test::octahedron_star(shift);
  improve_detail::Context fc = improve_detail::make_context(f);
  EXPECT_FALSE(improve_detail::slide_vertex(fc, 6, 0.5, changed));
  EXPECT_FALSE(improve_detail::slide_vertex(fc, 0, 0.5, changed));
}

TEST(VertexRelocation, RefinedMeshStaysConforming) {
  // Every interior vertex of the tets below 15 degrees of a refined mesh relocated without
  // the gain test (as a compound operation's first step does), then the slide of every
  // subsegment vertex of those tets to the middle of its interval: the conformity checker
  // (without the Delaunay test) reports nothing new, region volumes included.
  for (const char* rel :
       {"tetgen-tests/tetgen/example.poly", "multi-region-gmsh/multi_solid.stl"}) {
    Plc plc;
    MeshResult r;
    std::string problems;
    if (!test::refined_input(rel, 1.414, plc, r, problems)) {
      std::printf("%s absent, skipped\n", rel);
      continue;
    }
    improve_detail::Context ctx = improve_detail::make_context(r);
    improve_detail::grow_face_marker(ctx);
    std::size_t relocated = 0, slid = 0;
    std::vector<TetId> changed;
    for (int round = 0; round < 2; ++round) {
      std::vector<TetId> bad;
      for (TetId t = 0; t < r.mesh.num_tet_slots(); ++t)
        if (!r.mesh.is_deleted(t) && improve_detail::min_dihedral(r.mesh, t) < 15) bad.push_back(t);
      for (std::size_t i = 0; i < bad.size() && i < 40; ++i) {
        const TetId t = bad[i];
        if (r.mesh.is_deleted(t)) continue;
        for (int k = 0; k < 4 && !r.mesh.is_deleted(t); ++k) {
          const VertexId v = r.mesh.vertex(t, k);
          if (ctx.freedom_of(v) == Freedom::Free)
            relocated += improve_detail::relocate_vertex(ctx, v, t, changed, 15, nullptr, false);
          else if (ctx.freedom_of(v) == Freedom::Segment)
            slid += improve_detail::slide_vertex(ctx, v, 0.5, changed);
        }
      }
    }
    EXPECT_TRUE(all_positive(r.mesh)) << rel;
    // Compacted as improve() leaves a mesh: face markers follow their tets, regions recounted.
    std::vector<int> fm;
    for (TetId t = 0; t < r.mesh.num_tet_slots(); ++t)
      if (!r.mesh.is_deleted(t))
        for (int f = 0; f < 4; ++f) fm.push_back(r.face_marker[4 * std::size_t(t) + f]);
    r.mesh.compact();
    r.face_marker.swap(fm);
    for (RegionSummary& g : r.regions) {
      g.tets = 0;
      for (TetId t = 0; t < r.mesh.num_tet_slots(); ++t) g.tets += r.mesh.tet_region[t] == g.id;
    }
    r.stats.tets = r.mesh.num_live_tets();
    test::expect_no_new_problems(r, plc, problems, rel);
    std::printf("%s: %zu relocations, %zu slides\n", rel, relocated, slid);
    EXPECT_GT(relocated + slid, 0u) << rel;
  }
}

}  // namespace
}  // namespace delmesh
