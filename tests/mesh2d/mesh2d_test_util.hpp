#pragma once
/// Helpers of the 2D tests: the checker with gtest messages, the quality conditions every
/// refined mesh must meet, and an independent area oracle (shoelace over the input's loops).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "delmesh/mesh2d/check.hpp"
#include "delmesh/mesh2d/quality.hpp"
#include "delmesh/mesh2d/triangulate.hpp"

namespace delmesh::mesh2d::testing {

inline Check2DResult expect_valid(const Mesh2D& mesh, const Pslg& pslg, const std::string& what,
                                  bool conforming = false) {
  Check2DOptions o;
  o.conforming_delaunay = conforming;
  const Check2DResult r = check_mesh2d(mesh, pslg, o);
  EXPECT_TRUE(r.ok) << what << ": " << (r.problems.empty() ? "" : r.problems.front());
  return r;
}

/// Every triangle below the bound is one the report accounts for.
inline void expect_bound_accounted(const Mesh2D& mesh, double bound, const std::string& what) {
  const Quality2D q = quality2d(mesh);
  const std::size_t below = q.below(bound - 1e-9);
  const Report2D& r = mesh.report;
  EXPECT_EQ(below, r.bad_small_input_angle + r.bad_steiner_limit + r.bad_precision) << what;
}

/// Area enclosed by the input's segments under the even-odd rule, when the segments form
/// closed simple loops (every vertex of degree 0 or 2); NaN otherwise. Independent of the
/// triangulation: loops are traced from the input, nesting by point-in-polygon on the input.
inline double even_odd_area(const Pslg& p) {
  const std::size_t n = p.num_points();
  if (p.num_segments() == 0) return NAN;
  std::vector<std::vector<Index>> nb(n);
  for (std::size_t s = 0; s < p.num_segments(); ++s) {
    nb[p.segments[2 * s]].push_back(p.segments[2 * s + 1]);
    nb[p.segments[2 * s + 1]].push_back(p.segments[2 * s]);
  }
  for (const auto& v : nb) {
    if (!v.empty() && v.size() != 2) return NAN;
  }
  std::vector<char> seen(n, 0);
  std::vector<std::vector<Index>> loops;
  for (std::size_t v = 0; v < n; ++v) {
    if (seen[v] || nb[v].empty()) continue;
    std::vector<Index> loop;
    Index prev = kNone, cur = static_cast<Index>(v);
    while (!seen[cur]) {
      seen[cur] = 1;
      loop.push_back(cur);
      const Index next = nb[cur][0] != prev ? nb[cur][0] : nb[cur][1];
      prev = cur;
      cur = next;
    }
    loops.push_back(loop);
  }
  auto X = [&](Index v) { return p.points[2 * v]; };
  auto Y = [&](Index v) { return p.points[2 * v + 1]; };
  auto inside = [&](const std::vector<Index>& loop, double x, double y) {
    bool in = false;
    for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
      const double xi = X(loop[i]), yi = Y(loop[i]), xj = X(loop[j]), yj = Y(loop[j]);
      if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
    }
    return in;
  };
  double total = 0;
  for (std::size_t a = 0; a < loops.size(); ++a) {
    double area = 0;
    const auto& L = loops[a];
    for (std::size_t i = 0; i < L.size(); ++i) {
      const Index u = L[i], w = L[(i + 1) % L.size()];
      area += X(u) * Y(w) - X(w) * Y(u);
    }
    area = std::fabs(area) / 2;
    // Depth: loops containing a point just inside this one's first edge... use its centroid of
    // the first vertex nudged: a vertex of loop a tested against the others (loops are disjoint).
    int depth = 0;
    for (std::size_t b = 0; b < loops.size(); ++b) {
      if (b != a && inside(loops[b], X(L[0]), Y(L[0]))) ++depth;
    }
    total += depth % 2 == 0 ? area : -area;
  }
  return total;
}

}  // namespace delmesh::mesh2d::testing
