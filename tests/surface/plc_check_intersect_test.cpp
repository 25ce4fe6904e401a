// Tests of the triangle-pair intersection search of check_plc (surface/plc_check_intersect.hpp):
// the cheap rejections in front of the exact test never change its answer, and the pair search
// finds every pair of overlapping boxes once, on inputs built to be hard for both (coplanar fans
// in tilted planes, shared vertices and edges, nearly touching and crossing triangles).

#include "surface/plc_check_intersect.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace pcd = delmesh::plc_check_detail;

namespace {

/// Points of a jittered 2D grid (n x n, integer coordinates plus small multiples of 1/8, so many
/// triples are collinear and many triangles share edges) mapped into the plane spanned by u and
/// v (exactly, for integer-valued u and v); plus `extra` points off the plane by +-1/4.
std::vector<double> plane_points(int n, std::array<double, 3> u, std::array<double, 3> v, int extra,
                                 std::mt19937& rng) {
  std::vector<double> pts;
  std::uniform_int_distribution<int> jitter(-2, 2);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double s = i + jitter(rng) / 8.0, t = j + jitter(rng) / 8.0;
      for (int k = 0; k < 3; ++k) pts.push_back(s * u[k] + t * v[k]);
    }
  std::uniform_real_distribution<double> where(0, n - 1);
  for (int e = 0; e < extra; ++e) {
    const double s = where(rng), t = where(rng), h = (e % 2 ? 0.25 : -0.25);
    const std::array<double, 3> nrm = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                                       u[0] * v[1] - u[1] * v[0]};
    for (int k = 0; k < 3; ++k) pts.push_back(s * u[k] + t * v[k] + h * nrm[k]);
  }
  return pts;
}

bool degenerate(const std::vector<double>& pts, const std::array<std::uint32_t, 3>& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const double* a = &pts[3 * t[0]];
  const double* b = &pts[3 * t[1]];
  const double* c = &pts[3 * t[2]];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  // Coordinates are multiples of 1/8 (or 1/32 off the plane) of small size: exact products.
  return u[1] * v[2] - u[2] * v[1] == 0 && u[2] * v[0] - u[0] * v[2] == 0 &&
         u[0] * v[1] - u[1] * v[0] == 0;
}

/// Random non-degenerate triangles over the points, biased to small ones sharing vertices.
std::vector<std::uint32_t> random_triangles(const std::vector<double>& pts, int n_grid,
                                            std::size_t count, std::mt19937& rng) {
  const std::uint32_t np = static_cast<std::uint32_t>(pts.size() / 3);
  std::uniform_int_distribution<std::uint32_t> any(0, np - 1);
  std::uniform_int_distribution<int> step(-2, 2);
  std::vector<std::uint32_t> tris;
  while (tris.size() < 3 * count) {
    std::array<std::uint32_t, 3> t;
    t[0] = any(rng);
    for (int k = 1; k < 3; ++k) {
      if (t[0] < std::uint32_t(n_grid * n_grid) && rng() % 4 != 0) {
        const int i = int(t[0]) / n_grid + step(rng), j = int(t[0]) % n_grid + step(rng);
        t[k] = std::uint32_t(std::clamp(i, 0, n_grid - 1) * n_grid + std::clamp(j, 0, n_grid - 1));
      } else {
        t[k] = any(rng);
      }
    }
    if (degenerate(pts, t)) continue;
    tris.insert(tris.end(), t.begin(), t.end());
  }
  return tris;
}

}  // namespace

TEST(PlcCheckIntersect, CheapRejectionsKeepTheExactAnswer) {
  std::mt19937 rng(12345);
  const std::array<std::array<double, 3>, 3> us = {{{1, 0, 0}, {1, 1, 0}, {2, 1, 3}}};
  const std::array<std::array<double, 3>, 3> vs = {{{0, 1, 0}, {0, 1, 1}, {-1, 3, 1}}};
  std::size_t pairs = 0, hits = 0;
  for (int plane = 0; plane < 3; ++plane) {
    const int n = 6;
    const std::vector<double> pts = plane_points(n, us[plane], vs[plane], 12, rng);
    const std::vector<std::uint32_t> tris = random_triangles(pts, n, 400, rng);
    for (std::size_t i = 0; 3 * i < tris.size(); ++i) {
      for (std::size_t j = i + 1; 3 * j < tris.size(); ++j) {
        const bool fast =
            pcd::triangles_intersect_improperly(pts.data(), &tris[3 * i], &tris[3 * j]);
        const bool exact =
            pcd::triangles_intersect_improperly_exact(pts.data(), &tris[3 * i], &tris[3 * j]);
        ASSERT_EQ(fast, exact) << "plane " << plane << " triangles " << i << " " << j;
        ++pairs;
        hits += exact;
      }
    }
  }
  // Both answers occur often (the test would not notice a rejection that is always false).
  EXPECT_GT(hits, pairs / 20);
  EXPECT_LT(hits, pairs - pairs / 20);
}

TEST(PlcCheckIntersect, PairSearchFindsEveryOverlappingPairOnce) {
  std::mt19937 rng(777);
  const int n = 9;
  const std::vector<double> pts = plane_points(n, {1, 1, 0}, {0, 1, 1}, 40, rng);
  const std::vector<std::uint32_t> tris = random_triangles(pts, n, 700, rng);
  const std::size_t nt = tris.size() / 3;
  std::vector<std::uint32_t> group(nt);
  for (std::size_t t = 0; t < nt; ++t)
    group[t] = static_cast<std::uint32_t>(t / 3);  // some pairs skipped
  // Brute force: box overlap, different groups, exact test.
  auto box = [&](std::size_t t, int k, bool hi) {
    double m = pts[3 * tris[3 * t] + k];
    for (int c = 1; c < 3; ++c) {
      const double x = pts[3 * tris[3 * t + c] + k];
      m = hi ? std::max(m, x) : std::min(m, x);
    }
    return m;
  };
  std::size_t overlapping = 0;
  std::set<std::pair<std::uint32_t, std::uint32_t>> expected;
  for (std::size_t i = 0; i < nt; ++i) {
    for (std::size_t j = i + 1; j < nt; ++j) {
      if (group[i] == group[j]) continue;
      bool ov = true;
      for (int k = 0; k < 3; ++k)
        ov = ov && !(box(i, k, true) < box(j, k, false) || box(j, k, true) < box(i, k, false));
      if (!ov) continue;
      ++overlapping;
      if (pcd::triangles_intersect_improperly_exact(pts.data(), &tris[3 * i], &tris[3 * j]))
        expected.insert({std::uint32_t(i), std::uint32_t(j)});
    }
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> found;
  const std::size_t tested = pcd::find_intersecting_triangles(
      pts.data(), tris, group, [&](std::uint32_t i, std::uint32_t j) {
        found.push_back({i, j});
      });
  EXPECT_EQ(tested, overlapping);
  const std::set<std::pair<std::uint32_t, std::uint32_t>> got(found.begin(), found.end());
  EXPECT_EQ(got.size(), found.size()) << "a pair reported twice";
  for (const auto& [i, j] : found) EXPECT_LT(i, j);
  EXPECT_EQ(got, expected);
  EXPECT_GT(expected.size(), 100u);
}
