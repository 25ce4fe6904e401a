/// check_mesh2d (check.hpp).

#include "delmesh/mesh2d/check.hpp"

#include <cmath>
#include <map>
#include <unordered_map>
#include <unordered_set>

#include "delmesh/geom/predicates.hpp"

namespace delmesh::mesh2d {

namespace {

std::uint64_t ukey(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}

void problem(Check2DResult& r, const std::string& what) {
  r.ok = false;
  if (r.problems.size() < 20) r.problems.push_back(what);
}

}  // namespace

Check2DResult check_mesh2d(const Mesh2D& mesh, const Pslg& pslg, const Check2DOptions& options) {
  Check2DResult r;
  const std::size_t nt = mesh.num_triangles();
  const std::size_t nv = mesh.num_points();
  auto P = [&](Index v) { return &mesh.points[2 * std::size_t(v)]; };
  std::unordered_set<std::uint64_t> segs;
  for (std::size_t s = 0; s < mesh.num_segments(); ++s) {
    segs.insert(ukey(mesh.segments[2 * s], mesh.segments[2 * s + 1]));
  }
  std::unordered_map<std::uint64_t, int> edge_count;
  edge_count.reserve(3 * nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const Index* v = &mesh.triangles[3 * t];
    if (v[0] >= nv || v[1] >= nv || v[2] >= nv) {
      problem(r, "triangle " + std::to_string(t) + " names a missing vertex");
      return r;
    }
    if (geom::orient2d(P(v[0]), P(v[1]), P(v[2])) != Sign::Positive) {
      ++r.inverted;
      problem(r, "triangle " + std::to_string(t) + " is not counterclockwise");
    }
    for (int i = 0; i < 3; ++i) ++edge_count[ukey(v[(i + 1) % 3], v[(i + 2) % 3])];
  }
  for (const auto& [key, count] : edge_count) {
    if (count > 2) {
      ++r.bad_adjacency;
      problem(r, "an edge is shared by more than two triangles");
    }
  }
  for (std::size_t t = 0; t < nt; ++t) {
    const Index* v = &mesh.triangles[3 * t];
    for (int i = 0; i < 3; ++i) {
      const Index a = v[(i + 1) % 3], b = v[(i + 2) % 3];
      const Index n = mesh.neighbors[3 * t + i];
      if (n == kNone) {
        if (edge_count[ukey(a, b)] != 1) {
          ++r.bad_adjacency;
          problem(r, "triangle " + std::to_string(t) + " misses a neighbour");
        }
        if (!segs.count(ukey(a, b))) {
          ++r.open_boundary;
          problem(r, "boundary edge " + std::to_string(a) + "-" + std::to_string(b) +
                         " is not a segment");
        }
        r.boundary_area += 0.5 * (P(a)[0] * P(b)[1] - P(b)[0] * P(a)[1]);
        continue;
      }
      if (n >= nt) {
        ++r.bad_adjacency;
        continue;
      }
      const Index* w = &mesh.triangles[3 * std::size_t(n)];
      int j = -1;
      for (int k = 0; k < 3; ++k) {
        if (w[(k + 1) % 3] == b && w[(k + 2) % 3] == a) j = k;
      }
      if (j < 0 || mesh.neighbors[3 * std::size_t(n) + j] != t) {
        ++r.bad_adjacency;
        problem(r, "triangles " + std::to_string(t) + " and " + std::to_string(n) +
                       " are not mutual neighbours");
        continue;
      }
      if (!options.delaunay || n < t) continue;
      if (!options.conforming_delaunay && segs.count(ukey(a, b))) continue;
      if (geom::incircle(P(v[0]), P(v[1]), P(v[2]), P(w[j])) == Sign::Positive) {
        ++r.non_delaunay;
        problem(r,
                "edge " + std::to_string(a) + "-" + std::to_string(b) + " is not locally Delaunay");
      }
    }
  }
  // Areas.
  r.region_area.assign(pslg.regions.size() + 1, 0);
  for (std::size_t t = 0; t < nt; ++t) {
    const Index* v = &mesh.triangles[3 * t];
    const double a = 0.5 * geom::orient2d_value(P(v[0]), P(v[1]), P(v[2]));
    r.area += a;
    const int reg = t < mesh.triangle_regions.size() ? mesh.triangle_regions[t] : -1;
    const std::size_t slot =
        reg >= 0 && std::size_t(reg) < pslg.regions.size() ? std::size_t(reg) : pslg.regions.size();
    r.region_area[slot] += a;
  }
  if (std::fabs(r.area - r.boundary_area) > 1e-9 * std::max(1e-300, std::fabs(r.area))) {
    problem(r, "triangle area " + std::to_string(r.area) + " differs from the boundary's " +
                   std::to_string(r.boundary_area));
  }
  // Input segments covered by chains of subsegments along them.
  std::map<std::pair<double, double>, Index> first;
  std::vector<Index> rep(pslg.num_points());
  for (std::size_t v = 0; v < pslg.num_points(); ++v) {
    const auto key = std::make_pair(pslg.points[2 * v], pslg.points[2 * v + 1]);
    const auto it = first.emplace(key, static_cast<Index>(v)).first;
    rep[v] = it->second;
  }
  std::unordered_map<Index, std::vector<Index>> sub;
  for (std::size_t s = 0; s < mesh.num_segments(); ++s) {
    sub[mesh.segments[2 * s]].push_back(mesh.segments[2 * s + 1]);
    sub[mesh.segments[2 * s + 1]].push_back(mesh.segments[2 * s]);
  }
  for (std::size_t s = 0; s < pslg.num_segments(); ++s) {
    const Index a = rep[pslg.segments[2 * s]], b = rep[pslg.segments[2 * s + 1]];
    if (a == b) continue;
    const double dx = P(b)[0] - P(a)[0], dy = P(b)[1] - P(a)[1];
    const double len2 = dx * dx + dy * dy;
    auto param = [&](Index x) {
      return ((P(x)[0] - P(a)[0]) * dx + (P(x)[1] - P(a)[1]) * dy) / len2;
    };
    auto off = [&](Index x) {
      return std::fabs((P(x)[0] - P(a)[0]) * dy - (P(x)[1] - P(a)[1]) * dx) / len2;
    };
    Index cur = a;
    double tcur = 0;
    bool covered = true;
    for (std::size_t steps = 0; cur != b && steps <= mesh.num_segments(); ++steps) {
      Index best = kNone;
      double tbest = 2;
      for (const Index x : sub[cur]) {
        const double tx = param(x);
        if (tx > tcur && tx < tbest && tx <= 1 + 1e-12 && off(x) < 1e-9) best = x, tbest = tx;
      }
      if (best == kNone) {
        covered = false;
        break;
      }
      cur = best;
      tcur = tbest;
    }
    if (!covered || cur != b) {
      ++r.uncovered_segments;
      problem(r, "input segment " + std::to_string(s) + " is not covered by subsegments");
    }
  }
  if (r.inverted || r.bad_adjacency || r.non_delaunay || r.open_boundary || r.uncovered_segments) {
    r.ok = false;
  }
  return r;
}

}  // namespace delmesh::mesh2d
