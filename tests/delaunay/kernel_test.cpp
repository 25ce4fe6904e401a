#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "delaunay/filters.hpp"
#include "delaunay/hilbert_sort.hpp"
#include "delmesh/delaunay/delaunay.hpp"
#include "delmesh/geom/predicates.hpp"
#include "delmesh/mesh/check.hpp"

namespace delmesh {
namespace {

using Tet = std::array<VertexId, 4>;

std::vector<double> uniform_points(std::size_t n, std::uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> xyz(3 * n);
  for (double& v : xyz) v = u(rng);
  return xyz;
}

/// The real tets as sorted vertex quadruples, sorted: equal for equal triangulations (unlike
/// canonical_tets, also after renumbering vertices).
std::vector<Tet> vertex_sets(const TetMesh& m) {
  std::vector<Tet> tets;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t) || m.is_ghost(t)) continue;
    Tet q = {m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2), m.vertex(t, 3)};
    std::sort(q.begin(), q.end());
    tets.push_back(q);
  }
  std::sort(tets.begin(), tets.end());
  return tets;
}

double real_volume(const TetMesh& m) {
  double vol = 0;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t) || m.is_ghost(t)) continue;
    const double* a = m.point(m.vertex(t, 0));
    const double* b = m.point(m.vertex(t, 1));
    const double* c = m.point(m.vertex(t, 2));
    const double* d = m.point(m.vertex(t, 3));
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    vol += (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
            u[2] * (v[0] * w[1] - v[1] * w[0])) /
           6.0;
  }
  return vol;
}

/// The full validity check of the library plus the point-set checks.
void expect_valid(const DelaunayResult& r) {
  const CheckResult c = check(r.mesh, CheckLevel::Delaunay);
  EXPECT_TRUE(c.ok()) << c.message();
  const CheckResult p = check_point_set_triangulation(r.mesh, r.duplicate_of);
  EXPECT_TRUE(p.ok()) << p.message();
  EXPECT_EQ(r.stats.num_real_tets + r.stats.num_ghost_tets, r.mesh.num_live_tets());
}

TEST(DelaunayKernel, SingleTetAndInteriorPoint) {
  const std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.2, 0.2, 0.2};
  const DelaunayResult r = delaunay(xyz);
  expect_valid(r);
  EXPECT_EQ(r.stats.num_real_tets, 4u);
  EXPECT_EQ(r.stats.num_ghost_tets, 4u);
  EXPECT_EQ(r.mesh.num_vertices(), 5u);
  EXPECT_NEAR(real_volume(r.mesh), 1.0 / 6.0, 1e-15);
  for (VertexId v = 0; v < 5; ++v) EXPECT_EQ(r.duplicate_of[v], v);
}

TEST(DelaunayKernel, FivePointsOutsideHull) {
  // The fifth point sees two hull faces: ghosts in conflict.
  const std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
  const DelaunayResult r = delaunay(xyz);
  expect_valid(r);
  EXPECT_EQ(r.stats.num_real_tets + r.stats.num_ghost_tets, r.mesh.num_live_tets());
}

TEST(DelaunayKernel, CubeCornersCospherical) {
  std::vector<double> xyz;
  for (int i = 0; i < 8; ++i)
    xyz.insert(xyz.end(), {double(i & 1), double(i >> 1 & 1), double(i >> 2)});
  const DelaunayResult r = delaunay(xyz);
  expect_valid(r);
  EXPECT_NEAR(real_volume(r.mesh), 1.0, 1e-14);
  EXPECT_GE(r.stats.num_real_tets, 5u);
  EXPECT_LE(r.stats.num_real_tets, 6u);
  EXPECT_EQ(r.stats.num_ghost_tets, 12u);  // 6 square faces, 2 triangles each
}

TEST(DelaunayKernel, CoplanarPointOnHullFace) {
  // Points in the plane of hull faces exercise the coplanar ghost rule.
  const std::vector<double> xyz = {0, 0, 0, 2,   0, 0, 0,  2,  0, 0, 0, 2, 1, 1, 0,
                                   3, 3, 0, 0.5, 0, 0, -1, -1, 0, 1, 0, 1, 4, 0, 0};
  const DelaunayResult r = delaunay(xyz);
  expect_valid(r);
}

TEST(DelaunayKernel, Grid) {
  // Massively cospherical (every unit cube) and coplanar (every hull face) input.
  std::vector<double> xyz;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 7; ++j)
      for (int k = 0; k < 6; ++k) xyz.insert(xyz.end(), {double(i), double(j), double(k)});
  const DelaunayResult r = delaunay(xyz);
  expect_valid(r);
  EXPECT_NEAR(real_volume(r.mesh), 7.0 * 6.0 * 5.0, 1e-9);
}

TEST(DelaunayKernel, PointsOnSphere) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  std::vector<double> xyz;
  for (int i = 0; i < 2000; ++i) {
    const double v[3] = {g(rng), g(rng), g(rng)};
    const double s = 1.0 / std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    xyz.insert(xyz.end(), {v[0] * s, v[1] * s, v[2] * s});
  }
  const DelaunayResult r = delaunay(xyz);
  expect_valid(r);
}

TEST(DelaunayKernel, HugeCavity) {
  // Points near a sphere, then its centre, inserted last (no sort): the centre is inside every
  // circumsphere, so its cavity is the whole mesh and the retriangulation takes the hash path.
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g;
  std::vector<double> xyz;
  for (int i = 0; i < 1000; ++i) {
    const double v[3] = {g(rng), g(rng), g(rng)};
    const double s = 1.0 / std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    xyz.insert(xyz.end(), {v[0] * s, v[1] * s, v[2] * s});
  }
  xyz.insert(xyz.end(), {0.0, 0.0, 0.0});
  DelaunayOptions o;
  o.spatial_sort = false;
  const DelaunayResult r = delaunay(xyz, o);
  expect_valid(r);
  EXPECT_EQ(r.stats.num_real_tets, r.stats.num_ghost_tets);  // one tet per hull face
  EXPECT_EQ(vertex_sets(r.mesh), vertex_sets(delaunay(xyz).mesh));
}

class DelaunayRandom : public ::testing::TestWithParam<std::size_t> {};

TEST_P(DelaunayRandom, Uniform) {
  const std::size_t n = GetParam();
  const std::vector<double> xyz = uniform_points(n, 1234 + static_cast<std::uint32_t>(n));
  const DelaunayResult r = delaunay(xyz);
  expect_valid(r);
  EXPECT_EQ(r.stats.num_duplicates, 0u);
  // Every tet slot is used: the kernel reuses all cavity slots.
  EXPECT_TRUE(r.mesh.free_tets.empty());
  // Footprint: well under 50 bytes per tet (accounted capacities).
  if (n >= 10000) {
    EXPECT_LT(double(r.stats.peak_bytes) / double(r.stats.num_real_tets), 50.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, DelaunayRandom, ::testing::Values(10, 100, 1000, 10000, 100000));

TEST(DelaunayKernel, GrowsBeyondTheReservation) {
  const std::vector<double> xyz = uniform_points(20000, 4);
  DelaunayOptions o;
  const DelaunayResult a = delaunay(xyz, o);
  o.reserve_tets_per_point = 0.5;  // forces several growth steps
  const DelaunayResult b = delaunay(xyz, o);
  expect_valid(b);
  EXPECT_EQ(a.mesh.tet_vertices, b.mesh.tet_vertices);
  EXPECT_EQ(a.mesh.tet_adjacent, b.mesh.tet_adjacent);
}

TEST(DelaunayKernel, ClusteredGaussian) {
  std::mt19937_64 rng(99);
  std::normal_distribution<double> g(0.0, 0.01);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> xyz;
  for (int c = 0; c < 10; ++c) {
    const double centre[3] = {u(rng), u(rng), u(rng)};
    for (int i = 0; i < 2000; ++i)
      xyz.insert(xyz.end(), {centre[0] + g(rng), centre[1] + g(rng), centre[2] + g(rng)});
  }
  const DelaunayResult r = delaunay(xyz);
  expect_valid(r);
}

TEST(DelaunayKernel, DuplicatesAreReportedOnceAndSkipped) {
  std::vector<double> xyz = uniform_points(500, 5);
  const std::vector<double> base = xyz;
  // Copies of points 3, 10 (twice) and 499, plus a -0.0/+0.0 pair.
  const std::vector<VertexId> copied = {10, 3, 499, 10};
  for (VertexId c : copied) xyz.insert(xyz.end(), {base[3 * c], base[3 * c + 1], base[3 * c + 2]});
  xyz.insert(xyz.end(), {0.0, 0.5, 0.5});
  xyz.insert(xyz.end(), {-0.0, 0.5, 0.5});
  const std::size_t n = xyz.size() / 3;
  const DelaunayResult r = delaunay(xyz);
  expect_valid(r);
  EXPECT_EQ(r.stats.num_duplicates, 5u);
  for (std::size_t i = 0; i < copied.size(); ++i) EXPECT_EQ(r.duplicate_of[500 + i], copied[i]);
  EXPECT_EQ(r.duplicate_of[n - 1], n - 2);
  EXPECT_EQ(r.duplicate_of[n - 2], n - 2);
  for (VertexId i = 0; i < 500; ++i) EXPECT_EQ(r.duplicate_of[i], i);
  for (std::size_t i = 500; i < n - 2; ++i) EXPECT_EQ(r.mesh.vertex_tet[i], kNone);
  EXPECT_EQ(r.mesh.num_vertices(), n);
  // Same triangulation as without the copies (plus the extra point).
  std::vector<double> distinct = base;
  distinct.insert(distinct.end(), {0.0, 0.5, 0.5});
  const DelaunayResult d = delaunay(distinct);
  std::vector<Tet> expect = vertex_sets(d.mesh);
  for (Tet& t : expect)
    for (VertexId& v : t)
      if (v == 500) v = static_cast<VertexId>(n - 2);
  for (Tet& t : expect) std::sort(t.begin(), t.end());
  std::sort(expect.begin(), expect.end());
  EXPECT_EQ(vertex_sets(r.mesh), expect);
}

TEST(DelaunayKernel, DegenerateInputThrows) {
  const std::vector<double> three = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  EXPECT_THROW(delaunay(three), DegenerateInputError);
  const std::vector<double> none;
  EXPECT_THROW(delaunay(none), DegenerateInputError);
  // Many points, but only three distinct.
  std::vector<double> copies;
  for (int i = 0; i < 30; ++i) copies.insert(copies.end(), three.begin(), three.end());
  EXPECT_THROW(delaunay(copies), DegenerateInputError);
  std::vector<double> collinear, coplanar;
  for (int i = 0; i < 50; ++i) {
    collinear.insert(collinear.end(), {0.1 * i, 0.2 * i, 0.3 * i});
    coplanar.insert(coplanar.end(), {double(i % 7), double(i / 7), 1.0});
  }
  EXPECT_THROW(delaunay(collinear), DegenerateInputError);
  EXPECT_THROW(delaunay(coplanar), DegenerateInputError);
  // A single point off the plane makes it valid.
  coplanar.insert(coplanar.end(), {3.0, 3.0, 2.0});
  expect_valid(delaunay(coplanar));
}

TEST(DelaunayKernel, InvalidInputThrows) {
  std::vector<double> xyz = uniform_points(10, 1);
  xyz.push_back(0.5);
  EXPECT_THROW(delaunay(xyz), InvalidInputError);
  xyz.pop_back();
  xyz[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(delaunay(xyz), InvalidInputError);
  xyz[7] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(delaunay(xyz), InvalidInputError);
  xyz[7] = 1e300;  // finite, but beyond the predicates' exact range
  EXPECT_THROW(delaunay(xyz), InvalidInputError);
  xyz[7] = 1e-300;
  EXPECT_THROW(delaunay(xyz), InvalidInputError);
  xyz[7] = 0.0;
  expect_valid(delaunay(xyz));
}

TEST(DelaunayKernel, SeedDeterminismAndUniqueness) {
  const std::vector<double> xyz = uniform_points(3000, 77);
  DelaunayOptions o;
  const DelaunayResult a = delaunay(xyz, o);
  const DelaunayResult b = delaunay(xyz, o);
  EXPECT_EQ(a.mesh.tet_vertices, b.mesh.tet_vertices);
  EXPECT_EQ(a.mesh.tet_adjacent, b.mesh.tet_adjacent);
  EXPECT_EQ(a.mesh.vertex_tet, b.mesh.vertex_tet);
  // Another seed or no sort: other numbering, same (unique, SoS) triangulation.
  o.seed = 42;
  const DelaunayResult c = delaunay(xyz, o);
  EXPECT_NE(a.mesh.tet_vertices, c.mesh.tet_vertices);
  EXPECT_EQ(vertex_sets(a.mesh), vertex_sets(c.mesh));
  o.spatial_sort = false;
  const DelaunayResult d = delaunay(xyz, o);
  expect_valid(d);
  EXPECT_EQ(vertex_sets(a.mesh), vertex_sets(d.mesh));
}

TEST(DelaunayKernel, GridUniqueAcrossOrders) {
  // Ties everywhere: the SoS result must not depend on the insertion order.
  std::vector<double> xyz;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) xyz.insert(xyz.end(), {double(i), double(j), double(k)});
  DelaunayOptions o;
  const DelaunayResult a = delaunay(xyz, o);
  o.seed = 3;
  const DelaunayResult b = delaunay(xyz, o);
  o.spatial_sort = false;
  const DelaunayResult c = delaunay(xyz, o);
  expect_valid(a);
  expect_valid(c);
  EXPECT_EQ(vertex_sets(a.mesh), vertex_sets(b.mesh));
  EXPECT_EQ(vertex_sets(a.mesh), vertex_sets(c.mesh));
}

TEST(DelaunayKernel, ScaleInvariance) {
  const std::vector<double> base = uniform_points(2000, 31);
  const std::vector<Tet> expect = vertex_sets(delaunay(base).mesh);
  for (double s : {0x1p-40, 0x1p-20, 0x1p20, 0x1p60}) {
    std::vector<double> xyz = base;
    for (double& v : xyz) v *= s;  // powers of two: exact, same combinatorics
    const DelaunayResult r = delaunay(xyz);
    expect_valid(r);
    EXPECT_EQ(vertex_sets(r.mesh), expect) << "scale " << s;
  }
}

TEST(DelaunayKernel, ProgressIsReported) {
  const std::vector<double> xyz = uniform_points(200000 / 2, 8);
  DelaunayOptions o;
  std::size_t calls = 0, last = 0;
  o.progress = [&](std::size_t done, std::size_t total) {
    ++calls;
    EXPECT_LE(done, total);
    EXPECT_GE(done, last);
    last = done;
  };
  const DelaunayResult r = delaunay(xyz, o);
  EXPECT_GE(calls, 2u);
  EXPECT_EQ(last, xyz.size() / 3);
}

TEST(HilbertSort, CurveIsABijectionWithUnitSteps) {
  for (int bits = 1; bits <= 4; ++bits) {
    const std::uint32_t side = 1u << bits;
    std::vector<std::array<std::uint32_t, 3>> cell(std::size_t{side} * side * side, {~0u, 0, 0});
    for (std::uint32_t x = 0; x < side; ++x)
      for (std::uint32_t y = 0; y < side; ++y)
        for (std::uint32_t z = 0; z < side; ++z) {
          const std::uint64_t h = hilbert_index_3d(x, y, z, bits);
          ASSERT_LT(h, cell.size());
          ASSERT_EQ(cell[h][0], ~0u) << "index used twice";
          cell[h] = {x, y, z};
        }
    for (std::size_t h = 1; h < cell.size(); ++h) {
      int dist = 0;
      for (int k = 0; k < 3; ++k) dist += std::abs(int(cell[h][k]) - int(cell[h - 1][k]));
      EXPECT_EQ(dist, 1) << "bits " << bits << " step " << h;
    }
  }
}

TEST(HilbertSort, OrderIsAPermutationOfDistinctPoints) {
  std::vector<double> xyz = uniform_points(5000, 2);
  xyz.insert(xyz.end(), xyz.begin(), xyz.begin() + 300);  // 100 copies
  const SpatialOrder so = brio_hilbert_order(xyz, 1);
  EXPECT_EQ(so.num_duplicates, 100u);
  std::vector<VertexId> sorted = so.order;
  std::sort(sorted.begin(), sorted.end());
  ASSERT_EQ(sorted.size(), 5000u);
  for (VertexId i = 0; i < 5000; ++i) EXPECT_EQ(sorted[i], i);
}

/// The kernel's inline filters never disagree with the exact predicates when they decide.
TEST(DelaunayFilters, AgreeWithExactPredicates) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::size_t decided = 0;
  const detail::StaticBounds box = detail::static_bounds(2, 2, 2);
  for (int trial = 0; trial < 200000; ++trial) {
    double q[5][3];
    for (auto& p : q)
      for (double& c : p) c = u(rng);
    if (trial % 2 == 1) {
      // Near-degenerate: the last point close to the plane / sphere of the others, rounded.
      const double t = u(rng), s = u(rng);
      for (int k = 0; k < 3; ++k)
        q[3][k] = q[0][k] + t * (q[1][k] - q[0][k]) + s * (q[2][k] - q[0][k]);
      if (trial % 4 == 3) {
        for (int k = 0; k < 3; ++k) q[4][k] = q[0][k] + t * (q[3][k] - q[0][k]);
      }
    }
    if (trial % 8 >= 4) {
      // A tight cluster inside the box: the static bound (for the box) cannot decide, the
      // local stage (this test's differences) must.
      const double c[3] = {0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)};
      for (auto& p : q)
        for (int k = 0; k < 3; ++k) p[k] = c[k] + 1e-4 * p[k];
    }
    double d[4][3];
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) d[i][k] = q[i][k] - q[4][k];
    for (const detail::StaticBounds& bounds : {detail::StaticBounds{}, box}) {
      const int so = detail::orient3d_filter(d[0], d[1], d[2], bounds.orient3d);
      if (so != 0) {
        ++decided;
        ASSERT_EQ(so, to_int(geom::orient3d(q[0], q[1], q[2], q[4])));
      }
      // Same polynomial as geom::insphere (> 0 inside for positively oriented abcd).
      const int si = detail::insphere_filter(d[0], d[1], d[2], d[3], bounds.insphere);
      if (si != 0) {
        ASSERT_EQ(si, to_int(geom::insphere(q[0], q[1], q[2], q[3], q[4]))) << trial;
      }
      // The vector form on 4-double rows (a fourth value that must not matter) agrees.
      double rows[4][4];
      for (int i = 0; i < 4; ++i) {
        for (int k = 0; k < 3; ++k) rows[i][k] = q[i][k];
        rows[i][3] = i % 2 ? std::nan("") : 1e300;
      }
      ASSERT_EQ(si, detail::insphere_filter_rows(rows[0], rows[1], rows[2], rows[3], q[4],
                                                 bounds.insphere))
          << trial;
    }
  }
  EXPECT_GT(decided, 200000u);
}

}  // namespace
}  // namespace delmesh
