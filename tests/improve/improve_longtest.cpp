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
  // Better than the anchors on the same file at -q1.414: TetGen's worst tet (2.71 degrees)
  // and Gmsh/HXT's count of tets below 10 degrees (15). With the compound operations that
  // begin with a relocation or a slide, every tet reaches the 15 degree target on this
  // refinement (15.02; 13.41 with one tet below 15 before them; other bounds and refinements
  // leave 9.95 to 14.44 degrees, docs/improve.md).
  EXPECT_GT(s.min_dihedral_after, 2.71);
  EXPECT_LE(s.below_after[1], 15u);
  EXPECT_GE(s.min_dihedral_after, 15.0);
  EXPECT_EQ(s.below_after[1], 0u);
  EXPECT_EQ(s.bad_after, 0u);
}

TEST(ImproveLong, Casting) {
  const fs::path p = data("tetgen-tests/meshlab/casting.off");
  REQUIRE_DATA(p);
  const ImproveStats s = improve_and_check(p, 1.414);
  EXPECT_GT(s.min_dihedral_after, s.min_dihedral_before);
  // TetGen -pq1.414 leaves 1.14 degrees and 1751 tets below 10; Gmsh/HXT 334 below 10.
  // Reached: 10.55 degrees, none below 10.
  EXPECT_GT(s.min_dihedral_after, 1.14);
  EXPECT_LE(s.below_after[1], 334u);
  EXPECT_GT(s.min_dihedral_after, 10.0);
  EXPECT_EQ(s.below_after[1], 0u);
}

TEST(ImproveLong, UArch) {
  const fs::path p = data("tetgen-tests/cgal/u_arch.off");
  REQUIRE_DATA(p);
  const ImproveStats s = improve_and_check(p, 1.414);
  EXPECT_GT(s.min_dihedral_after, s.min_dihedral_before);
  EXPECT_EQ(s.bad_after, 0u);  // every tet at 15 degrees or more
}

}  // namespace
}  // namespace delmesh
