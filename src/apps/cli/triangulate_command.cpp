/// `delmesh triangulate IN.poly|IN.node [-q [ANGLE]] [-a [AREA]] [-D] [-c] [-o OUT]...`: 2D
/// quality triangulation with Triangle's switches (docs/mesh2d.md), and `--demo`, the MOS
/// transistor's cross-section refined to 30 degrees.

#include <cstdio>
#include <filesystem>
#include <string>

#include "apps/cli/commands.hpp"
#include "apps/cli/mosfet2d.hpp"
#include "apps/cli/report.hpp"
#include "delmesh/mesh2d/check.hpp"
#include "delmesh/mesh2d/io.hpp"
#include "delmesh/mesh2d/quality.hpp"
#include "delmesh/mesh2d/triangulate.hpp"

namespace delmesh::cli {

int run_triangulate(const TriangulateCommand& command) {
  Stopwatch total;
  mesh2d::Pslg pslg;
  std::string name;
  if (command.demo) {
    pslg = mosfet2d_pslg();
    name = "mosfet2d";
  } else {
    pslg = mesh2d::read_pslg(command.input);
    name = std::filesystem::path(command.input).filename().string();
  }
  mesh2d::Options2D options;
  options.quality = command.quality || command.demo;
  options.min_angle_degrees = command.min_angle;
  options.max_area = command.max_area;
  options.region_areas = command.area && command.max_area <= 0;
  options.conforming_delaunay = command.conforming;
  options.convex_hull = command.convex_hull;
  options.max_steiner = command.max_steiner;
  options.off_centers = command.off_centers;
  mesh2d::Mesh2D mesh;
  try {
    mesh = mesh2d::triangulate(pslg, options);
  } catch (const mesh2d::Input2DError& e) {
    throw Failure{kExitBadInput, e.what()};
  }
  const double seconds = total.seconds();
  bool valid = true;
  std::string first_problem;
  if (command.check) {
    mesh2d::Check2DOptions check;
    check.conforming_delaunay = command.conforming;
    const mesh2d::Check2DResult r = mesh2d::check_mesh2d(mesh, pslg, check);
    valid = r.ok;
    if (!r.problems.empty()) first_problem = r.problems.front();
  }
  for (const std::string& out : command.outputs) mesh2d::write_mesh2d(mesh, out);
  const mesh2d::Quality2D q = mesh2d::quality2d(mesh);
  if (!command.quality_svg.empty()) mesh2d::write_quality2d_svg(q, name, command.quality_svg);
  const mesh2d::Report2D& r = mesh.report;
  const std::size_t bound_misses = r.bad_small_input_angle + r.bad_steiner_limit + r.bad_precision;
  if (command.json) {
    JsonObject j;
    j.add("input", name)
        .add("vertices", static_cast<std::uint64_t>(mesh.num_points()))
        .add("triangles", static_cast<std::uint64_t>(mesh.num_triangles()))
        .add("segments", static_cast<std::uint64_t>(mesh.num_segments()))
        .add("steiner_points", static_cast<std::uint64_t>(r.steiner_points))
        .add("duplicate_vertices", static_cast<std::uint64_t>(r.duplicate_vertices))
        .add("segment_intersections", static_cast<std::uint64_t>(r.segment_intersections))
        .add("min_angle", q.min_angle)
        .add("max_angle", q.max_angle)
        .add("min_angle_bound", options.quality ? options.min_angle_degrees : 0.0)
        .add("below_bound_small_input_angle", static_cast<std::uint64_t>(r.bad_small_input_angle))
        .add("below_bound_steiner_limit", static_cast<std::uint64_t>(r.bad_steiner_limit))
        .add("below_bound_precision", static_cast<std::uint64_t>(r.bad_precision))
        .add("smallest_input_angle", r.smallest_input_angle_degrees)
        .add("seconds_cdt", r.seconds_cdt)
        .add("seconds_refine", r.seconds_refine)
        .add("seconds", seconds);
    if (command.check) j.add_bool("valid", valid);
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf("delmesh triangulate %s\n", name.c_str());
    std::printf("  vertices         %zu (%zu input, %zu Steiner, %zu on segments)\n",
                mesh.num_points(), r.input_vertices, r.steiner_points, r.steiner_on_segments);
    std::printf("  triangles        %zu\n  subsegments      %zu\n", mesh.num_triangles(),
                mesh.num_segments());
    if (r.duplicate_vertices) std::printf("  duplicates       %zu merged\n", r.duplicate_vertices);
    if (r.segment_intersections) {
      std::printf("  intersections    %zu vertices where segments cross\n",
                  r.segment_intersections);
    }
    std::printf("  angles           %.3f to %.3f degrees\n", q.min_angle, q.max_angle);
    if (options.quality) {
      std::printf("  bound            %.3f degrees: %zu triangles below it",
                  options.min_angle_degrees, bound_misses);
      if (bound_misses) {
        std::printf(" (%zu at small input angles, %zu Steiner limit, %zu precision)",
                    r.bad_small_input_angle, r.bad_steiner_limit, r.bad_precision);
      }
      std::printf("\n");
    }
    std::printf("  smallest input angle %.3f degrees\n", r.smallest_input_angle_degrees);
    std::printf("  area             %.6g to %.6g\n", q.min_area, q.max_area);
    std::printf("  angle histogram  ");
    for (std::size_t b = 0; b < q.angle_histogram.size(); ++b) {
      if (q.angle_histogram[b])
        std::printf("%zu-%zu: %zu  ", 10 * b, 10 * b + 10, q.angle_histogram[b]);
    }
    std::printf("\n  time             %.3f s (triangulation %.3f s, refinement %.3f s)\n", seconds,
                r.seconds_cdt, r.seconds_refine);
    if (command.check) {
      std::printf("  check            %s%s%s\n",
                  valid ? "valid" : "INVALID: ", valid ? "" : first_problem.c_str(), "");
    }
    for (const std::string& out : command.outputs)
      std::printf("  wrote            %s\n", out.c_str());
  }
  return valid ? kExitOk : kExitCheckFailed;
}

}  // namespace delmesh::cli
