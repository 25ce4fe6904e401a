/// Long test (CTest label `long`): a million random points through the Delaunay kernel and the
/// full checker, which must stay usable at this size (DESIGN.md §12).

#include <gtest/gtest.h>

#include <chrono>
#include <random>
#include <vector>

#include "delmesh/delaunay/delaunay.hpp"
#include "delmesh/mesh/check.hpp"

namespace delmesh {
namespace {

TEST(DelaunayLong, MillionRandomPoints) {
  std::mt19937_64 rng(1000003);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> p(3 * 1000000);
  for (auto& x : p) x = u(rng);

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const DelaunayResult r = delaunay(p);
  const auto t1 = Clock::now();
  const CheckResult c = check(r.mesh, CheckLevel::Delaunay);
  const auto t2 = Clock::now();
  const CheckResult h = check_point_set_triangulation(r.mesh, r.duplicate_of);
  const auto t3 = Clock::now();
  EXPECT_TRUE(c.ok()) << c.message();
  EXPECT_TRUE(h.ok()) << h.message();
  EXPECT_EQ(r.stats.num_duplicates, 0u);
  EXPECT_GT(r.mesh.num_real_tets(), 6000000u);

  const auto s = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  RecordProperty("delaunay_seconds", std::to_string(s(t0, t1)));
  RecordProperty("check_seconds", std::to_string(s(t1, t2)));
  RecordProperty("point_set_check_seconds", std::to_string(s(t2, t3)));
  RecordProperty("real_tets", std::to_string(r.mesh.num_real_tets()));
}

}  // namespace
}  // namespace delmesh
