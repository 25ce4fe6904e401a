/// \file
/// bench_predicates: nanoseconds per call of each predicate on random input (the filtered path),
/// on exactly degenerate input (the exact stage), and of the plain-double determinant evaluated
/// with the same formula on the same input; prints the ratio filtered / plain.
///
/// Usage: bench_predicates [points (default 1<<20)] [repetitions (default 5)]
/// The calls walk consecutive points of a large array (p[i], p[i+1], ...), so the loads stream
/// from memory like a kernel's would; results are summed into a volatile to defeat dead-code
/// elimination. Each figure is the best of the repetitions.

#include "delmesh/geom/predicates.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <vector>

namespace {

using delmesh::Sign;
using delmesh::to_int;
namespace g = delmesh::geom;
using Point = std::array<double, 3>;

volatile long g_sink = 0;

/// CPU time of the calling thread in nanoseconds: on a shared machine, wall time would count the
/// time slices given to other processes.
double thread_ns() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
}

/// Time of one pass of `f` over all consecutive tuples of `pts`, in ns per call. Not vectorized:
/// GCC would otherwise evaluate the inline plain determinants eight calls at a time in AVX-512,
/// which no caller that branches on each sign (every mesh algorithm) can do.
#if defined(__GNUC__) && !defined(__clang__)
#define DM_NO_VECTORIZE __attribute__((optimize("no-tree-vectorize")))
#else
#define DM_NO_VECTORIZE
#endif
template <class F>
DM_NO_VECTORIZE double one_pass(const std::vector<Point>& pts, F f) {
  const std::size_t n = pts.size() - 5;
  long acc = 0;
  const double t0 = thread_ns();
  for (std::size_t i = 0; i < n; ++i) acc += f(pts.data() + i);
  const double t1 = thread_ns();
  g_sink = g_sink + acc;
  return (t1 - t0) / static_cast<double>(n);
}

/// Best of `reps` passes of each function, the passes interleaved so that all of them see the
/// same machine load.
template <class... F>
std::array<double, sizeof...(F)> best_of(const std::vector<Point>& pts, int reps, F... f) {
  std::array<double, sizeof...(F)> best;
  best.fill(1e30);
  for (int r = 0; r < reps; ++r) {
    std::size_t k = 0;
    ((best[k] = std::min(best[k], one_pass(pts, f)), ++k), ...);
  }
  return best;
}

/// The plain determinants again, inline here, so the baseline pays no call either.
inline double orient3d_inline(const double* a, const double* b, const double* c, const double* d) {
  const double px = b[0] - a[0], py = b[1] - a[1], pz = b[2] - a[2];
  const double qx = c[0] - a[0], qy = c[1] - a[1], qz = c[2] - a[2];
  const double rx = d[0] - a[0], ry = d[1] - a[1], rz = d[2] - a[2];
  return (px * (qy * rz - qz * ry) - py * (qx * rz - qz * rx)) + pz * (qx * ry - qy * rx);
}
inline double insphere_inline(const double* a, const double* b, const double* c, const double* d,
                              const double* e) {
  const double px = a[0] - e[0], py = a[1] - e[1], pz = a[2] - e[2];
  const double qx = b[0] - e[0], qy = b[1] - e[1], qz = b[2] - e[2];
  const double rx = c[0] - e[0], ry = c[1] - e[1], rz = c[2] - e[2];
  const double sx = d[0] - e[0], sy = d[1] - e[1], sz = d[2] - e[2];
  const double mpq = px * qy - py * qx, mpr = px * ry - py * rx, mps = px * sy - py * sx;
  const double mqr = qx * ry - qy * rx, mqs = qx * sy - qy * sx, mrs = rx * sy - ry * sx;
  const double dqrs = (qz * mrs - rz * mqs) + sz * mqr;
  const double dprs = (pz * mrs - rz * mps) + sz * mpr;
  const double dpqs = (pz * mqs - qz * mps) + sz * mpq;
  const double dpqr = (pz * mqr - qz * mpr) + rz * mpq;
  const double lp = (px * px + py * py) + pz * pz;
  const double lq = (qx * qx + qy * qy) + qz * qz;
  const double lr = (rx * rx + ry * ry) + rz * rz;
  const double ls = (sx * sx + sy * sy) + sz * sz;
  return (lp * dqrs - lq * dprs) + (lr * dpqs - ls * dpqr);
}

std::vector<Point> random_points(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Point> p(n + 5);
  for (auto& q : p) q = {u(rng), u(rng), u(rng)};
  return p;
}

/// Consecutive 3/4/5-tuples of these are exactly collinear, coplanar, cocircular or cospherical:
/// lattice points on x^2 + y^2 + z^2 = 2025 (in 3D) or x^2 + y^2 = 5525 (in 2D) and on the
/// plane z = 7 for orient3d, the line y = 3 for orient2d, translated by 2^20.
std::vector<Point> degenerate_points(std::size_t n, int kind, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Point> lattice;
  if (kind == 2) {
    for (int x = -75; x <= 75; ++x)
      for (int y = -75; y <= 75; ++y)
        if (x * x + y * y == 5525) lattice.push_back({double(x), double(y), 0.0});
  } else if (kind == 3) {
    for (int x = -45; x <= 45; ++x)
      for (int y = -45; y <= 45; ++y)
        for (int z = -45; z <= 45; ++z)
          if (x * x + y * y + z * z == 2025) lattice.push_back({double(x), double(y), double(z)});
  }
  std::uniform_int_distribution<int> small(-1000, 1000);
  std::vector<Point> p(n + 5);
  const double t = 0x1p20;
  for (auto& q : p) {
    if (kind == 0) {
      q = {t + small(rng), t + 3, 0};  // collinear (orient2d)
    } else if (kind == 1) {
      q = {t + small(rng), t + small(rng), 7};  // coplanar (orient3d)
    } else {
      const Point& l = lattice[rng() % lattice.size()];
      q = {t + l[0], t + l[1], kind == 3 ? t + l[2] : 0.0};
    }
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : (1u << 20);
  const int reps = argc > 2 ? std::atoi(argv[2]) : 5;
  const auto rnd = random_points(n, 1);
  const std::size_t nd = std::max<std::size_t>(n / 16, 1024);
  const auto deg2 = degenerate_points(nd, 0, 2), deg3 = degenerate_points(nd, 1, 3);
  const auto degc = degenerate_points(nd, 2, 4), degs = degenerate_points(nd, 3, 5);

  auto pos = [](double v) { return static_cast<long>(v > 0) - static_cast<long>(v < 0); };
#define DM_P(i) p[i].data()
  // Per predicate: plain (library, out of line), filtered, exact stage on random input; then
  // filtered and SoS on degenerate input.
  const auto o2 = best_of(
      rnd, reps, [&](const Point* p) { return pos(g::orient2d_value(DM_P(0), DM_P(1), DM_P(2))); },
      [](const Point* p) { return to_int(g::orient2d(DM_P(0), DM_P(1), DM_P(2))); },
      [](const Point* p) { return to_int(g::detail::orient2d_exact(DM_P(0), DM_P(1), DM_P(2))); });
  const auto o2d = best_of(
      deg2, reps, [](const Point* p) { return to_int(g::orient2d(DM_P(0), DM_P(1), DM_P(2))); },
      [](const Point* p) { return to_int(g::orient2d_sos(DM_P(0), DM_P(1), DM_P(2), 0, 1, 2)); });
  const auto o3 = best_of(
      rnd, reps,
      [&](const Point* p) { return pos(g::orient3d_value(DM_P(0), DM_P(1), DM_P(2), DM_P(3))); },
      [](const Point* p) { return to_int(g::orient3d(DM_P(0), DM_P(1), DM_P(2), DM_P(3))); },
      [](const Point* p) {
        return to_int(g::detail::orient3d_exact(DM_P(0), DM_P(1), DM_P(2), DM_P(3)));
      },
      [&](const Point* p) { return pos(orient3d_inline(DM_P(0), DM_P(1), DM_P(2), DM_P(3))); });
  const auto o3d = best_of(
      deg3, reps,
      [](const Point* p) { return to_int(g::orient3d(DM_P(0), DM_P(1), DM_P(2), DM_P(3))); },
      [](const Point* p) {
        return to_int(g::orient3d_sos(DM_P(0), DM_P(1), DM_P(2), DM_P(3), 0, 1, 2, 3));
      });
  const auto ic = best_of(
      rnd, reps,
      [&](const Point* p) { return pos(g::incircle_value(DM_P(0), DM_P(1), DM_P(2), DM_P(3))); },
      [](const Point* p) { return to_int(g::incircle(DM_P(0), DM_P(1), DM_P(2), DM_P(3))); },
      [](const Point* p) {
        return to_int(g::detail::incircle_exact(DM_P(0), DM_P(1), DM_P(2), DM_P(3)));
      });
  const auto icd = best_of(
      degc, reps,
      [](const Point* p) { return to_int(g::incircle(DM_P(0), DM_P(1), DM_P(2), DM_P(3))); },
      [](const Point* p) {
        return to_int(g::incircle_sos(DM_P(0), DM_P(1), DM_P(2), DM_P(3), 0, 1, 2, 3));
      });
  const auto is = best_of(
      rnd, reps,
      [&](const Point* p) {
        return pos(g::insphere_value(DM_P(0), DM_P(1), DM_P(2), DM_P(3), DM_P(4)));
      },
      [](const Point* p) {
        return to_int(g::insphere(DM_P(0), DM_P(1), DM_P(2), DM_P(3), DM_P(4)));
      },
      [](const Point* p) {
        return to_int(g::detail::insphere_exact(DM_P(0), DM_P(1), DM_P(2), DM_P(3), DM_P(4)));
      },
      [&](const Point* p) {
        return pos(insphere_inline(DM_P(0), DM_P(1), DM_P(2), DM_P(3), DM_P(4)));
      });
  const auto isd = best_of(
      degs, reps,
      [](const Point* p) {
        return to_int(g::insphere(DM_P(0), DM_P(1), DM_P(2), DM_P(3), DM_P(4)));
      },
      [](const Point* p) {
        return to_int(g::insphere_sos(DM_P(0), DM_P(1), DM_P(2), DM_P(3), DM_P(4), 0, 1, 2, 3, 4));
      });
#undef DM_P

  std::printf(
      "bench_predicates: %zu random points, %zu degenerate, best of %d, ns/call "
      "(thread CPU time)\n",
      n, nd, reps);
  std::printf("%-9s %7s %8s %6s %8s %6s %11s %11s %9s\n", "predicate", "plain", "filtered", "ratio",
              "inline", "ratio", "exact(rnd)", "degenerate", "sos(deg)");
  auto row = [](const char* name, double plain, double filt, double exact, double inl, double deg,
                double sos) {
    std::printf("%-9s %7.2f %8.2f %6.2f ", name, plain, filt, filt / plain);
    if (inl > 0)
      std::printf("%8.2f %6.2f ", inl, filt / inl);
    else
      std::printf("%8s %6s ", "-", "-");
    std::printf("%11.1f %11.1f %9.1f\n", exact, deg, sos);
  };
  row("orient2d", o2[0], o2[1], o2[2], 0, o2d[0], o2d[1]);
  row("orient3d", o3[0], o3[1], o3[2], o3[3], o3d[0], o3d[1]);
  row("incircle", ic[0], ic[1], ic[2], 0, icd[0], icd[1]);
  row("insphere", is[0], is[1], is[2], is[3], isd[0], isd[1]);
  std::printf(
      "plain: the library's *_value (one call each); inline: the same formula inlined "
      "here;\nexact(rnd): the exact stage alone on random input (inexact differences); "
      "degenerate: the\npredicate on exactly degenerate lattice input (filter fails, "
      "exact stage on exact differences).\n");
  return 0;
}
