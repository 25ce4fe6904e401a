// Throughput of the 2D constrained Delaunay triangulation: uniform random points in a square,
// and a random star polygon with interior points. Usage: cdt2d_bench [num_points]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <numbers>
#include <random>
#include <vector>

#include "delmesh/surface/cdt2d.hpp"

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 100000;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> pts;
  for (std::size_t i = 0; i < n; ++i) {
    pts.push_back(u(rng));
    pts.push_back(u(rng));
  }
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const auto r = delmesh::surface::cdt2d(pts, {}, {}, {.keep_convex_hull = true});
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("random points: %zu points, %zu triangles, %.3f s wall, %.3f s cpu\n", n,
                r.triangles.size() / 3, s, cpu);
  }
  // Star polygon with n/2 boundary vertices and n/2 interior points.
  std::vector<double> poly;
  std::vector<std::uint32_t> segs;
  std::vector<double> angles(n / 2);
  for (double& a : angles) a = 2 * std::numbers::pi * u(rng);
  std::sort(angles.begin(), angles.end());
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const double r = 0.5 + 0.5 * u(rng);
    poly.push_back(r * std::cos(angles[i]));
    poly.push_back(r * std::sin(angles[i]));
    segs.push_back(std::uint32_t(i));
    segs.push_back(std::uint32_t((i + 1) % angles.size()));
  }
  for (std::size_t i = 0; i < n / 2; ++i) {
    poly.push_back(0.7 * u(rng) - 0.35);
    poly.push_back(0.7 * u(rng) - 0.35);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const auto r = delmesh::surface::cdt2d(poly, segs);
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("star polygon: %zu points, %zu segments, %zu triangles, %.3f s wall, %.3f s cpu\n",
              poly.size() / 2, segs.size() / 2, r.triangles.size() / 3, s, cpu);
  return 0;
}
