/// Throughput of quality_report() and of the per-tet measures on a jittered Kuhn grid.
/// Usage: quality_bench [cubes per side = 56 (about 1.05M tets)] [repetitions = 5]

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>

#include "delmesh/geom/constructions.hpp"
#include "delmesh/geom/measures.hpp"
#include "delmesh/mesh/quality.hpp"

namespace {

delmesh::TetMesh jittered_kuhn_grid(int n, std::uint64_t seed) {
  using namespace delmesh;
  TetMesh m;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const double p[3] = {i + jitter(rng), j + jitter(rng), k + jitter(rng)};
        m.add_vertex(p);
      }
  const VertexId s[3] = {1, VertexId(n + 1), VertexId((n + 1) * (n + 1))};
  const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& o : orders) {
          VertexId v[4];
          v[0] = VertexId(i) * s[0] + VertexId(j) * s[1] + VertexId(k) * s[2];
          for (int q = 0; q < 3; ++q) v[q + 1] = v[q] + s[o[q]];
          if (geom::tet_signed_volume(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3])) <
              0)
            std::swap(v[2], v[3]);
          m.new_tet(v[0], v[1], v[2], v[3]);
        }
  m.tet_region.assign(m.num_tet_slots(), 0);
  for (std::size_t t = 0; t < m.num_tet_slots(); ++t) m.tet_region[t] = std::int32_t(t % 3);
  return m;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 56;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 5;
  const auto mesh = jittered_kuhn_grid(n, 1);
  const std::size_t tets = mesh.num_tet_slots();
  std::printf("mesh: %zu vertices, %zu tets (3 regions)\n", mesh.num_vertices(), tets);

  // Wall time and process CPU time (the latter is what matters on a loaded machine).
  double best = 1e300, best_cpu = 1e300;
  delmesh::QualityReport r;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    r = delmesh::quality_report(mesh);
    best_cpu = std::min(best_cpu, double(std::clock() - c0) / CLOCKS_PER_SEC);
    best = std::min(best, seconds_since(t0));
  }
  std::printf(
      "quality_report: best of %d: wall %.3f s, cpu %.3f s  (%.1f M tets/s, %.0f ns/tet "
      "cpu)\n",
      reps, best, best_cpu, tets / best_cpu * 1e-6, best_cpu / tets * 1e9);

  // The individual constructions, for comparison.
  double sink = 0;
  auto t0 = std::chrono::steady_clock::now();
  for (std::size_t t = 0; t < tets; ++t) {
    const auto* v = &mesh.tet_vertices[4 * t];
    sink += delmesh::geom::tet_circumcenter(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]),
                                            mesh.point(v[3]))[0];
  }
  const double tc = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  for (std::size_t t = 0; t < tets; ++t) {
    const auto* v = &mesh.tet_vertices[4 * t];
    sink += delmesh::geom::tet_min_dihedral(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]),
                                            mesh.point(v[3]));
  }
  const double td = seconds_since(t0);
  std::printf("tet_circumcenter: %.0f ns/tet   tet_min_dihedral: %.0f ns/tet   (checksum %g)\n",
              tc / tets * 1e9, td / tets * 1e9, sink);

  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("peak RSS: %.1f MB\n\n", ru.ru_maxrss / 1024.0);
  std::fputs(delmesh::format_quality_report(r).c_str(), stdout);
  return 0;
}
