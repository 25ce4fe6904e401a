// mesh() on the bigger inputs of ../shared/data and on every defect class of Thingi10K-small:
// each file either gives a MeshError with a message naming the problem, or meshes, passes the
// conformity checker, and the front fill equals the insert fill. Labelled long.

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

TEST(VolumeMeshLong, BigInputs) {
  if (!fs::exists(kShared)) GTEST_SKIP() << "shared data absent";
  for (const char* f : {"tetgen-tests/cgal/am.off", "tetgen-tests/cgal/u_arch.off",
                        "tetgen-tests/meshlab/casting.off", "tetgen-tests/cgal/elephant.mesh",
                        "tetgen-tests/meshlab/knot_max_simplified.stl",
                        "tetgen-tests/meshlab/ascii-screwdriver.ply", "tetgen-tests/cgal/cubes.off",
                        "tetgen-tests/cgal/step.off"}) {
    const fs::path p = kShared / f;
    if (fs::exists(p)) test::mesh_file(p);
  }
}

TEST(VolumeMeshLong, ThingiDefectClasses) {
  const fs::path root = kShared / "thingi10k-small";
  if (!fs::exists(root)) GTEST_SKIP() << "shared data absent";
  for (const char* cls : {"holes", "self_intersecting", "non_manifold", "complex", "fragmented",
                          "many_small_holes", "multiple_components"}) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(root / cls))
      if (e.path().extension() == ".stl") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& p : files) test::mesh_file(p);
  }
}

}  // namespace
}  // namespace delmesh
