// check_plc throughput: closed tori of n triangles (no defects, so every candidate pair is
// tested and none is reported), then optional files: plc_check_bench [FILE...].

#include <chrono>
#include <cmath>
#include <cstdio>

#include "delmesh/io/read_plc.hpp"
#include "delmesh/surface/plc_check.hpp"

namespace {

delmesh::Plc torus(int n, int m) {
  delmesh::Plc plc;
  const double kPi = 3.14159265358979323846;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * kPi * i / n, v = 2 * kPi * j / m;
      plc.add_point((3 + std::cos(v)) * std::cos(u), (3 + std::cos(v)) * std::sin(u), std::sin(v));
    }
  auto id = [&](int i, int j) {
    return static_cast<std::uint32_t>(((i + n) % n) * m + (j + m) % m);
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      plc.add_triangle(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      plc.add_triangle(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return plc;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::printf("%12s %12s %10s %12s\n", "triangles", "pair tests", "seconds", "tri/s");
  for (int k : {100, 316, 1000}) {
    delmesh::Plc plc = torus(4 * k, k / 2 + 1);
    auto t0 = std::chrono::steady_clock::now();
    delmesh::PlcCheckReport r = delmesh::check_plc(plc);
    const double s = seconds_since(t0);
    std::printf("%12zu %12zu %10.3f %12.3g%s\n", plc.num_facets(), r.num_pairs_tested, s,
                static_cast<double>(plc.num_facets()) / s,
                r.problems.empty() ? "" : "  (problems!)");
  }
  for (int a = 1; a < argc; ++a) {
    try {
      auto t0 = std::chrono::steady_clock::now();
      delmesh::Plc plc = delmesh::io::read_plc(argv[a]);
      const double read_s = seconds_since(t0);
      t0 = std::chrono::steady_clock::now();
      delmesh::PlcCheckReport r = delmesh::check_plc(plc);
      std::printf("%s: %zu points, %zu facets, read %.3f s, check %.3f s\n%s", argv[a],
                  plc.num_points(), plc.num_facets(), read_s, seconds_since(t0),
                  r.summary().c_str());
    } catch (const std::exception& e) {
      std::printf("%s\n", e.what());
    }
  }
  return 0;
}
