/// The test oracle of DESIGN.md §6: the advancing front and the Bowyer–Watson kernel give the
/// same tetrahedra (as vertex sets) on the same points, for the convex hull and for cavities
/// made by removing regions, adding points and deleting points.

#include <gtest/gtest.h>

#include "delmesh/delaunay/delaunay.hpp"
#include "delmesh/front/delaunay_front.hpp"
#include "delmesh/front/regrid.hpp"
#include "delmesh/mesh/check.hpp"
#include "front/front_test_util.hpp"

namespace delmesh {
namespace {

using test::sorted_tets;

void expect_same_as_kernel(const std::vector<double>& xyz, const std::string& name) {
  SCOPED_TRACE(name);
  const DelaunayResult bw = delaunay(xyz);
  FrontStats stats;
  const DelaunayResult fr = delaunay_front(xyz, {}, {}, &stats);
  EXPECT_EQ(fr.duplicate_of, bw.duplicate_of);
  const auto a = sorted_tets(bw.mesh), b = sorted_tets(fr.mesh);
  EXPECT_EQ(test::tet_difference(a, b), 0u)
      << a.size() << " kernel tets, " << b.size() << " front tets";
  EXPECT_EQ(stats.tets, b.size());
  const CheckResult c = check(fr.mesh, CheckLevel::Delaunay);
  EXPECT_TRUE(c.ok()) << c.message();
  const CheckResult p = check_point_set_triangulation(fr.mesh, fr.duplicate_of);
  EXPECT_TRUE(p.ok()) << p.message();
}

TEST(FrontVsKernel, Lattices) {
  for (int n : {10, 12, 15})
    expect_same_as_kernel(test::lattice_points(n), "lattice " + std::to_string(n));
}

TEST(FrontVsKernel, Sphere) {
  // Every candidate lies on (within rounding of) every Delaunay sphere: no pruning, each face
  // compares all points exactly, so the front is quadratic here; keep n small.
  expect_same_as_kernel(test::sphere_points(400, 1), "sphere");
  expect_same_as_kernel(test::exact_sphere_points(325), "exact sphere r^2=325");
}

TEST(FrontVsKernel, Clusters) {
  expect_same_as_kernel(test::cluster_points(5000, 2), "clusters");
}

TEST(FrontVsKernel, Duplicates) {
  expect_same_as_kernel(test::duplicate_points(3000, 700, 3), "duplicates");
}

TEST(FrontVsKernel, TwoPlanes) {
  expect_same_as_kernel(test::two_plane_points(2000, 4), "two planes");
}

TEST(FrontVsKernel, Uniform) {
  for (std::uint64_t seed = 0; seed < 3; ++seed)
    expect_same_as_kernel(test::uniform_points(20000, 100 + seed),
                          "uniform " + std::to_string(seed));
}

// --- cavities that are not the hull ----------------------------------------------------------

TEST(FrontVsKernel, RandomSubRegionsRefill) {
  const auto xyz = test::uniform_points(4000, 31);
  DelaunayResult r = delaunay(xyz);
  TetMesh& m = r.mesh;
  const auto before = sorted_tets(m);
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const std::size_t size = 50 + 600 * seed;
    const auto region = test::random_region(m, size, 7 * seed + 1);
    regrid(m, region);
    ASSERT_EQ(test::tet_difference(sorted_tets(m), before), 0u) << "seed " << seed;
    const CheckResult c = check(m, CheckLevel::Delaunay);
    ASSERT_TRUE(c.ok()) << c.message();
  }
  const auto lattice = test::lattice_points(10);
  DelaunayResult rl = delaunay(lattice);
  const auto lbefore = sorted_tets(rl.mesh);
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const auto region = test::random_region(rl.mesh, 40 + 300 * seed, seed + 5);
    regrid(rl.mesh, region);
    ASSERT_EQ(test::tet_difference(sorted_tets(rl.mesh), lbefore), 0u) << "lattice seed " << seed;
  }
  EXPECT_TRUE(check(rl.mesh, CheckLevel::Delaunay).ok());
}

/// Real tets whose SoS circumsphere holds p (index id); empty if a ghost is in conflict too.
std::vector<TetId> conflict_cavity(const TetMesh& m, const double* p, VertexId id) {
  std::vector<TetId> cavity;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t) || m.is_ghost(t)) continue;
    const VertexId a = m.vertex(t, 0), b = m.vertex(t, 1), c = m.vertex(t, 2), d = m.vertex(t, 3);
    if (geom::insphere_sos(m.point(a), m.point(b), m.point(c), m.point(d), p, a, b, c, d, id) ==
        Sign::Positive)
      cavity.push_back(t);
  }
  return cavity;
}

TEST(FrontVsKernel, CavityOfAnAddedPoint) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(0.25, 0.75);
  for (const auto& base : {test::uniform_points(3000, 40), test::lattice_points(10)}) {
    std::vector<double> xyz = base;
    const double scale = xyz.size() == 3000 * 3 ? 1.0 : 9.0;
    DelaunayResult r = delaunay(xyz);
    for (int round = 0; round < 6; ++round) {
      double p[3] = {scale * u(rng), scale * u(rng), scale * u(rng)};
      if (round % 2 && scale > 1) p[0] = std::round(p[0]) + 0.5;  // on a lattice plane
      const auto id = static_cast<VertexId>(r.mesh.num_vertices());
      const auto cavity = conflict_cavity(r.mesh, p, id);
      ASSERT_FALSE(cavity.empty());
      const RegridResult g = regrid(r.mesh, cavity, std::span<const double>(p, 3));
      ASSERT_EQ(g.inserted, std::vector<VertexId>{id});
      xyz.insert(xyz.end(), p, p + 3);
      const DelaunayResult ref = delaunay(xyz);
      ASSERT_EQ(test::tet_difference(sorted_tets(r.mesh), sorted_tets(ref.mesh)), 0u)
          << "round " << round;
      const CheckResult c = check(r.mesh, CheckLevel::Delaunay);
      ASSERT_TRUE(c.ok()) << c.message();
    }
  }
}

TEST(FrontVsKernel, CavityOfSeveralAddedPoints) {
  const auto base = test::uniform_points(2000, 43);
  DelaunayResult r = delaunay(base);
  std::vector<double> xyz = base;
  std::vector<double> add = {0.4, 0.4, 0.4, 0.41, 0.43, 0.39, 0.6, 0.5, 0.45};
  std::vector<TetId> cavity;
  for (std::size_t i = 0; i < add.size() / 3; ++i) {
    const auto c = conflict_cavity(r.mesh, &add[3 * i], static_cast<VertexId>(2000 + i));
    cavity.insert(cavity.end(), c.begin(), c.end());
  }
  std::sort(cavity.begin(), cavity.end());
  cavity.erase(std::unique(cavity.begin(), cavity.end()), cavity.end());
  regrid(r.mesh, cavity, add);
  xyz.insert(xyz.end(), add.begin(), add.end());
  const DelaunayResult ref = delaunay(xyz);
  EXPECT_EQ(test::tet_difference(sorted_tets(r.mesh), sorted_tets(ref.mesh)), 0u);
  EXPECT_TRUE(check(r.mesh, CheckLevel::Delaunay).ok());
}

bool touches_ghost(const TetMesh& m, const std::vector<TetId>& star) {
  for (const TetId t : star)
    if (m.is_ghost(t)) return true;
  return false;
}

TEST(FrontVsKernel, StarOfADeletedPoint) {
  for (const auto& xyz : {test::uniform_points(2500, 50), test::lattice_points(9)}) {
    const std::size_t n = xyz.size() / 3;
    DelaunayResult r = delaunay(xyz);
    std::vector<char> deleted(n, 0);
    std::mt19937_64 rng(51);
    int done = 0;
    while (done < 8) {
      const auto v = static_cast<VertexId>(rng() % n);
      if (deleted[v]) continue;
      const auto star = vertex_star(r.mesh, v);
      if (star.empty() || touches_ghost(r.mesh, star)) continue;
      const VertexId rem[1] = {v};
      regrid(r.mesh, star, {}, rem);
      deleted[v] = 1;
      ++done;
      // The kernel on the remaining points, renumbered back to the original ids (the SoS order
      // of the survivors is unchanged by the renumbering).
      std::vector<double> rest;
      std::vector<VertexId> back;
      for (VertexId i = 0; i < n; ++i)
        if (!deleted[i]) {
          rest.insert(rest.end(), {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]});
          back.push_back(i);
        }
      const DelaunayResult ref = delaunay(rest);
      auto expect = sorted_tets(ref.mesh);
      for (auto& q : expect) {
        for (auto& x : q) x = back[x];
        std::sort(q.begin(), q.end());
      }
      std::sort(expect.begin(), expect.end());
      ASSERT_EQ(test::tet_difference(sorted_tets(r.mesh), expect), 0u) << "vertex " << v;
      const CheckResult c = check(r.mesh, CheckLevel::Delaunay);
      ASSERT_TRUE(c.ok()) << c.message();
    }
  }
}

}  // namespace
}  // namespace delmesh

namespace delmesh {
namespace {

TEST(GhostFront, RegionBoundaryAsTrianglesRefillsTheRegion) {
  const auto xyz = test::uniform_points(3000, 61);
  const DelaunayResult r = delaunay(xyz);
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    const auto region = test::random_region(r.mesh, 100 + 500 * seed, seed + 70);
    std::vector<char> in(r.mesh.num_tet_slots(), 0);
    for (const TetId t : region) in[t] = 1;
    // Boundary faces, oriented into the region, and the region's vertices.
    std::vector<VertexId> tris, verts;
    TetMesh expect_mesh;
    for (const TetId t : region) {
      for (int f = 0; f < 4; ++f) {
        verts.push_back(r.mesh.vertex(t, f));
        const FaceId A = r.mesh.adjacent(t, f);
        if (in[A >> 2]) continue;
        const auto& fv = kFaceVertex[A & 3];
        for (const int j : fv) tris.push_back(r.mesh.vertex(A >> 2, j));
      }
    }
    TetMesh m;
    for (VertexId v = 0; v < r.mesh.num_vertices(); ++v) m.add_vertex(r.mesh.point(v));
    const auto front = ghost_front(m, tris);
    advance_front(m, front, verts);
    std::vector<test::Quad> expect;
    for (const TetId t : region) {
      test::Quad q{r.mesh.vertex(t, 0), r.mesh.vertex(t, 1), r.mesh.vertex(t, 2),
                   r.mesh.vertex(t, 3)};
      std::sort(q.begin(), q.end());
      expect.push_back(q);
    }
    std::sort(expect.begin(), expect.end());
    EXPECT_EQ(sorted_tets(m), expect) << "seed " << seed;
    const CheckResult c = check(m, CheckLevel::Delaunay);
    EXPECT_TRUE(c.ok()) << c.message();
  }
}

}  // namespace
}  // namespace delmesh
