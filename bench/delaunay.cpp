/// \file
/// Throughput and memory of delmesh::delaunay, against CGAL's Delaunay_triangulation_3 with
/// Exact_predicates_inexact_constructions_kernel on the same points when CGAL is available.
///
/// Usage: bench_delaunay [max_n=1000000] [reps=3] [--no-cgal] [--uniform|--clustered]
///
/// Every (distribution, n, library) case runs in its own child process, so that getrusage's
/// peak RSS belongs to that case alone; the peak is reported per tet after subtracting the
/// resident size before the call (which holds the input points). Times are the best of `reps`
/// runs, as wall clock and as process CPU time (the CPU time is steadier on a shared machine).

#include "delmesh/delaunay/delaunay.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#if __has_include(<CGAL/Delaunay_triangulation_3.h>) && defined(DELMESH_BENCH_CGAL)
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#define HAVE_CGAL 1
#else
#define HAVE_CGAL 0
#endif

namespace {

enum class Dist { Uniform, Clustered };

std::vector<double> make_points(Dist dist, std::size_t n) {
  std::mt19937_64 rng(20180101 + n);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> xyz(3 * n);
  if (dist == Dist::Uniform) {
    for (double& v : xyz) v = u(rng);
  } else {
    // 32 Gaussian clusters (σ = 0.01) at uniform random centres.
    std::vector<double> centre(3 * 32);
    for (double& v : centre) v = u(rng);
    std::normal_distribution<double> g(0.0, 0.01);
    std::uniform_int_distribution<int> pick(0, 31);
    for (std::size_t i = 0; i < n; ++i) {
      const int c = pick(rng);
      for (int k = 0; k < 3; ++k) xyz[3 * i + k] = centre[3 * c + k] + g(rng);
    }
  }
  return xyz;
}

double cpu_now() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}
double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
/// Resident set size now, bytes.
double rss_now() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return double(resident) * double(sysconf(_SC_PAGESIZE));
}
double peak_rss() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) * 1024.0;
}

struct Measure {
  double wall = 1e300, cpu = 1e300;
  double tets = 0;         ///< finite (real) tets
  double accounted = 0;    ///< bytes by capacity accounting (delmesh only)
  double rss_delta = 0;    ///< peak RSS minus RSS before the first run, bytes
  double sort_cpu = 0;     ///< delmesh only
  double exact_calls = 0;  ///< delmesh only
  int ok = 0;
};

Measure run_delmesh(const std::vector<double>& xyz, int reps) {
  Measure m;
  const double rss0 = rss_now();
  for (int r = 0; r < reps; ++r) {
    const double w0 = wall_now(), c0 = cpu_now();
    delmesh::DelaunayResult res = delmesh::delaunay(xyz);
    const double c1 = cpu_now(), w1 = wall_now();
    m.wall = std::min(m.wall, w1 - w0);
    m.cpu = std::min(m.cpu, c1 - c0);
    m.tets = double(res.stats.num_real_tets);
    m.accounted = double(res.stats.peak_bytes);
    m.sort_cpu = res.stats.sort_seconds;
    m.exact_calls = double(res.stats.exact_insphere_calls + res.stats.exact_orient_calls);
  }
  m.rss_delta = peak_rss() - rss0;
  m.ok = 1;
  return m;
}

#if HAVE_CGAL
Measure run_cgal(const std::vector<double>& xyz, int reps) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using DT = CGAL::Delaunay_triangulation_3<K>;
  Measure m;
  const std::size_t n = xyz.size() / 3;
  std::vector<K::Point_3> pts;
  pts.reserve(n);
  for (std::size_t i = 0; i < n; ++i) pts.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  const double rss0 = rss_now();
  for (int r = 0; r < reps; ++r) {
    const double w0 = wall_now(), c0 = cpu_now();
    {
      DT dt;
      dt.insert(pts.begin(), pts.end());
      m.tets = double(dt.number_of_finite_cells());
      const double c1 = cpu_now(), w1 = wall_now();
      m.wall = std::min(m.wall, w1 - w0);
      m.cpu = std::min(m.cpu, c1 - c0);
    }
  }
  m.rss_delta = peak_rss() - rss0;
  m.ok = 1;
  return m;
}
#endif

/// Run `fn` in a child process and read its Measure back through a pipe.
template <class Fn>
Measure in_child(Fn fn) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    const Measure m = fn();
    const ssize_t w = write(fd[1], &m, sizeof m);
    close(fd[1]);
    _exit(w == ssize_t(sizeof m) ? 0 : 1);
  }
  close(fd[1]);
  Measure m;
  const ssize_t r = read(fd[0], &m, sizeof m);
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (r != ssize_t(sizeof m)) m = Measure{};
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t max_n = 1000000;
  int reps = 3;
  bool cgal = HAVE_CGAL;
  bool uniform = true, clustered = true;
  int positional = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--no-cgal") {
      cgal = false;
    } else if (a == "--uniform") {
      clustered = false;
    } else if (a == "--clustered") {
      uniform = false;
    } else if (positional == 0) {
      max_n = static_cast<std::size_t>(std::atof(argv[i]));
      ++positional;
    } else {
      reps = std::max(1, std::atoi(argv[i]));
      ++positional;
    }
  }
  std::printf("delmesh::delaunay vs %s; best of %d; times in seconds (wall / cpu)\n",
              cgal ? "CGAL Delaunay_triangulation_3<Epick> (range insert)" : "nothing (no CGAL)",
              reps);
  std::printf("%-9s %9s | %14s %9s %9s %8s %8s | %14s %9s %8s | %6s\n", "dist", "n",
              "delmesh w/cpu", "Mpts/s", "Mtets/s", "B/tet", "RSS/tet", "CGAL w/cpu", "Mpts/s",
              "RSS/tet", "ratio");
  for (int d = 0; d < 2; ++d) {
    const Dist dist = d == 0 ? Dist::Uniform : Dist::Clustered;
    if ((dist == Dist::Uniform && !uniform) || (dist == Dist::Clustered && !clustered)) continue;
    for (std::size_t n = 10000; n <= max_n; n *= 10) {
      const Measure dm = in_child([&] { return run_delmesh(make_points(dist, n), reps); });
      Measure cm;
#if HAVE_CGAL
      if (cgal) cm = in_child([&] { return run_cgal(make_points(dist, n), reps); });
#endif
      std::printf("%-9s %9zu | %6.3f/%6.3f %9.2f %9.2f %8.1f %8.1f |",
                  d == 0 ? "uniform" : "clustered", n, dm.wall, dm.cpu, double(n) / dm.cpu * 1e-6,
                  dm.tets / dm.cpu * 1e-6, dm.accounted / dm.tets, dm.rss_delta / dm.tets);
      if (cm.ok) {
        std::printf(" %6.3f/%6.3f %9.2f %8.1f | %5.2fx\n", cm.wall, cm.cpu,
                    double(n) / cm.cpu * 1e-6, cm.rss_delta / cm.tets, cm.cpu / dm.cpu);
      } else {
        std::printf(" %14s %9s %8s | %6s\n", "-", "-", "-", "-");
      }
      std::fflush(stdout);
    }
  }
  std::printf(
      "ratio = CGAL cpu time / delmesh cpu time (> 1: delmesh faster). B/tet: capacities\n"
      "of mesh + kernel buffers at the peak per real tet; RSS/tet: peak RSS growth per tet.\n");
  return 0;
}
