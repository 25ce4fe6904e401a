/// Degenerate point sets for the Delaunay kernel: lattices and integer points on a sphere (every
/// insphere test a tie, decided by SoS), near-cospherical, coplanar layers, near-duplicates,
/// exact duplicates, tight clusters, points a hair off a cube's faces, extreme magnitudes, and
/// qhull rbox files from the shared data folder. Every result must pass the library checker at
/// the Delaunay level and the point-set checks (closed convex hull, every distinct point used,
/// volume equal to an independently computed convex hull volume).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "delmesh/delaunay/delaunay.hpp"
#include "delmesh/geom/predicates.hpp"
#include "delmesh/mesh/check.hpp"

namespace delmesh {
namespace {

using Points = std::vector<double>;

/// duplicate_of computed independently: sort indices by coordinates, then by index.
std::vector<VertexId> reference_duplicates(const Points& xyz) {
  const std::size_t n = xyz.size() / 3;
  std::vector<VertexId> order(n);
  std::iota(order.begin(), order.end(), VertexId(0));
  auto key = [&](VertexId i) {
    return std::array<double, 3>{xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
  };
  std::sort(order.begin(), order.end(), [&](VertexId a, VertexId b) {
    const auto ka = key(a), kb = key(b);
    if (ka != kb) return ka < kb;
    return a < b;
  });
  std::vector<VertexId> dup(n);
  for (std::size_t k = 0; k < n; ++k) {
    const VertexId i = order[k];
    dup[i] = (k > 0 && key(order[k - 1]) == key(i)) ? dup[order[k - 1]] : i;
  }
  return dup;
}

/// Builds the tetrahedralization and runs every check on it.
DelaunayResult build_and_check(const Points& xyz, const DelaunayOptions& options = {}) {
  DelaunayResult r = delaunay(xyz, options);
  const std::size_t n = xyz.size() / 3;
  EXPECT_EQ(r.mesh.num_vertices(), n);
  EXPECT_EQ(r.stats.num_points, n);
  if (r.mesh.num_vertices() == n) {
    EXPECT_TRUE(std::equal(xyz.begin(), xyz.end(), r.mesh.coords.begin()))
        << "vertex i must be input point i";
  }
  const CheckResult c = check(r.mesh, CheckLevel::Delaunay);
  EXPECT_TRUE(c.ok()) << c.message();
  const CheckResult p = check_point_set_triangulation(r.mesh, r.duplicate_of);
  EXPECT_TRUE(p.ok()) << p.message();
  const std::vector<VertexId> dup = reference_duplicates(xyz);
  EXPECT_TRUE(r.duplicate_of == dup) << "duplicate_of differs from the reference";
  std::size_t ndup = 0;
  for (std::size_t i = 0; i < n; ++i) ndup += dup[i] != i ? 1 : 0;
  EXPECT_EQ(r.stats.num_duplicates, ndup);
  return r;
}

Points random_cube(std::size_t n, std::uint64_t seed, double lo = 0, double hi = 1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  Points p(3 * n);
  for (auto& x : p) x = u(rng);
  return p;
}

Points random_sphere(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Points p;
  p.reserve(3 * n);
  while (p.size() < 3 * n) {
    const double x = g(rng), y = g(rng), z = g(rng);
    const double r = std::sqrt(x * x + y * y + z * z);
    if (r < 1e-3) continue;
    p.insert(p.end(), {x / r, y / r, z / r});
  }
  return p;
}

Points lattice(int k) {
  Points p;
  p.reserve(3 * std::size_t(k) * k * k);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      for (int l = 0; l < k; ++l) p.insert(p.end(), {double(i), double(j), double(l)});
  return p;
}

/// Every integer point with x^2 + y^2 + z^2 = r^2.
Points integer_sphere(int r) {
  Points p;
  const long long r2 = (long long)r * r;
  for (long long x = -r; x <= r; ++x)
    for (long long y = -r; y <= r; ++y) {
      const long long z2 = r2 - x * x - y * y;
      if (z2 < 0) continue;
      const auto z = static_cast<long long>(std::llround(std::sqrt(double(z2))));
      if (z * z != z2) continue;
      p.insert(p.end(), {double(x), double(y), double(z)});
      if (z != 0) p.insert(p.end(), {double(x), double(y), double(-z)});
    }
  return p;
}

TEST(DegenerateDelaunay, Lattice30Cubed) {
  const Points p = lattice(30);
  const DelaunayResult r = build_and_check(p);
  // A lattice cube splits into cubes of volume 1, each into at least 5 tets.
  EXPECT_GE(r.mesh.num_real_tets(), 5u * 29 * 29 * 29);
}

TEST(DegenerateDelaunay, IntegerPointsOnSphere) {
  for (const int radius : {255, 273}) {
    const Points p = integer_sphere(radius);
    ASSERT_GT(p.size() / 3, 2000u) << "radius " << radius;
    SCOPED_TRACE("radius " + std::to_string(radius) + ", " + std::to_string(p.size() / 3) +
                 " points");
    build_and_check(p);
  }
}

TEST(DegenerateDelaunay, RandomPointsOnSphere) {
  build_and_check(random_sphere(100000, 11));
}

TEST(DegenerateDelaunay, TwoParallelPlanes) {
  // Random points in two planes: the sphere through any three points of one plane and one of
  // the other is the only kind of tet; many near-ties.
  {
    std::mt19937_64 rng(21);
    std::uniform_real_distribution<double> u(0, 1);
    Points p;
    for (int i = 0; i < 20000; ++i) p.insert(p.end(), {u(rng), u(rng), double(i % 2)});
    build_and_check(p);
  }
  // Identical square grids in both planes: everything cospherical.
  {
    Points p;
    for (int z = 0; z < 2; ++z)
      for (int i = 0; i < 60; ++i)
        for (int j = 0; j < 60; ++j) p.insert(p.end(), {double(i), double(j), 3.0 * z});
    build_and_check(p);
  }
}

TEST(DegenerateDelaunay, NearDuplicates1e13) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1, 1);
  const Points base = random_cube(20000, 32);
  Points p = base;
  for (std::size_t i = 0; i < base.size(); i += 3)
    for (int k = 0; k < 3; ++k) p.push_back(base[i + k] + 1e-13 * u(rng));
  build_and_check(p);
}

TEST(DegenerateDelaunay, EveryPointThreeTimes) {
  const std::size_t n = 10000;
  const Points base = random_cube(n, 41);
  Points p;
  for (int copy = 0; copy < 3; ++copy) p.insert(p.end(), base.begin(), base.end());
  const DelaunayResult r = build_and_check(p);
  EXPECT_EQ(r.stats.num_duplicates, 2 * n);
  for (std::size_t i = 0; i < 3 * n && i < r.duplicate_of.size(); ++i)
    ASSERT_EQ(r.duplicate_of[i], i % n) << "point " << i;

  // Copies interleaved, first copy not always first in memory order of the base.
  Points q;
  for (std::size_t i = 0; i < n; ++i)
    for (int copy = 0; copy < 3; ++copy) q.insert(q.end(), &base[3 * i], &base[3 * i] + 3);
  const DelaunayResult s = build_and_check(q);
  EXPECT_EQ(s.stats.num_duplicates, 2 * n);
}

TEST(DegenerateDelaunay, TightClusters) {
  // 10^5 points within 1e-3 of 20 centres.
  std::mt19937_64 rng(51);
  std::uniform_real_distribution<double> u(0, 1), d(-1e-3, 1e-3);
  Points centres(60);
  for (auto& c : centres) c = u(rng);
  Points p;
  p.reserve(300000);
  for (int i = 0; i < 100000; ++i) {
    const int c = i % 20;
    for (int k = 0; k < 3; ++k) p.push_back(centres[3 * c + k] + d(rng));
  }
  build_and_check(p);
}

TEST(DegenerateDelaunay, PointsWithin1e12OfCubeFaces) {
  std::mt19937_64 rng(61);
  std::uniform_real_distribution<double> u(0, 1), off(-1e-12, 1e-12);
  Points p;
  for (int i = 0; i < 30000; ++i) {
    const int axis = i % 3;
    const double side = (i / 3) % 2 ? 1.0 : 0.0;
    double q[3] = {u(rng), u(rng), u(rng)};
    q[axis] = side + off(rng);
    p.insert(p.end(), q, q + 3);
  }
  // The corners themselves, so the hull is the cube up to 1e-12.
  for (int c = 0; c < 8; ++c)
    p.insert(p.end(), {double(c & 1), double((c >> 1) & 1), double(c >> 2)});
  build_and_check(p);
}

TEST(DegenerateDelaunay, ExtremeMagnitudes) {
  const Points base = random_cube(20000, 71, -1, 1);
  for (const double scale : {1e-20, 1e20}) {
    SCOPED_TRACE("scale " + std::to_string(scale));
    Points p = base;
    for (auto& x : p) x *= scale;
    build_and_check(p);
  }
}

TEST(DegenerateDelaunay, PowerOfTwoScalingGivesTheSameMesh) {
  // Scaling by 2^k is exact, so every predicate sees the same signs and the SoS Delaunay
  // tetrahedralization, which is unique, must not change; also on a lattice full of ties.
  for (const bool use_lattice : {false, true}) {
    const Points base = use_lattice ? lattice(8) : random_cube(5000, 81, -1, 1);
    const auto reference = canonical_tets(build_and_check(base).mesh);
    for (const int e : {-66, 66}) {
      SCOPED_TRACE("lattice " + std::to_string(use_lattice) + ", scale 2^" + std::to_string(e));
      Points p = base;
      for (auto& x : p) x = std::ldexp(x, e);
      EXPECT_TRUE(canonical_tets(build_and_check(p).mesh) == reference);
    }
  }
}

TEST(DegenerateDelaunay, SymbolicPerturbationMakesTheResultUnique) {
  // Different seeds and insertion orders must give the same tets on a fully cospherical input.
  const Points p = lattice(7);
  const auto reference = canonical_tets(build_and_check(p).mesh);
  for (const std::uint64_t seed : {1u, 2u, 12345u}) {
    DelaunayOptions o;
    o.seed = seed;
    EXPECT_TRUE(canonical_tets(build_and_check(p, o).mesh) == reference) << "seed " << seed;
  }
  DelaunayOptions unsorted;
  unsorted.spatial_sort = false;
  EXPECT_TRUE(canonical_tets(build_and_check(p, unsorted).mesh) == reference) << "unsorted";
}

TEST(DegenerateDelaunay, RandomPoints) {
  const Points p = random_cube(100000, 91);
  const DelaunayResult r = build_and_check(p);
  // About 6.7 tets per point for uniform random points.
  EXPECT_GT(r.mesh.num_real_tets(), 6u * 100000);
  EXPECT_LT(r.mesh.num_real_tets(), 7u * 100000);
}

TEST(DegenerateDelaunay, SmallestInputs) {
  // One tet, a cospherical five-point set, an octahedron (three diagonals tied).
  build_and_check({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1});
  build_and_check({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1});
  build_and_check({1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1});
  // Four distinct points among copies.
  build_and_check({0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0});
}

TEST(DegenerateDelaunay, TooFewPointsThrow) {
  EXPECT_THROW(delaunay(Points{}), DegenerateInputError);
  EXPECT_THROW(delaunay(Points{1, 2, 3}), DegenerateInputError);
  EXPECT_THROW(delaunay(Points{0, 0, 0, 1, 0, 0}), DegenerateInputError);
  EXPECT_THROW(delaunay(Points{0, 0, 0, 1, 0, 0, 0, 1, 0}), DegenerateInputError);
  // Many copies of three distinct points.
  Points p;
  for (int i = 0; i < 10; ++i) p.insert(p.end(), {0, 0, 0, 1, 0, 0, 0, 1, 0});
  EXPECT_THROW(delaunay(p), DegenerateInputError);
  // Collinear points.
  Points line;
  for (int i = 0; i < 100; ++i) line.insert(line.end(), {double(i), 2.0 * i, -3.0 * i});
  EXPECT_THROW(delaunay(line), DegenerateInputError);
}

TEST(DegenerateDelaunay, CoplanarPointsThrow) {
  // Random points in z = 0.
  {
    Points p = random_cube(1000, 101);
    for (std::size_t i = 2; i < p.size(); i += 3) p[i] = 0;
    EXPECT_THROW(delaunay(p), DegenerateInputError);
  }
  // Integer points exactly on the tilted plane x + 2y + 3z = 0.
  {
    Points p;
    for (int x = -20; x <= 20; ++x)
      for (int y = -20; y <= 20; ++y)
        if ((x + 2 * y) % 3 == 0) p.insert(p.end(), {double(x), double(y), -(x + 2.0 * y) / 3});
    ASSERT_GT(p.size() / 3, 100u);
    EXPECT_THROW(delaunay(p), DegenerateInputError);
  }
  // A cocircular set: one plane, one circle.
  {
    Points p;
    for (int i = 0; i < 64; ++i) {
      const double a = 2 * std::numbers::pi * i / 64;
      p.insert(p.end(), {std::cos(a), std::sin(a), 5.0});
    }
    EXPECT_THROW(delaunay(p), DegenerateInputError);
  }
}

/// Replaces tets t and its neighbour across face f by the three tets around the edge joining
/// their apexes (a 2-3 flip), when that edge crosses the shared triangle. Returns false if not.
bool flip23(TetMesh& m, TetId t, int f) {
  const FaceId across = m.adjacent(t, f);
  const TetId u = across >> 2;
  const VertexId d = m.vertex(t, f), e = m.vertex(u, int(across & 3));
  const VertexId tri[3] = {m.vertex(t, kFaceVertex[f][0]), m.vertex(t, kFaceVertex[f][1]),
                           m.vertex(t, kFaceVertex[f][2])};
  Sign side[3];
  for (int k = 0; k < 3; ++k)
    side[k] = geom::orient3d(m.point(tri[k]), m.point(tri[(k + 1) % 3]), m.point(d), m.point(e));
  if (side[0] == Sign::Zero || side[0] != side[1] || side[1] != side[2]) return false;
  // Outer faces of the pair, unlinked; they are relinked to the new tets by matching vertices.
  std::vector<FaceId> outer;
  for (const TetId w : {t, u})
    for (int g = 0; g < 4; ++g) {
      const FaceId a = m.adjacent(w, g);
      if ((a >> 2) == t || (a >> 2) == u) continue;
      outer.push_back(a);
      m.tet_adjacent[a] = kNone;
    }
  m.delete_tet(t);
  m.delete_tet(u);
  std::vector<TetId> fresh;
  for (int k = 0; k < 3; ++k) {
    VertexId a = tri[k], b = tri[(k + 1) % 3];
    if (side[0] == Sign::Negative) std::swap(a, b);
    fresh.push_back(m.new_tet(a, b, d, e));
  }
  std::vector<FaceId> faces = outer;
  for (const TetId w : fresh)
    for (FaceId g = 0; g < 4; ++g) faces.push_back(4 * w + g);
  auto key = [&](FaceId x) {
    std::array<VertexId, 3> k = {m.vertex(x >> 2, kFaceVertex[x & 3][0]),
                                 m.vertex(x >> 2, kFaceVertex[x & 3][1]),
                                 m.vertex(x >> 2, kFaceVertex[x & 3][2])};
    std::sort(k.begin(), k.end());
    return k;
  };
  for (std::size_t i = 0; i < faces.size(); ++i)
    for (std::size_t j = i + 1; j < faces.size(); ++j)
      if (key(faces[i]) == key(faces[j]))
        m.link(faces[i] >> 2, int(faces[i] & 3), faces[j] >> 2, int(faces[j] & 3));
  for (const TetId w : fresh)
    for (int i = 0; i < 4; ++i) m.vertex_tet[m.vertex(w, i)] = w;
  return true;
}

TEST(DegenerateDelaunay, CheckerFindsOneFlippedFaceInALargeMesh) {
  DelaunayResult r = build_and_check(random_cube(20000, 111));
  TetMesh& m = r.mesh;
  bool flipped = false;
  for (TetId t = 0; t < m.num_tet_slots() && !flipped; t += 97) {
    if (m.is_deleted(t) || m.is_ghost(t)) continue;
    for (int f = 0; f < 4 && !flipped; ++f)
      if (!m.is_ghost(m.adjacent(t, f) >> 2)) flipped = flip23(m, t, f);
  }
  ASSERT_TRUE(flipped);
  // Still a valid triangulation of the hull, but no longer Delaunay.
  EXPECT_TRUE(check(m, CheckLevel::Geometry).ok()) << check(m, CheckLevel::Geometry).message();
  EXPECT_TRUE(check_point_set_triangulation(m, r.duplicate_of).ok());
  const CheckResult c = check(m, CheckLevel::Delaunay);
  ASSERT_FALSE(c.ok());
  for (const auto& e : c.errors) EXPECT_EQ(e.rfind("not Delaunay:", 0), 0u) << e;
}

/// A qhull rbox file: line 1 starts with the dimension, line 2 is the count, then coordinates.
/// Points of dimension below 3 get zero coordinates.
bool read_rbox(const std::filesystem::path& file, int& dim, Points& xyz) {
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) return false;
  std::istringstream(line) >> dim;
  if (!std::getline(in, line)) return false;
  std::size_t n = 0;
  std::istringstream(line) >> n;
  if (dim < 1 || dim > 3 || n == 0) return false;
  xyz.assign(3 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < dim; ++k)
      if (!(in >> xyz[3 * i + k])) return false;
  return true;
}

TEST(DegenerateDelaunay, SharedRboxPointSets) {
  const std::filesystem::path dir =
      std::filesystem::path(DELMESH_SHARED_DATA) / "pointsets-degenerate";
  if (!std::filesystem::is_directory(dir))
    GTEST_SKIP() << "shared data folder " << dir << " not present";
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".txt" && e.path().filename() != "SOURCE.txt")
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  for (const auto& f : files) {
    SCOPED_TRACE(f.filename().string());
    int dim = 0;
    Points p;
    ASSERT_TRUE(read_rbox(f, dim, p));
    if (dim < 3) {
      EXPECT_THROW(delaunay(p), DegenerateInputError);  // z = 0: all coplanar
    } else {
      // The SoS tetrahedralization is unique: another seed and no spatial sort give it too.
      const auto reference = canonical_tets(build_and_check(p).mesh);
      DelaunayOptions other;
      other.seed = 99;
      other.spatial_sort = false;
      EXPECT_TRUE(canonical_tets(build_and_check(p, other).mesh) == reference);
    }
  }
}

}  // namespace
}  // namespace delmesh
