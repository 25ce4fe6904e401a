// perturb_vertex (perturb.cpp): random moves that raise the star's worst angle, within the
// vertex's freedom, reproducible for one seed; and perturbation of the worst tets' vertices of a
// refined mesh (conformity checked afterwards).

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "delmesh/mesh/check.hpp"
#include "improve/improve_detail.hpp"
#include "improve/improve_test_util.hpp"

namespace delmesh {
namespace {

using improve_detail::Freedom;

void expect_valid(const TetMesh& m) {
  const CheckResult c = check(m, CheckLevel::Geometry);
  EXPECT_TRUE(c.ok()) << c.message();
}

TEST(Perturb, RaisesTheWorstAngleOfADisplacedCentre) {
  const double shift[3] = {0.35, -0.25, 0.2};
  MeshResult r = test::octahedron_star(shift);
  improve_detail::Context ctx = improve_detail::make_context(r, 3);
  double worst = test::worst_angle(r.mesh);
  const double start = worst;
  std::vector<TetId> changed;
  int accepted = 0;
  for (int i = 0; i < 30; ++i) {
    const std::vector<double> coords = r.mesh.coords;
    const bool ok = improve_detail::perturb_vertex(ctx, 6, changed);
    const double now = test::worst_angle(r.mesh);
    if (ok) {
      ++accepted;
      EXPECT_GT(now, worst);
    } else {
      EXPECT_EQ(r.mesh.coords, coords);
    }
    worst = now;
    expect_valid(r.mesh);
  }
  EXPECT_GT(accepted, 3);
  EXPECT_GT(worst, start + 5);
  EXPECT_LE(worst, test::kOctahedronBest + 1e-9);
}

TEST(Perturb, RandomStarsNeverGetWorse) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  int moved = 0;
  for (int i = 0; i < 100; ++i) {
    const double shift[3] = {u(rng), u(rng), u(rng)};
    if (std::abs(shift[0]) + std::abs(shift[1]) + std::abs(shift[2]) >= 0.99) continue;
    MeshResult r = test::octahedron_star(shift);
    improve_detail::Context ctx = improve_detail::make_context(r, unsigned(i));
    const double before = test::worst_angle(r.mesh);
    const std::vector<double> coords = r.mesh.coords;
    std::vector<TetId> changed;
    const bool ok = improve_detail::perturb_vertex(ctx, 6, changed);
    moved += ok;
    if (ok) {
      EXPECT_GT(test::worst_angle(r.mesh), before);
      EXPECT_EQ(changed.size(), 8u);
    } else {
      EXPECT_EQ(r.mesh.coords, coords);
      EXPECT_TRUE(changed.empty());
    }
    expect_valid(r.mesh);
  }
  EXPECT_GT(moved, 30);
}

TEST(Perturb, ReproducibleForOneSeed) {
  const double shift[3] = {0.2, 0.3, -0.25};
  std::vector<double> first;
  for (int run = 0; run < 2; ++run) {
    MeshResult r = test::octahedron_star(shift);
    improve_detail::Context ctx = improve_detail::make_context(r, 11);
    std::vector<TetId> changed;
    for (int i = 0; i < 5; ++i) improve_detail::perturb_vertex(ctx, 6, changed);
    if (run == 0) {
      first = r.mesh.coords;
    } else {
      EXPECT_EQ(r.mesh.coords, first);
    }
  }
}

TEST(Perturb, FacetAndSegmentVerticesKeepTheirPlaneAndLine) {
  const double fshift[3] = {0.3, -0.2, 0};
  MeshResult f = test::octahedron_star(fshift, true);
  for (VertexId a : {0u, 1u})
    for (VertexId b : {2u, 3u}) f.surface_triangles.insert(f.surface_triangles.end(), {6, a, b});
  f.surface_facet.assign(4, 0);
  improve_detail::Context fc = improve_detail::make_context(f);
  ASSERT_EQ(fc.freedom[6], Freedom::Facet);
  const double z = f.mesh.point(6)[2];
  std::vector<TetId> changed;
  int accepted = 0;
  for (int i = 0; i < 20; ++i) accepted += improve_detail::perturb_vertex(fc, 6, changed);
  EXPECT_GT(accepted, 0);
  EXPECT_EQ(f.mesh.point(6)[2], z);
  expect_valid(f.mesh);

  const double sshift[3] = {0.45, 0, 0};
  MeshResult s = test::octahedron_star(sshift);
  s.segments = {1, 6, 0, 6};
  improve_detail::Context sc = improve_detail::make_context(s);
  ASSERT_EQ(sc.freedom[6], Freedom::Segment);
  const double y = s.mesh.point(6)[1], zz = s.mesh.point(6)[2];
  accepted = 0;
  for (int i = 0; i < 20; ++i) accepted += improve_detail::perturb_vertex(sc, 6, changed);
  EXPECT_GT(accepted, 0);
  EXPECT_EQ(s.mesh.point(6)[1], y);
  EXPECT_EQ(s.mesh.point(6)[2], zz);
  EXPECT_GT(s.mesh.point(6)[0], s.mesh.point(1)[0]);
  EXPECT_LT(s.mesh.point(6)[0], s.mesh.point(0)[0]);
  expect_valid(s.mesh);
}

TEST(Perturb, FixedVertexNeverMoves) {
  const double shift[3] = {0.3, 0.2, -0.1};
  MeshResult r = test::octahedron_star(shift);
  r.input_vertex.push_back(6);
  improve_detail::Context ctx = improve_detail::make_context(r);
  const std::vector<double> coords = r.mesh.coords;
  std::vector<TetId> changed;
  for (VertexId v = 0; v < 7; ++v) EXPECT_FALSE(improve_detail::perturb_vertex(ctx, v, changed));
  EXPECT_EQ(r.mesh.coords, coords);
}

TEST(Perturb, RefinedMeshStaysConforming) {
  Plc plc;
  MeshResult r;
  std::string problems;
  if (!test::refined_input("tetgen-tests/tetgen/example.poly", 1.414, plc, r, problems))
    GTEST_SKIP() << "example.poly absent";
  const double before = test::worst_angle(r.mesh);
  improve_detail::Context ctx = improve_detail::make_context(r);
  std::vector<TetId> changed;
  std::size_t moved = 0;
  for (int round = 0; round < 3; ++round)
    for (VertexId v : test::vertices_of_bad_tets(r.mesh, 15))
      moved += improve_detail::perturb_vertex(ctx, v, changed);
  EXPECT_GT(moved, 0u);
  EXPECT_GE(test::worst_angle(r.mesh), before);
  test::expect_no_new_problems(r, plc, problems, "example.poly");
}

}  // namespace
}  // namespace delmesh
