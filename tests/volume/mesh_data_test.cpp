// mesh() on the real inputs of ../shared/data: TetGen's example (regions and holes), the
// testing drafts, the clean Thingi10K solids and the multi-region STL surfaces. Every mesh
// passes the conformity checker, and the front fill equals the insert fill. Bigger files are in
// mesh_longtest.cpp.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "delmesh/io/read_plc.hpp"
#include "volume/volume_data_util.hpp"

namespace fs = std::filesystem;

namespace delmesh {
namespace {

const fs::path kShared = DELMESH_SHARED_DATA;

#define REQUIRE_FILE(p)                                                     \
  do {                                                                      \
    if (!fs::exists(p)) GTEST_SKIP() << "shared data file absent: " << (p); \
  } while (0)

std::vector<fs::path> files_in(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ext) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(VolumeMeshData, TetgenExampleRegionsAndHoles) {
  const fs::path p = kShared / "tetgen-tests/tetgen/example.poly";
  REQUIRE_FILE(p);
  const Plc plc = io::read_plc(p.string());
  ASSERT_EQ(plc.regions.size(), 2u);
  ASSERT_EQ(plc.num_holes(), 2u);
  const MeshResult r = test::mesh_both(plc, p.filename().string());
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  ASSERT_EQ(r.regions.size(), 2u);
  // The checker compared every region's tet volume with its divergence-theorem volume; the ids
  // are the file's.
  for (const RegionSummary& g : r.regions) {
    EXPECT_GT(g.tets, 0u);
    EXPECT_GT(g.volume, 0);
    bool from_file = false;
    for (const PlcRegion& s : plc.regions) from_file |= s.id == g.id;
    EXPECT_TRUE(from_file) << g.id;
  }
}

TEST(VolumeMeshData, CoincidingCircumcentres) {
  // Two boxes 0.5 apart whose surface needed two circumcentres of one circle in one batch of
  // the conforming surface (they met in one point, and its facet could not be triangulated).
  const fs::path p = fs::path(DELMESH_TEST_DATA) / "coinciding_circumcentres.off";
  const Plc plc = io::read_plc(p.string());
  const MeshResult r = test::mesh_both(plc, p.filename().string());
  EXPECT_EQ(r.regions.size(), 2u);
}

TEST(VolumeMeshData, TestingDrafts) {
  const auto files = files_in(kShared / "tetgen-tests/testingdrafts", ".smesh");
  if (files.empty()) GTEST_SKIP() << "shared data absent";
  for (const auto& p : files) {
    if (p.filename() == "stanfordbunny.smesh") continue;  // in Bunny below
    SCOPED_TRACE(p.filename().string());
    const Plc plc = io::read_plc(p.string());
    const MeshResult r = test::mesh_both(plc, p.filename().string());
    EXPECT_FALSE(r.regions.empty());
  }
}

TEST(VolumeMeshData, Bunny) {
  const fs::path p = kShared / "tetgen-tests/testingdrafts/stanfordbunny.smesh";
  REQUIRE_FILE(p);
  const Plc plc = io::read_plc(p.string());
  const MeshResult r = test::mesh_both(plc, "stanfordbunny.smesh");
  ASSERT_EQ(r.regions.size(), 1u);
  const auto& s = r.stats;
  std::printf(
      "stanfordbunny: %zu vertices %zu tets; check %.3f surface %.3f classify %.3f fill %.3f "
      "total %.3f s\n",
      s.vertices, s.tets, s.check_seconds, s.surface_seconds, s.classify_seconds, s.fill_seconds,
      s.total_seconds);
}

TEST(VolumeMeshData, CleanThingi) {
  const auto files = files_in(kShared / "thingi10k-small/clean", ".stl");
  if (files.empty()) GTEST_SKIP() << "shared data absent";
  for (const auto& p : files) {
    SCOPED_TRACE(p.filename().string());
    const Plc plc = io::read_plc(p.string());
    const MeshResult r = test::mesh_both(plc, p.filename().string());
    EXPECT_EQ(r.regions.size(), 1u);
  }
}

TEST(VolumeMeshData, MultiRegionStl) {
  const fs::path dir = kShared / "multi-region-gmsh";
  REQUIRE_FILE(dir);
  for (const auto& p : files_in(dir, ".stl")) {
    SCOPED_TRACE(p.filename().string());
    const Plc plc = io::read_plc(p.string());
    if (p.filename().string().rfind("sp2tmp01_", 0) == 0) {
      // One shell of three: open where it meets the others.
      try {
        mesh(plc);
        ADD_FAILURE() << "an open shell meshed";
      } catch (const MeshError& e) {
        EXPECT_EQ(e.kind(), MeshError::Kind::InvalidInput);
        EXPECT_NE(std::string(e.what()).find("open edge"), std::string::npos) << e.what();
      }
      continue;
    }
    const MeshResult r = test::mesh_both(plc, p.filename().string());
    EXPECT_EQ(r.regions.size(), 2u);
  }
  // The three shells of sp2tmp01 together: nested or adjacent solids, one region each
  // (numbered in file order by their smallest facet).
  Plc all;
  for (int k = 1; k <= 3; ++k) {
    const fs::path p = dir / ("sp2tmp01_" + std::to_string(k) + ".stl");
    REQUIRE_FILE(p);
    append_plc(all, io::read_plc(p.string()), 100 * k);
  }
  const MeshResult r = test::mesh_both(all, "sp2tmp01_{1,2,3}.stl");
  EXPECT_GE(r.regions.size(), 2u);
  for (const RegionSummary& g : r.regions)
    std::printf("sp2tmp01 region %d: %zu tets volume %.9g\n", g.id, g.tets, g.volume);
}

// The two defect classes that stop at the input check or mesh quickly; the others are in
// mesh_longtest.cpp.
TEST(VolumeMeshData, ThingiHolesAndSelfIntersecting) {
  const fs::path root = kShared / "thingi10k-small";
  if (!fs::exists(root)) GTEST_SKIP() << "shared data absent";
  for (const char* cls : {"holes", "self_intersecting"}) {
    for (const auto& p : files_in(root / cls, ".stl")) test::mesh_file(p);
  }
}

}  // namespace
}  // namespace delmesh

namespace delmesh {
namespace {

// Two parts of this Thingi10K model lie 1e-16 apart (one face at x = 0, the other at x =
// 1.1e-16): the conforming surface cannot separate them in finitely many splits. The automatic
// Steiner limit must stop it quickly with a message naming the place, not run for hours.
TEST(VolumeMeshData, NearlyTouchingPartsStopAtTheSteinerLimit) {
  const fs::path p = kShared / "thingi10k-small/multiple_components/44901.stl";
  if (!fs::exists(p)) GTEST_SKIP() << "shared data file absent: " << p;
  const Plc plc = io::read_plc(p.string());
  const auto t0 = std::chrono::steady_clock::now();
  try {
    (void)mesh(plc);
    FAIL() << "expected MeshError(Surface)";
  } catch (const MeshError& e) {
    EXPECT_EQ(e.kind(), MeshError::Kind::Surface);
    const std::string what = e.what();
    EXPECT_NE(what.find("Steiner points"), std::string::npos) << what;
    EXPECT_NE(what.find("facet 9"), std::string::npos) << what;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(secs, 120.0);  // about 1.2 s in Release; generous for sanitizer builds
}

}  // namespace
}  // namespace delmesh
