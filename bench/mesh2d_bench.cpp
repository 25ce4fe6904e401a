/// bench_mesh2d [POINTS] [REPEATS]: the 2D layer against CGAL, in the same run.
///  1. Delaunay triangulation of POINTS (default 10^6) uniform random points: delmesh
///     mesh2d::delaunay against CGAL::Delaunay_triangulation_2<Epick> (range insertion, which
///     sorts spatially); best of REPEATS (default 3), interleaved; CPU seconds.
///  2. Quality meshes of the .poly inputs of ../shared/data/triangle-2d at CGAL's criteria
///     B = 0.125 (20.7 degrees) and B = 0.25 (30 degrees), no size bound: triangles, smallest
///     angle and seconds for delmesh triangulate -q and CGAL::refine_Delaunay_mesh_2.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "delmesh/mesh2d/io.hpp"
#include "delmesh/mesh2d/quality.hpp"
#include "delmesh/mesh2d/triangulate.hpp"

#ifdef DELMESH_BENCH_CGAL
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#endif

namespace {

/// Process CPU seconds: both sides are single-threaded, and the machine may be shared, so CPU
/// time is the fair clock.
double now() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

#ifdef DELMESH_BENCH_CGAL
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;

struct CgalResult {
  std::size_t triangles = 0;
  double min_angle = 180, seconds = 0;
};

CgalResult cgal_mesh(const delmesh::mesh2d::Pslg& p, double b) {
  const double t0 = now();
  CDT cdt;
  std::vector<CDT::Vertex_handle> vh(p.num_points());
  for (std::size_t i = 0; i < p.num_points(); ++i) {
    vh[i] = cdt.insert(K::Point_2(p.points[2 * i], p.points[2 * i + 1]));
  }
  for (std::size_t s = 0; s < p.num_segments(); ++s) {
    const auto a = vh[p.segments[2 * s]], c = vh[p.segments[2 * s + 1]];
    if (a != c) cdt.insert_constraint(a, c);
  }
  std::vector<K::Point_2> seeds;
  for (std::size_t h = 0; h + 1 < p.holes.size(); h += 2) {
    seeds.emplace_back(p.holes[h], p.holes[h + 1]);
  }
  CGAL::refine_Delaunay_mesh_2(cdt, seeds.begin(), seeds.end(), Criteria(b, 0), false);
  CgalResult r;
  r.seconds = now() - t0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    ++r.triangles;
    for (int i = 0; i < 3; ++i) {
      const K::Point_2 a = f->vertex(i)->point(), c = f->vertex((i + 1) % 3)->point(),
                       d = f->vertex((i + 2) % 3)->point();
      const double ux = c.x() - a.x(), uy = c.y() - a.y(), vx = d.x() - a.x(), vy = d.y() - a.y();
      const double ang = std::atan2(std::fabs(ux * vy - uy * vx), ux * vx + uy * vy) * 180 / M_PI;
      r.min_angle = std::min(r.min_angle, ang);
    }
  }
  return r;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1000000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> pts(2 * n);
  for (double& x : pts) x = u(rng);

  std::printf("== Delaunay triangulation of %zu random points (best of %d)\n", n, repeats);
  double best_ours = 1e300, best_cgal = 1e300;
  std::size_t ours_tris = 0, cgal_tris = 0;
  for (int r = 0; r < repeats; ++r) {
    double t0 = now();
    const delmesh::mesh2d::Mesh2D m = delmesh::mesh2d::delaunay(pts);
    best_ours = std::min(best_ours, now() - t0);
    ours_tris = m.num_triangles();
#ifdef DELMESH_BENCH_CGAL
    std::vector<K::Point_2> cp;
    cp.reserve(n);
    for (std::size_t i = 0; i < n; ++i) cp.emplace_back(pts[2 * i], pts[2 * i + 1]);
    t0 = now();
    CGAL::Delaunay_triangulation_2<K> dt;
    dt.insert(cp.begin(), cp.end());
    best_cgal = std::min(best_cgal, now() - t0);
    cgal_tris = dt.number_of_faces();
#endif
  }
  std::printf("delmesh  %zu triangles  %.3f s\n", ours_tris, best_ours);
#ifdef DELMESH_BENCH_CGAL
  std::printf("CGAL     %zu triangles  %.3f s   (CGAL / delmesh = %.2f)\n", cgal_tris, best_cgal,
              best_cgal / best_ours);
#endif

  std::printf("\n== Quality meshes (no size bound)\n");
  std::printf("%-24s %6s | %9s %7s %8s | %9s %7s %8s | %6s %6s\n", "input", "angle", "delmesh",
              "min", "s", "CGAL", "min", "s", "tris", "time");
  std::vector<std::string> files;
  const std::filesystem::path dir = std::filesystem::path(DELMESH_SHARED_DATA) / "triangle-2d";
  if (std::filesystem::exists(dir)) {
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.path().extension() == ".poly" && e.path().filename() != "box.poly") {
        files.push_back(e.path().string());
      }
    }
  }
  std::sort(files.begin(), files.end());
  for (const std::string& file : files) {
    const delmesh::mesh2d::Pslg p = delmesh::mesh2d::read_pslg(file);
    for (const double b : {0.125, 0.25}) {
      const double angle = std::asin(std::sqrt(b)) * 180 / M_PI;
      delmesh::mesh2d::Options2D o;
      o.quality = true;
      o.min_angle_degrees = angle;
      double best = 1e300;
      delmesh::mesh2d::Mesh2D m;
      for (int r = 0; r < repeats; ++r) {
        const double t0 = now();
        m = delmesh::mesh2d::triangulate(p, o);
        best = std::min(best, now() - t0);
      }
      const double ours_min = delmesh::mesh2d::quality2d(m).min_angle;
      std::printf("%-24s %6.2f | %9zu %7.2f %8.4f |",
                  std::filesystem::path(file).filename().string().c_str(), angle, m.num_triangles(),
                  ours_min, best);
#ifdef DELMESH_BENCH_CGAL
      CgalResult c;
      double cbest = 1e300;
      for (int r = 0; r < repeats; ++r) {
        c = cgal_mesh(p, b);
        cbest = std::min(cbest, c.seconds);
      }
      std::printf(" %9zu %7.2f %8.4f | %6.2f %6.2f\n", c.triangles, c.min_angle, cbest,
                  static_cast<double>(m.num_triangles()) / static_cast<double>(c.triangles),
                  cbest / best);
#else
      std::printf("\n");
#endif
    }
  }
  std::printf("(tris: delmesh / CGAL triangle count; time: CGAL / delmesh seconds)\n");
  return 0;
}
