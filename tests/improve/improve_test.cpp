// improve() on meshes of real inputs (mesh() + refine() of files in ../shared/data): the
// checker's conformity and region-volume checks pass without the Delaunay test, no tet is
// inverted, the worst dihedral angle never gets worse and fewer tets stay below the target.
// Also the driver's options: the target's range, the switches, the time budget, the seed.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "improve/improve_data.hpp"

namespace delmesh {
namespace {

using test::data;
using test::improve_and_check;
using test::Refined;
using test::refined;
namespace fs = std::filesystem;

TEST(Improve, TetgenExamplePoly) {
  const fs::path p = data("tetgen-tests/tetgen/example.poly");
  REQUIRE_DATA(p);
  const ImproveStats s = improve_and_check(p, 1.414);
  EXPECT_GT(s.min_dihedral_after, s.min_dihedral_before);
  EXPECT_LT(s.bad_after, s.bad_before);
}

TEST(Improve, SmallInputs) {
  for (const char* name :
       {"tetgen-tests/testingdrafts/wedge-5.smesh", "tetgen-tests/testingdrafts/slit-5.smesh",
        "tetgen-tests/testingdrafts/spike-5-7.smesh", "tetgen-tests/cgal/step.off",
        "tetgen-tests/cgal/cubes.off", "thingi10k-small/clean/52141.stl"}) {
    const fs::path p = data(name);
    if (!fs::exists(p)) continue;
    improve_and_check(p, 1.414);
  }
}

/// The compound operations run after the passes and keep only what gains: from the same
/// refined mesh, the run with them ends with no fewer degrees at the worst tet and no more tets
/// below 5, 10 and 15 degrees than the run without (the passes before them are the same).
TEST(Improve, CompoundOperationsOnlyKeepGains) {
  const fs::path p = data("thingi10k-small/clean/53429.stl");
  REQUIRE_DATA(p);
  ImproveOptions off;
  off.compound = false;
  const ImproveStats a = improve_and_check(p, 1.414, off);
  EXPECT_EQ(a.compound, 0u);
  const ImproveStats b = improve_and_check(p, 1.414);
  EXPECT_GE(b.min_dihedral_after, a.min_dihedral_after);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LE(b.below_after[i], a.below_after[i]) << i;
  }
  EXPECT_LE(b.bad_after, a.bad_after);
  // Each kept compound operation inserted one vertex (or began with a relocation or a slide,
  // counted in `relocated`) and lowered the count or raised the worst angle.
  EXPECT_LE(b.relocated, b.compound);
  EXPECT_GE(b.inserted, a.inserted + b.compound - b.relocated);
  if (b.compound > 0) {
    EXPECT_TRUE(b.bad_after < a.bad_after || b.min_dihedral_after > a.min_dihedral_after);
  }
}

TEST(Improve, RejectsATargetOutOfRange) {
  MeshResult r;
  for (const double bad : {0.0, -1.0, 71.0, std::nan("")}) {
    ImproveOptions o;
    o.min_dihedral_degrees = bad;
    EXPECT_THROW(improve(r, o), std::invalid_argument) << bad;
  }
}

/// Each operation family alone keeps the invariants; the seed makes runs reproducible; the
/// progress callback sees every pass; a zero budget changes nothing.
TEST(Improve, SwitchesSeedProgressAndBudget) {
  const fs::path p = data("tetgen-tests/tetgen/example.poly");
  REQUIRE_DATA(p);
  // Vertex insertion alone is covered by VertexInsertion.TheDriverUsesItWhenNothingElseHelps
  // (on this mesh it would search for every bad tet, seconds under the sanitizers).
  for (int only = 0; only < 5; ++only) {
    ImproveOptions o;
    o.flips = only == 0;
    o.edge_removal = only == 1;
    o.multi_face_removal = only == 2;
    o.smoothing = only == 3;
    o.perturbation = only == 4;
    o.vertex_insertion = false;
    SCOPED_TRACE(only);
    const ImproveStats s = improve_and_check(p, 1.414, o);
    if (only != 0 && only != 1) {
      EXPECT_EQ(s.flips32 + s.flips44, 0u);
    }
    if (only != 1) {
      EXPECT_EQ(s.edge_removals, 0u);
    }
    if (only != 0 && only != 2) {
      EXPECT_EQ(s.flips23, 0u);
    }
    if (only != 2) {
      EXPECT_EQ(s.multi_face_removals, 0u);
    }
    if (only != 3) {
      EXPECT_EQ(s.smoothed, 0u);
    }
    if (only != 4) {
      EXPECT_EQ(s.perturbed, 0u);
    }
    EXPECT_EQ(s.inserted, 0u);
  }
  Refined a = refined(p, 1.414);
  MeshResult b = a.result;
  ImproveOptions o;
  int passes = 0;
  o.progress = [&](int pass, std::size_t, double) { EXPECT_EQ(pass, ++passes); };
  const ImproveStats sa = improve(a.result, o);
  EXPECT_EQ(passes, sa.passes);
  passes = 0;
  improve(b, o);
  EXPECT_EQ(canonical_tets(a.result.mesh), canonical_tets(b.mesh));
  EXPECT_EQ(a.result.mesh.coords, b.mesh.coords);

  Refined c = refined(p, 1.414);
  const std::vector<std::uint32_t> tets = c.result.mesh.tet_vertices;
  o.time_budget_seconds = 0;
  const ImproveStats sc = improve(c.result, o);
  EXPECT_EQ(sc.passes, 0);
  EXPECT_TRUE(sc.time_budget_reached);
  EXPECT_EQ(c.result.mesh.tet_vertices, tets);
  EXPECT_TRUE(check(c.result.mesh, CheckLevel::Delaunay).ok());
}

}  // namespace
}  // namespace delmesh
