// smooth_vertex (smooth.cpp): hand-made stars with a known optimum, the freedom of facet,
// segment and fixed vertices, and smoothing the worst tets of refined meshes of shared inputs
// (conformity, markers, region volumes and the worst angle checked afterwards).

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "delmesh/mesh/check.hpp"
#include "improve/improve_detail.hpp"
#include "improve/improve_test_util.hpp"
#include "improve/vertex_move.hpp"
#include "volume/volume_test_util.hpp"

namespace delmesh {
namespace {

using improve_detail::Freedom;
using test::kOctahedronBest;
using test::kStarOffset;

double distance_to_offset(const double* p) {
  double s = 0;
  for (int k = 0; k < 3; ++k) s += (p[k] - kStarOffset[k]) * (p[k] - kStarOffset[k]);
  return std::sqrt(s);
}

void expect_valid(const TetMesh& m) {
  const CheckResult c = check(m, CheckLevel::Geometry);
  EXPECT_TRUE(c.ok()) << c.message();
}

TEST(Smooth, DihedralGradientsMatchFiniteDifferences) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int tested = 0;
  for (int trial = 0; trial < 200; ++trial) {
    double q[4][3];
    for (auto& p : q)
      for (double& c : p) c = u(rng);
    if (improve_detail::min_dihedral(q[0], q[1], q[2], q[3]) < 5) continue;
    ++tested;
    for (int s = 0; s < 4; ++s) {
      const std::array<const double*, 4> p{q[0], q[1], q[2], q[3]};
      const std::array<geom::Vec3, 6> g = improve_detail::dihedral_gradients(p, s);
      for (int k = 0; k < 3; ++k) {
        const double h = 1e-6;
        double plus[4][3], minus[4][3];
        std::copy(&q[0][0], &q[0][0] + 12, &plus[0][0]);
        std::copy(&q[0][0], &q[0][0] + 12, &minus[0][0]);
        plus[s][k] += h;
        minus[s][k] -= h;
        const auto ap = geom::tet_dihedral_angles(plus[0], plus[1], plus[2], plus[3]);
        const auto am = geom::tet_dihedral_angles(minus[0], minus[1], minus[2], minus[3]);
        for (int e = 0; e < 6; ++e) {
          const double fd = (ap[e] - am[e]) / (2 * h);
          EXPECT_NEAR(g[e][k], fd, 1e-4 * (1 + std::abs(fd))) << trial << " " << s << " " << e;
        }
      }
    }
  }
  EXPECT_GT(tested, 20);
}

TEST(Smooth, FreeVertexReturnsToTheCentre) {
  for (const auto& shift :
       {std::array<double, 3>{0.3, 0.2, -0.1}, std::array<double, 3>{-0.45, 0.05, 0.4},
        std::array<double, 3>{0.01, -0.02, 0.015}, std::array<double, 3>{0.6, 0.1, 0.1}}) {
    MeshResult r = test::octahedron_star(shift.data());
    improve_detail::Context ctx = improve_detail::make_context(r);
    ASSERT_EQ(ctx.freedom[6], Freedom::Free);
    const double before = test::worst_angle(r.mesh);
    std::vector<TetId> changed;
    ASSERT_TRUE(improve_detail::smooth_vertex(ctx, 6, changed));
    const double after = test::worst_angle(r.mesh);
    EXPECT_GT(after, before);
    EXPECT_GT(after, kOctahedronBest - 0.05) << "from shift " << shift[0];
    EXPECT_LE(after, kOctahedronBest + 1e-9);
    EXPECT_LT(distance_to_offset(r.mesh.point(6)), 1e-3);
    EXPECT_EQ(changed.size(), 8u);
    expect_valid(r.mesh);
    // At the optimum nothing is gained any more.
    changed.clear();
    const std::vector<double> at = r.mesh.coords;
    if (!improve_detail::smooth_vertex(ctx, 6, changed)) {
      EXPECT_EQ(r.mesh.coords, at);
    }
    EXPECT_GE(test::worst_angle(r.mesh), after);
  }
}

TEST(Smooth, FacetVertexStaysInItsPlane) {
  // The upper half of the octahedron: the centre lies on the square's plane z = 0.7, a facet
  // (its four triangles are surface triangles).
  const double shift[3] = {0.3, -0.2, 0};
  MeshResult r = test::octahedron_star(shift, true);
  for (VertexId a : {0u, 1u})
    for (VertexId b : {2u, 3u}) r.surface_triangles.insert(r.surface_triangles.end(), {6, a, b});
  r.surface_facet.assign(4, 0);
  improve_detail::Context ctx = improve_detail::make_context(r);
  ASSERT_EQ(ctx.freedom[6], Freedom::Facet);
  EXPECT_EQ(std::abs(ctx.axis[6][2]), 1.0);
  const double z = r.mesh.point(6)[2];
  const double before = test::worst_angle(r.mesh);
  std::vector<TetId> changed;
  ASSERT_TRUE(improve_detail::smooth_vertex(ctx, 6, changed));
  EXPECT_EQ(r.mesh.point(6)[2], z);  // bit-identical
  EXPECT_GT(test::worst_angle(r.mesh), before);
  EXPECT_GT(test::worst_angle(r.mesh), kOctahedronBest - 0.05);
  EXPECT_LT(distance_to_offset(r.mesh.point(6)), 1e-3);
  expect_valid(r.mesh);
}

TEST(Smooth, TiltedFacetVertexStaysNearItsPlane) {
  // The half octahedron rotated: the plane is no longer axis-aligned; the centre stays on it up
  // to rounding.
  const double shift[3] = {0.25, 0.3, 0};
  MeshResult r = test::octahedron_star(shift, true);
  const double c = std::cos(0.4), s = std::sin(0.4);
  for (std::size_t i = 0; i < r.mesh.coords.size(); i += 3) {
    double* p = &r.mesh.coords[i];
    const double y = p[1], zz = p[2];
    p[1] = c * y - s * zz;
    p[2] = s * y + c * zz;
  }
  for (VertexId a : {0u, 1u})
    for (VertexId b : {2u, 3u}) r.surface_triangles.insert(r.surface_triangles.end(), {6, a, b});
  r.surface_facet.assign(4, 0);
  improve_detail::Context ctx = improve_detail::make_context(r);
  ASSERT_EQ(ctx.freedom[6], Freedom::Facet);
  const geom::Vec3 n = ctx.axis[6];
  auto off_plane = [&](VertexId v) {
    const geom::Vec3 d = geom::sub(r.mesh.point(v), r.mesh.point(0));
    return std::abs(geom::dot(d, n));
  };
  EXPECT_LT(off_plane(6), 1e-15);
  std::vector<TetId> changed;
  ASSERT_TRUE(improve_detail::smooth_vertex(ctx, 6, changed));
  EXPECT_LT(off_plane(6), 1e-14);
  EXPECT_GT(test::worst_angle(r.mesh), kOctahedronBest - 0.05);
  expect_valid(r.mesh);
}

TEST(Smooth, SegmentVertexStaysOnItsLine) {
  // The centre on the subsegments (-x, centre) and (centre, +x): it moves along x only.
  const double shift[3] = {0.4, 0, 0};
  MeshResult r = test::octahedron_star(shift);
  r.segments = {1, 6, 0, 6};
  improve_detail::Context ctx = improve_detail::make_context(r);
  ASSERT_EQ(ctx.freedom[6], Freedom::Segment);
  const double y = r.mesh.point(6)[1], z = r.mesh.point(6)[2];
  const double before = test::worst_angle(r.mesh);
  std::vector<TetId> changed;
  ASSERT_TRUE(improve_detail::smooth_vertex(ctx, 6, changed));
  EXPECT_EQ(r.mesh.point(6)[1], y);
  EXPECT_EQ(r.mesh.point(6)[2], z);
  EXPECT_GT(test::worst_angle(r.mesh), before);
  EXPECT_GT(test::worst_angle(r.mesh), kOctahedronBest - 0.05);
  EXPECT_LT(distance_to_offset(r.mesh.point(6)), 1e-3);
  expect_valid(r.mesh);
}

TEST(Smooth, SegmentVertexOffTheOptimumLine) {
  // Displaced off the x axis too: along its line the best point is the foot of the centre,
  // reached without leaving the line (y and z unchanged) and strictly inside the segment.
  const double shift[3] = {-0.5, 0.2, 0.1};
  MeshResult r = test::octahedron_star(shift);
  // the segment neighbours sit on the line through the centre parallel to x
  r.mesh.coords[0 * 3 + 1] = r.mesh.coords[1 * 3 + 1] = r.mesh.point(6)[1];
  r.mesh.coords[0 * 3 + 2] = r.mesh.coords[1 * 3 + 2] = r.mesh.point(6)[2];
  r.segments = {0, 6, 1, 6};
  improve_detail::Context ctx = improve_detail::make_context(r);
  ASSERT_EQ(ctx.freedom[6], Freedom::Segment);
  const double y = r.mesh.point(6)[1], z = r.mesh.point(6)[2];
  const double before = test::worst_angle(r.mesh);
  std::vector<TetId> changed;
  ASSERT_TRUE(improve_detail::smooth_vertex(ctx, 6, changed));
  EXPECT_EQ(r.mesh.point(6)[1], y);
  EXPECT_EQ(r.mesh.point(6)[2], z);
  EXPECT_GT(r.mesh.point(6)[0], r.mesh.point(1)[0]);
  EXPECT_LT(r.mesh.point(6)[0], r.mesh.point(0)[0]);
  EXPECT_GT(test::worst_angle(r.mesh), before);
  expect_valid(r.mesh);
}

TEST(Smooth, FixedVertexNeverMoves) {
  const double shift[3] = {0.3, 0.2, -0.1};
  MeshResult r = test::octahedron_star(shift);
  r.input_vertex.push_back(6);
  improve_detail::Context ctx = improve_detail::make_context(r);
  ASSERT_EQ(ctx.freedom[6], Freedom::Fixed);
  const std::vector<double> coords = r.mesh.coords;
  std::vector<TetId> changed;
  for (VertexId v = 0; v < 7; ++v) EXPECT_FALSE(improve_detail::smooth_vertex(ctx, v, changed));
  EXPECT_EQ(r.mesh.coords, coords);
  EXPECT_TRUE(changed.empty());
  // A vertex on two subsegments that are not collinear is Fixed too.
  MeshResult k = test::octahedron_star(shift);
  k.segments = {0, 6, 2, 6};
  improve_detail::Context kc = improve_detail::make_context(k);
  EXPECT_EQ(kc.freedom[6], Freedom::Fixed);
  EXPECT_FALSE(improve_detail::smooth_vertex(kc, 6, changed));
}

TEST(Smooth, RandomStarsNeverGetWorse) {
  // Random positions of the centre, some of them near the hull: the worst angle never drops
  // and no tet inverts.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.55, 0.55);
  int moved = 0;
  for (int i = 0; i < 200; ++i) {
    const double shift[3] = {u(rng), u(rng), u(rng)};
    if (std::abs(shift[0]) + std::abs(shift[1]) + std::abs(shift[2]) >= 0.98) continue;
    MeshResult r = test::octahedron_star(shift);
    improve_detail::Context ctx = improve_detail::make_context(r);
    const double before = test::worst_angle(r.mesh);
    std::vector<TetId> changed;
    const bool ok = improve_detail::smooth_vertex(ctx, 6, changed);
    moved += ok;
    const double after = test::worst_angle(r.mesh);
    if (ok) {
      EXPECT_GT(after, before);
      EXPECT_GT(after, kOctahedronBest - 0.5);
    } else {
      EXPECT_EQ(after, before);
    }
    expect_valid(r.mesh);
  }
  EXPECT_GT(moved, 100);
}

struct SmoothOutcome {
  double worst_before = 0, worst_after = 0;
  std::size_t below10_before = 0, below10_after = 0, moved = 0, tried = 0;
  double seconds = 0;
};

/// Smooth every vertex of the tets below 15 degrees, twice over, and check the result.
SmoothOutcome smooth_bad_tets(const std::string& rel, double q) {
  SmoothOutcome o;
  Plc plc;
  MeshResult r;
  std::string problems;
  if (!test::refined_input(rel, q, plc, r, problems)) return o;
  o.worst_before = test::worst_angle(r.mesh);
  o.below10_before = test::count_below(r.mesh, 10);
  improve_detail::Context ctx = improve_detail::make_context(r);
  std::vector<TetId> changed;
  const auto t0 = std::chrono::steady_clock::now();
  for (int round = 0; round < 2; ++round) {
    for (VertexId v : test::vertices_of_bad_tets(r.mesh, 15)) {
      ++o.tried;
      o.moved += improve_detail::smooth_vertex(ctx, v, changed);
    }
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  o.worst_after = test::worst_angle(r.mesh);
  o.below10_after = test::count_below(r.mesh, 10);
  test::expect_no_new_problems(r, plc, problems, rel);
  EXPECT_GE(o.worst_after, o.worst_before) << rel;
  std::printf(
      "%s q%.3f: %zu tets, worst %.4g -> %.4g deg, below 10: %zu -> %zu, moved %zu of %zu "
      "(%.3f s)\n",
      rel.c_str(), q, r.mesh.num_live_tets(), o.worst_before, o.worst_after, o.below10_before,
      o.below10_after, o.moved, o.tried, o.seconds);
  return o;
}

TEST(Smooth, RefinedMeshesStayConforming) {
  for (const char* rel : {"tetgen-tests/tetgen/example.poly", "tetgen-tests/cgal/step.off",
                          "multi-region-gmsh/multi_solid.stl"}) {
    if (!std::filesystem::exists(test::shared_data(rel))) {
      std::printf("%s absent, skipped\n", rel);
      continue;
    }
    const SmoothOutcome o = smooth_bad_tets(rel, 1.414);
    // step.off's bad tets may have input vertices only; the others have Steiner points there
    const bool movable = o.below10_before > 0 && std::string(rel) != "tetgen-tests/cgal/step.off";
    EXPECT_TRUE(!movable || o.moved > 0) << rel;
  }
}

TEST(Smooth, RefinedBoxesKeepAxisCoordinatesExactly) {
  // Two boxes sharing the wall x = 1 (two regions, an interface facet), refined with a volume
  // bound so that there are Steiner points of every kind. After smoothing and perturbing every
  // vertex of the tets below 25 degrees: facet vertices keep their facet's coordinate and
  // segment vertices their two edge coordinates bit for bit, input vertices do not move, and
  // the checker (surface faces, markers, interface, facet coverage, region volumes) passes.
  Plc plc;
  const double lo0[3] = {0, 0, 0}, hi0[3] = {1, 0.8, 0.6}, lo1[3] = {1, 0, 0},
               hi1[3] = {2.1, 0.8, 0.6};
  test::add_box(plc, lo0, hi0, 1);
  test::add_box(plc, lo1, hi1, 7);
  MeshResult r = mesh(plc);
  RefineOptions ro;
  ro.radius_edge_bound = 1.414;
  ro.max_volume = 0.002;
  refine(r, ro);
  const std::string before = test::conformity_problems(r, plc);
  EXPECT_EQ(before, "");
  const std::vector<double> coords = r.mesh.coords;
  improve_detail::Context ctx = improve_detail::make_context(r, 5);
  std::size_t counts[4] = {0, 0, 0, 0};
  for (VertexId v = 0; v < r.mesh.num_vertices(); ++v) ++counts[int(ctx.freedom[v])];
  EXPECT_GT(counts[int(Freedom::Facet)], 10u);
  EXPECT_GT(counts[int(Freedom::Segment)], 4u);
  const double worst = test::worst_angle(r.mesh);
  std::vector<TetId> changed;
  std::size_t moved = 0;
  for (int round = 0; round < 2; ++round)
    for (VertexId v : test::vertices_of_bad_tets(r.mesh, 25)) {
      moved += improve_detail::smooth_vertex(ctx, v, changed);
      moved += improve_detail::perturb_vertex(ctx, v, changed);
    }
  EXPECT_GT(moved, 10u);
  std::size_t facet_moved = 0, segment_moved = 0;
  for (VertexId v = 0; v < r.mesh.num_vertices(); ++v) {
    const double* p = r.mesh.point(v);
    const double* q = &coords[3 * v];
    const bool same = p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
    switch (ctx.freedom[v]) {
      case Freedom::Fixed:
        EXPECT_TRUE(same) << v;
        break;
      case Freedom::Free:
        break;
      case Freedom::Facet:
      case Freedom::Segment:
        for (int k = 0; k < 3; ++k) {
          // the facet's normal axis, or the two axes across the segment
          const bool constant =
              ctx.freedom[v] == Freedom::Facet ? ctx.axis[v][k] != 0 : ctx.axis[v][k] == 0;
          EXPECT_TRUE(!constant || p[k] == q[k])
              << v << " axis " << k << ": " << q[k] << " -> " << p[k];
        }
        (ctx.freedom[v] == Freedom::Facet ? facet_moved : segment_moved) += !same;
        break;
    }
  }
  EXPECT_GT(facet_moved, 0u);
  EXPECT_GT(segment_moved, 0u);
  EXPECT_GE(test::worst_angle(r.mesh), worst);
  test::expect_no_new_problems(r, plc, before, "two boxes");
}

}  // namespace
}  // namespace delmesh
