// The angles the pass driver keeps per tet slot (Context::tet_angle) and the early stops of
// the vertex-move star scan (VertexMove::worst_at with a cut): after every kind of operation
// each kept angle is the tet's angle computed afresh, and a scan stopped at a cut says no more
// than it may.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "delmesh/geom/measures.hpp"
#include "delmesh/io/read_plc.hpp"
#include "delmesh/mesh/check.hpp"
#include "delmesh/refine/refine.hpp"
#include "improve/improve_detail.hpp"
#include "improve/improve_test_util.hpp"
#include "improve/topology.hpp"
#include "improve/vertex_move.hpp"

namespace delmesh {
namespace {

using improve_detail::Context;

/// Every live slot whose angle is kept holds min_dihedral of the tet as it is now; returns
/// the number of kept values looked at.
std::size_t expect_kept_angles_current(const Context& ctx, const std::string& what) {
  const TetMesh& m = ctx.mesh();
  std::size_t kept = 0;
  for (TetId t = 0; t < ctx.angle.size() && t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t) || ctx.angle[t] < 0) continue;
    ++kept;
    EXPECT_EQ(ctx.angle[t], improve_detail::min_dihedral(m, t)) << what << ", slot " << t;
  }
  return kept;
}

/// The bunny refined at radius-edge 1.414 (about 17k tets); false when the file is absent.
bool refined_bunny(MeshResult& r) {
  const std::string path = test::shared_data("tetgen-tests/testingdrafts/stanfordbunny.smesh");
  if (!std::filesystem::exists(path)) return false;
  const Plc plc = io::read_plc(path);
  r = mesh(plc);
  RefineOptions ro;
  ro.radius_edge_bound = 1.414;
  refine(r, ro);
  return true;
}

TEST(AngleCache, KeptAnglesStayCurrentThroughEveryOperation) {
  MeshResult r;
  if (!refined_bunny(r)) GTEST_SKIP() << "stanfordbunny.smesh absent";
  Context ctx = improve_detail::make_context(r);
  improve_detail::grow_face_marker(ctx);
  ctx.cache_angles = true;
  ctx.angle.assign(r.mesh.num_tet_slots(), -1);
  // Every angle known before anything changes, so a stale one would show.
  for (TetId t = 0; t < r.mesh.num_tet_slots(); ++t)
    if (!r.mesh.is_deleted(t)) ctx.tet_angle(t);
  const double target = 20;  // above the default, so that there is work of every kind
  // One kind of operation at a time over the tets below the target: smoothing, perturbation,
  // vertex insertion, edge removal, multi-face removal.
  std::array<std::size_t, 5> accepted{};
  std::vector<TetId> changed;
  for (int kind = 0; kind < 5; ++kind) {
    std::vector<TetId> bad;
    for (TetId t = 0; t < r.mesh.num_tet_slots(); ++t)
      if (!r.mesh.is_deleted(t) && !r.mesh.is_ghost(t) && ctx.tet_angle(t) < target)
        bad.push_back(t);
    for (const TetId t : bad) {
      if (r.mesh.is_deleted(t) || !(ctx.tet_angle(t) < target)) continue;
      changed.clear();
      bool done = false;
      std::array<VertexId, 4> vs;
      for (int i = 0; i < 4; ++i) vs[i] = r.mesh.vertex(t, i);
      std::size_t cavity_bad = 0;
      switch (kind) {
        case 0:
          for (const VertexId v : vs) done = done || improve_detail::smooth_vertex(ctx, v, changed);
          break;
        case 1:
          for (const VertexId v : vs)
            done = done || improve_detail::perturb_vertex(ctx, v, changed);
          break;
        case 2:
          done = improve_detail::insert_vertex(ctx, t, 0, target, changed, &cavity_bad);
          break;
        case 3:
          for (int e = 0; e < 6 && !done; ++e)
            done =
                improve_detail::remove_edge_of(ctx, t, geom::kTetEdges[e][0], geom::kTetEdges[e][1],
                                               3, improve_detail::kMaxEdgeRing, changed, target);
          break;
        default:
          for (int f = 0; f < 4 && !done; ++f)
            done = improve_detail::multi_face_of(ctx, t, f, 3, improve_detail::kMaxRemovedFaces,
                                                 changed, target);
          break;
      }
      if (!done) continue;
      ++accepted[kind];
      // The tets made or changed, each time; every kept angle now and then.
      for (const TetId c : changed)
        EXPECT_EQ(ctx.tet_angle(c), improve_detail::min_dihedral(r.mesh, c)) << kind;
      if (accepted[kind] % 64 == 1)
        expect_kept_angles_current(ctx, "after operation " + std::to_string(kind));
    }
  }
  std::printf(
      "accepted: %zu smoothed, %zu perturbed, %zu inserted, %zu edge removals, %zu "
      "multi-face\n",
      accepted[0], accepted[1], accepted[2], accepted[3], accepted[4]);
  for (int k = 0; k < 5; ++k) EXPECT_GT(accepted[k], 0u) << "operation " << k << " never ran";
  EXPECT_GT(expect_kept_angles_current(ctx, "at the end"), r.mesh.num_live_tets() / 2);
  const CheckResult c = check(r.mesh, CheckLevel::Geometry);
  EXPECT_TRUE(c.ok()) << c.message();
}

TEST(AngleCache, WorstAtWithCutIsExactAboveTheCut) {
  MeshResult r;
  if (!refined_bunny(r)) GTEST_SKIP() << "stanfordbunny.smesh absent";
  Context ctx = improve_detail::make_context(r);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<TetId> star;
  std::size_t above = 0, at_or_below = 0, reused = 0;
  for (VertexId v = 0; v < r.mesh.num_vertices() && above + at_or_below < 4000; v += 3) {
    if (ctx.freedom_of(v) != improve_detail::Freedom::Free) continue;
    vertex_star(r.mesh, v, star);
    improve_detail::VertexMove move;
    if (!improve_detail::setup_move(ctx, v, star, move)) continue;
    improve_detail::VertexMove fresh = move;  // scans every tet from the first
    for (int trial = 0; trial < 8; ++trial) {
      const double h = 0.2 * move.shortest_edge;
      const geom::Vec3 x{move.origin[0] + h * u(rng), move.origin[1] + h * u(rng),
                         move.origin[2] + h * u(rng)};
      fresh.hot = 0;
      const double full = fresh.worst_at(x);
      const double cut = full * (1 + 0.5 * u(rng));  // below or above the star's worst
      const double value = move.worst_at(x, cut);
      if (full > cut) {
        ++above;
        EXPECT_EQ(value, full) << "vertex " << v;
        EXPECT_TRUE(move.scanned_full);
        for (std::size_t i = 0; i < move.tets.size() && move.scanned_full; ++i) {
          EXPECT_EQ(move.scanned[i], move.min_angle_at(i, x));
          ++reused;
        }
      } else {
        ++at_or_below;
        EXPECT_LE(value, cut) << "vertex " << v;
        EXPECT_GE(value, full) << "vertex " << v;
        EXPECT_FALSE(move.scanned_full);
      }
    }
  }
  EXPECT_GT(above, 100u);
  EXPECT_GT(at_or_below, 100u);
  EXPECT_GT(reused, 100u);
}

}  // namespace
}  // namespace delmesh
