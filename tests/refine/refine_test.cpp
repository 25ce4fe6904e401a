// refine() end to end: PLCs meshed by mesh(), refined, then checked by the conformity checker
// and by an independent recount of the bounds (every tet meets them except the reported ones).

#include "delmesh/refine/refine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "delmesh/geom/measures.hpp"
#include "delmesh/io/read_plc.hpp"
#include "delmesh/mesh/check.hpp"
#include "delmesh/volume/check_mesh.hpp"
#include "delmesh/volume/mesh.hpp"
#include "volume/volume_test_util.hpp"

namespace delmesh {
namespace {

using test::add_box;

Plc box(double x, double y, double z) {
  Plc plc;
  const double lo[3] = {0, 0, 0}, hi[3] = {x, y, z};
  add_box(plc, lo, hi, 1);
  return plc;
}

/// Two unit boxes sharing the wall x = 1 (the wall is one facet of both), two regions.
Plc two_boxes() {
  Plc plc;
  for (int i = 0; i < 12; ++i)
    plc.add_point(static_cast<double>(i % 3), static_cast<double>((i / 3) % 2),
                  static_cast<double>(i / 6));
  // point (x,y,z) = index x + 3y + 6z
  auto id = [](int x, int y, int z) { return static_cast<std::uint32_t>(x + 3 * y + 6 * z); };
  plc.add_facet({id(0, 0, 0), id(0, 1, 0), id(1, 1, 0), id(1, 0, 0)}, 1);
  plc.add_facet({id(1, 0, 0), id(1, 1, 0), id(2, 1, 0), id(2, 0, 0)}, 1);
  plc.add_facet({id(0, 0, 1), id(1, 0, 1), id(1, 1, 1), id(0, 1, 1)}, 2);
  plc.add_facet({id(1, 0, 1), id(2, 0, 1), id(2, 1, 1), id(1, 1, 1)}, 2);
  plc.add_facet({id(0, 0, 0), id(1, 0, 0), id(1, 0, 1), id(0, 0, 1)}, 3);
  plc.add_facet({id(1, 0, 0), id(2, 0, 0), id(2, 0, 1), id(1, 0, 1)}, 3);
  plc.add_facet({id(0, 1, 0), id(0, 1, 1), id(1, 1, 1), id(1, 1, 0)}, 4);
  plc.add_facet({id(1, 1, 0), id(1, 1, 1), id(2, 1, 1), id(2, 1, 0)}, 4);
  plc.add_facet({id(0, 0, 0), id(0, 0, 1), id(0, 1, 1), id(0, 1, 0)}, 5);
  plc.add_facet({id(2, 0, 0), id(2, 1, 0), id(2, 1, 1), id(2, 0, 1)}, 6);
  plc.add_facet({id(1, 0, 0), id(1, 1, 0), id(1, 1, 1), id(1, 0, 1)}, 7);  // the wall
  PlcRegion a, b;
  a.point[0] = 0.5, a.point[1] = 0.5, a.point[2] = 0.5, a.attribute = 1, a.id = 1;
  b.point[0] = 1.5, b.point[1] = 0.5, b.point[2] = 0.5, b.attribute = 2, b.id = 2;
  plc.regions = {a, b};
  return plc;
}

struct Outcome {
  MeshResult mesh;
  RefineStats stats;
  std::size_t recount = 0;  ///< tets above a bound, counted here
};

double max_volume_for(const MeshResult& r, const RefineOptions& o, std::int32_t region) {
  double mv = o.max_volume;
  if (!o.region_max_volume) return mv;
  for (const auto& g : r.regions)
    if (g.id == region && g.max_volume > 0 && (mv < 0 || g.max_volume < mv)) mv = g.max_volume;
  return mv;
}

/// Mesh options as the CLI sets them before refining: the insert fill keeps its whole
/// tetrahedralization for refine().
MeshOptions keeping_full(bool keep = true, FillMethod fill = FillMethod::Insert) {
  MeshOptions mo;
  mo.keep_full_triangulation = keep;
  mo.fill = fill;
  return mo;
}

/// Mesh, refine, check; the recount of bad tets must equal the reported number. `edit` changes
/// the meshed result before refine().
Outcome run(const Plc& plc, const RefineOptions& o, const std::string& what,
            const MeshOptions& mo = keeping_full(),
            const std::function<void(MeshResult&)>& edit = nullptr) {
  Outcome out;
  out.mesh = mesh(plc, mo);
  if (edit) edit(out.mesh);
  const std::size_t before = out.mesh.mesh.num_live_tets();
  std::vector<double> region_volume;
  for (const auto& g : out.mesh.regions) region_volume.push_back(g.volume);
  const auto t0 = std::chrono::steady_clock::now();
  out.stats = refine(out.mesh, o);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const CheckResult c = check_mesh_conformity(out.mesh, plc);
  EXPECT_TRUE(c.ok()) << what << ":\n" << c.message();
  const CheckResult c2 = check(out.mesh.mesh);
  EXPECT_TRUE(c2.ok()) << what << ":\n" << c2.message();
  const TetMesh& m = out.mesh.mesh;
  EXPECT_EQ(m.free_tets.size(), 0u);
  EXPECT_EQ(out.mesh.face_marker.size(), 4 * m.num_tet_slots());
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    const double *a = m.point(m.vertex(t, 0)), *b = m.point(m.vertex(t, 1)),
                 *cc = m.point(m.vertex(t, 2)), *d = m.point(m.vertex(t, 3));
    bool bad =
        o.radius_edge_bound > 0 && geom::tet_radius_edge_ratio(a, b, cc, d) > o.radius_edge_bound;
    const double mv = max_volume_for(out.mesh, o, m.tet_region[t]);
    if (mv > 0 && geom::tet_signed_volume(a, b, cc, d) > mv) bad = true;
    if (bad) ++out.recount;
  }
  EXPECT_EQ(out.recount, out.stats.remaining_bad) << what;
  EXPECT_EQ(out.stats.tets_before, before);
  EXPECT_EQ(out.stats.tets_after, m.num_live_tets());
  EXPECT_EQ(out.mesh.regions.size(), region_volume.size());
  for (std::size_t i = 0; i < region_volume.size(); ++i)
    EXPECT_NEAR(out.mesh.regions[i].volume, region_volume[i], 1e-9 * (1 + region_volume[i]))
        << what << " region " << out.mesh.regions[i].id;
  std::printf(
      "[refine] %-28s q=%.3f V=%g: tets %zu -> %zu, points vol %zu facet %zu seg %zu, "
      "rejected %zu, remaining %zu, %.3f s\n",
      what.c_str(), o.radius_edge_bound, o.max_volume, before, out.stats.tets_after,
      out.stats.volume_points, out.stats.facet_points, out.stats.segment_points, out.stats.rejected,
      out.stats.remaining_bad, secs);
  for (std::size_t i = 0; i < out.stats.remaining.size() && i < 1; ++i)
    std::printf("[refine]   remaining: ratio %.2f: %s\n", out.stats.remaining[i].radius_edge,
                out.stats.remaining[i].reason.c_str());
  return out;
}

RefineOptions bound(double q, double v = -1) {
  RefineOptions o;
  o.radius_edge_bound = q;
  o.max_volume = v;
  return o;
}

TEST(Refine, UnitCube) {
  const Plc plc = box(1, 1, 1);
  for (double q : {2.0, 1.414}) {
    Outcome r = run(plc, bound(q), "unit cube");
    EXPECT_EQ(r.stats.remaining_bad, 0u);
  }
  Outcome r = run(plc, bound(2.0, 0.001), "unit cube");
  EXPECT_EQ(r.stats.remaining_bad, 0u);
  EXPECT_GE(r.stats.tets_after, 1000u);  // volume 1 in tets of at most 0.001
  EXPECT_GT(r.stats.volume_points, 0u);
  EXPECT_GT(r.stats.segment_points + r.stats.facet_points, 0u);
}

TEST(Refine, ThinLayer) {
  const Plc plc = box(1, 1, 0.02);
  for (double q : {2.0, 1.414}) {
    Outcome r = run(plc, bound(q), "thin box 1x1x0.02");
    EXPECT_EQ(r.stats.remaining_bad, 0u);
  }
}

TEST(Refine, TwoBoxesKeepRegions) {
  const Plc plc = two_boxes();
  for (double q : {2.0, 1.414}) {
    Outcome r = run(plc, bound(q, 0.01), "two boxes");
    EXPECT_EQ(r.stats.remaining_bad, 0u);
    ASSERT_EQ(r.mesh.regions.size(), 2u);
    for (const auto& g : r.mesh.regions) EXPECT_NEAR(g.volume, 1.0, 1e-9);
  }
}

TEST(Refine, ProgressAndSteinerLimit) {
  const Plc plc = box(1, 1, 1);
  RefineOptions o = bound(1.414, 0.0001);
  o.max_steiner_points = 50;
  std::size_t calls = 0;
  o.progress = [&](std::size_t, std::size_t) { ++calls; };
  Outcome r = run(plc, o, "cube, limit 50");
  EXPECT_TRUE(r.stats.steiner_limit_reached);
  EXPECT_EQ(r.stats.volume_points + r.stats.facet_points + r.stats.segment_points, 50u);
  EXPECT_GT(r.stats.remaining_bad, 0u);
  EXPECT_GE(calls, 1u);
  RefineOptions bad;
  bad.radius_edge_bound = 0.9;
  MeshResult m = mesh(plc);
  EXPECT_THROW(refine(m, bad), std::invalid_argument);
}

std::string shared(const std::string& rel) {
  return std::string(DELMESH_SHARED_DATA) + "/tetgen-tests/" + rel;
}

TEST(Refine, TetgenExample) {
  const std::string path = shared("tetgen/example.poly");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  const Plc plc = io::read_plc(path);
  for (double q : {2.0, 1.414}) {
    RefineOptions o = bound(q);
    o.region_max_volume = false;  // TetGen's -pq (regions' bounds only with -a)
    Outcome r = run(plc, o, "example.poly, no region bounds");
    EXPECT_EQ(r.stats.remaining_bad, 0u);
  }
  for (double q : {2.0, 1.414}) {
    Outcome r = run(plc, bound(q), "example.poly");
    EXPECT_EQ(r.stats.remaining_bad, 0u);
    for (const auto& rb : r.stats.remaining)
      EXPECT_NE(rb.reason.find("small input angle at vertex"), std::string::npos) << rb.reason;
  }
}

// The insert fill keeps the Delaunay tetrahedralization of all mesh vertices when asked
// (outside tets and ghosts tagged, the domain tets in the mesh's order), and refine() starts
// from it; without it (not asked for, the front fill) or when it does not match the mesh,
// refine() computes it again. Every way ends in a valid refined mesh.
TEST(Refine, FullTriangulationHandedOver) {
  std::vector<std::pair<std::string, Plc>> inputs = {{"two boxes", two_boxes()},
                                                     {"thin box", box(1, 1, 0.02)}};
  const std::string path = shared("tetgen/example.poly");
  if (std::filesystem::exists(path)) inputs.push_back({"example.poly", io::read_plc(path)});
  for (const auto& [name, plc] : inputs) {
    const MeshResult kept = mesh(plc, keeping_full());
    const TetMesh& f = kept.full_triangulation;
    ASSERT_GT(f.num_tet_slots(), kept.mesh.num_tet_slots()) << name;
    const CheckResult cf = check(f);
    EXPECT_TRUE(cf.ok()) << name << ":\n" << cf.message();
    EXPECT_EQ(f.coords, kept.mesh.coords) << name;
    std::size_t domain = 0, ghosts = 0;
    for (TetId t = 0; t < f.num_tet_slots(); ++t) {
      ghosts += f.is_ghost(t);
      if (f.tet_region[t] == kOutsideRegionTag) continue;
      EXPECT_FALSE(f.is_ghost(t)) << name;
      ASSERT_LT(domain, kept.mesh.num_tet_slots()) << name;
      for (int i = 0; i < 4; ++i) EXPECT_EQ(f.vertex(t, i), kept.mesh.vertex(domain, i)) << name;
      EXPECT_EQ(f.tet_region[t], kept.mesh.tet_region[domain]) << name;
      ++domain;
    }
    EXPECT_EQ(domain, kept.mesh.num_tet_slots()) << name;
    EXPECT_GT(ghosts, 0u) << name;
    EXPECT_EQ(mesh(plc).full_triangulation.num_tet_slots(), 0u) << name;
    EXPECT_EQ(mesh(plc, keeping_full(true, FillMethod::Front)).full_triangulation.num_tet_slots(),
              0u)
        << name;

    const RefineOptions o = bound(1.414);
    Outcome a = run(plc, o, name + ", handed over");
    EXPECT_TRUE(a.stats.handed_over) << name;
    EXPECT_TRUE(a.stats.crossing) << name;
    EXPECT_EQ(a.mesh.full_triangulation.num_tet_slots(), 0u) << name;
    EXPECT_EQ(a.stats.remaining_bad, 0u) << name;
    Outcome b = run(plc, o, name + ", computed again", keeping_full(false));
    EXPECT_FALSE(b.stats.handed_over) << name;
    EXPECT_TRUE(b.stats.crossing) << name;
    Outcome c = run(plc, o, name + ", front fill", keeping_full(true, FillMethod::Front));
    EXPECT_FALSE(c.stats.handed_over) << name;
    EXPECT_TRUE(c.stats.crossing) << name;
    // Not matching the mesh: a domain tet tagged outside (missing), two vertices swapped.
    Outcome d = run(plc, o, name + ", a domain tet missing", keeping_full(), [](MeshResult& r) {
      TetMesh& ft = r.full_triangulation;
      for (TetId t = 0; t < ft.num_tet_slots(); ++t)
        if (ft.tet_region[t] != kOutsideRegionTag) {
          ft.tet_region[t] = kOutsideRegionTag;
          break;
        }
    });
    EXPECT_FALSE(d.stats.handed_over) << name;
    EXPECT_TRUE(d.stats.crossing) << name;
    Outcome e = run(plc, o, name + ", renumbered", keeping_full(), [](MeshResult& r) {
      std::swap_ranges(r.full_triangulation.coords.begin(), r.full_triangulation.coords.begin() + 3,
                       r.full_triangulation.coords.begin() + 3);
    });
    EXPECT_FALSE(e.stats.handed_over) << name;
    EXPECT_TRUE(e.stats.crossing) << name;
    EXPECT_EQ(b.stats.remaining_bad + c.stats.remaining_bad + d.stats.remaining_bad +
                  e.stats.remaining_bad,
              0u)
        << name;
  }
}

TEST(Refine, SmallAnglesTerminate) {
  for (const char* name :
       {"wedge-1.smesh", "wedge-2.smesh", "wedge-5.smesh", "wedge-7.smesh", "wedge-10.smesh",
        "slit-1.smesh", "slit-2.smesh", "slit-5.smesh", "slit-7.smesh", "slit-10.smesh",
        "spike-1-7.smesh", "spike-1-10.smesh", "spike-2-7.smesh", "spike-2-10.smesh",
        "spike-5-7.smesh", "spike-5-10.smesh", "spike-10-4.smesh", "spike-10-7.smesh",
        "spike-10-10.smesh"}) {
    const std::string path = shared(std::string("testingdrafts/") + name);
    if (!std::filesystem::exists(path)) continue;
    const Plc plc = io::read_plc(path);
    for (double q : {2.0, 1.414}) {
      Outcome r = run(plc, bound(q), name);
      EXPECT_FALSE(r.stats.steiner_limit_reached) << name;
      const TetMesh& m = r.mesh.mesh;
      // Every tet left bad is explained by a small input angle: the reason names it, and the
      // tet is at least as large as the width the angle leaves at the tet's distance from it
      // (distance * sin(angle)), i.e. the tet sits in the narrow part the angle makes.
      for (const auto& rb : r.stats.remaining) {
        const std::size_t at = rb.reason.find("small input angle at vertex");
        ASSERT_NE(at, std::string::npos) << name << ": " << rb.reason;
        unsigned vertex = 0;
        double degrees = 0;
        ASSERT_EQ(std::sscanf(rb.reason.c_str() + at, "small input angle at vertex %u: %lf",
                              &vertex, &degrees),
                  2)
            << rb.reason;
        const std::size_t dat = rb.reason.rfind("distance ");
        ASSERT_NE(dat, std::string::npos) << rb.reason;
        const double dist = std::stod(rb.reason.substr(dat + 9));
        const double* p[4];
        for (int i = 0; i < 4; ++i) p[i] = m.point(rb.vertices[i]);
        const double longest = geom::tet_longest_edge(p[0], p[1], p[2], p[3]);
        EXPECT_LT(degrees, 60.0) << rb.reason;
        EXPECT_GE(longest, dist * std::sin(degrees * M_PI / 180.0)) << name << ": " << rb.reason;
      }
    }
  }
}

}  // namespace
}  // namespace delmesh

namespace delmesh {
namespace {

std::size_t below(const TetMesh& m, double degrees) {
  std::size_t n = 0;
  for (TetId t = 0; t < m.num_tet_slots(); ++t)
    n += geom::tet_min_dihedral(m.point(m.vertex(t, 0)), m.point(m.vertex(t, 1)),
                                m.point(m.vertex(t, 2)), m.point(m.vertex(t, 3))) < degrees;
  return n;
}

// Sliver-aware refinement: circumcentres of good tets below 10 degrees go in where they are
// admissible; the mesh stays conforming and Delaunay, the bound holds, fewer slivers remain.
TEST(Refine, SliverAware) {
  const std::string path = shared("tetgen/example.poly");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  const Plc plc = io::read_plc(path);
  RefineOptions plain = bound(1.414);  // with the region list's volume bounds (24 000 tets)
  RefineOptions aware = plain;
  aware.sliver_dihedral_degrees = 10;
  Outcome a = run(plc, plain, "example.poly q1.414");
  Outcome b = run(plc, aware, "example.poly q1.414 slivers 10");
  EXPECT_EQ(a.stats.sliver_points, 0u);
  EXPECT_GT(b.stats.sliver_points, 0u);
  EXPECT_EQ(b.stats.remaining_bad, 0u);
  const CheckResult d = check(b.mesh.mesh, CheckLevel::Delaunay);
  EXPECT_TRUE(d.ok()) << d.message();
  const std::size_t na = below(a.mesh.mesh, 10), nb = below(b.mesh.mesh, 10);
  std::printf(
      "[refine] example.poly q1.414: tets below 10 degrees %zu of %zu, sliver-aware %zu of %zu\n",
      na, a.mesh.mesh.num_live_tets(), nb, b.mesh.mesh.num_live_tets());
  EXPECT_LT(nb, na);
}

// Target edge lengths per vertex (TetGen's -m): a cube with 0.2 everywhere except 0.04 at the
// origin. Every tet ends below its vertices' mean target, and the mesh grades towards the
// origin.
TEST(Refine, SizeTargets) {
  const Plc plc = box(1, 1, 1);
  MeshResult r = mesh(plc);
  RefineOptions o = bound(2.0);
  o.vertex_size.assign(r.mesh.num_vertices(), 0.2);
  for (VertexId v = 0; v < r.mesh.num_vertices(); ++v) {
    const double* p = r.mesh.point(v);
    if (p[0] == 0 && p[1] == 0 && p[2] == 0) o.vertex_size[v] = 0.04;
  }
  RefineOptions wrong = o;
  wrong.vertex_size.pop_back();
  MeshResult copy = r;
  EXPECT_THROW(refine(copy, wrong), std::invalid_argument);

  const RefineStats st = refine(r, o);
  EXPECT_EQ(st.remaining_bad, 0u);
  const CheckResult c = check_mesh_conformity(r, plc);
  EXPECT_TRUE(c.ok()) << c.message();
  const TetMesh& m = r.mesh;
  double near_sum = 0, far_sum = 0;
  std::size_t near = 0, far = 0, too_long = 0;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    double longest = 0, dist = 0;
    for (const auto& e : geom::kTetEdges)
      longest =
          std::max(longest, geom::distance(m.point(m.vertex(t, e[0])), m.point(m.vertex(t, e[1]))));
    for (int i = 0; i < 4; ++i)
      dist += 0.25 * geom::norm(geom::Vec3{m.point(m.vertex(t, i))[0], m.point(m.vertex(t, i))[1],
                                           m.point(m.vertex(t, i))[2]});
    too_long += longest > 0.2 * (1 + 1e-12);
    if (dist < 0.15) near_sum += longest, ++near;
    if (dist > 0.8) far_sum += longest, ++far;
  }
  EXPECT_EQ(too_long, 0u);
  ASSERT_GT(near, 0u);
  ASSERT_GT(far, 0u);
  EXPECT_LT(near_sum / near, 0.6 * (far_sum / far));
  std::printf("[refine] size targets 0.2 / 0.04: %zu tets, mean longest edge near %.3f far %.3f\n",
              m.num_live_tets(), near_sum / near, far_sum / far);
}

}  // namespace
}  // namespace delmesh

namespace delmesh {
namespace {

// Inputs that once came out of refinement non-conforming (a region meeting the outside across
// a face that was no surface triangle): every run must pass the checker, whether the crossing
// run succeeds or starts over conservatively.
TEST(Refine, RegressionInputsStayConforming) {
  const std::string root = DELMESH_SHARED_DATA;
  for (const char* rel : {"thingi10k-small/clean/53427.stl", "multi-region-gmsh/multi_solid.stl",
                          "tetgen-tests/cgal/step.off"}) {
    const std::string path = root + "/" + rel;
    if (!std::filesystem::exists(path)) continue;
    const Plc plc = io::read_plc(path);
    for (double q : {2.0, 1.414}) {
      Outcome r = run(plc, bound(q), rel);
      EXPECT_EQ(r.stats.label_conflicts, 0u) << rel;
      if (r.stats.restarted) {
        EXPECT_FALSE(r.stats.restart_reason.empty()) << rel;
      }
    }
  }
}

}  // namespace
}  // namespace delmesh
