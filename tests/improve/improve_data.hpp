#pragma once
/// \file
/// The improve layer's data tests: mesh() + refine() of a file in ../shared/data, improve(),
/// and every invariant checked (conformity without the Delaunay test, region volumes, no tet
/// inverted, worst angle not worse, no more tets below the target).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "delmesh/geom/measures.hpp"
#include "delmesh/improve/improve.hpp"
#include "delmesh/io/read_plc.hpp"
#include "delmesh/mesh/check.hpp"
#include "delmesh/refine/refine.hpp"
#include "delmesh/volume/check_mesh.hpp"

namespace delmesh::test {

namespace fs = std::filesystem;

inline fs::path data(const std::string& rel) {
  return fs::path(DELMESH_SHARED_DATA) / rel;
}

/// Smallest dihedral angle over the tets and the count below `below`, computed here.
inline std::pair<double, std::size_t> worst(const TetMesh& m, double below) {
  double w = 180;
  std::size_t n = 0;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t)) continue;
    const double a = geom::tet_min_dihedral(m.point(m.vertex(t, 0)), m.point(m.vertex(t, 1)),
                                            m.point(m.vertex(t, 2)), m.point(m.vertex(t, 3)));
    w = std::min(w, a);
    n += a < below;
  }
  return {w, n};
}

struct Refined {
  Plc plc;
  MeshResult result;
};

inline Refined refined(const fs::path& p, double ratio) {
  Refined r;
  r.plc = io::read_plc(p.string());
  r.result = mesh(r.plc);
  RefineOptions ro;
  ro.radius_edge_bound = ratio;
  refine(r.result, ro);
  return r;
}

/// Improve a refined mesh of `p` and check every invariant. Prints one line of numbers.
inline ImproveStats improve_and_check(const fs::path& p, double ratio,
                                      const ImproveOptions& options = {}) {
  SCOPED_TRACE(p.string());
  Refined in = refined(p, ratio);
  MeshResult& r = in.result;
  const std::vector<RegionSummary> regions = r.regions;
  const std::vector<std::uint32_t> surface = r.surface_triangles;
  ConformityCheckOptions co;
  co.check_delaunay = false;
  {
    // The input of improve() must be valid, or a failure below would not be improve()'s.
    const CheckResult before = check_mesh_conformity(r, in.plc, co);
    if (!before.ok()) {
      ADD_FAILURE() << "the refined mesh is not valid before improvement:\n" << before.message();
      return {};
    }
  }
  const auto [worst_before, bad_before] = worst(r.mesh, options.min_dihedral_degrees);
  const ImproveStats s = improve(r, options);

  const CheckResult c = check(r.mesh, CheckLevel::Geometry);
  EXPECT_TRUE(c.ok()) << c.message();
  const CheckResult cc = check_mesh_conformity(r, in.plc, co);
  EXPECT_TRUE(cc.ok()) << cc.message();
  EXPECT_EQ(r.surface_triangles, surface);
  EXPECT_EQ(r.face_marker.size(), 4 * r.mesh.num_tet_slots());
  EXPECT_TRUE(r.mesh.free_tets.empty());
  EXPECT_EQ(r.stats.tets, r.mesh.num_live_tets());
  EXPECT_EQ(s.tets_after, r.mesh.num_live_tets());
  // Regions: same ids, counts that add up, volumes unchanged.
  EXPECT_EQ(r.regions.size(), regions.size());
  std::size_t tets = 0;
  for (std::size_t i = 0; i < r.regions.size() && i < regions.size(); ++i) {
    EXPECT_EQ(r.regions[i].id, regions[i].id);
    EXPECT_NEAR(r.regions[i].volume, regions[i].volume, 1e-9 * std::abs(regions[i].volume));
    tets += r.regions[i].tets;
  }
  EXPECT_EQ(tets, r.mesh.num_live_tets());
  // The worst angle never gets worse; fewer tets below the target.
  const auto [worst_after, bad_after] = worst(r.mesh, options.min_dihedral_degrees);
  EXPECT_GE(worst_after, worst_before);
  EXPECT_LE(bad_after, bad_before);
  EXPECT_NEAR(s.min_dihedral_before, worst_before, 1e-9);
  EXPECT_NEAR(s.min_dihedral_after, worst_after, 1e-9);
  EXPECT_EQ(s.bad_before, bad_before);
  EXPECT_EQ(s.bad_after, bad_after);
  EXPECT_LE(s.bad_after, s.bad_before);
  std::printf(
      "%-24s -q %.3g: %zu -> %zu tets, min dihedral %.2f -> %.2f, <10 deg %zu -> %zu, "
      "<%g deg %zu -> %zu; 2-3 %zu 3-2 %zu 4-4 %zu edge %zu multi-face %zu smooth %zu "
      "perturb %zu insert %zu compound %zu; %d passes, %.2f s\n",
      p.filename().c_str(), ratio, s.tets_before, s.tets_after, s.min_dihedral_before,
      s.min_dihedral_after, s.below_before[1], s.below_after[1], options.min_dihedral_degrees,
      s.bad_before, s.bad_after, s.flips23, s.flips32, s.flips44, s.edge_removals,
      s.multi_face_removals, s.smoothed, s.perturbed, s.inserted, s.compound, s.passes, s.seconds);
  std::fflush(stdout);
  return s;
}

#define REQUIRE_DATA(p) \
  if (!fs::exists(p)) GTEST_SKIP() << (p) << " not found"

}  // namespace delmesh::test
