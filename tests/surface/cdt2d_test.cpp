// Tests of the 2D constrained Delaunay triangulation. Every result goes through check_cdt(), an
// oracle independent of the implementation: orientation, one use per directed edge, every input
// segment a union of triangle edges, local Delaunay of every unconstrained edge (exact incircle),
// domain boundary made of segments, area and Euler characteristic against the polygon.

#include "delmesh/surface/cdt2d.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "delmesh/geom/predicates.hpp"

namespace {

using delmesh::Sign;
using delmesh::surface::cdt2d;
using delmesh::surface::Cdt2dError;
using delmesh::surface::Cdt2dErrorKind;
using delmesh::surface::Cdt2dOptions;
using delmesh::surface::Cdt2dResult;
using delmesh::surface::kNoIndex;

struct Pslg {
  std::vector<double> points;
  std::vector<std::uint32_t> segments;
  std::vector<double> holes;
  std::uint32_t add_point(double x, double y) {
    points.push_back(x);
    points.push_back(y);
    return std::uint32_t(points.size() / 2 - 1);
  }
  /// Closed loop through the given points (appended).
  void add_loop(const std::vector<std::array<double, 2>>& loop) {
    const std::uint32_t first = std::uint32_t(points.size() / 2);
    for (auto& p : loop) add_point(p[0], p[1]);
    for (std::uint32_t i = 0; i < loop.size(); ++i) {
      segments.push_back(first + i);
      segments.push_back(first + (i + 1) % std::uint32_t(loop.size()));
    }
  }
};

/// Signed area of a closed loop (shoelace, long double).
long double loop_area(const std::vector<std::array<double, 2>>& loop) {
  long double s = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const auto& p = loop[i];
    const auto& q = loop[(i + 1) % loop.size()];
    s += (long double)p[0] * q[1] - (long double)q[0] * p[1];
  }
  return s / 2;
}

std::uint64_t undirected(std::uint32_t a, std::uint32_t b) {
  return a < b ? (std::uint64_t(a) << 32) | b : (std::uint64_t(b) << 32) | a;
}

struct Expect {
  double area = -1;  ///< expected total area, < 0: do not check
  double area_rel_tol = 1e-12;
  int euler = 1000;                ///< expected V - E + F, 1000: do not check
  bool segments_in_domain = true;  ///< every segment must be a union of output edges
  bool boundary_is_constrained = true;
};

/// The validity oracle. Returns the number of triangles.
std::size_t check_cdt(const Pslg& in, const Cdt2dResult& r, const Expect& ex) {
  const std::size_t n = in.points.size() / 2;
  auto P = [&](std::uint32_t v) { return &in.points[2 * std::size_t(v)]; };
  EXPECT_EQ(r.representative.size(), n);
  const std::size_t nt = r.triangles.size() / 3;
  // Orientation and representatives.
  std::unordered_map<std::uint64_t, std::uint32_t> directed;  // (a,b) -> opposite vertex
  directed.reserve(3 * nt);
  std::unordered_set<std::uint32_t> used;
  long double area = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t* v = &r.triangles[3 * t];
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT(v[i], n);
      if (v[i] >= n) return nt;
      EXPECT_EQ(r.representative[v[i]], v[i]) << "triangle uses a merged duplicate";
      used.insert(v[i]);
    }
    EXPECT_EQ(delmesh::geom::orient2d(P(v[0]), P(v[1]), P(v[2])), Sign::Positive)
        << "triangle " << t << " not counterclockwise";
    area += ((long double)P(v[1])[0] - P(v[0])[0]) * ((long double)P(v[2])[1] - P(v[0])[1]) -
            ((long double)P(v[1])[1] - P(v[0])[1]) * ((long double)P(v[2])[0] - P(v[0])[0]);
    for (int i = 0; i < 3; ++i) {
      const std::uint64_t key = (std::uint64_t(v[(i + 1) % 3]) << 32) | v[(i + 2) % 3];
      EXPECT_TRUE(directed.emplace(key, v[i]).second) << "directed edge used twice: overlap";
    }
  }
  area /= 2;
  // Constrained edges: each segment split at the vertices lying on it.
  std::unordered_set<std::uint64_t> constrained;
  std::vector<std::uint32_t> distinct;
  for (std::uint32_t v = 0; v < n; ++v) {
    if (r.representative[v] == v) distinct.push_back(v);
  }
  for (std::size_t s = 0; 2 * s < in.segments.size(); ++s) {
    const std::uint32_t a = r.representative[in.segments[2 * s]];
    const std::uint32_t b = r.representative[in.segments[2 * s + 1]];
    if (a == b) continue;
    const int k = P(a)[0] != P(b)[0] ? 0 : 1;
    const double lo = std::min(P(a)[k], P(b)[k]), hi = std::max(P(a)[k], P(b)[k]);
    std::vector<std::pair<double, std::uint32_t>> on;
    on.push_back({P(a)[k], a});
    on.push_back({P(b)[k], b});
    for (std::uint32_t v : distinct) {
      if (v == a || v == b || P(v)[k] <= lo || P(v)[k] >= hi) continue;
      if (delmesh::geom::orient2d(P(a), P(b), P(v)) == Sign::Zero) on.push_back({P(v)[k], v});
    }
    std::sort(on.begin(), on.end());
    for (std::size_t i = 0; i + 1 < on.size(); ++i) {
      const std::uint32_t p = on[i].second, q = on[i + 1].second;
      constrained.insert(undirected(p, q));
      if (ex.segments_in_domain) {
        EXPECT_TRUE(directed.count((std::uint64_t(p) << 32) | q) ||
                    directed.count((std::uint64_t(q) << 32) | p))
            << "segment " << s << " piece (" << p << "," << q << ") is not an edge";
      }
    }
  }
  // Local Delaunay and boundary.
  std::size_t edges = 0;
  for (const auto& [key, c] : directed) {
    const std::uint32_t a = std::uint32_t(key >> 32), b = std::uint32_t(key);
    auto twin = directed.find((std::uint64_t(b) << 32) | a);
    const bool con = constrained.count(undirected(a, b)) > 0;
    if (twin == directed.end()) {
      ++edges;
      if (ex.boundary_is_constrained) {
        EXPECT_TRUE(con) << "boundary edge (" << a << "," << b << ") is not on a segment";
      }
      continue;
    }
    if (a < b) ++edges;
    if (!con && a < b) {
      EXPECT_NE(delmesh::geom::incircle(P(a), P(b), P(c), P(twin->second)), Sign::Positive)
          << "edge (" << a << "," << b << ") is not locally Delaunay";
    }
  }
  // Adjacency and edge_segment agree with the triangles.
  if (!r.adjacency.empty()) {
    EXPECT_EQ(r.adjacency.size(), 3 * nt);
    EXPECT_EQ(r.edge_segment.size(), 3 * nt);
    for (std::size_t s = 0; s < 3 * nt && s < r.adjacency.size(); ++s) {
      const std::uint32_t t = std::uint32_t(s / 3), e = std::uint32_t(s % 3);
      const std::uint32_t a = r.triangles[3 * t + (e + 1) % 3],
                          b = r.triangles[3 * t + (e + 2) % 3];
      const std::uint32_t adj = r.adjacency[s];
      if (adj == kNoIndex) {
        EXPECT_EQ(directed.count((std::uint64_t(b) << 32) | a), 0u);
      } else {
        EXPECT_EQ(r.adjacency[adj], s);
        const std::uint32_t t2 = adj / 3, e2 = adj % 3;
        EXPECT_EQ(r.triangles[3 * t2 + (e2 + 1) % 3], b);
        EXPECT_EQ(r.triangles[3 * t2 + (e2 + 2) % 3], a);
      }
      EXPECT_EQ(r.edge_segment[s] != kNoIndex, constrained.count(undirected(a, b)) > 0)
          << "edge_segment disagrees on (" << a << "," << b << ")";
    }
  }
  if (ex.area >= 0) {
    EXPECT_NEAR(double(area), ex.area, ex.area_rel_tol * ex.area) << "area";
  }
  if (ex.euler != 1000) {
    EXPECT_EQ(int(used.size()) - int(edges) + int(nt), ex.euler) << "Euler characteristic";
  }
  return nt;
}

/// Area of the convex hull (monotone chain), for the keep_convex_hull oracle.
double hull_area(const std::vector<double>& pts) {
  std::vector<std::array<double, 2>> p;
  for (std::size_t i = 0; i < pts.size(); i += 2) p.push_back({{pts[i], pts[i + 1]}});
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  auto cross = [](const auto& o, const auto& a, const auto& b) {
    return delmesh::geom::orient2d(o.data(), a.data(), b.data());
  };
  std::vector<std::array<double, 2>> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) != Sign::Positive) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) != Sign::Positive) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return double(loop_area(h));
}

std::vector<std::array<double, 2>> square(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}}, {{x1, y0}}, {{x1, y1}}, {{x0, y1}}};
}

std::vector<std::array<double, 2>> reversed(std::vector<std::array<double, 2>> v) {
  std::reverse(v.begin(), v.end());
  return v;
}

TEST(Cdt2d, SingleTriangle) {
  Pslg in;
  in.add_loop({{{0, 0}}, {{1, 0}}, {{0, 1}}});
  const Cdt2dResult r = cdt2d(in.points, in.segments);
  ASSERT_EQ(r.triangles.size(), 3u);
  check_cdt(in, r, {.area = 0.5, .euler = 1});
}

TEST(Cdt2d, SquareWithHole) {
  Pslg in;
  in.add_loop(square(0, 0, 4, 4));
  in.add_loop(reversed(square(1, 1, 3, 3)));  // loop orientation does not matter
  in.holes = {2, 2};
  const Cdt2dResult r = cdt2d(in.points, in.segments, in.holes);
  check_cdt(in, r, {.area = 12, .euler = 0});
  EXPECT_EQ(r.triangles.size() / 3, 8u);
}

TEST(Cdt2d, SquareWithHoleKeepsIslandInsideHole) {
  Pslg in;
  in.add_loop(square(0, 0, 10, 10));
  in.add_loop(square(2, 2, 8, 8));
  in.add_loop(square(4, 4, 6, 6));  // island inside the hole: stays
  in.holes = {3, 3};
  const Cdt2dResult r = cdt2d(in.points, in.segments, in.holes);
  check_cdt(in, r, {.area = 100 - 36 + 4, .euler = 1});
}

TEST(Cdt2d, ConvexHullOption) {
  Pslg in;
  in.add_loop({{{0, 0}}, {{4, 0}}, {{4, 4}}, {{2, 1}}, {{0, 4}}});  // notch at the top
  Cdt2dOptions opt;
  const Cdt2dResult r = cdt2d(in.points, in.segments, {}, opt);
  check_cdt(in, r, {.area = 16 - 6, .euler = 1});
  opt.keep_convex_hull = true;
  const Cdt2dResult h = cdt2d(in.points, in.segments, {}, opt);
  check_cdt(in, h, {.area = 16, .euler = 1, .boundary_is_constrained = false});
}

TEST(Cdt2d, SquareWithCircularHoleAndInteriorPoints) {
  Pslg in;
  in.add_loop(square(-2, -2, 2, 2));
  std::vector<std::array<double, 2>> circle;
  const int k = 64;
  for (int i = 0; i < k; ++i) {
    const double t = 2 * std::numbers::pi * i / k;
    circle.push_back({{std::cos(t), std::sin(t)}});
  }
  in.add_loop(circle);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int i = 0; i < 500; ++i) in.add_point(u(rng), u(rng));
  in.holes = {0, 0};
  const Cdt2dResult r = cdt2d(in.points, in.segments, in.holes);
  check_cdt(in, r, {.area = double(16 - loop_area(circle)), .euler = 0});
}

TEST(Cdt2d, CombPolygon) {
  // A comb: long thin teeth force segments across many Delaunay triangles.
  std::vector<std::array<double, 2>> loop;
  const int teeth = 40;
  loop.push_back({{0, 0}});
  loop.push_back({{2.0 * teeth - 1, 0}});
  for (int i = teeth - 1; i >= 0; --i) {
    loop.push_back({{2.0 * i + 1, 50}});
    loop.push_back({{2.0 * i, 50}});
    if (i > 0) {
      loop.push_back({{2.0 * i, 1}});
      loop.push_back({{2.0 * i - 1, 1}});
    }
  }
  Pslg in;
  in.add_loop(loop);
  const long double a = loop_area(loop);
  ASSERT_GT(a, 0);
  const Cdt2dResult r = cdt2d(in.points, in.segments);
  check_cdt(in, r, {.area = double(a), .euler = 1});
}

TEST(Cdt2d, SpiralPolygon) {
  // A thick spiral: inner and outer arcs of an Archimedean spiral joined at the ends.
  std::vector<std::array<double, 2>> outer, inner;
  const int m = 600;
  for (int i = 0; i <= m; ++i) {
    const double t = 6 * std::numbers::pi * i / m + 0.5;
    outer.push_back({{(t + 1.0) * std::cos(t), (t + 1.0) * std::sin(t)}});
    inner.push_back({{(t + 0.5) * std::cos(t), (t + 0.5) * std::sin(t)}});
  }
  std::vector<std::array<double, 2>> loop = outer;
  for (int i = m; i >= 0; --i) loop.push_back(inner[i]);
  Pslg in;
  in.add_loop(loop);
  const long double a = loop_area(loop);
  ASSERT_GT(a, 0);
  const Cdt2dResult r = cdt2d(in.points, in.segments);
  check_cdt(in, r, {.area = double(a), .area_rel_tol = 1e-11, .euler = 1});
}

TEST(Cdt2d, RandomStarPolygonsWithPoints) {
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 30; ++trial) {
    std::uniform_real_distribution<double> rad(0.2, 1.0);
    std::uniform_int_distribution<int> count(3, 300);
    const int k = count(rng);
    std::vector<double> angles(k);
    std::uniform_real_distribution<double> ang(0, 2 * std::numbers::pi);
    for (double& a : angles) a = ang(rng);
    std::sort(angles.begin(), angles.end());
    double gap = angles.front() + 2 * std::numbers::pi - angles.back();
    for (int i = 1; i < k; ++i) gap = std::max(gap, angles[i] - angles[i - 1]);
    if (gap > 0.9 * std::numbers::pi) continue;  // keep the origin inside: a simple polygon
    std::vector<std::array<double, 2>> loop;
    for (double a : angles) {
      const double r = rad(rng);
      loop.push_back({{r * std::cos(a), r * std::sin(a)}});
    }
    Pslg in;
    in.add_loop(loop);
    std::uniform_real_distribution<double> u(-0.15, 0.15);  // inside every star (r >= 0.2)
    for (int i = 0; i < 100; ++i) in.add_point(u(rng), u(rng));
    const long double a = loop_area(loop);
    if (a <= 0) continue;  // star not around the origin
    const Cdt2dResult r = cdt2d(in.points, in.segments);
    check_cdt(in, r, {.area = double(a), .area_rel_tol = 1e-10, .euler = 1});
  }
}

TEST(Cdt2d, RegularThousandGonIsDeterministic) {
  Pslg in;
  std::vector<std::array<double, 2>> loop;
  for (int i = 0; i < 1000; ++i) {
    const double t = 2 * std::numbers::pi * i / 1000;
    loop.push_back({{std::cos(t), std::sin(t)}});
  }
  in.add_loop(loop);
  const Cdt2dResult r1 = cdt2d(in.points, in.segments);
  const Cdt2dResult r2 = cdt2d(in.points, in.segments);
  check_cdt(in, r1, {.area = double(loop_area(loop)), .area_rel_tol = 1e-12, .euler = 1});
  EXPECT_EQ(r1.triangles, r2.triangles);
  EXPECT_EQ(r1.triangles.size(), 3u * 998);
}

TEST(Cdt2d, ExactlyCocircularLatticePoints) {
  // Integer points on x^2 + y^2 = 5525^2 (5525 = 5^2 * 13 * 17 has many representations):
  // exactly cocircular, every incircle test among them is an exact tie broken by SoS.
  const long long R = 5525;
  Pslg in;
  for (long long x = -R; x <= R; ++x) {
    const long long y2 = R * R - x * x;
    const long long y = std::llround(std::sqrt(double(y2)));
    if (y * y != y2) continue;
    in.add_point(double(x), double(y));
    if (y != 0) in.add_point(double(x), double(-y));
  }
  ASSERT_GT(in.points.size() / 2, 50u);
  Cdt2dOptions opt;
  opt.keep_convex_hull = true;
  const Cdt2dResult r1 = cdt2d(in.points, {}, {}, opt);
  const Cdt2dResult r2 = cdt2d(in.points, {}, {}, opt);
  check_cdt(in, r1, {.euler = 1, .boundary_is_constrained = false});
  EXPECT_EQ(r1.triangles, r2.triangles);
  EXPECT_EQ(r1.triangles.size() / 3, in.points.size() / 2 - 2);
}

TEST(Cdt2d, GridWithDiagonalAndCollinearConstraints) {
  // A 30x30 integer grid: all cells cocircular. Constraints run along grid lines (through many
  // vertices: split there) and along a diagonal through vertices.
  Pslg in;
  const int g = 30;
  for (int j = 0; j < g; ++j) {
    for (int i = 0; i < g; ++i) in.add_point(i, j);
  }
  auto id = [&](int i, int j) { return std::uint32_t(j * g + i); };
  auto seg = [&](std::uint32_t a, std::uint32_t b) {
    in.segments.push_back(a);
    in.segments.push_back(b);
  };
  seg(id(0, 0), id(g - 1, 0));
  seg(id(g - 1, 0), id(g - 1, g - 1));
  seg(id(g - 1, g - 1), id(0, g - 1));
  seg(id(0, g - 1), id(0, 0));
  seg(id(0, 0), id(g - 1, g - 1));  // diagonal through g-2 vertices
  seg(id(3, 1), id(20, 18));        // along the diagonal direction, off it
  seg(id(12, 1), id(27, 6));        // slope 1/3: through vertices every 3 columns
  seg(id(10, 0), id(10, 12));       // overlaps nothing, through grid vertices
  seg(id(10, 4), id(10, 8));        // overlaps the previous one
  const Cdt2dResult r = cdt2d(in.points, in.segments);
  check_cdt(in, r, {.area = double((g - 1) * (g - 1)), .area_rel_tol = 0, .euler = 1});
  EXPECT_GT(r.num_split_segments, 0u);
}

TEST(Cdt2d, SegmentsCrossingManyTriangles) {
  // Random points and long random segments that do not cross each other (all from one hub).
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(0, 1);
  Pslg in;
  in.add_loop(square(0, 0, 1, 1));
  const std::uint32_t hub = in.add_point(0.5, 0.5);
  for (int i = 0; i < 2000; ++i) in.add_point(u(rng), u(rng));
  for (std::uint32_t k = 0; k < 40; ++k) {
    const std::uint32_t v = 5 + 50 * k;
    in.segments.push_back(hub);
    in.segments.push_back(v);
  }
  const Cdt2dResult r = cdt2d(in.points, in.segments);
  check_cdt(in, r, {.area = 1, .area_rel_tol = 1e-14, .euler = 1});
}

TEST(Cdt2d, MonotoneChainThroughRandomPoints) {
  // An x-monotone polyline through every random point: thousands of non-crossing segments, each
  // cutting across the Delaunay triangulation (large, often non-simple pseudo-polygons).
  for (int trial = 0; trial < 3; ++trial) {
    std::mt19937 rng(500 + trial);
    std::uniform_real_distribution<double> u(0, 1);
    Pslg in;
    const int n = trial == 0 ? 200 : 5000;
    for (int i = 0; i < n; ++i) in.add_point(u(rng), u(rng));
    std::vector<std::uint32_t> by_x(n);
    for (int i = 0; i < n; ++i) by_x[i] = std::uint32_t(i);
    std::sort(by_x.begin(), by_x.end(), [&](std::uint32_t a, std::uint32_t b) {
      return in.points[2 * a] < in.points[2 * b];
    });
    for (int i = 0; i + 1 < n; ++i) {
      in.segments.push_back(by_x[i]);
      in.segments.push_back(by_x[i + 1]);
    }
    Cdt2dOptions opt;
    opt.keep_convex_hull = true;
    const Cdt2dResult r = cdt2d(in.points, in.segments, {}, opt);
    check_cdt(in, r,
              {.area = hull_area(in.points),
               .area_rel_tol = 1e-12,
               .euler = 1,
               .boundary_is_constrained = false});
  }
}

TEST(Cdt2d, SnakeThroughGrid) {
  // A polyline through every vertex of an integer grid, column by column: vertical runs through
  // collinear vertices and diagonal jumps, on a fully cocircular point set.
  const int g = 40;
  Pslg in;
  for (int i = 0; i < g; ++i) {
    for (int j = 0; j < g; ++j) in.add_point(i, j);
  }
  for (int i = 0; i < g; ++i) {
    in.segments.push_back(std::uint32_t(i * g));
    in.segments.push_back(std::uint32_t(i * g + g - 1));  // whole column in one segment
    if (i + 1 < g) {
      in.segments.push_back(std::uint32_t(i * g + g - 1));
      in.segments.push_back(std::uint32_t((i + 1) * g));
    }
  }
  Cdt2dOptions opt;
  opt.keep_convex_hull = true;
  const Cdt2dResult r = cdt2d(in.points, in.segments, {}, opt);
  check_cdt(in, r,
            {.area = double((g - 1) * (g - 1)),
             .area_rel_tol = 0,
             .euler = 1,
             .boundary_is_constrained = false});
  EXPECT_EQ(r.num_split_segments, std::size_t(g));
}

/// Do segments (a,b) and (c,d) cross at a point interior to both (exact)?
bool properly_cross(const double* a, const double* b, const double* c, const double* d) {
  using delmesh::geom::orient2d;
  const int s1 = delmesh::to_int(orient2d(a, b, c)), s2 = delmesh::to_int(orient2d(a, b, d));
  const int s3 = delmesh::to_int(orient2d(c, d, a)), s4 = delmesh::to_int(orient2d(c, d, b));
  return s1 * s2 < 0 && s3 * s4 < 0;
}

TEST(Cdt2d, RandomDegenerateLatticePslgs) {
  // Small integer lattices: duplicates, collinear and cocircular points everywhere. Random
  // segments are kept when they do not cross a kept one; random hole seeds.
  std::mt19937 rng(31337);
  for (int trial = 0; trial < 1500; ++trial) {
    const int side = 3 + trial % 6;
    std::uniform_int_distribution<int> coord(0, side), npts(3, 40), nseg(0, 25);
    Pslg in;
    const int n = npts(rng);
    for (int i = 0; i < n; ++i) in.add_point(coord(rng), coord(rng));
    std::uniform_int_distribution<std::uint32_t> pick(0, std::uint32_t(n - 1));
    const int m = nseg(rng);
    for (int k = 0; k < m; ++k) {
      const std::uint32_t a = pick(rng), b = pick(rng);
      bool ok = true;
      for (std::size_t s = 0; ok && 2 * s < in.segments.size(); ++s) {
        ok = !properly_cross(&in.points[2 * a], &in.points[2 * b],
                             &in.points[2 * in.segments[2 * s]],
                             &in.points[2 * in.segments[2 * s + 1]]);
      }
      if (!ok) continue;
      in.segments.push_back(a);
      in.segments.push_back(b);
    }
    std::uniform_real_distribution<double> hole(0, side);
    if (trial % 3 == 0) {
      in.holes.push_back(hole(rng));
      in.holes.push_back(hole(rng));
    }
    SCOPED_TRACE(trial);
    Cdt2dOptions opt;
    opt.keep_convex_hull = true;
    const Cdt2dResult h = cdt2d(in.points, in.segments, {}, opt);
    if (h.collinear) continue;
    check_cdt(in, h,
              {.area = hull_area(in.points),
               .area_rel_tol = 0,
               .euler = 1,
               .boundary_is_constrained = false});
    const Cdt2dResult r = cdt2d(in.points, in.segments, in.holes);
    check_cdt(in, r, {.segments_in_domain = false});
    if (::testing::Test::HasFailure()) break;
  }
}

TEST(Cdt2d, IntersectingSegmentsAreReported) {
  Pslg in;
  in.add_loop(square(0, 0, 4, 4));
  const std::uint32_t a = in.add_point(1, 1), b = in.add_point(3, 3);
  const std::uint32_t c = in.add_point(1, 3), d = in.add_point(3, 1);
  in.segments.insert(in.segments.end(), {a, b, c, d});
  try {
    cdt2d(in.points, in.segments);
    FAIL() << "expected an error";
  } catch (const Cdt2dError& e) {
    EXPECT_EQ(e.reason(), Cdt2dErrorKind::IntersectingSegments);
    EXPECT_EQ(e.segment_a(), 4u);
    EXPECT_EQ(e.segment_b(), 5u);
    EXPECT_NE(std::string(e.what()).find("segments 4 and 5"), std::string::npos) << e.what();
  }
}

TEST(Cdt2d, SegmentThroughVertexIsNotAnIntersection) {
  Pslg in;
  in.add_loop(square(0, 0, 4, 4));
  const std::uint32_t a = in.add_point(1, 1), b = in.add_point(3, 3);
  const std::uint32_t c = in.add_point(1, 3), d = in.add_point(3, 1), m = in.add_point(2, 2);
  in.segments.insert(in.segments.end(), {a, b, c, d});
  const Cdt2dResult r = cdt2d(in.points, in.segments);
  check_cdt(in, r, {.area = 16, .euler = 1});
  EXPECT_EQ(r.num_split_segments, 2u);
  (void)m;
}

TEST(Cdt2d, DuplicatePointsAreMerged) {
  Pslg in;
  in.add_point(0, 0);
  in.add_point(1, 0);
  in.add_point(1, 1);
  in.add_point(1, 0);  // duplicate of 1
  in.add_point(0, 1);
  in.add_point(0, 0);                            // duplicate of 0
  in.segments = {0, 3, 3, 2, 2, 4, 4, 5, 1, 3};  // the last is degenerate after merging
  const Cdt2dResult r = cdt2d(in.points, in.segments);
  EXPECT_EQ(r.num_duplicates, 2u);
  EXPECT_EQ(r.representative[3], 1u);
  EXPECT_EQ(r.representative[5], 0u);
  ASSERT_EQ(r.degenerate_segments.size(), 1u);
  EXPECT_EQ(r.degenerate_segments[0], 4u);
  check_cdt(in, r, {.area = 1, .euler = 1});
}

TEST(Cdt2d, CollinearInputGivesNoTriangles) {
  Pslg in;
  for (int i = 0; i < 10; ++i) in.add_point(i, 2 * i);
  in.add_point(3, 6);
  const Cdt2dResult r = cdt2d(in.points, {});
  EXPECT_TRUE(r.collinear);
  EXPECT_TRUE(r.triangles.empty());
  EXPECT_EQ(r.num_duplicates, 1u);
  EXPECT_EQ(r.representative[10], 3u);
}

TEST(Cdt2d, InvalidInputIsReported) {
  const std::vector<double> pts = {0, 0, 1, 0, 0, 1};
  const std::vector<std::uint32_t> bad = {0, 3};
  EXPECT_THROW(cdt2d(pts, bad), Cdt2dError);
  const std::vector<double> nan_pts = {0, 0, 1, 0, 0, std::nan("")};
  EXPECT_THROW(cdt2d(nan_pts, {}), Cdt2dError);
  const std::vector<double> huge = {0, 0, 1e250, 0, 0, 1};
  EXPECT_THROW(cdt2d(huge, {}), Cdt2dError);
  const std::vector<double> odd = {0, 0, 1};
  EXPECT_THROW(cdt2d(odd, {}), Cdt2dError);
}

TEST(Cdt2d, ScaledInputsGiveTheSameTriangulation) {
  // A square with a hole and interior points, scaled by powers of two (exact: the same
  // combinatorics) and by powers of ten (inexact: still valid) from 1e-20 to 1e20.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  Pslg base;
  base.add_loop(square(0, 0, 1, 1));
  base.add_loop(square(0.4, 0.4, 0.6, 0.6));
  for (int i = 0; i < 300; ++i) {
    const double x = u(rng), y = u(rng);
    if (x > 0.38 && x < 0.62 && y > 0.38 && y < 0.62) continue;
    base.add_point(x, y);
  }
  base.holes = {0.5, 0.5};
  const Cdt2dResult ref = cdt2d(base.points, base.segments, base.holes);
  check_cdt(base, ref, {.area = 0.96, .area_rel_tol = 1e-14, .euler = 0});
  for (int e = -66; e <= 66; e += 6) {
    Pslg in = base;
    for (double& v : in.points) v = std::ldexp(v, e);
    for (double& v : in.holes) v = std::ldexp(v, e);
    const Cdt2dResult r = cdt2d(in.points, in.segments, in.holes);
    EXPECT_EQ(r.triangles, ref.triangles) << "scale 2^" << e;
  }
  for (int e = -20; e <= 20; e += 5) {
    Pslg in = base;
    const double s = std::pow(10.0, e);
    for (double& v : in.points) v *= s;
    for (double& v : in.holes) v *= s;
    const Cdt2dResult r = cdt2d(in.points, in.segments, in.holes);
    check_cdt(in, r, {.area = 0.96 * s * s, .area_rel_tol = 1e-12, .euler = 0});
  }
}

TEST(Cdt2d, HundredThousandRandomPointsFast) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(0, 1);
  Pslg in;
  in.add_loop(square(0, 0, 1, 1));
  for (int i = 0; i < 100000; ++i) in.add_point(u(rng), u(rng));
  // Processor time, not wall time: the test machine is shared.
  const std::clock_t c0 = std::clock();
  const Cdt2dResult r = cdt2d(in.points, in.segments);
  const double secs = double(std::clock() - c0) / CLOCKS_PER_SEC;
  check_cdt(in, r, {.area = 1, .area_rel_tol = 1e-12, .euler = 1});
  RecordProperty("cpu_seconds", std::to_string(secs));
  std::printf("cdt2d: 100000 random points in %.3f s cpu\n", secs);
#ifdef NDEBUG
  EXPECT_LT(secs, 1.0);
#endif
}

TEST(Cdt2d, LargeRandomPolygonFast) {
  // A star polygon of 20000 vertices with 20000 interior points.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> rad(0.5, 1.0), ang(0, 2 * std::numbers::pi);
  std::vector<double> angles(20000);
  for (double& a : angles) a = ang(rng);
  std::sort(angles.begin(), angles.end());
  std::vector<std::array<double, 2>> loop;
  for (double a : angles) {
    const double r = rad(rng);
    loop.push_back({{r * std::cos(a), r * std::sin(a)}});
  }
  Pslg in;
  in.add_loop(loop);
  std::uniform_real_distribution<double> u(-0.35, 0.35);
  for (int i = 0; i < 20000; ++i) in.add_point(u(rng), u(rng));
  const std::clock_t c0 = std::clock();
  const Cdt2dResult r = cdt2d(in.points, in.segments);
  const double secs = double(std::clock() - c0) / CLOCKS_PER_SEC;
  std::printf("cdt2d: 20000-gon with 20000 points in %.3f s cpu\n", secs);
  Expect ex{.area = double(loop_area(loop)), .area_rel_tol = 1e-10, .euler = 1};
  ex.segments_in_domain = true;
  check_cdt(in, r, ex);
}

// --- Triangle's .poly files ---------------------------------------------------------------

/// Minimal reader of Triangle's .poly format (points, segments, holes; attributes and markers
/// skipped). Returns false when the file is absent or has no inline points.
bool read_poly(const std::string& path, Pslg& out) {
  std::ifstream f(path);
  if (!f) return false;
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(f, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    lines.push_back(line);
  }
  std::size_t at = 0;
  auto next = [&]() -> std::istringstream { return std::istringstream(lines.at(at++)); };
  std::size_t n, dim, nattr, nmark;
  next() >> n >> dim >> nattr >> nmark;
  if (n == 0 || dim != 2) return false;
  long first_id = 0;
  for (std::size_t i = 0; i < n; ++i) {
    auto s = next();
    long id;
    double x, y;
    s >> id >> x >> y;
    if (i == 0) first_id = id;
    out.add_point(x, y);
  }
  std::size_t m, smark;
  next() >> m >> smark;
  for (std::size_t i = 0; i < m; ++i) {
    auto s = next();
    long id, a, b;
    s >> id >> a >> b;
    out.segments.push_back(std::uint32_t(a - first_id));
    out.segments.push_back(std::uint32_t(b - first_id));
  }
  if (at < lines.size()) {
    std::size_t h;
    next() >> h;
    for (std::size_t i = 0; i < h; ++i) {
      auto s = next();
      long id;
      double x, y;
      s >> id >> x >> y;
      out.holes.push_back(x);
      out.holes.push_back(y);
    }
  }
  return true;
}

TEST(Cdt2d, TrianglePolyFiles) {
  const std::filesystem::path dir = std::filesystem::path(DELMESH_SHARED_DATA) / "triangle-2d";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no shared data at " << dir;
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".poly") continue;
    Pslg in;
    if (!read_poly(entry.path().string(), in)) continue;
    SCOPED_TRACE(entry.path().filename().string());
    ++files;
    // (box.poly lists one side of its outer box only: the exterior fill eats everything.)
    const Cdt2dResult r = cdt2d(in.points, in.segments, in.holes);
    check_cdt(in, r, {.segments_in_domain = false});
    Cdt2dOptions opt;
    opt.keep_convex_hull = true;
    const Cdt2dResult h = cdt2d(in.points, in.segments, {}, opt);
    check_cdt(in, h,
              {.area = hull_area(in.points),
               .area_rel_tol = 1e-12,
               .euler = 1,
               .boundary_is_constrained = false});
  }
  EXPECT_GT(files, 0);
}

}  // namespace
