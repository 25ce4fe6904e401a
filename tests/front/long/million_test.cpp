/// One million uniform points: the advancing front and the Bowyer–Watson kernel give the same
/// tetrahedra. Labelled `long` (minutes on one core).

#include <gtest/gtest.h>

#include "delmesh/delaunay/delaunay.hpp"
#include "delmesh/front/delaunay_front.hpp"
#include "delmesh/mesh/check.hpp"
#include "front/front_test_util.hpp"

namespace delmesh {
namespace {

TEST(FrontVsKernelLong, MillionUniformPoints) {
  const auto xyz = test::uniform_points(1000000, 2026);
  std::vector<test::Quad> kernel_tets;
  {
    const DelaunayResult bw = delaunay(xyz);
    kernel_tets = test::sorted_tets(bw.mesh);
  }
  FrontStats stats;
  const DelaunayResult fr = delaunay_front(xyz, {}, {}, &stats);
  const auto front_tets = test::sorted_tets(fr.mesh);
  EXPECT_EQ(front_tets.size(), kernel_tets.size());
  EXPECT_EQ(test::tet_difference(front_tets, kernel_tets), 0u);
  const CheckResult c = check(fr.mesh, CheckLevel::Delaunay);
  EXPECT_TRUE(c.ok()) << c.message();
  RecordProperty("front_fill_seconds", std::to_string(stats.fill_seconds));
}

}  // namespace
}  // namespace delmesh
