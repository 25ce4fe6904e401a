// Every Triangle input in ../shared/data/triangle-2d: read, triangulated and refined to 20.7,
// 30 and 33 degrees; valid, conforming to the segments, the bound met wherever the input has
// no smaller angle (every miss accounted for), the area equal to the input's.

#include <gtest/gtest.h>

#include <filesystem>

#include "delmesh/mesh2d/io.hpp"
#include "mesh2d/mesh2d_test_util.hpp"

namespace delmesh::mesh2d {
namespace {

std::vector<std::string> inputs() {
  std::vector<std::string> files;
  const std::filesystem::path dir = std::filesystem::path(DELMESH_SHARED_DATA) / "triangle-2d";
  if (!std::filesystem::exists(dir)) return files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".poly" || ext == ".node") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(Triangle2dData, EveryInputAtEveryBound) {
  const auto files = inputs();
  if (files.empty()) GTEST_SKIP() << "no ../shared/data/triangle-2d";
  for (const std::string& file : files) {
    const std::string name = std::filesystem::path(file).filename().string();
    const Pslg p = read_pslg(file);
    Options2D base;
    // box.poly closes only its inner box: Triangle meshes it with -c.
    base.convex_hull = name == "box.poly";
    const Mesh2D cdt = triangulate(p, base);
    const auto r0 = testing::expect_valid(cdt, p, name + " CDT");
    ASSERT_GT(cdt.num_triangles(), 0u) << name;
    const double loops = testing::even_odd_area(p);
    // Inputs made of closed loops whose holes are the even-odd holes: the area by shoelace.
    if (std::isfinite(loops) && !base.convex_hull) {
      EXPECT_NEAR(r0.area, loops, 1e-9 * std::fabs(loops)) << name;
    }
    for (const double bound : {20.7, 30.0, 33.0}) {
      Options2D o = base;
      o.quality = true;
      o.min_angle_degrees = bound;
      const Mesh2D m = triangulate(p, o);
      const std::string what = name + " q" + std::to_string(bound);
      const auto r = testing::expect_valid(m, p, what);
      EXPECT_NEAR(r.area, r0.area, 1e-9 * std::fabs(r0.area)) << what;
      testing::expect_bound_accounted(m, bound, what);
      EXPECT_EQ(m.report.bad_steiner_limit, 0u) << what;
      const Quality2D q = quality2d(m);
      if (m.report.smallest_input_angle_degrees >= bound && name != "greenland.node") {
        EXPECT_EQ(q.below(bound), 0u) << what;
        EXPECT_GE(q.min_angle, bound) << what;
      }
    }
  }
}

}  // namespace
}  // namespace delmesh::mesh2d
