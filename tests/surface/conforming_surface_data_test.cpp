// Conforming Delaunay surface on real inputs of ../shared/data, read through the io layer and
// prepared like the mesh pipeline does (merge duplicates, drop repeated facets, require a valid
// PLC; files with PLC errors are skipped). Prints the statistics of each file (rounds, Steiner
// points, seconds) for docs/surface.md.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "delmesh/io/read_plc.hpp"
#include "delmesh/surface/conforming_surface.hpp"
#include "delmesh/surface/plc_check.hpp"
#include "surface/conforming_surface_verify.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kShared = DELMESH_SHARED_DATA;

std::vector<std::string> inputs() {
  std::vector<std::string> files;
  auto add_dir = [&](const std::string& dir, const std::string& ext) {
    std::vector<std::string> here;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(kShared / dir, ec)) {
      if (e.path().extension() == ext) here.push_back(dir + "/" + e.path().filename().string());
    }
    std::sort(here.begin(), here.end());
    files.insert(files.end(), here.begin(), here.end());
  };
  add_dir("tetgen-tests/testingdrafts", ".smesh");
  files.push_back("tetgen-tests/tetgen/example.poly");
  files.push_back("tetgen-tests/meshlab/casting.off");
  add_dir("tetgen-tests/cgal", ".off");
  add_dir("thingi10k-small/clean", ".stl");
  add_dir("multi-region-gmsh", ".stl");
  return files;
}

class ConformingData : public testing::TestWithParam<std::string> {};

TEST_P(ConformingData, EveryTriangleIsADelaunayFace) {
  const fs::path path = kShared / GetParam();
  if (!fs::exists(path)) GTEST_SKIP() << "absent: " << path;
  delmesh::Plc plc = delmesh::io::read_plc(path.string());
  plc = delmesh::merge_duplicate_vertices(plc).plc;
  plc = delmesh::remove_duplicate_facets(plc);
  try {
    delmesh::require_valid_plc(plc);
  } catch (const delmesh::PlcError& e) {
    GTEST_SKIP() << "PLC errors: " << e.report().summary();
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto s = delmesh::conforming_surface(plc);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  conforming_test::verify(plc, s);
  const auto& st = s.stats;
  std::printf(
      "[stats] %s: points %zu facets %zu -> points %zu (seg %zu, facet %zu), triangles %zu, "
      "patches %zu, rounds %zu, flips %zu, %.3f s (triangulate %.3f, delaunay %.3f, conform "
      "%.3f), deviation %.2g\n",
      GetParam().c_str(), plc.num_points(), plc.num_facets(), s.points.size() / 3,
      st.segment_splits, st.facet_splits, s.triangles.size() / 3, st.patches, st.rounds, st.flips,
      secs, st.triangulate_seconds, st.delaunay_seconds, st.conform_seconds, st.max_deviation);
  // Sane point counts: small-angle inputs need splits, but not an explosion.
  EXPECT_LT(s.points.size() / 3, 50 * plc.num_points() + 1000);
  EXPECT_LE(st.rounds, 12u);
}

INSTANTIATE_TEST_SUITE_P(Shared, ConformingData, testing::ValuesIn(inputs()),
                         [](const testing::TestParamInfo<std::string>& param) {
                           std::string name = param.param;
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

}  // namespace

namespace {

// With a feature angle, near-flat facets form patches (projected onto their average plane) and
// their common edges may flip: still every triangle is a Delaunay face; the surface lies within
// the angle's reach of the input (no area check: a flipped edge between two non-coplanar facets
// changes the area).
TEST(ConformingDataFeatureAngle, NearFlatPatches) {
  for (const char* file : {"tetgen-tests/testingdrafts/stanfordbunny.smesh",
                           "tetgen-tests/meshlab/casting.off", "tetgen-tests/cgal/am.off"}) {
    SCOPED_TRACE(file);
    const fs::path path = kShared / file;
    if (!fs::exists(path)) GTEST_SKIP() << "absent: " << path;
    delmesh::Plc plc = delmesh::io::read_plc(path.string());
    plc = delmesh::merge_duplicate_vertices(plc).plc;
    plc = delmesh::remove_duplicate_facets(plc);
    delmesh::require_valid_plc(plc);
    delmesh::ConformingOptions opt;
    opt.feature_angle_degrees = 5;
    const auto s = delmesh::conforming_surface(plc, opt);
    conforming_test::verify(plc, s, 1e-2, false);
    EXPECT_LT(s.stats.patches, plc.num_facets());
    std::printf("[stats] %s, feature angle 5: points %zu, patches %zu, flips %zu, rounds %zu\n",
                file, s.points.size() / 3, s.stats.patches, s.stats.flips, s.stats.rounds);
  }
}

}  // namespace
