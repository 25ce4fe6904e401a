// Vertex smoothing and perturbation on larger shared inputs, alone and through improve() with
// only the vertex moves switched on: conformity, region volumes and the worst angle checked;
// the numbers printed are those of docs/improve-smoothing.md.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "delmesh/improve/improve.hpp"
#include "improve/improve_detail.hpp"
#include "improve/improve_test_util.hpp"

namespace delmesh {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(VertexMoveLong, SharedInputs) {
  for (const char* rel :
       {"tetgen-tests/tetgen/example.poly", "multi-region-gmsh/multi_solid.stl",
        "tetgen-tests/cgal/u_arch.off", "tetgen-tests/testingdrafts/stanfordbunny.smesh"}) {
    Plc plc;
    MeshResult refined;
    std::string problems;
    if (!test::refined_input(rel, 1.414, plc, refined, problems)) {
      std::printf("%s absent, skipped\n", rel);
      continue;
    }
    const double worst0 = test::worst_angle(refined.mesh);
    const std::size_t below0 = test::count_below(refined.mesh, 10);
    std::printf("%s q1.414: %zu tets, worst %.3f deg, %zu below 10\n", rel,
                refined.mesh.num_live_tets(), worst0, below0);

    // 1. smoothing of every vertex of the tets below 15 degrees, one sweep
    {
      MeshResult r = refined;
      improve_detail::Context ctx = improve_detail::make_context(r);
      std::vector<TetId> changed;
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<VertexId> verts = test::vertices_of_bad_tets(r.mesh, 15);
      std::size_t moved = 0;
      for (VertexId v : verts) moved += improve_detail::smooth_vertex(ctx, v, changed);
      const double s = seconds_since(t0);
      std::printf("  smoothing sweep: worst %.3f, %zu below 10, moved %zu of %zu (%.1f us each)\n",
                  test::worst_angle(r.mesh), test::count_below(r.mesh, 10), moved, verts.size(),
                  1e6 * s / double(std::max<std::size_t>(1, verts.size())));
      EXPECT_GE(test::worst_angle(r.mesh), worst0) << rel;
      test::expect_no_new_problems(r, plc, problems, rel);
    }
    // 2. improve() with only the vertex moves, then only smoothing
    for (bool perturb : {false, true}) {
      MeshResult r = refined;
      ImproveOptions o;
      o.flips = o.edge_removal = o.multi_face_removal = false;
      o.perturbation = perturb;
      const ImproveStats st = improve(r, o);
      std::printf(
          "  improve(), smoothing%s: worst %.3f -> %.3f, below 10 %zu -> %zu, below 15 %zu -> "
          "%zu, smoothed %zu, perturbed %zu, %d passes, %.2f s\n",
          perturb ? " + perturbation" : "", st.min_dihedral_before, st.min_dihedral_after,
          st.below_before[1], st.below_after[1], st.below_before[2], st.below_after[2], st.smoothed,
          st.perturbed, st.passes, st.seconds);
      EXPECT_GE(st.min_dihedral_after, st.min_dihedral_before) << rel;
      test::expect_no_new_problems(r, plc, problems, rel);
    }
    std::fflush(stdout);
  }
}

}  // namespace
}  // namespace delmesh
