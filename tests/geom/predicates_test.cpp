/// \file
/// Exact predicates against GMP rationals.

#include <gmpxx.h>
#include <gtest/gtest.h>

#include "delmesh/geom/predicates.hpp"

namespace delmesh::geom {
namespace {

TEST(PredicateSmoke, Conventions) {
  const double o[3] = {0, 0, 0}, x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1};
  EXPECT_EQ(orient2d(o, x, y), Sign::Positive);
  EXPECT_EQ(orient2d(o, y, x), Sign::Negative);
  EXPECT_EQ(orient2d(o, x, x), Sign::Zero);
  EXPECT_EQ(orient3d(o, x, y, z), Sign::Positive);
  EXPECT_EQ(orient3d(o, y, x, z), Sign::Negative);
  const double c2[2] = {0.25, 0.25}, far2[2] = {5, 5}, on2[2] = {1, 1};
  EXPECT_EQ(incircle(o, x, y, c2), Sign::Positive);
  EXPECT_EQ(incircle(o, x, y, far2), Sign::Negative);
  EXPECT_EQ(incircle(o, x, y, on2), Sign::Zero);
  const double c3[3] = {0.25, 0.25, 0.25}, far3[3] = {5, 5, 5}, on3[3] = {1, 1, 1};
  EXPECT_EQ(insphere(o, x, y, z, c3), Sign::Positive);
  EXPECT_EQ(insphere(o, x, y, z, far3), Sign::Negative);
  EXPECT_EQ(insphere(o, x, y, z, on3), Sign::Zero);
  EXPECT_EQ(insphere_sos(o, x, y, z, on3, 0, 1, 2, 3, 4), -insphere_sos(o, x, y, z, on3, 1, 0, 2, 3, 4));
}

}  // namespace
}  // namespace delmesh::geom
