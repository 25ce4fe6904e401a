/// The demo's MOS transistor: a valid PLC (no errors from check_plc), the regions and contacts it
/// declares, and a mesh whose regions have the boxes' volumes.

#include "apps/cli/mosfet.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "delmesh/geom/measures.hpp"
#include "delmesh/mesh/check.hpp"
#include "delmesh/refine/refine.hpp"
#include "delmesh/surface/plc_check.hpp"
#include "delmesh/volume/check_mesh.hpp"
#include "delmesh/volume/mesh.hpp"

namespace {

using namespace delmesh;
using namespace delmesh::cli;

TEST(Mosfet, IsAValidPlc) {
  const Plc plc = mosfet_plc();
  EXPECT_NO_THROW(plc.validate_indices());
  EXPECT_EQ(plc.num_points(), 32u);
  EXPECT_EQ(plc.num_facets(), 29u);
  EXPECT_EQ(plc.regions.size(), 5u);
  const PlcCheckReport report = check_plc(plc);
  EXPECT_FALSE(report.has_errors()) << report.summary();
  EXPECT_EQ(report.num_errors(), 0u);
  // Every interface is one facet: nothing is listed twice, no point is repeated.
  EXPECT_EQ(report.count(PlcProblemKind::DuplicateFacet), 0u) << report.summary();
  EXPECT_EQ(report.count(PlcProblemKind::DuplicateVertex), 0u) << report.summary();
  EXPECT_EQ(report.count(PlcProblemKind::OpenEdge), 0u);
  EXPECT_EQ(report.count(PlcProblemKind::IntersectingFacets), 0u);
  EXPECT_GT(report.num_triangles_tested, 0u);
  // Edges where the wells, the oxide and the silicon surface meet carry 3 or 4 facets: triple
  // lines of a multi-region input, counted, not warned about.
  EXPECT_GT(report.triple_lines, 0u);
  EXPECT_EQ(report.count(PlcProblemKind::NonManifoldEdge), 0u) << report.summary();
}

TEST(Mosfet, MarkersAndRegions) {
  const Plc plc = mosfet_plc();
  std::map<int, int> facets_per_marker;
  for (int m : plc.facet_markers) ++facets_per_marker[m];
  for (int contact : {kSourceContact, kDrainContact, kGateContact, kBulkContact}) {
    EXPECT_EQ(facets_per_marker[contact], 1) << contact;
  }
  EXPECT_EQ(facets_per_marker[kSubstrateSide], 4);
  EXPECT_EQ(facets_per_marker[kOxideSide], 4);
  EXPECT_EQ(facets_per_marker[kGateSide], 4);
  EXPECT_EQ(facets_per_marker[kSourceJunction], 5);
  EXPECT_EQ(facets_per_marker[kDrainJunction], 5);
  for (const auto& [marker, n] : facets_per_marker) {
    EXPECT_STRNE(mosfet_marker_name(marker), "") << marker;
  }
  // The silicon surface is the one facet with two loops and a hole point.
  std::size_t with_hole = 0;
  for (std::size_t f = 0; f < plc.num_facets(); ++f) {
    if (plc.facet_num_holes(f) == 0) continue;
    ++with_hole;
    EXPECT_EQ(plc.facet_markers[f], kSiliconSurface);
    EXPECT_EQ(plc.facet_num_polygons(f), 2u);
  }
  EXPECT_EQ(with_hole, 1u);

  const std::vector<MosfetRegionInfo> info = mosfet_regions();
  ASSERT_EQ(info.size(), plc.regions.size());
  std::set<int> ids;
  for (std::size_t i = 0; i < info.size(); ++i) {
    EXPECT_EQ(plc.regions[i].id, info[i].id);
    EXPECT_EQ(plc.regions[i].attribute, info[i].id);
    EXPECT_GT(info[i].volume, 0);
    ids.insert(info[i].id);
  }
  EXPECT_EQ(ids, (std::set<int>{1, 2, 3, 4, 5}));

  // The oxide is thin: its thickness (volume / the gate's footprint) is the gate length / 50.
  // Gate length 1 and footprint 1 x 1 in this geometry, so oxide volume = 1/50.
  EXPECT_NEAR(info[kGateOxide - 1].volume, 1.0 / 50, 1e-15);
  double zmin = 1e9, zmax = -1e9;
  for (std::size_t i = 0; i < plc.num_points(); ++i) {
    zmin = std::min(zmin, plc.point(i)[2]);
    zmax = std::max(zmax, plc.point(i)[2]);
  }
  double total = 0;
  for (const MosfetRegionInfo& r : info) total += r.volume;
  // Substrate 3 x 2 x 1 plus oxide and gate on a 1 x 1 footprint.
  EXPECT_NEAR(total, 6.0 + (zmax - 0.0), 1e-12);
  EXPECT_EQ(zmin, -1.0);
}

void expect_mesh_matches_geometry(const Plc& plc, const MeshResult& r) {
  const CheckResult valid = check(r.mesh, CheckLevel::Delaunay);
  EXPECT_TRUE(valid.ok()) << valid.message();
  const CheckResult conforming = check_mesh_conformity(r, plc);
  EXPECT_TRUE(conforming.ok()) << conforming.message();
  const std::vector<MosfetRegionInfo> info = mosfet_regions();
  ASSERT_EQ(r.regions.size(), info.size());
  std::size_t tets = 0;
  for (std::size_t i = 0; i < info.size(); ++i) {
    EXPECT_EQ(r.regions[i].id, info[i].id);
    EXPECT_GT(r.regions[i].tets, 0u) << info[i].name;
    EXPECT_NEAR(r.regions[i].volume, info[i].volume, 1e-9 * info[i].volume) << info[i].name;
    tets += r.regions[i].tets;
  }
  EXPECT_EQ(tets, r.stats.tets);
  // Every marker of the input appears on the surface.
  std::set<int> input_markers(plc.facet_markers.begin(), plc.facet_markers.end());
  std::set<int> surface_markers;
  for (std::uint32_t f : r.surface_facet) surface_markers.insert(plc.facet_markers[f]);
  EXPECT_EQ(surface_markers, input_markers);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(Mosfet, MeshedRegionsHaveTheirVolumes) {
  const Plc plc = mosfet_plc();
  const MeshResult insert = mesh(plc);
  expect_mesh_matches_geometry(plc, insert);

  MeshOptions front_options;
  front_options.fill = FillMethod::Front;
  const MeshResult front = mesh(plc, front_options);
  expect_mesh_matches_geometry(plc, front);
  EXPECT_EQ(front.stats.tets, insert.stats.tets);
  EXPECT_EQ(front.stats.vertices, insert.stats.vertices);
}

// The thin gate oxide refines like everything else: a point on one of its faces removes faces
// of the other side from the tetrahedralization, which are split in turn (lost subfacets), so
// every tet meets the bound and the regions keep their volumes.
TEST(Mosfet, RefinesThinOxideToTheBound) {
  const Plc plc = mosfet_plc();
  MeshResult r = mesh(plc);
  RefineOptions options;
  options.radius_edge_bound = 2.0;
  const RefineStats stats = refine(r, options);
  EXPECT_FALSE(stats.restarted) << stats.restart_reason;
  EXPECT_TRUE(stats.crossing);
  EXPECT_GT(stats.lost_subfacets, 0u);
  EXPECT_EQ(stats.label_conflicts, 0u);
  EXPECT_EQ(stats.remaining_bad, 0u);
  expect_mesh_matches_geometry(plc, r);
  std::size_t bad = 0, oxide = 0;
  for (TetId t = 0; t < r.mesh.num_tet_slots(); ++t) {
    const double ratio = geom::tet_radius_edge_ratio(
        r.mesh.point(r.mesh.vertex(t, 0)), r.mesh.point(r.mesh.vertex(t, 1)),
        r.mesh.point(r.mesh.vertex(t, 2)), r.mesh.point(r.mesh.vertex(t, 3)));
    bad += ratio > 2.0 * (1 + 1e-12);
    oxide += r.mesh.tet_region[t] == kGateOxide;
  }
  EXPECT_EQ(bad, 0u);
  // A tet of ratio <= 2 in a layer of thickness 1/50 has edges of that order: many of them.
  EXPECT_GT(oxide, 1000u);
}

}  // namespace
