// check_plc on real inputs of ../shared/data: the Thingi10K defect classes (index.json,
// stats.txt), TetGen's and CGAL's examples and the multi-region surfaces. Reads through the io
// layer, so this file builds into its own executable (tests/surface/CMakeLists.txt).

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "delmesh/io/read_plc.hpp"
#include "delmesh/surface/plc_check.hpp"

namespace fs = std::filesystem;
using delmesh::check_plc;
using delmesh::Plc;
using delmesh::PlcCheckReport;
using K = delmesh::PlcProblemKind;

namespace {

const fs::path kShared = DELMESH_SHARED_DATA;

#define REQUIRE_SHARED()                                                                \
  do {                                                                                  \
    if (!fs::exists(kShared)) GTEST_SKIP() << "shared data folder absent: " << kShared; \
  } while (0)

/// One line of thingi10k-small/stats.txt: counts of boundary (bnd), non-manifold (nm) and
/// degenerate (deg) elements found by the data set's own tool.
struct Stats {
  std::size_t v = 0, f = 0, bnd = 0, nm = 0, deg = 0;
  bool closed = false;
};

std::map<std::string, Stats> thingi_stats() {
  std::map<std::string, Stats> rows;
  std::ifstream in(kShared / "thingi10k-small/stats.txt");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string name, size, field;
    ls >> name >> size;
    Stats s;
    while (ls >> field) {
      auto eq = field.find('=');
      if (field == "CLOSED") s.closed = true;
      if (eq == std::string::npos) continue;
      const std::string key = field.substr(0, eq);
      const std::size_t value = std::stoul(field.substr(eq + 1));
      if (key == "V") s.v = value;
      if (key == "F") s.f = value;
      if (key == "bnd") s.bnd = value;
      if (key == "nm") s.nm = value;
      if (key == "deg") s.deg = value;
    }
    rows[name] = s;
  }
  return rows;
}

std::string counts(const PlcCheckReport& r) {
  std::string s;
  for (std::size_t k = 0; k < delmesh::kNumPlcProblemKinds; ++k)
    s.append(" ").append(std::to_string(r.counts[k]));
  return s;
}

}  // namespace

TEST(PlcCheckData, ThingiDefectClassesGiveTheirProblem) {
  REQUIRE_SHARED();
  auto stats = thingi_stats();
  ASSERT_EQ(stats.size(), 160u);
  std::size_t n_clean = 0, n_holes = 0, n_self = 0, n_nonman = 0;
  for (const auto& [name, st] : stats) {
    SCOPED_TRACE(name);
    Plc plc = delmesh::io::read_plc((kShared / "thingi10k-small" / name).string());
    PlcCheckReport r = check_plc(plc);
    const std::string cls = name.substr(0, name.find('/'));
    const bool degenerate = st.deg > 0 || r.count(K::DegenerateFacet) > 0;
    // The data set's own edge counts (stats.txt) agree with ours when no triangle degenerates
    // (its tool and ours count edges of degenerate triangles differently).
    if (!degenerate) {
      EXPECT_EQ(r.count(K::OpenEdge), st.bnd) << r.summary();
      // Its non-manifold edges are every edge in more than two triangles: ours plus the triple
      // lines.
      EXPECT_EQ(r.count(K::NonManifoldEdge) + r.triple_lines, st.nm) << r.summary();
    }
    if (cls == "clean") {
      EXPECT_TRUE(r.problems.empty()) << r.summary();
      ++n_clean;
    } else if (cls == "holes" || cls == "many_small_holes") {
      // Three files close their holes with triangles collapsed onto an edge: there the
      // degenerate triangles are what is reported.
      EXPECT_GT(r.count(K::OpenEdge) + r.count(K::DegenerateFacet), 0u) << r.summary();
      if (!degenerate) {
        EXPECT_GT(r.count(K::OpenEdge), 0u) << r.summary();
      }
      EXPECT_TRUE(r.has_errors());
      ++n_holes;
    } else if (cls == "self_intersecting") {
      EXPECT_GT(r.count(K::IntersectingFacets), 0u) << r.summary();
      ++n_self;
    } else if (cls == "non_manifold") {
      // Thingi10K's "non-manifold" covers edges in more than two triangles, vertices joining
      // separate fans, and inconsistent orientation; some files also degenerate or intersect.
      const std::size_t specific = r.count(K::NonManifoldEdge) + r.triple_lines +
                                   r.count(K::NonManifoldVertex) +
                                   r.count(K::InconsistentOrientation) +
                                   r.count(K::DegenerateFacet) + r.count(K::IntersectingFacets);
      EXPECT_GT(specific, 0u) << r.summary();
      ++n_nonman;
    } else if (cls == "multiple_components" && st.closed && !degenerate) {
      EXPECT_FALSE(r.has_errors()) << r.summary();
    }
  }
  EXPECT_EQ(n_clean, 20u);
  EXPECT_EQ(n_holes, 40u);
  EXPECT_EQ(n_self, 20u);
  EXPECT_EQ(n_nonman, 20u);
}

TEST(PlcCheckData, TetgenAndCgalInputs) {
  REQUIRE_SHARED();
  // Valid inputs: no errors.
  for (const char* f :
       {"tetgen-tests/tetgen/example.poly", "tetgen-tests/testingdrafts/stanfordbunny.smesh",
        "tetgen-tests/cgal/am.off", "tetgen-tests/cgal/u_arch.off", "tetgen-tests/cgal/step.off",
        "tetgen-tests/meshlab/casting.off", "tetgen-tests/meshlab/ascii-screwdriver.ply",
        "tetgen-tests/meshlab/knot_max_simplified.stl"}) {
    SCOPED_TRACE(f);
    PlcCheckReport r = check_plc(delmesh::io::read_plc((kShared / f).string()));
    EXPECT_FALSE(r.has_errors()) << r.summary();
  }
  for (const auto& entry : fs::directory_iterator(kShared / "tetgen-tests/testingdrafts")) {
    if (entry.path().extension() != ".smesh") continue;
    SCOPED_TRACE(entry.path().string());
    PlcCheckReport r = check_plc(delmesh::io::read_plc(entry.path().string()));
    EXPECT_FALSE(r.has_errors()) << r.summary();
    EXPECT_EQ(r.count(K::NonManifoldEdge), 0u);
    EXPECT_EQ(r.triple_lines, 0u);
  }
  // TetGen's example: two boxes inside a box, touching its walls (facet holes), 8 edges in three
  // facets.
  PlcCheckReport ex =
      check_plc(delmesh::io::read_plc((kShared / "tetgen-tests/tetgen/example.poly").string()));
  EXPECT_EQ(ex.count(K::NonManifoldEdge), 0u) << ex.summary();
  EXPECT_EQ(ex.triple_lines, 8u) << ex.summary();
  // CGAL's cubes.off: two cubes sharing an edge (4 facets on it).
  PlcCheckReport cubes =
      check_plc(delmesh::io::read_plc((kShared / "tetgen-tests/cgal/cubes.off").string()));
  EXPECT_FALSE(cubes.has_errors()) << cubes.summary();
  EXPECT_EQ(cubes.count(K::NonManifoldEdge), 0u) << cubes.summary();
  EXPECT_EQ(cubes.triple_lines, 1u);
  // CGAL's elephant.mesh (two subdomains): one triangle of the interface lacks a neighbour —
  // counted independently of delmesh: edge (759, 981) (1-based) is in one triangle only.
  PlcCheckReport el =
      check_plc(delmesh::io::read_plc((kShared / "tetgen-tests/cgal/elephant.mesh").string()));
  ASSERT_EQ(el.count(K::OpenEdge), 1u) << el.summary();
  EXPECT_EQ(el.count(K::NonManifoldEdge) + el.triple_lines, 2u);
  for (const auto& p : el.problems)
    if (p.kind == K::OpenEdge) {
      EXPECT_EQ((std::array<std::uint32_t, 2>{758, 980}), p.vertices);
    }
}

TEST(PlcCheckData, MultiRegionSurfaces) {
  REQUIRE_SHARED();
  // Three surfaces of a two-volume model, each open on its own; together closed, with the
  // triple line where they meet used by three facets.
  Plc all;
  int marker = 0;
  for (const char* f : {"sp2tmp01_1.stl", "sp2tmp01_2.stl", "sp2tmp01_3.stl"}) {
    Plc part = delmesh::io::read_plc((kShared / "multi-region-gmsh" / f).string());
    EXPECT_GT(check_plc(part).count(K::OpenEdge), 0u) << f;
    delmesh::append_plc(all, part, marker);
    marker += 1;
  }
  PlcCheckReport r = check_plc(all);
  EXPECT_GT(r.count(K::DuplicateVertex), 0u);
  EXPECT_FALSE(r.has_errors()) << r.summary();
  EXPECT_EQ(r.count(K::NonManifoldEdge), 0u) << r.summary();
  EXPECT_EQ(r.triple_lines, 13u) << r.summary();
  delmesh::MergedPlc merged = delmesh::merge_duplicate_vertices(all);
  PlcCheckReport rm = check_plc(merged.plc);
  EXPECT_EQ(rm.count(K::DuplicateVertex), 0u);
  EXPECT_FALSE(rm.has_errors()) << rm.summary();

  // One file with five solids; the interface is listed twice (solids 3 and 4).
  Plc multi = delmesh::io::read_plc((kShared / "multi-region-gmsh/multi_solid.stl").string());
  PlcCheckReport rs = check_plc(multi);
  EXPECT_FALSE(rs.has_errors()) << rs.summary();
  EXPECT_EQ(rs.count(K::DuplicateFacet), 23u);
  std::vector<std::uint32_t> kept;
  Plc unique = delmesh::remove_duplicate_facets(multi, &kept);
  EXPECT_EQ(unique.num_facets(), multi.num_facets() - 23);
  EXPECT_EQ(kept.size(), unique.num_facets());
  EXPECT_EQ(check_plc(unique).count(K::DuplicateFacet), 0u);
}

TEST(PlcCheckData, ThingiTable) {
  REQUIRE_SHARED();
  if (!std::getenv("PLC_TABLE")) GTEST_SKIP() << "set PLC_TABLE=1 to print the table";
  auto stats = thingi_stats();
  for (const auto& [name, st] : stats) {
    Plc plc = delmesh::io::read_plc((kShared / "thingi10k-small" / name).string());
    PlcCheckReport r = check_plc(plc);
    std::printf("%-34s bnd=%zu nm=%zu deg=%zu |%s\n", name.c_str(), st.bnd, st.nm, st.deg,
                counts(r).c_str());
  }
}

TEST(PlcCheckData, Explain) {
  REQUIRE_SHARED();
  const char* f = std::getenv("PLC_EXPLAIN");
  if (!f) GTEST_SKIP();
  Plc plc = delmesh::io::read_plc(f);
  PlcCheckReport r = check_plc(plc);
  std::printf("%s", r.summary().c_str());
  for (const auto& p : r.problems)
    if (!delmesh::is_error(p.kind)) std::printf("  %s\n", p.message.c_str());
}
