#pragma once
/// \file
/// Shared helpers of the front tests: point families, canonical tet lists, a brute-force
/// Delaunay oracle and a mesh made without the kernel (a big enclosing tet closed by ghosts).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "delmesh/geom/predicates.hpp"
#include "delmesh/mesh/tet_mesh.hpp"

namespace delmesh::test {

using Quad = std::array<VertexId, 4>;

/// Real tets as sorted vertex quadruples, sorted: equal lists mean equal triangulations.
inline std::vector<Quad> sorted_tets(const TetMesh& m) {
  std::vector<Quad> out;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t) || m.is_ghost(t)) continue;
    Quad q{m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2), m.vertex(t, 3)};
    std::sort(q.begin(), q.end());
    out.push_back(q);
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Number of tets of `a` missing from `b` plus those of `b` missing from `a`.
inline std::size_t tet_difference(const std::vector<Quad>& a, const std::vector<Quad>& b) {
  std::vector<Quad> d;
  std::set_symmetric_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(d));
  return d.size();
}

inline std::vector<double> uniform_points(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> xyz(3 * n);
  for (auto& x : xyz) x = u(rng);
  return xyz;
}

inline std::vector<double> lattice_points(int n) {
  std::vector<double> xyz;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) xyz.insert(xyz.end(), {double(i), double(j), double(k)});
  return xyz;
}

inline std::vector<double> sphere_points(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> xyz;
  for (std::size_t i = 0; i < n; ++i) {
    double p[3] = {g(rng), g(rng), g(rng)};
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    xyz.insert(xyz.end(), {p[0] / r, p[1] / r, p[2] / r});
  }
  return xyz;
}

/// Integer points exactly on the sphere x^2+y^2+z^2 = r2 (exactly cospherical), plus the
/// centre so there is an interior.
inline std::vector<double> exact_sphere_points(int r2) {
  std::vector<double> xyz;
  const int r = static_cast<int>(std::sqrt(double(r2))) + 1;
  for (int i = -r; i <= r; ++i)
    for (int j = -r; j <= r; ++j)
      for (int k = -r; k <= r; ++k)
        if (i * i + j * j + k * k == r2) xyz.insert(xyz.end(), {double(i), double(j), double(k)});
  xyz.insert(xyz.end(), {0.0, 0.0, 0.0});
  return xyz;
}

inline std::vector<double> cluster_points(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::array<double, 4>> centres(6);
  for (auto& c : centres) c = {u(rng), u(rng), u(rng), std::pow(10.0, -1 - 4 * u(rng))};
  std::vector<double> xyz;
  std::normal_distribution<double> g(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& c = centres[i % centres.size()];
    xyz.insert(xyz.end(), {c[0] + c[3] * g(rng), c[1] + c[3] * g(rng), c[2] + c[3] * g(rng)});
  }
  return xyz;
}

inline std::vector<double> duplicate_points(std::size_t n, std::size_t copies, std::uint64_t seed) {
  std::vector<double> xyz = uniform_points(n, seed);
  std::mt19937_64 rng(seed + 1);
  for (std::size_t i = 0; i < copies; ++i) {
    const std::size_t j = rng() % n;
    xyz.insert(xyz.end(), {xyz[3 * j], xyz[3 * j + 1], xyz[3 * j + 2]});
  }
  return xyz;
}

/// Points on the planes z = 0 and z = 1, on a coarse (x,y) grid with random picks, so there are
/// many coplanar and cocircular points.
inline std::vector<double> two_plane_points(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> xyz;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = double(rng() % 64) / 8, y = double(rng() % 64) / 8;
    xyz.insert(xyz.end(), {x, y, double(i % 2)});
  }
  // Drop exact duplicates so the family tests coplanarity, not duplicates.
  std::vector<std::array<double, 3>> p;
  for (std::size_t i = 0; i < xyz.size(); i += 3) p.push_back({xyz[i], xyz[i + 1], xyz[i + 2]});
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  std::shuffle(p.begin(), p.end(), rng);
  xyz.clear();
  for (const auto& q : p) xyz.insert(xyz.end(), q.begin(), q.end());
  return xyz;
}

/// Link every pair of open faces with the same vertex triple (the mesh is built tet by tet).
inline void link_open_faces(TetMesh& m) {
  std::unordered_map<std::string, FaceId> open;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t)) continue;
    for (int f = 0; f < 4; ++f) {
      if (m.adjacent(t, f) != kNone) continue;
      std::array<VertexId, 3> k{};
      for (int i = 0; i < 3; ++i) k[i] = m.vertex(t, kFaceVertex[f][i]);
      std::sort(k.begin(), k.end());
      const std::string key =
          std::to_string(k[0]) + "," + std::to_string(k[1]) + "," + std::to_string(k[2]);
      auto it = open.find(key);
      if (it == open.end()) {
        open.emplace(key, 4 * t + f);
      } else {
        m.link(t, f, it->second >> 2, static_cast<int>(it->second & 3));
        open.erase(it);
      }
    }
  }
}

/// A mesh whose vertices are four far corners (ids 0..3, a positively oriented tet) followed by
/// `xyz`; the big tet's faces are closed by four ghost tets and no real tet exists yet. The
/// returned front (face 3 of each ghost) encloses every point: fill it with advance_front.
inline TetMesh big_tet_shell(const std::vector<double>& xyz, std::vector<FaceId>& front) {
  TetMesh m;
  const double s = 100;
  const double corners[4][3] = {{-s, -s, -s}, {s, -s, -s}, {0, s, -s}, {0, 0, s}};
  for (const auto& c : corners) m.add_vertex(c);
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) m.add_vertex(&xyz[i]);
  front.clear();
  for (int f = 0; f < 4; ++f) {
    const auto& fv = kFaceVertex[f];
    // The big tet's face f seen from outside is (x,y,z); the ghost (x,y,z,kGhost) sees it
    // reversed as its face 3, pointing into the big tet.
    const TetId g = m.new_tet(static_cast<VertexId>(fv[0]), static_cast<VertexId>(fv[1]),
                              static_cast<VertexId>(fv[2]), kGhost);
    front.push_back(4 * g + 3);
  }
  link_open_faces(m);  // ghost-ghost adjacency; faces 3 stay open
  return m;
}

/// Brute-force Delaunay oracle: no vertex strictly inside the (SoS) sphere of any real tet.
/// Returns the number of violations. O(tets x vertices).
inline std::size_t brute_force_violations(const TetMesh& m, const std::vector<VertexId>& pts) {
  std::size_t bad = 0;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t) || m.is_ghost(t)) continue;
    const VertexId a = m.vertex(t, 0), b = m.vertex(t, 1), c = m.vertex(t, 2), d = m.vertex(t, 3);
    for (const VertexId q : pts) {
      if (q == a || q == b || q == c || q == d) continue;
      if (geom::insphere_sos(m.point(a), m.point(b), m.point(c), m.point(d), m.point(q), a, b, c, d,
                             q) == Sign::Positive)
        ++bad;
    }
  }
  return bad;
}

/// A random connected set of real tets grown from a random seed tet by adding random
/// neighbours: ragged, non-convex, often with tunnels and enclosed pockets.
inline std::vector<TetId> random_region(const TetMesh& m, std::size_t size, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<TetId> real;
  for (TetId t = 0; t < m.num_tet_slots(); ++t)
    if (!m.is_deleted(t) && !m.is_ghost(t)) real.push_back(t);
  std::vector<char> in(m.num_tet_slots(), 0);
  std::vector<TetId> region{real[rng() % real.size()]}, frontier;
  in[region[0]] = 1;
  auto grow = [&](TetId t) {
    for (int f = 0; f < 4; ++f) {
      const FaceId A = m.adjacent(t, f);
      if (A == kNone) continue;
      const TetId n = A >> 2;
      if (!in[n] && !m.is_ghost(n)) frontier.push_back(n);
    }
  };
  grow(region[0]);
  while (region.size() < size && !frontier.empty()) {
    const std::size_t i = rng() % frontier.size();
    const TetId t = frontier[i];
    frontier[i] = frontier.back();
    frontier.pop_back();
    if (in[t]) continue;
    in[t] = 1;
    region.push_back(t);
    grow(t);
  }
  return region;
}

}  // namespace delmesh::test
