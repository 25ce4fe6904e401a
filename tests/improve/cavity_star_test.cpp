// The cavity star shared by insertion and relocation (cavity_star.hpp): the boundary of the
// octahedron split around its centre, with and without the centre as the moving vertex; the
// bound of star_angle_bound against the best star (the octahedron's centre, 54.74 degrees) and
// against stars of random points; the compass search finding that best point from off-centre.
#include "improve/cavity_star.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "delmesh/mesh/check.hpp"
#include "improve/improve_detail.hpp"
#include "improve/improve_test_util.hpp"

namespace delmesh {
namespace {

using improve_detail::CavityStar;

constexpr VertexId kCentre = 6;

CavityStar whole_star(const MeshResult& r) {
  CavityStar c;
  for (TetId t = 0; t < r.mesh.num_tet_slots(); ++t)
    if (!r.mesh.is_deleted(t)) c.tets.push_back(t);
  return c;
}

TEST(CavityStar, BoundaryOfTheOctahedron) {
  const double shift[3] = {0.05, -0.03, 0.02};
  MeshResult r = test::octahedron_star(shift);
  ASSERT_TRUE(check(r.mesh, CheckLevel::Geometry).ok());
  const improve_detail::Context ctx = improve_detail::make_context(r);
  CavityStar c = whole_star(r);
  // Without a moving vertex the centre is on no boundary face: refused.
  EXPECT_FALSE(improve_detail::cavity_boundary(ctx, c));
  // With the centre moving: the octahedron's eight faces, each with the centre's slot.
  ASSERT_TRUE(improve_detail::cavity_boundary(ctx, c, kCentre));
  ASSERT_EQ(c.star.size(), 8u);
  for (std::size_t i = 0; i < c.star.size(); ++i) EXPECT_EQ(c.star[i][c.apex[i]], kCentre);
  // An outer vertex as the moving one lies on boundary faces: refused.
  EXPECT_FALSE(improve_detail::cavity_boundary(ctx, c, 0));
}

TEST(CavityStar, BoundBoundsEveryStarAndIsReachedAtTheCentre) {
  const double shift[3] = {0.2, -0.1, 0.15};
  MeshResult r = test::octahedron_star(shift);
  const improve_detail::Context ctx = improve_detail::make_context(r);
  CavityStar c = whole_star(r);
  ASSERT_TRUE(improve_detail::cavity_boundary(ctx, c, kCentre));
  const double bound = improve_detail::star_angle_bound(r.mesh, c);
  // Half the octahedron's dihedral angle (acos(-1/3) / 2), which the centre's star reaches.
  EXPECT_NEAR(bound, test::kOctahedronBest, 1e-9);
  const geom::Vec3 centre{test::kStarOffset[0], test::kStarOffset[1], test::kStarOffset[2]};
  EXPECT_NEAR(improve_detail::star_worst(c, centre, 15, nullptr), bound, 1e-9);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (int k = 0; k < 200; ++k) {
    const geom::Vec3 x{centre[0] + u(rng), centre[1] + u(rng), centre[2] + u(rng)};
    EXPECT_LE(improve_detail::star_worst(c, x, 15, nullptr), bound + 1e-9);
  }
  // The compass search on the degree measure climbs from the old position to the centre.
  geom::Vec3 x{r.mesh.point(kCentre)[0], r.mesh.point(kCentre)[1], r.mesh.point(kCentre)[2]};
  const double start = improve_detail::star_worst_from_hot(c, x);
  ASSERT_GT(start, 0);
  double neg = -start;
  improve_detail::compass_search(0.25, x, neg, [&](const geom::Vec3& y, double cut, int) {
    return -improve_detail::star_worst_from_hot(c, y, -cut);
  });
  EXPECT_GT(-neg, start);
  EXPECT_GT(-neg, test::kOctahedronBest - 0.1);
  EXPECT_LE(-neg, bound + 1e-9);
}

}  // namespace
}  // namespace delmesh
