// mesh() end to end on small hand-made PLCs: one box, two boxes sharing a wall, nested boxes
// with and without a hole, defects, duplicates, extra points, progress stages.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "volume/volume_test_util.hpp"

namespace delmesh {
namespace {

using test::add_box;

Plc unit_box() {
  Plc plc;
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  add_box(plc, lo, hi, 1);
  return plc;
}

double total_volume(const MeshResult& r) {
  double v = 0;
  for (const auto& g : r.regions) v += g.volume;
  return v;
}

TEST(VolumeMesh, OneBox) {
  const Plc plc = unit_box();
  const MeshResult r = test::mesh_both(plc, "unit box");
  ASSERT_EQ(r.regions.size(), 1u);
  EXPECT_EQ(r.regions[0].id, 1);
  EXPECT_NEAR(r.regions[0].volume, 1.0, 1e-14);
  ASSERT_EQ(r.input_vertex.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    ASSERT_NE(r.input_vertex[i], kNone);
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(r.mesh.point(r.input_vertex[i])[k], plc.points[3 * i + k]);
  }
  std::size_t marked = 0;
  for (const int mk : r.face_marker) {
    if (mk == kNoFaceMarker) continue;
    EXPECT_GE(mk, 1);
    EXPECT_LE(mk, 6);
    ++marked;
  }
  EXPECT_EQ(marked, r.surface_triangles.size() / 3);  // every boundary face has one side
  EXPECT_EQ(r.stats.tets, r.mesh.num_tet_slots());
  EXPECT_EQ(r.stats.vertices, r.mesh.num_vertices());
  EXPECT_TRUE(r.warnings.empty());
  // The feature subsegments cover the box's 12 edges (no Steiner points on this box), each a
  // mesh edge with its smaller end first.
  ASSERT_EQ(r.segments.size(), 24u);
  for (std::size_t i = 0; i < r.segments.size(); i += 2) {
    const VertexId a = r.segments[i], b = r.segments[i + 1];
    ASSERT_LT(a, b);
    int axes_differing = 0;
    for (int k = 0; k < 3; ++k) axes_differing += r.mesh.point(a)[k] != r.mesh.point(b)[k];
    EXPECT_EQ(axes_differing, 1) << "segment " << a << "-" << b << " is not a box edge";
    bool edge = false;
    for (std::size_t t = 0; t < r.mesh.num_tet_slots(); ++t) {
      int hits = 0;
      for (int j = 0; j < 4; ++j)
        hits += r.mesh.tet_vertices[4 * t + j] == a || r.mesh.tet_vertices[4 * t + j] == b;
      edge = edge || hits == 2;
    }
    EXPECT_TRUE(edge) << "segment " << a << "-" << b << " is not a mesh edge";
  }
}

TEST(VolumeMesh, TwoBoxesWithSeeds) {
  // [0,1]x[0,1]x[0,1] and [1,2]x[0,1]x[0,1]; the shared wall is listed twice (once per box)
  // and dropped once by the pipeline.
  Plc plc;
  const double lo1[3] = {0, 0, 0}, hi1[3] = {1, 1, 1}, lo2[3] = {1, 0, 0}, hi2[3] = {2, 1, 1};
  add_box(plc, lo1, hi1, 1);
  add_box(plc, lo2, hi2, 11);
  PlcRegion a, b;
  a.point[0] = 0.25, a.point[1] = 0.5, a.point[2] = 0.5, a.id = 7, a.attribute = 7;
  b.point[0] = 1.75, b.point[1] = 0.5, b.point[2] = 0.5, b.id = 9, b.attribute = 9.5;
  b.max_volume = 0.1;
  plc.regions = {a, b};
  const MeshResult r = test::mesh_both(plc, "two boxes");
  EXPECT_EQ(r.stats.merged_duplicates, 4u);
  EXPECT_EQ(r.stats.removed_facets, 1u);
  ASSERT_EQ(r.regions.size(), 2u);
  EXPECT_EQ(r.regions[0].id, 7);
  EXPECT_EQ(r.regions[1].id, 9);
  EXPECT_NEAR(r.regions[0].volume, 1.0, 1e-14);
  EXPECT_NEAR(r.regions[1].volume, 1.0, 1e-14);
  EXPECT_EQ(r.regions[1].attribute, 9.5);
  EXPECT_EQ(r.regions[1].max_volume, 0.1);
  // Merged duplicates map to the kept copy's vertex.
  EXPECT_EQ(r.input_vertex[8], r.input_vertex[1]);
  // Interface faces are linked across (two tet sides each).
  std::size_t interface_sides = 0;
  for (TetId t = 0; t < r.mesh.num_tet_slots(); ++t)
    for (int f = 0; f < 4; ++f)
      if (r.face_marker[4 * t + f] != kNoFaceMarker && r.mesh.adjacent(t, f) != kNone)
        ++interface_sides;
  EXPECT_GE(interface_sides, 4u);
}

TEST(VolumeMesh, NestedBoxesNumberedByFacetOrder) {
  Plc plc;
  const double lo1[3] = {0, 0, 0}, hi1[3] = {3, 3, 3}, lo2[3] = {1, 1, 1}, hi2[3] = {2, 2, 2};
  add_box(plc, lo1, hi1, 1);
  add_box(plc, lo2, hi2, 7);
  const MeshResult r = test::mesh_both(plc, "nested boxes");
  ASSERT_EQ(r.regions.size(), 2u);
  EXPECT_NEAR(r.regions[0].volume, 26.0, 1e-12);  // the shell holds facet 0
  EXPECT_NEAR(r.regions[1].volume, 1.0, 1e-12);

  plc.holes = {1.5, 1.5, 1.5};
  const MeshResult h = test::mesh_both(plc, "nested boxes with a hole");
  ASSERT_EQ(h.regions.size(), 1u);
  EXPECT_NEAR(h.regions[0].volume, 26.0, 1e-12);
}

TEST(VolumeMesh, SeedOutsideAndUnseededCell) {
  Plc plc;
  const double lo1[3] = {0, 0, 0}, hi1[3] = {3, 3, 3}, lo2[3] = {1, 1, 1}, hi2[3] = {2, 2, 2};
  add_box(plc, lo1, hi1, 1);
  add_box(plc, lo2, hi2, 7);
  PlcRegion in, out;
  in.point[0] = in.point[1] = in.point[2] = 1.5;
  in.id = 4;
  out.point[0] = 10;
  out.id = 5;
  plc.regions = {in, out};
  const MeshResult r = test::mesh_both(plc, "seed outside");
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("outside the domain"), std::string::npos) << r.warnings[0];
  ASSERT_EQ(r.regions.size(), 2u);
  EXPECT_EQ(r.regions[0].id, 0);  // the unseeded shell
  EXPECT_NEAR(r.regions[0].volume, 26.0, 1e-12);
  EXPECT_EQ(r.regions[1].id, 4);
}

TEST(VolumeMesh, ExtraPoints) {
  Plc plc = unit_box();
  plc.extra_points = {0.5, 0.5, 0.5, 2, 2, 2, 0.25, 0.75, 0.5};
  const MeshResult r = test::mesh_both(plc, "extra points");
  ASSERT_EQ(r.extra_vertex.size(), 3u);
  EXPECT_NE(r.extra_vertex[0], kNone);
  EXPECT_EQ(r.extra_vertex[1], kNone);
  EXPECT_NE(r.extra_vertex[2], kNone);
  EXPECT_EQ(r.stats.extra_points, 3u);
  EXPECT_EQ(r.stats.extra_points_used, 2u);
  EXPECT_EQ(r.mesh.point(r.extra_vertex[0])[0], 0.5);
  EXPECT_NEAR(total_volume(r), 1.0, 1e-14);
}

TEST(VolumeMesh, OpenBoxIsInvalidInput) {
  Plc plc = unit_box();
  Plc open;
  open.points = plc.points;
  for (std::size_t f = 0; f < 5; ++f) open.add_facet(plc.polygon(f), 1);
  try {
    mesh(open);
    FAIL() << "an open box meshed";
  } catch (const MeshError& e) {
    EXPECT_EQ(e.kind(), MeshError::Kind::InvalidInput);
    EXPECT_NE(std::string(e.what()).find("open edge"), std::string::npos) << e.what();
    EXPECT_TRUE(e.report().has_errors());
  }
}

TEST(VolumeMesh, ProgressStagesInOrder) {
  std::vector<std::string> stages;
  MeshOptions opt;
  opt.progress = [&](const char* s, std::size_t, std::size_t) {
    if (stages.empty() || stages.back() != s) stages.emplace_back(s);
  };
  const MeshResult r = mesh(unit_box(), opt);
  EXPECT_EQ(stages, (std::vector<std::string>{"check", "surface", "classify", "fill"}));
  EXPECT_GE(r.stats.total_seconds, r.stats.fill_seconds);
}

}  // namespace
}  // namespace delmesh
