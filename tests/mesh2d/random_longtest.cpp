// 10^5 random points in a square: Delaunay, then the square as a PSLG refined to 30 degrees
// with the points inside.

#include <gtest/gtest.h>

#include <random>

#include "mesh2d/mesh2d_test_util.hpp"

namespace delmesh::mesh2d {
namespace {

TEST(Triangulate2dLong, HundredThousandRandomPoints) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  Pslg p;
  p.add_point(0, 0);
  p.add_point(1, 0);
  p.add_point(1, 1);
  p.add_point(0, 1);
  for (int i = 0; i < 100000; ++i) p.add_point(u(rng), u(rng));
  const Mesh2D d = triangulate(p);
  const auto r = testing::expect_valid(d, p, "DT 1e5");
  EXPECT_NEAR(r.area, 1, 1e-12);
  for (Index i = 0; i < 4; ++i) p.add_segment(i, (i + 1) % 4, 1);
  Options2D o;
  o.quality = true;
  o.min_angle_degrees = 30;
  const Mesh2D m = triangulate(p, o);
  testing::expect_valid(m, p, "q30 1e5");
  testing::expect_bound_accounted(m, 30, "q30 1e5");
  EXPECT_EQ(m.report.bad_steiner_limit, 0u);
}

}  // namespace
}  // namespace delmesh::mesh2d
