/// Tests of the validity checker: hand-built meshes that pass, and one corruption per kind of
/// error, each of which must be reported with its key (see check.hpp).

#include "delmesh/mesh/check.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "delmesh/geom/predicates.hpp"

namespace delmesh {
namespace {

using P3 = std::array<double, 3>;
using Tet = std::array<VertexId, 4>;

/// Links every pair of open faces with the same three vertices.
void link_faces(TetMesh& m) {
  std::map<std::array<VertexId, 3>, FaceId> open;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t)) continue;
    for (int f = 0; f < 4; ++f) {
      if (m.adjacent(t, f) != kNone) continue;
      std::array<VertexId, 3> key = {m.vertex(t, kFaceVertex[f][0]), m.vertex(t, kFaceVertex[f][1]),
                                     m.vertex(t, kFaceVertex[f][2])};
      std::sort(key.begin(), key.end());
      const auto it = open.find(key);
      if (it == open.end()) {
        open.emplace(key, 4 * t + FaceId(f));
      } else {
        m.link(t, f, it->second >> 2, int(it->second & 3));
        open.erase(it);
      }
    }
  }
}

/// A mesh of the given tets (orientation as given), optionally closed by ghosts
/// (a,b,c,kGhost) on every open face (a,b,c) (kFaceVertex order of the real tet).
TetMesh make_mesh(const std::vector<P3>& pts, const std::vector<Tet>& tets, bool ghosts = true) {
  TetMesh m;
  for (const auto& p : pts) m.add_vertex(p.data());
  for (const auto& t : tets) m.new_tet(t[0], t[1], t[2], t[3]);
  link_faces(m);
  if (ghosts) {
    const auto real = static_cast<TetId>(m.num_tet_slots());
    for (TetId t = 0; t < real; ++t)
      for (int f = 0; f < 4; ++f) {
        if (m.adjacent(t, f) != kNone) continue;
        const TetId g = m.new_tet(m.vertex(t, kFaceVertex[f][0]), m.vertex(t, kFaceVertex[f][1]),
                                  m.vertex(t, kFaceVertex[f][2]), kGhost);
        m.link(t, f, g, 3);
      }
    link_faces(m);
  }
  for (TetId t = 0; t < m.num_tet_slots(); ++t)
    for (int i = 0; i < 4; ++i)
      if (m.vertex(t, i) != kGhost) m.vertex_tet[m.vertex(t, i)] = t;
  return m;
}

std::vector<VertexId> identity(std::size_t n) {
  std::vector<VertexId> d(n);
  for (std::size_t i = 0; i < n; ++i) d[i] = VertexId(i);
  return d;
}

/// True when some error line starts with `key`.
bool has_error(const CheckResult& r, const std::string& key) {
  return std::any_of(r.errors.begin(), r.errors.end(),
                     [&](const std::string& e) { return e.rfind(key, 0) == 0; });
}

#define EXPECT_ERROR(result, key)                                                              \
  do {                                                                                         \
    const CheckResult r_ = (result);                                                           \
    EXPECT_TRUE(has_error(r_, key)) << "expected \"" << (key) << "\", got:\n" << r_.message(); \
  } while (0)

const std::vector<P3> kUnitTet = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

TetMesh one_tet() {
  return make_mesh(kUnitTet, {{0, 1, 2, 3}});
}

/// Triangle in z = 0 around the origin with apexes at +-h: two tets (Delaunay for h = 2) or
/// three tets around the apex edge (Delaunay for h = 1/2).
std::vector<P3> bipyramid(double h) {
  return {{1, 0, 0}, {-0.5, 0.875, 0}, {-0.5, -0.875, 0}, {0, 0, h}, {0, 0, -h}};
}
const std::vector<Tet> kTwoTets = {{0, 1, 2, 3}, {0, 2, 1, 4}};
const std::vector<Tet> kThreeTets = {{3, 4, 1, 0}, {3, 4, 2, 1}, {3, 4, 0, 2}};

/// Cube corners, vertex i at (i&1, i>>1&1, i>>2&1).
std::vector<P3> cube() {
  std::vector<P3> p;
  for (int i = 0; i < 8; ++i) p.push_back({double(i & 1), double((i >> 1) & 1), double(i >> 2)});
  return p;
}
/// Five tets: the regular tet on the even corners and four corner tets.
const std::vector<Tet> kCubeFive = {
    {0, 3, 5, 6}, {1, 0, 3, 5}, {2, 0, 6, 3}, {4, 0, 5, 6}, {7, 3, 6, 5}};
/// Six tets around the diagonal 0-7.
std::vector<Tet> cube_six() {
  const VertexId ring[6] = {1, 3, 2, 6, 4, 5};
  std::vector<Tet> t;
  for (int i = 0; i < 6; ++i) t.push_back({0, ring[i], ring[(i + 1) % 6], 7});
  return t;
}
/// The cube compressed by 1/8 along its diagonal (an affine map, exact in binary): convex, and
/// the six tets around the diagonal are strictly Delaunay.
std::vector<P3> compressed_cube() {
  auto p = cube();
  for (auto& q : p) {
    const double s = (q[0] + q[1] + q[2] - 1.5) / 8;
    for (auto& x : q) x -= s;
  }
  return p;
}

void orient_positive(std::vector<Tet>& tets, const std::vector<P3>& p) {
  for (auto& t : tets)
    if (geom::orient3d(p[t[0]].data(), p[t[1]].data(), p[t[2]].data(), p[t[3]].data()) ==
        Sign::Negative)
      std::swap(t[0], t[1]);
}

// ---- meshes that pass ------------------------------------------------------------------------

TEST(Check, OneTetWithGhostsPasses) {
  const TetMesh m = one_tet();
  ASSERT_EQ(m.num_tet_slots(), 5u);
  const CheckResult r = check(m);
  EXPECT_TRUE(r.ok()) << r.message();
  EXPECT_FALSE(r.truncated);
  const CheckResult s = check_point_set_triangulation(m, identity(4));
  EXPECT_TRUE(s.ok()) << s.message();
}

TEST(Check, TwoTetsPass) {
  const TetMesh m = make_mesh(bipyramid(2), kTwoTets);
  EXPECT_TRUE(check(m).ok()) << check(m).message();
  EXPECT_TRUE(check_point_set_triangulation(m, identity(5)).ok())
      << check_point_set_triangulation(m, identity(5)).message();
  const TetMesh three = make_mesh(bipyramid(0.5), kThreeTets);
  EXPECT_TRUE(check(three).ok()) << check(three).message();
  EXPECT_TRUE(check_point_set_triangulation(three, identity(5)).ok());
}

TEST(Check, CubeInFiveAndSixTets) {
  // The exact cube is cospherical: both decompositions are valid, convex and of volume 1; which
  // one is Delaunay under SoS is not asserted here.
  for (auto tets : {kCubeFive, cube_six()}) {
    orient_positive(tets, cube());
    const TetMesh m = make_mesh(cube(), tets);
    EXPECT_TRUE(check(m, CheckLevel::Geometry).ok()) << check(m, CheckLevel::Geometry).message();
    EXPECT_TRUE(check_point_set_triangulation(m, identity(8)).ok())
        << check_point_set_triangulation(m, identity(8)).message();
  }
  auto six = cube_six();
  orient_positive(six, compressed_cube());
  const TetMesh m = make_mesh(compressed_cube(), six);
  EXPECT_TRUE(check(m).ok()) << check(m).message();
  EXPECT_TRUE(check_point_set_triangulation(m, identity(8)).ok())
      << check_point_set_triangulation(m, identity(8)).message();
}

TEST(Check, OpenFacesAllowedInSubMeshes) {
  const TetMesh m = make_mesh(kUnitTet, {{0, 1, 2, 3}}, /*ghosts=*/false);
  EXPECT_TRUE(check(m).ok()) << check(m).message();
  EXPECT_ERROR(check_point_set_triangulation(m, identity(4)), "open face:");
}

TEST(Check, DeletedSlotsOnTheFreeListPass) {
  TetMesh m = one_tet();
  const TetId extra = m.new_tet(0, 1, 2, 3);
  m.delete_tet(extra);
  EXPECT_TRUE(check(m).ok()) << check(m).message();
  EXPECT_TRUE(check_point_set_triangulation(m, identity(4)).ok());
}

TEST(Check, DuplicatesMayBeLeftOut) {
  auto pts = kUnitTet;
  pts.push_back(pts[2]);  // point 4 is a copy of point 2
  const TetMesh m = make_mesh(pts, {{0, 1, 2, 3}});
  std::vector<VertexId> dup = identity(5);
  dup[4] = 2;
  EXPECT_TRUE(check_point_set_triangulation(m, dup).ok())
      << check_point_set_triangulation(m, dup).message();
  const CheckResult r = check_point_set_triangulation(m, identity(5));
  EXPECT_ERROR(r, "unused point:");
  EXPECT_ERROR(r, "duplicate_of:");
}

// ---- each corruption is reported -------------------------------------------------------------

TEST(Check, SizeMismatch) {
  TetMesh m = one_tet();
  m.tet_adjacent.pop_back();
  EXPECT_ERROR(check(m), "size:");
  TetMesh n = one_tet();
  n.vertex_tet.push_back(0);
  EXPECT_ERROR(check(n), "size:");
}

TEST(Check, AsymmetricAdjacency) {
  TetMesh m = one_tet();
  // Point face 0 of the real tet at the ghost on its face 1, which points back to face 1.
  const FaceId g1 = m.adjacent(0, 1);
  m.tet_adjacent[0] = g1;
  EXPECT_ERROR(check(m, CheckLevel::Topology), "asymmetric adjacency:");
}

TEST(Check, AdjacencyToDeletedOrMissingTet) {
  TetMesh m = one_tet();
  m.tet_adjacent[0] = 4 * 100 + 2;
  EXPECT_ERROR(check(m), "adjacency:");
  TetMesh n = one_tet();
  const TetId g = n.adjacent(0, 0) >> 2;
  n.delete_tet(g);
  EXPECT_ERROR(check(n), "adjacency:");
}

TEST(Check, FaceMismatch) {
  // A ghost with two vertices swapped: the same vertex set seen in the same orientation.
  TetMesh m = one_tet();
  const TetId g = m.adjacent(0, 0) >> 2;
  std::swap(m.tet_vertices[4 * g], m.tet_vertices[4 * g + 1]);
  EXPECT_ERROR(check(m, CheckLevel::Topology), "face mismatch:");
  // Two faces linked although their vertices differ.
  TetMesh n = make_mesh(bipyramid(2), kTwoTets);
  const TetId a = n.adjacent(0, 0) >> 2, b = n.adjacent(1, 0) >> 2;
  ASSERT_TRUE(n.is_ghost(a) && n.is_ghost(b));
  n.link(0, 0, b, 3);
  n.link(1, 0, a, 3);
  EXPECT_ERROR(check(n, CheckLevel::Topology), "face mismatch:");
}

TEST(Check, VertexIds) {
  TetMesh m = one_tet();
  m.tet_vertices[1] = 17;
  EXPECT_ERROR(check(m), "vertex id:");
  TetMesh n = one_tet();
  n.tet_vertices[0] = kGhost;
  EXPECT_ERROR(check(n), "vertex id:");
  TetMesh r = one_tet();
  r.tet_vertices[2] = r.tet_vertices[0];
  EXPECT_ERROR(check(r), "repeated vertex:");
}

TEST(Check, InvertedTet) {
  // Same topology, vertex 3 moved through the opposite face: the real tet is inverted.
  auto pts = kUnitTet;
  pts[3] = {0.2, 0.2, -1};
  const TetMesh m = make_mesh(pts, {{0, 1, 2, 3}});
  EXPECT_TRUE(check(m, CheckLevel::Topology).ok());
  EXPECT_ERROR(check(m, CheckLevel::Geometry), "inverted tet:");
  // Flat.
  pts[3] = {0.2, 0.2, 0};
  EXPECT_ERROR(check(make_mesh(pts, {{0, 1, 2, 3}}), CheckLevel::Geometry), "inverted tet:");
}

TEST(Check, GhostWithoutRealNeighbour) {
  TetMesh m = one_tet();
  const TetId g = m.adjacent(0, 2) >> 2;
  m.tet_adjacent[4 * 0 + 2] = kNone;
  m.tet_adjacent[4 * g + 3] = kNone;
  EXPECT_TRUE(check(m, CheckLevel::Topology).ok());
  EXPECT_ERROR(check(m, CheckLevel::Geometry), "ghost:");
}

TEST(Check, NonDelaunayFace) {
  // The two-tet bipyramid with flat apexes: the bottom apex is inside the top tet's sphere.
  const TetMesh m = make_mesh(bipyramid(0.5), kTwoTets);
  EXPECT_TRUE(check(m, CheckLevel::Geometry).ok()) << check(m, CheckLevel::Geometry).message();
  EXPECT_ERROR(check(m), "not Delaunay:");
  // And the three-tet configuration is non-Delaunay for tall apexes.
  EXPECT_ERROR(check(make_mesh(bipyramid(2), kThreeTets)), "not Delaunay:");
}

TEST(Check, DanglingVertexHint) {
  TetMesh m = make_mesh(bipyramid(2), kTwoTets);
  m.vertex_tet[3] = 1;  // tet 1 does not contain vertex 3
  EXPECT_ERROR(check(m, CheckLevel::Topology), "vertex hint:");
  TetMesh n = one_tet();
  n.vertex_tet[0] = 99;
  EXPECT_ERROR(check(n, CheckLevel::Topology), "vertex hint:");
  TetMesh d = one_tet();
  const TetId extra = d.new_tet(0, 1, 2, 3);
  d.delete_tet(extra);
  d.vertex_tet[1] = extra;
  EXPECT_ERROR(check(d, CheckLevel::Topology), "vertex hint:");
}

TEST(Check, BadFreeList) {
  TetMesh m = one_tet();
  const TetId extra = m.new_tet(0, 1, 2, 3);
  m.tet_flags[extra] = kTetDeleted;  // deleted but not listed
  EXPECT_ERROR(check(m, CheckLevel::Topology), "free list:");
  TetMesh n = one_tet();
  n.free_tets.push_back(0);  // listed but live
  EXPECT_ERROR(check(n, CheckLevel::Topology), "free list:");
  TetMesh d = one_tet();
  const TetId e2 = d.new_tet(0, 1, 2, 3);
  d.delete_tet(e2);
  d.free_tets.push_back(e2);  // listed twice
  EXPECT_ERROR(check(d, CheckLevel::Topology), "free list:");
  TetMesh o = one_tet();
  o.free_tets.push_back(1000);  // beyond the slots
  EXPECT_ERROR(check(o, CheckLevel::Topology), "free list:");
}

TEST(Check, ScratchFlagLeftSet) {
  TetMesh m = one_tet();
  m.tet_flags[0] |= kTetMarked;
  EXPECT_ERROR(check(m, CheckLevel::Topology), "flags:");
}

TEST(Check, ErrorsAreCapped) {
  TetMesh m = one_tet();
  for (int i = 0; i < 50; ++i) m.new_tet(0, 0, 1, 2);  // repeated vertices
  const CheckResult r = check(m);
  EXPECT_EQ(r.errors.size(), kMaxCheckErrors);
  EXPECT_TRUE(r.truncated);
  EXPECT_NE(r.message().find("more errors"), std::string::npos);
}

TEST(Check, ErrorsNameTetsAndVertices) {
  const TetMesh m = make_mesh(bipyramid(0.5), kTwoTets);
  const CheckResult r = check(m);
  ASSERT_FALSE(r.ok());
  // "not Delaunay: vertex 4 of tet 1 (0 2 1 4) is inside the circumsphere of tet 0 (0 1 2 3)..."
  EXPECT_NE(r.errors[0].find("tet 0 (0 1 2 3)"), std::string::npos) << r.errors[0];
  EXPECT_NE(r.errors[0].find("tet 1 (0 2 1 4)"), std::string::npos) << r.errors[0];
}

TEST(Check, NonFiniteCoordinates) {
  TetMesh m = one_tet();
  m.coords[4] = std::nan("");
  EXPECT_TRUE(check(m, CheckLevel::Topology).ok());
  EXPECT_ERROR(check(m, CheckLevel::Geometry), "coordinates:");
  EXPECT_ERROR(check_point_set_triangulation(m, identity(4)), "coordinates:");
}

TEST(Check, RandomCorruptionsAreFoundWithoutCrashing) {
  // Random single-entry corruptions of closed meshes. In a mesh closed by ghosts every face is
  // linked, so any change of a live tet's vertex, of an adjacency entry, of a flag or of the
  // free list is a topology error; hint changes may be harmless. No input may crash a checker.
  std::mt19937_64 rng(2024);
  auto five = kCubeFive;
  orient_positive(five, cube());
  const std::vector<TetMesh> bases = {one_tet(), make_mesh(bipyramid(2), kTwoTets),
                                      make_mesh(bipyramid(0.5), kThreeTets),
                                      make_mesh(cube(), five)};
  int detected = 0;
  for (int iter = 0; iter < 4000; ++iter) {
    TetMesh m = bases[std::size_t(iter) % bases.size()];
    const auto slots = static_cast<std::uint32_t>(m.num_tet_slots());
    const auto nv = static_cast<std::uint32_t>(m.num_vertices());
    const std::uint32_t specials[] = {kNone, kGhost, 0, nv, 4 * slots, 0x7FFFFFFFu};
    auto pick = [&](std::uint32_t range) {
      return rng() % 3 == 0 ? specials[rng() % 6] : std::uint32_t(rng() % (range + 2));
    };
    bool must_fail = false;
    switch (rng() % 6) {
      case 0: {
        const std::size_t i = rng() % m.tet_vertices.size();
        const VertexId old = m.tet_vertices[i];
        m.tet_vertices[i] = pick(nv);
        must_fail = m.tet_vertices[i] != old;
        break;
      }
      case 1: {
        const std::size_t i = rng() % m.tet_adjacent.size();
        const FaceId old = m.tet_adjacent[i];
        m.tet_adjacent[i] = pick(4 * slots);
        must_fail = m.tet_adjacent[i] != old;
        break;
      }
      case 2: {
        const std::size_t t = rng() % slots;
        m.tet_flags[t] ^= std::uint8_t(1u << (rng() % 8));
        must_fail = true;
        break;
      }
      case 3:
        m.free_tets.push_back(pick(slots));
        must_fail = true;
        break;
      case 4:
        m.vertex_tet[rng() % nv] = pick(slots);
        break;
      default:
        m.coords[rng() % m.coords.size()] += (rng() % 2 ? 1.0 : -1.0) * double(rng() % 4) / 4;
        break;
    }
    const CheckResult t = check(m, CheckLevel::Topology);
    if (must_fail) {
      EXPECT_FALSE(t.ok()) << "iteration " << iter;
    }
    detected += t.ok() ? 0 : 1;
    (void)check(m, CheckLevel::Delaunay);
    (void)check_point_set_triangulation(m, identity(nv));
  }
  EXPECT_GT(detected, 2000);
}

// ---- point-set checks ------------------------------------------------------------------------

TEST(CheckPointSet, UnusedInteriorPoint) {
  auto pts = kUnitTet;
  pts.push_back({0.1, 0.1, 0.1});
  const TetMesh m = make_mesh(pts, {{0, 1, 2, 3}});
  EXPECT_ERROR(check_point_set_triangulation(m, identity(5)), "unused point:");
}

TEST(CheckPointSet, PointOutsideTheHull) {
  auto pts = kUnitTet;
  pts.push_back({2, 2, 2});
  const TetMesh m = make_mesh(pts, {{0, 1, 2, 3}});
  const CheckResult r = check_point_set_triangulation(m, identity(5));
  EXPECT_ERROR(r, "bounding box:");
  EXPECT_ERROR(r, "unused point:");
  EXPECT_ERROR(r, "volume:");
}

TEST(CheckPointSet, NonConvexHull) {
  // Six tets around the diagonal of a cube whose ends 0 and 7 are pushed inwards: locally
  // Delaunay, but the hull is not convex and misses volume.
  auto pts = cube();
  pts[0] = {0.125, 0.125, 0.125};
  pts[7] = {0.875, 0.875, 0.875};
  auto six = cube_six();
  orient_positive(six, pts);
  const TetMesh m = make_mesh(pts, six);
  EXPECT_TRUE(check(m).ok()) << check(m).message();
  const CheckResult r = check_point_set_triangulation(m, identity(8));
  EXPECT_ERROR(r, "convexity:");
  EXPECT_ERROR(r, "volume:");
}

TEST(CheckPointSet, BadDuplicateMap) {
  auto pts = kUnitTet;
  pts.push_back({0.5, 0.5, 0.5});
  const TetMesh m = make_mesh(pts, {{0, 1, 2, 3}});
  std::vector<VertexId> dup = identity(5);
  dup[4] = 1;  // not equal coordinates
  EXPECT_ERROR(check_point_set_triangulation(m, dup), "duplicate_of:");
  EXPECT_ERROR(check_point_set_triangulation(m, identity(3)), "duplicate_of:");
  std::vector<VertexId> fwd = identity(5);
  fwd[1] = 4;  // maps forward
  EXPECT_ERROR(check_point_set_triangulation(m, fwd), "duplicate_of:");
}

TEST(CheckPointSet, UsedDuplicate) {
  auto pts = kUnitTet;
  pts.push_back(pts[0]);
  const TetMesh m = make_mesh(pts, {{4, 1, 2, 3}});  // uses the copy
  std::vector<VertexId> dup = identity(5);
  dup[4] = 0;
  const CheckResult r = check_point_set_triangulation(m, dup);
  EXPECT_ERROR(r, "used duplicate:");
  EXPECT_ERROR(r, "unused point:");
}

TEST(CheckPointSet, TwoComponents) {
  auto pts = kUnitTet;
  for (const auto& p : kUnitTet) pts.push_back({p[0] + 5, p[1], p[2]});
  const TetMesh m = make_mesh(pts, {{0, 1, 2, 3}, {4, 5, 6, 7}});
  EXPECT_TRUE(check(m).ok()) << check(m).message();
  EXPECT_ERROR(check_point_set_triangulation(m, identity(8)), "hull:");
}

TEST(CheckPointSet, MissingTet) {
  // The five-tet cube without its central tet: ghosts close the hole too, and
  // their surface shares edges with the outer one.
  auto five = kCubeFive;
  orient_positive(five, cube());
  five.erase(five.begin());
  const TetMesh m = make_mesh(cube(), five);
  const CheckResult r = check_point_set_triangulation(m, identity(8));
  EXPECT_FALSE(r.ok());
}

// ---- the independent convex hull -------------------------------------------------------------

TEST(ConvexHullVolume, SimpleShapes) {
  EXPECT_DOUBLE_EQ(convex_hull_volume(std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}),
                   1.0 / 6);
  std::vector<double> octa = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
  EXPECT_DOUBLE_EQ(convex_hull_volume(octa), 4.0 / 3);
  octa.insert(octa.end(), octa.begin(), octa.end());  // duplicates
  octa.insert(octa.end(), {0, 0, 0, 0.5, 0, 0});      // interior, and on a face's plane
  EXPECT_DOUBLE_EQ(convex_hull_volume(octa), 4.0 / 3);
}

TEST(ConvexHullVolume, DegenerateSetsHaveZeroVolume) {
  EXPECT_EQ(convex_hull_volume(std::vector<double>{}), 0.0);
  EXPECT_EQ(convex_hull_volume(std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0}), 0.0);
  std::vector<double> line, plane, same;
  for (int i = 0; i < 50; ++i) {
    line.insert(line.end(), {1.0 * i, 2.0 * i, 3.0 * i});
    plane.insert(plane.end(), {1.0 * (i % 7), 1.0 * (i / 7), 1.0 * (i % 7) + 2.0 * (i / 7)});
    same.insert(same.end(), {0.3, 0.3, 0.3});
  }
  EXPECT_EQ(convex_hull_volume(line), 0.0);
  EXPECT_EQ(convex_hull_volume(plane), 0.0);
  EXPECT_EQ(convex_hull_volume(same), 0.0);
}

TEST(ConvexHullVolume, LatticeAndScaling) {
  std::vector<double> p;
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j)
      for (int k = 0; k < 9; ++k) p.insert(p.end(), {double(i), double(j), double(k)});
  EXPECT_DOUBLE_EQ(convex_hull_volume(p), 512.0);
  for (auto& x : p) x = std::ldexp(x, -70);
  EXPECT_DOUBLE_EQ(convex_hull_volume(p), std::ldexp(512.0, -210));
}

/// Brute force: a triple is a hull facet iff every other point is on its inner side (general
/// position); the volume sums the tets from the centroid.
double brute_force_hull_volume(const std::vector<double>& p) {
  const std::size_t n = p.size() / 3;
  double o[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) o[k] += p[3 * i + k] / double(n);
  double vol = 0;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      for (std::size_t c = 0; c < n; ++c) {
        if (a == b || b == c || a == c || !(a < b && a < c)) continue;  // each cyclic order once
        bool facet = true;
        for (std::size_t q = 0; q < n && facet; ++q)
          if (q != a && q != b && q != c &&
              geom::orient3d(&p[3 * a], &p[3 * b], &p[3 * c], &p[3 * q]) != Sign::Negative)
            facet = false;
        if (!facet) continue;
        const double* A = &p[3 * a];
        const double* B = &p[3 * b];
        const double* C = &p[3 * c];
        const double ax = A[0] - o[0], ay = A[1] - o[1], az = A[2] - o[2];
        const double bx = B[0] - o[0], by = B[1] - o[1], bz = B[2] - o[2];
        const double cx = C[0] - o[0], cy = C[1] - o[1], cz = C[2] - o[2];
        vol += (ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)) / 6;
      }
  return vol;
}

TEST(ConvexHullVolume, MatchesBruteForceOnRandomSets) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> p(3 * (10 + 3 * trial));
    for (auto& x : p) x = u(rng);
    const double ref = brute_force_hull_volume(p);
    EXPECT_NEAR(convex_hull_volume(p), ref, 1e-12 * ref) << "trial " << trial;
  }
}

TEST(ConvexHullVolume, PointsOnASphere) {
  std::mt19937_64 rng(8);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> p;
  for (int i = 0; i < 20000; ++i) {
    const double x = g(rng), y = g(rng), z = g(rng), r = std::sqrt(x * x + y * y + z * z);
    p.insert(p.end(), {x / r, y / r, z / r});
  }
  const double v = convex_hull_volume(p);
  const double ball = 4.0 / 3 * 3.14159265358979323846;
  EXPECT_LT(v, ball);
  EXPECT_GT(v, 0.999 * ball);
}

TEST(CanonicalTets, KeepsOrientationAndVertexSet) {
  std::mt19937_64 rng(9);
  std::vector<P3> pts;
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 12; ++i) pts.push_back({u(rng), u(rng), u(rng)});
  TetMesh m;
  for (const auto& p : pts) m.add_vertex(p.data());
  std::vector<Tet> in;
  for (int i = 0; i < 200; ++i) {
    std::array<VertexId, 12> perm;
    for (VertexId k = 0; k < 12; ++k) perm[k] = k;
    std::shuffle(perm.begin(), perm.end(), rng);
    Tet t = {perm[0], perm[1], perm[2], perm[3]};
    m.new_tet(t[0], t[1], t[2], t[3]);
    in.push_back(t);
  }
  const TetId g = m.new_tet(0, 1, 2, kGhost);
  (void)g;
  const auto c = canonical_tets(m);
  ASSERT_EQ(c.size(), in.size());  // the ghost is left out
  EXPECT_TRUE(std::is_sorted(c.begin(), c.end()));
  auto orient = [&](const Tet& t) {
    return geom::orient3d(pts[t[0]].data(), pts[t[1]].data(), pts[t[2]].data(), pts[t[3]].data());
  };
  for (const auto& t : c) {
    EXPECT_LT(t[0], t[1]);
    EXPECT_LT(t[1], t[2]);
    EXPECT_LT(t[1], t[3]);
  }
  // Every input tet appears with its orientation.
  for (const auto& t : in) {
    Tet s = t;
    std::sort(s.begin(), s.end());
    const auto it = std::find_if(c.begin(), c.end(), [&](const Tet& x) {
      Tet y = x;
      std::sort(y.begin(), y.end());
      return y == s && orient(x) == orient(t);
    });
    EXPECT_NE(it, c.end());
  }
}

}  // namespace
}  // namespace delmesh
