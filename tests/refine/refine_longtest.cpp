// refine() on larger meshes: the cube down to small volume bounds, TetGen's example with its
// region bounds at a tighter ratio; counts and times printed, the checkers run on the result.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "delmesh/geom/measures.hpp"
#include "delmesh/io/read_plc.hpp"
#include "delmesh/mesh/check.hpp"
#include "delmesh/refine/refine.hpp"
#include "delmesh/volume/check_mesh.hpp"
#include "delmesh/volume/mesh.hpp"

namespace delmesh {
namespace {

Plc unit_cube() {
  Plc plc;
  for (int i = 0; i < 8; ++i) plc.add_point(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int f = 0; f < 6; ++f)
    plc.add_facet({quads[f][0], quads[f][1], quads[f][2], quads[f][3]}, f + 1);
  return plc;
}

void refine_and_check(const Plc& plc, const RefineOptions& o, const std::string& what,
                      bool expect_all_good = true) {
  MeshResult r = mesh(plc);
  const bool input_ok = check_mesh_conformity(r, plc).ok();
  if (!input_ok) std::printf("[refine] %s: the input mesh fails the checker\n", what.c_str());
  const auto t0 = std::chrono::steady_clock::now();
  const RefineStats st = refine(r, o);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "[refine] %s: tets %zu -> %zu (vol %zu, facet %zu, seg %zu points), remaining %zu, "
      "%.2f s (%.0f tets/s)\n",
      what.c_str(), st.tets_before, st.tets_after, st.volume_points, st.facet_points,
      st.segment_points, st.remaining_bad, secs, st.tets_after / secs);
  if (expect_all_good) {
    EXPECT_EQ(st.remaining_bad, 0u) << what;
  }
  for (std::size_t i = 0; i < st.remaining.size() && i < 2; ++i)
    std::printf("[refine]   remaining: ratio %.2f: %s\n", st.remaining[i].radius_edge,
                st.remaining[i].reason.c_str());
  const CheckResult c = check_mesh_conformity(r, plc);
  if (input_ok) {
    EXPECT_TRUE(c.ok()) << what << ":\n" << c.message();
  }
  const TetMesh& m = r.mesh;
  std::size_t over = 0;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    const double *a = m.point(m.vertex(t, 0)), *b = m.point(m.vertex(t, 1)),
                 *cc = m.point(m.vertex(t, 2)), *d = m.point(m.vertex(t, 3));
    if (geom::tet_radius_edge_ratio(a, b, cc, d) > o.radius_edge_bound) ++over;
    if (o.max_volume > 0 && geom::tet_signed_volume(a, b, cc, d) > o.max_volume) ++over;
  }
  EXPECT_EQ(over, st.remaining_bad) << what;
}

TEST(RefineLong, CubeSmallVolume) {
  RefineOptions o;
  o.radius_edge_bound = 1.414;
  o.max_volume = std::getenv("REFINE_BENCH_V") ? std::atof(std::getenv("REFINE_BENCH_V")) : 2e-6;
  refine_and_check(unit_cube(), o, "unit cube q1.414 a" + std::to_string(o.max_volume));
}

TEST(RefineLong, ExampleRegionsTight) {
  const std::string path = std::string(DELMESH_SHARED_DATA) + "/tetgen-tests/tetgen/example.poly";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  RefineOptions o;
  o.radius_edge_bound = 1.2;
  refine_and_check(io::read_plc(path), o, "example.poly q1.2 with region bounds");
}

/// Surface inputs of the shared data (CAD parts, scans): mesh, refine at TetGen's default and
/// tighter bounds, check. Inputs mesh() rejects are skipped.
TEST(RefineLong, SharedSurfaces) {
  const std::string base = std::string(DELMESH_SHARED_DATA) + "/tetgen-tests/";
  for (const char* rel : {"cgal/cubes.off", "cgal/step.off", "cgal/u_arch.off", "cgal/am.off",
                          "meshlab/casting.off", "testingdrafts/stanfordbunny.smesh"}) {
    const std::string path = base + rel;
    const char* only = std::getenv("REFINE_INPUT");  // run one input when set
    if (only && std::string(only) != rel) continue;
    if (!std::filesystem::exists(path)) continue;
    Plc plc;
    try {
      plc = io::read_plc(path);
      (void)mesh(plc);
    } catch (const std::exception& e) {
      std::printf("[refine] %s skipped: %s\n", rel, e.what());
      continue;
    }
    for (double q : {2.0, 1.414}) {
      RefineOptions o;
      o.radius_edge_bound = q;
      refine_and_check(plc, o, std::string(rel) + " q" + std::to_string(q), false);
    }
  }
}

}  // namespace
}  // namespace delmesh
