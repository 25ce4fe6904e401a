/// generate(): the whole pipeline through its one entry point, checked against the stages
/// called one by one, the library's validity checkers, exact orientation, and a scaled copy of
/// the same input.

#include "delmesh/pipeline/generate.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "delmesh/delmesh.hpp"
#include "delmesh/geom/predicates.hpp"

namespace delmesh {
namespace {

/// The box [lo, hi]: 8 points, 6 quads oriented outwards with markers m0 .. m0+5.
void add_box(Plc& plc, const std::array<double, 3>& lo, const std::array<double, 3>& hi, int m0) {
  const auto base = static_cast<std::uint32_t>(plc.num_points());
  for (int i = 0; i < 8; ++i) {
    plc.add_point(i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]);
  }
  const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int f = 0; f < 6; ++f) {
    plc.add_facet({base + quads[f][0], base + quads[f][1], base + quads[f][2], base + quads[f][3]},
                  m0 + f);
  }
}

/// Two regions: a 4 x 2 x 2 block with a smaller block inside it (an interface).
Plc nested_boxes(double scale = 1.0) {
  Plc plc;
  add_box(plc, {0, 0, 0}, {4 * scale, 2 * scale, 2 * scale}, 1);
  add_box(plc, {1 * scale, 0.5 * scale, 0.5 * scale}, {2.5 * scale, 1.5 * scale, 1.25 * scale}, 11);
  plc.regions.push_back({{0.5 * scale, 0.25 * scale, 0.25 * scale}, 1, 1, -1});
  plc.regions.push_back({{1.5 * scale, 1 * scale, 1 * scale}, 2, 2, -1});
  return plc;
}

void expect_valid(const Mesh& m) {
  const CheckResult r = m.check();
  EXPECT_TRUE(r.ok()) << r.message();
  // Every tet positively oriented, by the exact predicate (not the checker's own code path).
  const std::span<const double> xyz = m.points();
  const std::span<const VertexId> t = m.tets();
  ASSERT_EQ(t.size(), 4 * m.num_tets());
  for (std::size_t i = 0; i < m.num_tets(); ++i) {
    const double* p[4];
    for (int k = 0; k < 4; ++k) p[k] = xyz.data() + 3 * std::size_t(t[4 * i + k]);
    ASSERT_EQ(geom::orient3d(p[0], p[1], p[2], p[3]), Sign::Positive) << "tet " << i;
  }
  EXPECT_EQ(m.tet_regions().size(), m.num_tets());
  EXPECT_EQ(m.boundary_faces().size(), 3 * m.num_boundary_faces());
  EXPECT_EQ(m.face_markers().size(), m.num_boundary_faces());
}

/// Sorted vertex quadruples with regions, in input-point numbers where the vertex is an input
/// point, so meshes of differently numbered runs compare.
std::vector<std::array<long long, 5>> canonical(const Mesh& m) {
  std::vector<std::array<long long, 5>> out;
  for (std::size_t i = 0; i < m.num_tets(); ++i) {
    std::array<long long, 5> t{};
    for (int k = 0; k < 4; ++k) t[k] = m.tets()[4 * i + k];
    std::sort(t.begin(), t.begin() + 4);
    t[4] = m.tet_regions()[i];
    out.push_back(t);
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Generate, WithoutBoundIsDelaunayAndConforming) {
  const Plc plc = nested_boxes();
  GenerateOptions o;
  o.check = true;
  const Mesh m = generate(plc, o);
  expect_valid(m);
  EXPECT_TRUE(m.report().delaunay);
  EXPECT_FALSE(m.report().refined);
  EXPECT_TRUE(m.report().checked);
  EXPECT_TRUE(m.report().valid());
  ASSERT_EQ(m.regions().size(), 2u);
  EXPECT_NEAR(m.regions()[0].volume + m.regions()[1].volume, 16.0, 1e-12);
  EXPECT_NEAR(m.regions()[1].volume, 1.5 * 1 * 0.75, 1e-12);
  // Markers of both boxes appear on the boundary: 1..6 outside, 11..16 on the interface.
  std::vector<int> markers(m.face_markers().begin(), m.face_markers().end());
  std::sort(markers.begin(), markers.end());
  markers.erase(std::unique(markers.begin(), markers.end()), markers.end());
  EXPECT_EQ(markers, (std::vector<int>{1, 2, 3, 4, 5, 6, 11, 12, 13, 14, 15, 16}));
  // Input points map to mesh vertices with the same coordinates.
  ASSERT_EQ(m.input_vertex().size(), plc.num_points());
  for (std::size_t i = 0; i < plc.num_points(); ++i) {
    const VertexId v = m.input_vertex()[i];
    ASSERT_NE(v, kNone);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.points()[3 * v + k], plc.points[3 * i + k]);
  }
}

TEST(Generate, RefinedAndImprovedMeetsTheBounds) {
  GenerateOptions o;
  o.radius_edge = 1.414;
  o.max_volume = 0.05;
  o.check = true;
  const Mesh m = generate(nested_boxes(), o);
  expect_valid(m);
  EXPECT_TRUE(m.report().refined);
  EXPECT_TRUE(m.report().improved);
  EXPECT_TRUE(m.report().valid());
  EXPECT_EQ(m.report().refine.remaining_bad, 0u);
  EXPECT_GT(m.quality().min_dihedral, 10.0);
  EXPECT_GT(m.num_tets(), 300u);
}

/// generate() equals the stages called by hand (mesh, refine, improve), tet for tet.
TEST(Generate, EqualsTheStagesCalledOneByOne) {
  const Plc plc = nested_boxes();
  GenerateOptions o;
  o.radius_edge = 1.5;
  const Mesh m = generate(plc, o);

  MeshResult r = mesh(plc);
  RefineOptions ro;
  ro.radius_edge_bound = 1.5;
  refine(r, ro);
  improve(r);
  ASSERT_EQ(r.mesh.num_tet_slots(), m.num_tets());
  EXPECT_EQ(r.mesh.coords, std::vector<double>(m.points().begin(), m.points().end()));
  EXPECT_EQ(r.mesh.tet_vertices, std::vector<VertexId>(m.tets().begin(), m.tets().end()));
  EXPECT_EQ(r.mesh.tet_region,
            std::vector<std::int32_t>(m.tet_regions().begin(), m.tet_regions().end()));
}

TEST(Generate, DelaunayModeRefinesWithoutImproving) {
  GenerateOptions o;
  o.radius_edge = 1.414;
  o.max_volume = 0.05;
  o.delaunay = true;
  o.check = true;  // with the Delaunay test, since the mesh stays Delaunay
  const Mesh m = generate(nested_boxes(), o);
  EXPECT_LE(m.quality().max_volume, 0.05 * (1 + 1e-12));
  EXPECT_TRUE(m.report().refined);
  EXPECT_FALSE(m.report().improved);
  EXPECT_TRUE(m.report().delaunay);
  EXPECT_TRUE(m.report().valid()) << m.report().verdict.message();
  EXPECT_LE(m.quality().max_radius_edge, 1.414 + 1e-9);
}

TEST(Generate, SizesPerInputPointAndUniformSize) {
  const Plc plc = nested_boxes();
  GenerateOptions uniform;
  uniform.size = 0.4;
  const Mesh a = generate(plc, uniform);
  expect_valid(a);
  EXPECT_TRUE(a.report().refined);
  GenerateOptions per_point;
  per_point.sizes.assign(plc.num_points(), 0.4);
  const Mesh b = generate(plc, per_point);
  expect_valid(b);
  // Both refine to a target; the uniform one everywhere (Steiner points included), so it
  // has at least as many tets; both have far more than the unrefined mesh.
  const Mesh plain = generate(plc);
  EXPECT_GT(b.num_tets(), 4 * plain.num_tets());
  EXPECT_GE(a.num_tets(), b.num_tets());
  EXPECT_LT(a.quality().longest_edge, 0.4 * 1.8);
}

TEST(Generate, ScaledByPowersOfTwoGivesTheSameMesh) {
  GenerateOptions o;
  o.radius_edge = 1.414;
  const Mesh ref = generate(nested_boxes(), o);
  for (const int k : {-40, -12, 9, 30}) {
    const double s = std::ldexp(1.0, k);
    const Mesh m = generate(nested_boxes(s), o);
    ASSERT_EQ(m.num_vertices(), ref.num_vertices()) << k;
    EXPECT_EQ(canonical(m), canonical(ref)) << k;
    for (std::size_t i = 0; i < m.points().size(); ++i) {
      ASSERT_EQ(m.points()[i], ref.points()[i] * s) << "k " << k << " coordinate " << i;
    }
    expect_valid(m);
  }
}

TEST(Generate, ReportsEveryStageInOrderAndCancels) {
  std::vector<std::string> stages;
  GenerateOptions o;
  o.radius_edge = 1.414;
  o.check = true;
  o.progress = [&stages](const Progress& p) {
    if (stages.empty() || stages.back() != p.stage) stages.emplace_back(p.stage);
    return true;
  };
  (void)generate(nested_boxes(), o);
  const std::vector<std::string> want = {"check",  "surface", "classify", "fill",
                                         "refine", "improve", "quality",  "verify"};
  EXPECT_EQ(stages, want);

  for (const char* stop_at : {"surface", "refine", "improve"}) {
    GenerateOptions c;
    c.radius_edge = 1.414;
    c.progress = [stop_at](const Progress& p) { return std::string(p.stage) != stop_at; };
    try {
      (void)generate(nested_boxes(), c);
      ADD_FAILURE() << "not cancelled at " << stop_at;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Cancelled) << stop_at;
    }
  }
}

TEST(Generate, ProgressCarriesEachStagesNumbers) {
  // The last report of each stage, as a progress display shows it when the stage ends.
  std::map<std::string, Progress> last;
  GenerateOptions o;
  o.radius_edge = 1.414;
  o.progress = [&last](const Progress& p) {
    last[p.stage] = p;
    return true;
  };
  const Mesh m = generate(nested_boxes(), o);
  const GenerateReport& rep = m.report();
  // surface: (Steiner points, round), at least one Delaunay round.
  EXPECT_GE(last["surface"].left, 1u);
  EXPECT_EQ(last["surface"].total, 0u);
  // fill: its tets, at its end: the tets of the mesh without refinement.
  EXPECT_GT(last["fill"].done, 0u);
  EXPECT_EQ(last["fill"].done, generate(nested_boxes()).num_tets());
  // refine: points inserted at its end, nothing left queued.
  EXPECT_GT(last["refine"].done, 0u);
  EXPECT_EQ(last["refine"].left, 0u);
  // improve: passes done of the limit, tets below the target left, the worst angle (the
  // compound operations after the passes report nothing more).
  ASSERT_TRUE(rep.improved);
  ASSERT_GT(rep.improve.bad_before, 0u);
  EXPECT_GE(last["improve"].done, 1u);
  EXPECT_LE(last["improve"].done, static_cast<std::size_t>(rep.improve.passes));
  EXPECT_EQ(last["improve"].total, 20u);
  EXPECT_LE(last["improve"].left, rep.improve.bad_before);
  EXPECT_GT(last["improve"].value, 0.0);
  for (const auto& [stage, p] : last) EXPECT_GE(p.seconds, 0.0) << stage;
}

TEST(Generate, ErrorsAreDelmeshErrorsWithTheirKind) {
  // An open box (one face missing): the input check refuses it, with the report.
  Plc open = nested_boxes();
  open.facet_markers.pop_back();
  open.facet_polygon_offsets.pop_back();
  open.facet_hole_offsets.pop_back();
  open.polygon_offsets.pop_back();
  open.polygon_vertices.resize(open.polygon_offsets.back());
  try {
    (void)generate(open);
    ADD_FAILURE() << "an open surface was meshed";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidInput);
    ASSERT_NE(e.input_report(), nullptr);
    EXPECT_GT(e.input_report()->count(PlcProblemKind::OpenEdge), 0u);
  }

  GenerateOptions wrong_sizes;
  wrong_sizes.sizes = {1.0, 2.0};
  try {
    (void)generate(nested_boxes(), wrong_sizes);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
    EXPECT_EQ(e.input_report(), nullptr);
  }

  GenerateOptions low;
  low.radius_edge = 1.05;
  try {
    (void)generate(nested_boxes(), low);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument) << e.what();
  }

  // A reader's error is a delmesh::Error too.
  try {
    (void)io::read_plc("/nonexistent/part.poly");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Read);
  }
}

TEST(Generate, WritesEveryFormatWithTheBoundary) {
  GenerateOptions o;
  o.radius_edge = 2.0;
  const Mesh m = generate(nested_boxes(), o);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("delmesh_generate_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const char* ext : {".vtu", ".msh", ".mesh"}) {
    const std::string path = (dir / (std::string("m") + ext)).string();
    EXPECT_EQ(m.write(path), std::vector<std::string>{path});
    EXPECT_GT(std::filesystem::file_size(path), 100u);
  }
  const std::vector<std::string> tetgen = m.write((dir / "m.node").string());
  ASSERT_EQ(tetgen.size(), 3u);
  const TetMesh back = io::read_mesh((dir / "m.ele").string());
  EXPECT_EQ(back.num_tet_slots(), m.num_tets());
  EXPECT_EQ(back.tet_region,
            std::vector<std::int32_t>(m.tet_regions().begin(), m.tet_regions().end()));
  EXPECT_THROW(m.write((dir / "m.obj").string()), io::WriteError);
  std::filesystem::remove_all(dir);
}

TEST(Generate, JsonReportHasTheCliKeys) {
  GenerateOptions o;
  o.radius_edge = 1.414;
  o.check = true;
  const Mesh m = generate(nested_boxes(), o);
  const std::string json = report_json(m);
  ASSERT_GE(json.size(), 2u);
  EXPECT_EQ(json.front(), '{');
  EXPECT_EQ(json.back(), '}');
  for (const char* key :
       {"\"points\":16", "\"tets\":", "\"refine\":{", "\"improvement\":{", "\"regions\":[",
        "\"quality\":{", "\"seconds\":{", "\"valid\":true", "\"delaunay\":false"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  }
}

}  // namespace
}  // namespace delmesh
