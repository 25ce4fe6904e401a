#include "delmesh/mesh/quality.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include "delmesh/geom/measures.hpp"
#include "delmesh/mesh/check.hpp"

namespace {

using namespace delmesh;

/// Add a tet, swapping two vertices if needed so that it is positively oriented.
TetId add_positive_tet(TetMesh& m, VertexId a, VertexId b, VertexId c, VertexId d) {
  if (geom::tet_signed_volume(m.point(a), m.point(b), m.point(c), m.point(d)) < 0) std::swap(c, d);
  return m.new_tet(a, b, c, d);
}

VertexId add_point(TetMesh& m, double x, double y, double z) {
  const double p[3] = {x, y, z};
  return m.add_vertex(p);
}

/// Unit cube [0,1]^3 vertices, index i + 2j + 4k for corner (i, j, k).
void add_cube_vertices(TetMesh& m) {
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) add_point(m, i, j, k);
}

/// Kuhn (Freudenthal) split of the cube with corner index base and vertex stride (sx, sy, sz):
/// six congruent tets around the diagonal (0,0,0)-(1,1,1), one per axis order.
void add_kuhn_cube(TetMesh& m, VertexId base, VertexId sx, VertexId sy, VertexId sz) {
  const VertexId step[3] = {sx, sy, sz};
  const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& o : orders) {
    const VertexId v0 = base, v1 = v0 + step[o[0]], v2 = v1 + step[o[1]], v3 = v2 + step[o[2]];
    add_positive_tet(m, v0, v1, v2, v3);
  }
}

TEST(QualityReport, EmptyMesh) {
  TetMesh m;
  const auto r = quality_report(m);
  EXPECT_EQ(r.num_tets, 0u);
  EXPECT_EQ(r.min_dihedral, 0);
  EXPECT_NE(format_quality_report(r).find("Tetrahedra: 0"), std::string::npos);
  EXPECT_NE(quality_report_json(r).find("\"num_tets\":0"), std::string::npos);
}

TEST(QualityReport, RegularTetWithGhosts) {
  TetMesh m;
  add_point(m, 1, 1, 1);
  add_point(m, 1, -1, -1);
  add_point(m, -1, 1, -1);
  add_point(m, -1, -1, 1);
  add_point(m, 5, 5, 5);  // unused vertex
  const TetId t = add_positive_tet(m, 0, 1, 2, 3);
  // Ghosts on the four hull faces (reversed face orientation, kGhost as vertex 3).
  for (int f = 0; f < 4; ++f) {
    const auto& fv = kFaceVertex[f];
    m.new_tet(m.vertex(t, fv[0]), m.vertex(t, fv[2]), m.vertex(t, fv[1]), kGhost);
  }
  const auto r = quality_report(m);
  EXPECT_EQ(r.num_vertices, 5u);
  EXPECT_EQ(r.num_used_vertices, 4u);
  EXPECT_EQ(r.num_tets, 1u);
  EXPECT_EQ(r.num_ghost_tets, 4u);
  EXPECT_EQ(r.num_inverted, 0u);
  EXPECT_NEAR(r.min_dihedral, geom::kRegularTetDihedral, 1e-12);
  EXPECT_NEAR(r.max_dihedral, geom::kRegularTetDihedral, 1e-12);
  EXPECT_NEAR(r.min_radius_edge, geom::kRegularTetRadiusEdge, 1e-15);
  EXPECT_NEAR(r.mean_radius_edge, geom::kRegularTetRadiusEdge, 1e-15);
  EXPECT_NEAR(r.min_radius_ratio, 1.0, 1e-15);
  EXPECT_NEAR(r.total_volume, 8.0 / 3.0, 1e-15);
  EXPECT_EQ(r.min_dihedral_histogram[14], 1u);  // [70, 75)
  EXPECT_EQ(r.max_dihedral_histogram[14], 1u);
  EXPECT_EQ(r.radius_edge_histogram[0], 1u);   // < 0.7
  EXPECT_EQ(r.radius_ratio_histogram[9], 1u);  // [0.9, 1]
  EXPECT_TRUE(r.regions.empty());
}

TEST(QualityReport, CubeInFiveTets) {
  TetMesh m;
  add_cube_vertices(m);
  // Corners 0 (000), 3 (110), 5 (101), 6 (011) cut off; the middle tet 1 2 4 7 is regular.
  add_positive_tet(m, 0, 1, 2, 4);
  add_positive_tet(m, 3, 1, 2, 7);
  add_positive_tet(m, 5, 1, 4, 7);
  add_positive_tet(m, 6, 2, 4, 7);
  add_positive_tet(m, 1, 2, 4, 7);
  const auto r = quality_report(m);
  EXPECT_EQ(r.num_tets, 5u);
  EXPECT_EQ(r.num_used_vertices, 8u);
  EXPECT_NEAR(r.total_volume, 1.0, 1e-15);
  EXPECT_NEAR(r.min_volume, 1.0 / 6, 1e-15);
  EXPECT_NEAR(r.max_volume, 1.0 / 3, 1e-15);
  // Corner tets: angles 90 at the corner edges and acos(1/sqrt 3) = 54.74 at the others.
  EXPECT_NEAR(r.min_dihedral, std::acos(1 / std::sqrt(3.0)) * 180 / M_PI, 1e-12);
  EXPECT_NEAR(r.max_dihedral, 90, 1e-12);
  // Corner tet: R = sqrt(3)/2, shortest edge 1.
  EXPECT_NEAR(r.max_radius_edge, std::sqrt(3.0) / 2, 1e-15);
  EXPECT_NEAR(r.min_radius_edge, geom::kRegularTetRadiusEdge, 1e-15);
  EXPECT_NEAR(r.mean_radius_edge, (4 * std::sqrt(3.0) / 2 + geom::kRegularTetRadiusEdge) / 5,
              1e-15);
  EXPECT_NEAR(r.shortest_edge, 1, 1e-15);
  EXPECT_NEAR(r.longest_edge, std::sqrt(2.0), 1e-15);
  EXPECT_EQ(r.min_dihedral_histogram[10], 4u);  // 54.7 in [50, 55)
  EXPECT_EQ(r.min_dihedral_histogram[14], 1u);
  EXPECT_EQ(r.max_dihedral_histogram[18], 4u);  // 90 in [90, 95)
  EXPECT_EQ(r.radius_edge_histogram[2], 4u);    // 0.866 in [0.8, 0.9)
}

TEST(QualityReport, CubeInSixTetsWithRegionsAndDeletedSlots) {
  TetMesh m;
  add_cube_vertices(m);
  add_kuhn_cube(m, 0, 1, 2, 4);
  const TetId extra = m.new_tet(0, 1, 2, 7);
  m.delete_tet(extra);
  m.tet_region.assign(m.num_tet_slots(), 0);
  for (TetId t = 0; t < 6; ++t) m.tet_region[t] = t < 2 ? 7 : -3;
  const auto r = quality_report(m);
  EXPECT_EQ(r.num_tets, 6u);
  EXPECT_NEAR(r.total_volume, 1.0, 1e-15);
  EXPECT_NEAR(r.min_volume, 1.0 / 6, 1e-15);
  // Kuhn simplex: dihedral angles 45, 60 and 90 degrees.
  EXPECT_NEAR(r.min_dihedral, 45, 1e-12);
  EXPECT_NEAR(r.max_dihedral, 90, 1e-12);
  EXPECT_NEAR(r.max_radius_edge, std::sqrt(3.0) / 2, 1e-15);
  EXPECT_NEAR(r.min_radius_edge, std::sqrt(3.0) / 2, 1e-15);
  EXPECT_EQ(r.min_dihedral_histogram[9], 6u);
  ASSERT_EQ(r.regions.size(), 2u);
  EXPECT_EQ(r.regions[0].region, -3);
  EXPECT_EQ(r.regions[0].num_tets, 4u);
  EXPECT_NEAR(r.regions[0].volume, 4.0 / 6, 1e-15);
  EXPECT_EQ(r.regions[1].region, 7);
  EXPECT_EQ(r.regions[1].num_tets, 2u);
  EXPECT_NEAR(r.regions[1].min_dihedral, 45, 1e-12);
  const std::string text = format_quality_report(r);
  EXPECT_NE(text.find("Smallest dihedral"), std::string::npos);
  EXPECT_NE(text.find("Regions:"), std::string::npos);
  const std::string json = quality_report_json(r);
  EXPECT_NE(json.find("\"regions\":[{\"region\":-3,\"num_tets\":4"), std::string::npos) << json;
}

TEST(QualityReport, SliverAndFlatAndInverted) {
  TetMesh m;
  const double h = 1e-3;
  add_point(m, 1, 0, -h);
  add_point(m, 0, 1, h);
  add_point(m, -1, 0, -h);
  add_point(m, 0, -1, h);
  add_point(m, 2, 2, 0);
  add_positive_tet(m, 0, 1, 2, 3);  // sliver
  const VertexId a = add_point(m, 0, 0, 5), b = add_point(m, 1, 0, 5), c = add_point(m, 0, 1, 5),
                 d = add_point(m, 1, 1, 5);
  m.new_tet(a, b, c, d);  // flat
  const VertexId e = add_point(m, 0, 0, 1);
  m.new_tet(a, b, c, e);  // inverted corner tet (e below the plane abc)
  const auto r = quality_report(m);
  EXPECT_EQ(r.num_tets, 3u);
  EXPECT_EQ(r.num_flat, 1u);
  EXPECT_EQ(r.num_inverted, 1u);
  EXPECT_EQ(r.num_used_vertices, 9u);
  EXPECT_EQ(r.min_dihedral, 0);
  EXPECT_EQ(r.max_dihedral, 180);
  EXPECT_TRUE(std::isinf(r.max_radius_edge));
  EXPECT_TRUE(std::isfinite(r.mean_radius_edge));
  EXPECT_EQ(r.min_radius_ratio, 0);
  EXPECT_LT(r.total_volume, 0);  // the sliver's volume is smaller than the corner tet's
  EXPECT_EQ(r.radius_edge_histogram.back(), 1u);
  EXPECT_EQ(r.min_dihedral_histogram[0], 2u);  // sliver and flat
  const std::string json = quality_report_json(r);
  EXPECT_NE(json.find("\"max_radius_edge\":null"), std::string::npos) << json;
  EXPECT_EQ(json.find("inf"), std::string::npos);
  EXPECT_EQ(json.find("nan"), std::string::npos);
  EXPECT_NE(format_quality_report(r).find("1 inverted, 1 flat"), std::string::npos);
}

TEST(QualityReport, NonFiniteCoordinatesStayInTheHistograms) {
  TetMesh m;
  add_point(m, 0, 0, 0);
  add_point(m, 1, 0, 0);
  add_point(m, 0, 1, 0);
  add_point(m, std::nan(""), 0, 1);
  add_point(m, HUGE_VAL, 0, 1);
  m.new_tet(0, 1, 2, 3);
  m.new_tet(0, 1, 2, 4);
  const auto r = quality_report(m);
  EXPECT_EQ(r.num_tets, 2u);
  const auto sum = [](const auto& h) {
    return std::accumulate(h.begin(), h.end(), std::size_t(0));
  };
  EXPECT_EQ(sum(r.min_dihedral_histogram), 2u);
  EXPECT_EQ(sum(r.max_dihedral_histogram), 2u);
  EXPECT_EQ(sum(r.radius_edge_histogram), 2u);
  EXPECT_EQ(sum(r.radius_ratio_histogram), 2u);
  EXPECT_FALSE(format_quality_report(r).empty());
  EXPECT_EQ(quality_report_json(r).find("nan"), std::string::npos);
}

TEST(QualityReport, MalformedMeshIsReportedNotRead) {
  TetMesh m;
  add_cube_vertices(m);
  add_kuhn_cube(m, 0, 1, 2, 4);
  m.new_tet(0, 1, 2, 99);  // vertex id out of range
  auto r = quality_report(m);
  EXPECT_EQ(r.num_tets, 6u);
  EXPECT_EQ(r.num_invalid_tets, 1u);
  EXPECT_NE(format_quality_report(r).find("Skipped 1 tets"), std::string::npos);
  m.tet_region.assign(3, 0);  // wrong size
  EXPECT_THROW(quality_report(m), std::runtime_error);
}

/// A structured grid of Kuhn cubes: every count and total is known.
TEST(QualityReport, KuhnGrid) {
  const int n = 12;
  TetMesh m;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) add_point(m, i * 0.5, j * 0.5, k * 0.5);
  const VertexId sx = 1, sy = n + 1, sz = (n + 1) * (n + 1);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) add_kuhn_cube(m, i * sx + j * sy + k * sz, sx, sy, sz);
  const auto r = quality_report(m);
  EXPECT_EQ(r.num_tets, 6u * n * n * n);
  EXPECT_EQ(r.num_used_vertices, m.num_vertices());
  EXPECT_NEAR(r.total_volume, std::pow(n * 0.5, 3), 1e-9);
  EXPECT_NEAR(r.min_dihedral, 45, 1e-12);
  EXPECT_NEAR(r.max_dihedral, 90, 1e-12);
  std::size_t hist_total = 0;
  for (auto c : r.min_dihedral_histogram) hist_total += c;
  EXPECT_EQ(hist_total, r.num_tets);
  hist_total = std::accumulate(r.radius_edge_histogram.begin(), r.radius_edge_histogram.end(),
                               std::size_t(0));
  EXPECT_EQ(hist_total, r.num_tets);
  hist_total = std::accumulate(r.radius_ratio_histogram.begin(), r.radius_ratio_histogram.end(),
                               std::size_t(0));
  EXPECT_EQ(hist_total, r.num_tets);
  const std::string text = format_quality_report(r);
  EXPECT_NE(text.find("45 -  50 degrees:      10368"), std::string::npos) << text;
}

TEST(QualityReport, JsonIsWellFormed) {
  TetMesh m;
  add_cube_vertices(m);
  add_kuhn_cube(m, 0, 1, 2, 4);
  m.tet_region.assign(m.num_tet_slots(), 1);
  const std::string json = quality_report_json(quality_report(m));
  // Balanced brackets outside strings, every key quoted, no trailing commas.
  int depth = 0;
  bool in_string = false;
  char prev = 0;
  for (char ch : json) {
    if (ch == '"') in_string = !in_string;
    if (!in_string) {
      if (ch == '{' || ch == '[') ++depth;
      if (ch == '}' || ch == ']') {
        EXPECT_NE(prev, ',');
        --depth;
      }
      EXPECT_GE(depth, 0);
    }
    prev = ch;
  }
  EXPECT_EQ(depth, 0);
  EXPECT_FALSE(in_string);
  EXPECT_EQ(json.front(), '{');
  EXPECT_EQ(json.back(), '}');
  for (const char* k : {"\"num_tets\":6", "\"min_dihedral\":", "\"radius_edge_histogram\":[",
                        "\"min_dihedral_histogram\":[", "\"regions\":[{\"region\":1"})
    EXPECT_NE(json.find(k), std::string::npos) << k << " in " << json;
}

/// A tet whose smallest dihedral angle is `deg` (for deg up to ~30), at the edge along x:
/// O = (0,0,0), A = (1,0,0) on the edge, B = (0,1,0) in the plane z = 0 and
/// D = (0, cos t, sin t) in the plane rotated by t about the x axis. The other edges have
/// angles near 90 (OB, OD, AB, AD) and 45 degrees (BD). Placed at x offset `x0`, on its own
/// vertices.
void add_wedge_tet(TetMesh& m, double deg, double x0) {
  const double t = deg * M_PI / 180;
  const VertexId o = add_point(m, x0, 0, 0), a = add_point(m, x0 + 1, 0, 0),
                 b = add_point(m, x0, 1, 0), d = add_point(m, x0, std::cos(t), std::sin(t));
  const TetId id = add_positive_tet(m, o, a, b, d);
  // The construction, checked independently of the report.
  const auto q = geom::tet_quality(m.point(m.vertex(id, 0)), m.point(m.vertex(id, 1)),
                                   m.point(m.vertex(id, 2)), m.point(m.vertex(id, 3)));
  ASSERT_NEAR(q.min_dihedral, deg, 1e-9);
}

/// 200 tets: one at 2 degrees, one at 7, eight at 12 and 190 Kuhn tets (45). Nearest rank:
/// the 1st percentile is the 2nd smallest (7), the 5th the 10th smallest (12); an off-by-one
/// in either rank gives 2 or 12, and 12 or 45.
TEST(QualityReport, LowAnglePercentilesAndCounts) {
  TetMesh m;
  double x = 0;
  add_wedge_tet(m, 12, x += 3);
  add_wedge_tet(m, 7, x += 3);
  for (int i = 0; i < 4; ++i) add_wedge_tet(m, 12, x += 3);
  add_wedge_tet(m, 2, x += 3);
  for (int i = 0; i < 3; ++i) add_wedge_tet(m, 12, x += 3);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  // 190 Kuhn tets: 32 cubes of 6, the last two slots deleted.
  for (int c = 0; c < 32; ++c) {
    const VertexId base = static_cast<VertexId>(m.num_vertices());
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) add_point(m, -3.0 * (c + 1) + i, j, k);
    add_kuhn_cube(m, base, 1, 2, 4);
  }
  for (int i = 0; i < 2; ++i) m.delete_tet(static_cast<TetId>(m.num_tet_slots() - 1 - i));
  const CheckResult ok = check(m, CheckLevel::Geometry);
  ASSERT_TRUE(ok.ok()) << ok.message();

  const auto r = quality_report(m);
  ASSERT_EQ(r.num_tets, 200u);
  EXPECT_NEAR(r.min_dihedral, 2, 1e-9);
  EXPECT_NEAR(r.min_dihedral_p1, 7, 1e-9);
  EXPECT_NEAR(r.min_dihedral_p5, 12, 1e-9);
  EXPECT_EQ(r.num_min_dihedral_below[0], 1u);   // < 5
  EXPECT_EQ(r.num_min_dihedral_below[1], 2u);   // < 10
  EXPECT_EQ(r.num_min_dihedral_below[2], 10u);  // < 15
  // The counts agree with the 5-degree histogram.
  EXPECT_EQ(r.min_dihedral_histogram[0], 1u);
  EXPECT_EQ(r.min_dihedral_histogram[1], 1u);
  EXPECT_EQ(r.min_dihedral_histogram[2], 8u);
  EXPECT_EQ(r.min_dihedral_histogram[9], 190u);

  const std::string text = format_quality_report(r);
  EXPECT_NE(text.find("1st percentile: 7   |  5th percentile: 12"), std::string::npos) << text;
  EXPECT_NE(text.find("< 5: 1  | < 10: 2  | < 15: 10"), std::string::npos) << text;
  const std::string json = quality_report_json(r);
  EXPECT_NE(json.find("\"low_angle_thresholds\":[5,10,15],\"num_min_dihedral_below\":[1,2,10]"),
            std::string::npos)
      << json;
  const auto json_value = [&json](const std::string& k) {
    const std::size_t at = json.find("\"" + k + "\":");
    return at == std::string::npos ? std::nan("")
                                   : std::strtod(json.c_str() + at + k.size() + 3, nullptr);
  };
  EXPECT_NEAR(json_value("min_dihedral_p1"), 7, 1e-9) << json;
  EXPECT_NEAR(json_value("min_dihedral_p5"), 12, 1e-9) << json;
}

/// Few tets: both percentiles are small ranks (k = 1 below 20 tets for the 5th), and the
/// 101st tet moves the 1st percentile to rank 2.
TEST(QualityReport, PercentileRanksAtSmallCounts) {
  TetMesh m;
  add_wedge_tet(m, 20, 0);
  add_wedge_tet(m, 8, 3);
  add_wedge_tet(m, 14, 6);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  auto r = quality_report(m);
  EXPECT_NEAR(r.min_dihedral_p1, 8, 1e-9);
  EXPECT_NEAR(r.min_dihedral_p5, 8, 1e-9);
  EXPECT_EQ(r.num_min_dihedral_below[0], 0u);
  EXPECT_EQ(r.num_min_dihedral_below[1], 1u);
  EXPECT_EQ(r.num_min_dihedral_below[2], 2u);
  // 21 tets: the 5th percentile is rank ceil(105/100) = 2, i.e. 14.
  for (int i = 0; i < 18; ++i) add_wedge_tet(m, 25, 9 + 3 * i);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  r = quality_report(m);
  ASSERT_EQ(r.num_tets, 21u);
  EXPECT_NEAR(r.min_dihedral_p1, 8, 1e-9);
  EXPECT_NEAR(r.min_dihedral_p5, 14, 1e-9);
  // 101 tets: the 1st percentile is rank 2.
  for (int i = 0; i < 80; ++i) add_wedge_tet(m, 25, 100 + 3 * i);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  const CheckResult ok = check(m, CheckLevel::Geometry);
  ASSERT_TRUE(ok.ok()) << ok.message();
  r = quality_report(m);
  ASSERT_EQ(r.num_tets, 101u);
  EXPECT_NEAR(r.min_dihedral_p1, 14, 1e-9);
  EXPECT_NEAR(r.min_dihedral_p5, 25, 1e-9);  // rank 6: 8, 14, 20, then 25
  EXPECT_EQ(r.num_min_dihedral_below[2], 2u);
}

TEST(QualityReport, PercentilesOfAnEmptyMeshAreZero) {
  TetMesh m;
  const auto r = quality_report(m);
  EXPECT_EQ(r.min_dihedral_p1, 0);
  EXPECT_EQ(r.min_dihedral_p5, 0);
  EXPECT_EQ(r.num_min_dihedral_below[1], 0u);
}

}  // namespace
