/// bench_front: advancing-front Delaunay fill vs the Bowyer–Watson kernel on uniform points.
///
///   bench_front [N ...] [--bucket B] [--bfs] [--check]
///
/// For each N (default 100000 and 1000000) the kernel tetrahedralizes N uniform random points;
/// then the real tets are deleted and the front refills the hull from the ghost faces
/// (refill_interior). Prints both throughputs in tets/s, their ratio (goal >= 0.25), whether the
/// tets are identical, and, for several N, how the front's time grows (goal: <= 12x from 1e5
/// to 1e6).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "delmesh/delaunay/delaunay.hpp"
#include "delmesh/front/delaunay_front.hpp"
#include "delmesh/mesh/check.hpp"

namespace {

using namespace delmesh;
using Quad = std::array<VertexId, 4>;

std::vector<Quad> sorted_tets(const TetMesh& m) {
  std::vector<Quad> out;
  out.reserve(m.num_tet_slots());
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t) || m.is_ghost(t)) continue;
    Quad q{m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2), m.vertex(t, 3)};
    std::sort(q.begin(), q.end());
    out.push_back(q);
  }
  std::sort(out.begin(), out.end());
  return out;
}

double peak_rss_mb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::size_t> sizes;
  FrontOptions fopt;
  bool verify = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--bucket") && i + 1 < argc) {
      fopt.bucket_size = std::strtoul(argv[++i], nullptr, 10);
    } else if (!std::strcmp(argv[i], "--bfs")) {
      fopt.order = FrontOptions::Order::BreadthFirst;
    } else if (!std::strcmp(argv[i], "--check")) {
      verify = true;
    } else {
      sizes.push_back(std::strtoul(argv[i], nullptr, 10));
    }
  }
  if (sizes.empty()) sizes = {100000, 1000000};

  std::printf("%10s %10s %12s %12s %12s %12s %7s %6s %9s\n", "points", "tets", "kernel s",
              "kernel t/s", "front s", "front t/s", "ratio", "same", "nodes/tet");
  std::vector<double> front_times;
  for (const std::size_t n : sizes) {
    std::mt19937_64 rng(12345 + n);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> xyz(3 * n);
    for (auto& x : xyz) x = u(rng);

    auto t0 = std::chrono::steady_clock::now();
    DelaunayResult r = delaunay(xyz);
    const double kernel_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto kernel_tets = sorted_tets(r.mesh);

    t0 = std::chrono::steady_clock::now();
    const FrontStats s = refill_interior(r.mesh, r.duplicate_of, fopt);
    const double front_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const bool same = sorted_tets(r.mesh) == kernel_tets;
    const double nt = double(kernel_tets.size());
    std::printf("%10zu %10zu %12.3f %12.0f %12.3f %12.0f %7.2f %6s %9.1f\n", n, kernel_tets.size(),
                kernel_s, nt / kernel_s, front_s, double(s.tets) / front_s,
                (double(s.tets) / front_s) / (nt / kernel_s), same ? "yes" : "NO",
                double(s.nodes_visited) / double(s.tets));
    std::printf(
        "           front: octree %.3f s, fill %.3f s, %.2f points tested and %.2f "
        "insphere per tet; peak RSS %.0f MB\n",
        s.octree_seconds, s.fill_seconds, double(s.points_tested) / double(s.tets),
        double(s.insphere_calls) / double(s.tets), peak_rss_mb());
    if (verify) {
      const CheckResult c = check(r.mesh, CheckLevel::Delaunay);
      std::printf("           check: %s\n", c.ok() ? "ok" : c.message().c_str());
    }
    front_times.push_back(front_s);
  }
  for (std::size_t i = 1; i < sizes.size(); ++i)
    std::printf("front time grows %.2fx from %zu to %zu points (%.1fx more points)\n",
                front_times[i] / front_times[i - 1], sizes[i - 1], sizes[i],
                double(sizes[i]) / double(sizes[i - 1]));
  return 0;
}
