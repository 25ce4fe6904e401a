// Edge removal and multi-face removal on random rings around an edge: the operation either
// leaves the mesh untouched or replaces it by a valid mesh with the same boundary, markers and
// volume and a better worst angle; edge removal's choice is checked against every
// triangulation of the ring polygon (brute force), multi-face removal against the full set.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "delmesh/geom/predicates.hpp"
#include "delmesh/mesh/check.hpp"
#include "improve/improve_detail.hpp"
#include "improve/improve_test_util.hpp"
#include "improve/topology.hpp"

namespace delmesh {
namespace {

using improve_detail::Context;
using improve_detail::min_dihedral;

using test::context_of;

/// Points 0 = a above, 1 = b below the origin, then a ring of n points around the z axis
/// (angles sorted with gaps below 150 degrees, radius and height jittered).
std::vector<std::array<double, 3>> random_ring(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u01(0, 1);
  for (;;) {
    std::vector<double> angle(n);
    for (double& x : angle) x = 2 * std::numbers::pi * u01(rng);
    std::sort(angle.begin(), angle.end());
    bool ok = true;
    for (int i = 0; i < n; ++i) {
      const double gap =
          i + 1 < n ? angle[i + 1] - angle[i] : angle[0] + 2 * std::numbers::pi - angle[i];
      ok = ok && gap < 150 * std::numbers::pi / 180 && gap > 0.05;
    }
    if (!ok) continue;
    std::vector<std::array<double, 3>> p = {
        {0.1 * (u01(rng) - 0.5), 0.1 * (u01(rng) - 0.5), 0.2 + 1.5 * u01(rng)},
        {0.1 * (u01(rng) - 0.5), 0.1 * (u01(rng) - 0.5), -0.2 - 1.5 * u01(rng)}};
    for (int i = 0; i < n; ++i) {
      const double r = 0.7 + 0.6 * u01(rng);
      p.push_back({r * std::cos(angle[i]), r * std::sin(angle[i]), 0.3 * (u01(rng) - 0.5)});
    }
    return p;
  }
}

/// Every tet of `tets` has the same orientation sign (so hand_mesh builds a proper complex).
bool consistently_oriented(const std::vector<std::array<double, 3>>& p,
                           const std::vector<std::array<VertexId, 4>>& tets) {
  int sign = 0;
  for (const auto& t : tets) {
    const Sign s = geom::orient3d(p[t[0]].data(), p[t[1]].data(), p[t[2]].data(), p[t[3]].data());
    if (s == Sign::Zero) return false;
    const int v = s == Sign::Positive ? 1 : -1;
    if (sign != 0 && v != sign) return false;
    sign = v;
  }
  return true;
}

/// The best worst angle over all triangulations of the ring polygon 2..n+1 joined to a and b
/// (orientations from the ring's sense), by enumerating them.
double brute_force_best(const std::vector<std::array<double, 3>>& p, bool ring_positive, int n) {
  std::function<double(int, int)> best = [&](int i, int k) -> double {
    if (k - i < 2) return 180;
    double b = 0;
    for (int j = i + 1; j < k; ++j) {
      const double* pi = p[2 + i].data();
      const double* pj = p[2 + j].data();
      const double* pk = p[2 + k].data();
      // With orient3d(a, b, p_i, p_i+1) > 0, (p_j, p_i, p_k, a) and (p_i, p_j, p_k, b) are the
      // positive orders; with the other sense, their mirror images.
      const double q = ring_positive ? std::min(min_dihedral(pj, pi, pk, p[0].data()),
                                                min_dihedral(pi, pj, pk, p[1].data()))
                                     : std::min(min_dihedral(pi, pj, pk, p[0].data()),
                                                min_dihedral(pj, pi, pk, p[1].data()));
      b = std::max(b, std::min({q, best(i, j), best(j, k)}));
    }
    return b;
  };
  return best(0, n - 1);
}

TEST(EdgeRemoval, RandomRingsMatchTheBestTriangulation) {
  std::mt19937 rng(7);
  std::array<int, 11> accepted{}, tried{};
  for (int n = 3; n <= 8; ++n) {
    for (int trial = 0; trial < 150; ++trial) {
      const auto p = random_ring(rng, n);
      std::vector<std::array<VertexId, 4>> tets;
      for (int i = 0; i < n; ++i)
        tets.push_back({0, 1, VertexId(2 + i), VertexId(2 + (i + 1) % n)});
      if (!consistently_oriented(p, tets)) continue;
      const bool positive =
          geom::orient3d(p[0].data(), p[1].data(), p[2].data(), p[3].data()) == Sign::Positive;
      MeshResult r = test::hand_mesh(p, tets);
      ASSERT_TRUE(check(r.mesh, CheckLevel::Geometry).ok());
      const MeshResult before = r;
      const double old_worst = test::worst_angle(r.mesh);
      const double best = brute_force_best(p, positive, n);
      Context c = context_of(r);
      std::vector<TetId> changed;
      const bool ok = improve_detail::remove_edge(c, 0, 1, changed);
      ++tried[n];
      EXPECT_EQ(ok, best > old_worst) << "n " << n << " trial " << trial;
      if (!ok) {
        EXPECT_EQ(r.mesh.tet_vertices, before.mesh.tet_vertices);
        EXPECT_EQ(r.face_marker, before.face_marker);
        continue;
      }
      ++accepted[n];
      EXPECT_EQ(changed.size(), std::size_t(2 * (n - 2)));
      const CheckResult cr = check(r.mesh, CheckLevel::Geometry);
      ASSERT_TRUE(cr.ok()) << cr.message();
      EXPECT_EQ(test::boundary_faces(r), test::boundary_faces(before));
      EXPECT_NEAR(test::total_volume(r.mesh), test::total_volume(before.mesh), 1e-12);
      EXPECT_NEAR(test::worst_angle(r.mesh), best, 1e-9);
      TetId t;
      int ia, ib;
      EXPECT_FALSE(find_edge_tet(r.mesh, 0, 1, t, ia, ib));
    }
  }
  for (int n = 3; n <= 8; ++n) {
    EXPECT_GT(tried[n], 50) << n;
    EXPECT_GT(accepted[n], 0) << n;
  }
}

TEST(EdgeRemoval, RefusedForABoundaryEdgeASurfaceFaceOrTwoRegions) {
  std::mt19937 rng(11);
  int checked = 0;
  for (int trial = 0; trial < 200 && checked < 20; ++trial) {
    const int n = 5;
    const auto p = random_ring(rng, n);
    std::vector<std::array<VertexId, 4>> tets;
    for (int i = 0; i < n; ++i) tets.push_back({0, 1, VertexId(2 + i), VertexId(2 + (i + 1) % n)});
    if (!consistently_oriented(p, tets)) continue;
    {
      MeshResult r = test::hand_mesh(p, tets);
      Context c = context_of(r);
      std::vector<TetId> changed;
      if (!improve_detail::remove_edge(c, 0, 1, changed)) continue;  // only rings that would go
    }
    ++checked;
    std::vector<TetId> changed;
    // One ring face is a surface face.
    MeshResult s = test::hand_mesh(p, tets);
    test::mark_face(s, {0, 1, 4}, 9);
    Context cs = context_of(s);
    EXPECT_FALSE(improve_detail::remove_edge(cs, 0, 1, changed));
    // The ring is open: the edge lies on the boundary.
    auto open = tets;
    open.pop_back();
    MeshResult o = test::hand_mesh(p, open);
    Context co = context_of(o);
    EXPECT_FALSE(improve_detail::remove_edge(co, 0, 1, changed));
    // Two regions (interface markers removed, so the tags alone must refuse it).
    MeshResult g = test::hand_mesh(p, tets, {1, 1, 2, 2, 2});
    for (int& m : g.face_marker) m = kNoFaceMarker;
    Context cg = context_of(g);
    EXPECT_FALSE(improve_detail::remove_edge(cg, 0, 1, changed));
    // The ring is too long for the limit.
    MeshResult l = test::hand_mesh(p, tets);
    Context cl = context_of(l);
    EXPECT_FALSE(improve_detail::remove_edge_of(cl, 0, 0, 1, 3, 4, changed));
    EXPECT_TRUE(changed.empty());
  }
  EXPECT_EQ(checked, 20);
}

TEST(MultiFaceRemoval, RandomSandwichesAreReplacedByValidRings) {
  std::mt19937 rng(3);
  std::array<int, 11> accepted{}, full_better{};
  for (int m = 3; m <= 8; ++m) {
    for (int trial = 0; trial < 150; ++trial) {
      // The fan of the ring polygon from its first vertex, with the tets to a and to b.
      const auto p = random_ring(rng, m);
      std::vector<std::array<VertexId, 4>> tets, up, down;
      for (int i = 1; i + 1 < m; ++i) {
        up.push_back({VertexId(2), VertexId(2 + i), VertexId(3 + i), 0});
        down.push_back({VertexId(2), VertexId(2 + i), VertexId(3 + i), 1});
      }
      if (!consistently_oriented(p, up) || !consistently_oriented(p, down)) continue;
      tets = up;
      tets.insert(tets.end(), down.begin(), down.end());
      MeshResult r = test::hand_mesh(p, tets);
      if (!check(r.mesh, CheckLevel::Geometry).ok()) continue;
      // The ring around edge a-b, for the oracle: all 2(m-2) tets replaced.
      std::vector<std::array<VertexId, 4>> ring;
      for (int i = 0; i < m; ++i)
        ring.push_back({0, 1, VertexId(2 + i), VertexId(2 + (i + 1) % m)});
      if (!consistently_oriented(p, ring)) continue;
      const MeshResult full = test::hand_mesh(p, ring);
      const MeshResult before = r;
      const double old_worst = test::worst_angle(r.mesh);
      const bool full_wins = test::worst_angle(full.mesh) > old_worst;
      full_better[m] += full_wins;
      Context c = context_of(r);
      std::vector<TetId> changed;
      bool ok = false;
      for (TetId t = 0; t < r.mesh.num_tet_slots() && !ok; ++t)
        ok = improve_detail::multi_face_removal(c, t, changed);
      if (full_wins) {
        EXPECT_TRUE(ok) << "m " << m << " trial " << trial;
      }
      if (!ok) {
        EXPECT_EQ(r.mesh.tet_vertices, before.mesh.tet_vertices);
        continue;
      }
      ++accepted[m];
      const CheckResult cr = check(r.mesh, CheckLevel::Geometry);
      ASSERT_TRUE(cr.ok()) << cr.message();
      EXPECT_EQ(test::boundary_faces(r), test::boundary_faces(before));
      EXPECT_NEAR(test::total_volume(r.mesh), test::total_volume(before.mesh), 1e-12);
      EXPECT_GE(test::worst_angle(r.mesh), old_worst);
    }
  }
  for (int m = 3; m <= 8; ++m) {
    EXPECT_GT(full_better[m], 0) << m;
    EXPECT_GT(accepted[m], 0) << m;
  }
}

}  // namespace
}  // namespace delmesh
