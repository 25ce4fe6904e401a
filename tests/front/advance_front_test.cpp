/// Tests of the advancing front that need no Bowyer–Watson kernel: the octree, fills of a big
/// enclosing tet checked by a brute-force Delaunay oracle, regridding of sub-regions, and the
/// errors for invalid fronts.

#include "delmesh/front/advance_front.hpp"

#include <gtest/gtest.h>

#include <numeric>

#include "delmesh/front/regrid.hpp"
#include "delmesh/mesh/check.hpp"
#include "front/front_test_util.hpp"
#include "front/point_octree.hpp"

namespace delmesh {
namespace {

using test::big_tet_shell;
using test::sorted_tets;

std::vector<VertexId> all_vertices(const TetMesh& m) {
  std::vector<VertexId> v(m.num_vertices());
  std::iota(v.begin(), v.end(), VertexId(0));
  return v;
}

TetMesh filled_big_tet(const std::vector<double>& xyz, const FrontOptions& opt = {},
                       FrontStats* stats = nullptr) {
  std::vector<FaceId> front;
  TetMesh m = big_tet_shell(xyz, front);
  FrontStats s = advance_front(m, front, all_vertices(m), opt);
  if (stats) *stats = s;
  return m;
}

TEST(PointOctree, HoldsEveryPointOnceWithinTightBoxes) {
  const auto xyz = test::cluster_points(3000, 7);
  std::vector<VertexId> ids(1000);
  for (VertexId i = 0; i < ids.size(); ++i) ids[i] = 3 * i + 1;  // a subset, out of order
  std::reverse(ids.begin(), ids.end());
  PointOctree tree;
  tree.build(xyz, ids, 5);
  ASSERT_EQ(tree.size(), ids.size());
  std::vector<VertexId> seen;
  for (std::size_t j = 0; j < tree.nodes().size(); ++j) {
    const auto& nd = tree.nodes()[j];
    const auto& box = tree.boxes()[j];
    for (std::uint32_t i = nd.begin; i < nd.end; ++i)
      for (int k = 0; k < 3; ++k) {
        EXPECT_LE(double(box.lo[k]), tree.xyz(i)[k]);
        EXPECT_GE(double(box.hi[k]), tree.xyz(i)[k]);
        EXPECT_EQ(tree.xyz(i)[k], xyz[3 * std::size_t(tree.id(i)) + k]);
      }
    if (!nd.is_leaf()) continue;
    EXPECT_LE(nd.end - nd.begin, 5u);
    for (std::uint32_t i = nd.begin; i < nd.end; ++i) seen.push_back(tree.id(i));
  }
  std::sort(seen.begin(), seen.end());
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(seen, ids);
}

TEST(PointOctree, CoincidentPointsStopAtOneLeaf) {
  std::vector<double> xyz;
  for (int i = 0; i < 100; ++i) xyz.insert(xyz.end(), {0.25, 0.5, 0.75});
  std::vector<VertexId> ids(100);
  std::iota(ids.begin(), ids.end(), VertexId(0));
  PointOctree tree;
  tree.build(xyz, ids, 4);
  EXPECT_EQ(tree.num_leaves(), 1u);
}

TEST(AdvanceFront, FillsBigTetWithDelaunayTets) {
  const auto xyz = test::uniform_points(400, 1);
  FrontStats stats;
  TetMesh m = filled_big_tet(xyz, {}, &stats);
  const CheckResult r = check(m, CheckLevel::Delaunay);
  EXPECT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(test::brute_force_violations(m, all_vertices(m)), 0u);
  EXPECT_EQ(stats.tets, m.num_real_tets());
  EXPECT_EQ(stats.front_faces, 4u);
  EXPECT_EQ(stats.points, 404u);
  // Every point is used.
  for (VertexId v = 0; v < m.num_vertices(); ++v) EXPECT_NE(m.vertex_tet[v], kNone) << v;
}

TEST(AdvanceFront, CosphericalLatticeAndClusters) {
  for (const auto& xyz :
       {test::lattice_points(6), test::cluster_points(600, 3), test::two_plane_points(300, 5)}) {
    TetMesh m = filled_big_tet(xyz);
    const CheckResult r = check(m, CheckLevel::Delaunay);
    EXPECT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(test::brute_force_violations(m, all_vertices(m)), 0u);
  }
}

TEST(AdvanceFront, OrderAndBucketSizeDoNotChangeTheResult) {
  const auto xyz = test::lattice_points(5);
  const auto ref = sorted_tets(filled_big_tet(xyz));
  for (std::size_t bucket : {1, 3, 8, 64, 1000}) {
    for (auto order : {FrontOptions::Order::DepthFirst, FrontOptions::Order::BreadthFirst}) {
      FrontOptions opt;
      opt.bucket_size = bucket;
      opt.order = order;
      EXPECT_EQ(sorted_tets(filled_big_tet(xyz, opt)), ref) << "bucket " << bucket;
    }
  }
}

TEST(AdvanceFront, SearchTouchesFewNodes) {
  const auto xyz = test::uniform_points(20000, 11);
  FrontStats s;
  TetMesh m = filled_big_tet(xyz, {}, &s);
  const double per_tet = double(s.nodes_visited) / double(s.tets);
  const double tested = double(s.points_tested) / double(s.tets);
  EXPECT_LT(per_tet, 60.0);
  EXPECT_LT(tested, 60.0);
  RecordProperty("nodes_per_tet", std::to_string(per_tet));
  RecordProperty("points_per_tet", std::to_string(tested));
}

// --- invalid fronts --------------------------------------------------------------------------

TetMesh one_tet() {
  TetMesh m;
  const double p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const auto& q : p) m.add_vertex(q);
  m.new_tet(0, 1, 2, 3);
  return m;
}

TEST(AdvanceFrontErrors, NoPointOnTheInnerSide) {
  // The faces of a lone tet point out of it: the region is the unbounded outside, and no point
  // lies beyond any face.
  TetMesh m = one_tet();
  const std::vector<FaceId> front = {0, 1, 2, 3};
  try {
    advance_front(m, front, {});
    FAIL() << "expected FrontError";
  } catch (const FrontError& e) {
    EXPECT_EQ(e.reason(), FrontError::Reason::NoInnerPoint);
    auto f = e.face();
    std::sort(f.begin(), f.end());
    // Some face of the tet; the message names its vertices.
    EXPECT_TRUE(std::includes(std::begin({0u, 1u, 2u, 3u}), std::end({0u, 1u, 2u, 3u}), f.begin(),
                              f.end()));
    EXPECT_NE(std::string(e.what()).find("inner side"), std::string::npos) << e.what();
  }
}

TEST(AdvanceFrontErrors, OpenFrontNamesAFaceAndEdge) {
  TetMesh m = one_tet();
  const std::vector<FaceId> front = {0, 1, 2};  // face 3 = (0,2,1) missing
  try {
    advance_front(m, front, {});
    FAIL() << "expected FrontError";
  } catch (const FrontError& e) {
    EXPECT_EQ(e.reason(), FrontError::Reason::OpenFront);
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos) << e.what();
    // The reported face is one of the three given faces.
    bool is_given = false;
    for (const FaceId F : front) {
      const auto& fv = kFaceVertex[F & 3];
      is_given |= e.face() == std::array<VertexId, 3>{m.vertex(0, fv[0]), m.vertex(0, fv[1]),
                                                      m.vertex(0, fv[2])};
    }
    EXPECT_TRUE(is_given);
  }
  EXPECT_EQ(m.num_live_tets(), 1u);  // nothing built
}

TEST(AdvanceFrontErrors, FaceTwiceWithOneOrientationAndClosedFaces) {
  std::vector<FaceId> front;
  TetMesh m = big_tet_shell(test::uniform_points(10, 2), front);
  std::vector<FaceId> twice = front;
  twice.insert(twice.end(), front.begin(), front.end());
  try {
    advance_front(m, twice, all_vertices(m));
    FAIL() << "expected FrontError";
  } catch (const FrontError& e) {
    EXPECT_EQ(e.reason(), FrontError::Reason::Overlap);
  }
  TetMesh m2 = big_tet_shell(test::uniform_points(10, 2), front);
  const std::vector<FaceId> closed = {0};  // face 0 of ghost 0 is linked to another ghost
  try {
    advance_front(m2, closed, {});
    FAIL() << "expected FrontError";
  } catch (const FrontError& e) {
    EXPECT_EQ(e.reason(), FrontError::Reason::NotOpen);
  }
}

TEST(AdvanceFrontErrors, CandidateOutOfRange) {
  std::vector<FaceId> front;
  TetMesh m = big_tet_shell(test::uniform_points(10, 2), front);
  const std::vector<VertexId> pts = {999};
  EXPECT_THROW(advance_front(m, front, pts), delmesh::Error);
}

// --- regridding without the kernel -------------------------------------------------------------

TEST(Regrid, RandomSubRegionsRefillToTheSameTets) {
  const auto xyz = test::uniform_points(1500, 21);
  TetMesh m = filled_big_tet(xyz);
  const auto before = sorted_tets(m);
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    const std::size_t size = seed < 6 ? 30 + 40 * seed : 2000;
    const auto region = test::random_region(m, size, seed);
    const RegridResult r = regrid(m, region);
    EXPECT_EQ(r.tets.size(), region.size()) << "seed " << seed;
    ASSERT_EQ(sorted_tets(m), before) << "seed " << seed;
    const CheckResult c = check(m, CheckLevel::Delaunay);
    ASSERT_TRUE(c.ok()) << c.message();
  }
}

TEST(Regrid, InsertedPointGivesDelaunayMesh) {
  const auto xyz = test::uniform_points(800, 4);
  TetMesh m = filled_big_tet(xyz);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.2, 0.8);
  for (int round = 0; round < 10; ++round) {
    const double p[3] = {u(rng), u(rng), u(rng)};
    const auto id = static_cast<VertexId>(m.num_vertices());
    std::vector<TetId> cavity;
    for (TetId t = 0; t < m.num_tet_slots(); ++t) {
      if (m.is_deleted(t) || m.is_ghost(t)) continue;
      const VertexId a = m.vertex(t, 0), b = m.vertex(t, 1), c = m.vertex(t, 2), d = m.vertex(t, 3);
      if (geom::insphere_sos(m.point(a), m.point(b), m.point(c), m.point(d), p, a, b, c, d, id) ==
          Sign::Positive)
        cavity.push_back(t);
    }
    const RegridResult r = regrid(m, cavity, std::span<const double>(p, 3));
    ASSERT_EQ(r.inserted, std::vector<VertexId>{id});
    const CheckResult c = check(m, CheckLevel::Delaunay);
    ASSERT_TRUE(c.ok()) << c.message();
    ASSERT_EQ(test::brute_force_violations(m, all_vertices(m)), 0u);
  }
}

TEST(Regrid, DeletedVertexGivesDelaunayMesh) {
  const auto xyz = test::uniform_points(600, 5);
  TetMesh m = filled_big_tet(xyz);
  std::vector<VertexId> alive = all_vertices(m);
  for (VertexId v = 10; v < 400; v += 37) {
    const auto star = vertex_star(m, v);
    ASSERT_FALSE(star.empty());
    const VertexId rem[1] = {v};
    regrid(m, star, {}, rem);
    alive.erase(std::find(alive.begin(), alive.end(), v));
    EXPECT_EQ(m.vertex_tet[v], kNone);
    const CheckResult c = check(m, CheckLevel::Delaunay);
    ASSERT_TRUE(c.ok()) << c.message();
    ASSERT_EQ(test::brute_force_violations(m, alive), 0u);
  }
}

TEST(RegridErrors, InvalidRequestsLeaveTheMeshUnchanged) {
  const auto xyz = test::uniform_points(300, 6);
  TetMesh m = filled_big_tet(xyz);
  const TetMesh copy = m;
  auto unchanged = [&] {
    EXPECT_EQ(m.tet_vertices, copy.tet_vertices);
    EXPECT_EQ(m.tet_adjacent, copy.tet_adjacent);
    EXPECT_EQ(m.tet_flags, copy.tet_flags);
    EXPECT_EQ(m.coords, copy.coords);
    EXPECT_EQ(m.vertex_tet, copy.vertex_tet);
  };
  const auto star = vertex_star(m, 50);
  // A point far outside the cavity.
  const double far[3] = {50, 50, 50};
  EXPECT_THROW(regrid(m, star, std::span<const double>(far, 3)), RegridError);
  unchanged();
  // A point on a vertex.
  EXPECT_THROW(regrid(m, star, std::span<const double>(m.point(50), 3)), RegridError);
  unchanged();
  // A boundary vertex of the cavity cannot be removed.
  const VertexId bnd[1] = {m.vertex(star[0], m.vertex(star[0], 0) == 50 ? 1 : 0)};
  EXPECT_THROW(regrid(m, star, {}, bnd), RegridError);
  unchanged();
  // A ghost tet, a repeated tet.
  std::vector<TetId> with_ghost = {0};
  EXPECT_THROW(regrid(m, with_ghost), RegridError);
  std::vector<TetId> twice = {star[0], star[0]};
  EXPECT_THROW(regrid(m, twice), RegridError);
  unchanged();
  // Keeping vertex 50 but dropping it from the candidates is impossible; a cavity with an
  // interior vertex that is removed is fine, and the vertex is unused afterwards.
  const VertexId rem[1] = {50};
  regrid(m, star, {}, rem);
  EXPECT_EQ(m.vertex_tet[50], kNone);
  EXPECT_TRUE(check(m, CheckLevel::Delaunay).ok());
}

TEST(RegridErrors, EitherValidOrRolledBack) {
  // Points inserted into a small non-convex cavity that is not their conflict region: the
  // boundary need not be Delaunay for the new point set. A fill that closes with positive tets
  // is a valid triangulation of the cavity (the covering degree equals the winding number of
  // the front); otherwise regrid throws and must leave the mesh exactly as it was.
  const auto xyz = test::uniform_points(300, 8);
  const TetMesh original = filled_big_tet(xyz);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  int ok = 0, failed = 0;
  for (int trial = 0; trial < 60; ++trial) {
    TetMesh m = original;
    const auto region = test::random_region(m, 3 + trial % 20, 100 + trial);
    std::vector<double> pts;
    for (int k = 0; k <= trial % 3; ++k) {
      const TetId t = region[rng() % region.size()];
      double w[4] = {u(rng), u(rng), u(rng), u(rng)};
      const double sum = w[0] + w[1] + w[2] + w[3];
      double p[3] = {0, 0, 0};
      for (int i = 0; i < 4; ++i)
        for (int c = 0; c < 3; ++c) p[c] += w[i] / sum * m.point(m.vertex(t, i))[c];
      pts.insert(pts.end(), p, p + 3);
    }
    try {
      regrid(m, region, pts);
      ++ok;
      const CheckResult c = check(m, CheckLevel::Geometry);
      ASSERT_TRUE(c.ok()) << "trial " << trial << "\n" << c.message();
    } catch (const std::runtime_error& e) {
      ++failed;
      ASSERT_EQ(m.tet_vertices, original.tet_vertices) << "trial " << trial << ": " << e.what();
      ASSERT_EQ(m.tet_adjacent, original.tet_adjacent) << "trial " << trial;
      ASSERT_EQ(m.tet_flags, original.tet_flags) << "trial " << trial;
      ASSERT_EQ(m.coords, original.coords) << "trial " << trial;
      ASSERT_EQ(m.vertex_tet, original.vertex_tet) << "trial " << trial;
      ASSERT_TRUE(check(m, CheckLevel::Delaunay).ok());
    }
  }
  EXPECT_GT(ok, 0);
  RecordProperty("refills_ok", ok);
  RecordProperty("refills_rolled_back", failed);
}

TEST(VertexStar, ContainsExactlyTheIncidentTets) {
  const auto xyz = test::uniform_points(200, 3);
  TetMesh m = filled_big_tet(xyz);
  for (VertexId v = 0; v < m.num_vertices(); v += 13) {
    auto star = vertex_star(m, v);
    std::sort(star.begin(), star.end());
    std::vector<TetId> expect;
    for (TetId t = 0; t < m.num_tet_slots(); ++t) {
      if (m.is_deleted(t)) continue;
      for (int i = 0; i < 4; ++i)
        if (m.vertex(t, i) == v) expect.push_back(t);
    }
    EXPECT_EQ(star, expect) << v;
  }
}

}  // namespace
}  // namespace delmesh
