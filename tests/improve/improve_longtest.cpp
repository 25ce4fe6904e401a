// improve() on the larger inputs of ../shared/data (refinement alone takes tens of seconds):
// the same invariants as improve_test.cpp.
#include <gtest/gtest.h>

#include "improve/improve_data.hpp"

namespace delmesh {
namespace {

using test::data;
using test::improve_and_check;
namespace fs = std::filesystem;

TEST(ImproveLong, StanfordBunny) {
  const fs::path p = data("tetgen-tests/testingdrafts/stanfordbunny.smesh");
  REQUIRE_DATA(p);
  const ImproveStats s = improve_and_check(p, 1.414);
  EXPECT_GT(s.min_dihedral_after, s.min_dihedral_before);
}

TEST(ImproveLong, Casting) {
  const fs::path p = data("tetgen-tests/meshlab/casting.off");
  REQUIRE_DATA(p);
  const ImproveStats s = improve_and_check(p, 1.414);
  EXPECT_GT(s.min_dihedral_after, s.min_dihedral_before);
}

TEST(ImproveLong, UArch) {
  const fs::path p = data("tetgen-tests/cgal/u_arch.off");
  REQUIRE_DATA(p);
  const ImproveStats s = improve_and_check(p, 1.414);
  EXPECT_GT(s.min_dihedral_after, s.min_dihedral_before);
}

}  // namespace
}  // namespace delmesh
