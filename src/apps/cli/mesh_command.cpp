/// `delmesh mesh IN... [-o OUT]... [--fill insert|front] [--feature-angle DEG] [--extra NODE]
/// [-q [R] | --radius-edge R] [--max-volume V] [--min-dihedral DEG] [--improve-time S]
/// [--no-improve | --delaunay] [--json] [--check] [--quiet] [--no-check-input]`: generate()
/// (pipeline/generate.hpp) on boundary descriptions read with io::read_plc.

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "apps/cli/commands.hpp"
#include "apps/cli/mesh_report.hpp"
#include "delmesh/io/read_plc.hpp"
#include "delmesh/io/read_sizes.hpp"
#include "delmesh/surface/split_nonplanar.hpp"

namespace delmesh::cli {

namespace {

std::string join(const std::vector<std::string>& items, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) s += sep;
    s += items[i];
  }
  return s;
}

}  // namespace

int run_mesh(const MeshCommand& command) {
  // Refuse an unknown output extension before doing any work.
  for (const std::string& out : command.outputs) require_mesh_format(out);
  StageLog log(command.quiet);
  MeshRun run;

  // Read and append. With several inputs each file's facet markers are shifted to follow the
  // previous files' markers, so that every file's surfaces stay distinguishable (three STL
  // files, each with marker 1, become markers 1, 2, 3).
  log.stage("read");
  Stopwatch read_watch;
  Plc plc;
  std::vector<InputRange> ranges;
  int max_marker = 0;
  std::size_t nonplanar_split = 0;
  for (std::size_t i = 0; i < command.inputs.size(); ++i) {
    Plc part = io::read_plc(command.inputs[i]);
    const io::PlcFormat format = io::plc_format_for(command.inputs[i]);
    if (!command.strict_planar && format != io::PlcFormat::Poly && format != io::PlcFormat::Smesh) {
      const std::size_t split = split_nonplanar_polygons(part).polygons_split;
      if (split > 0) {
        std::fprintf(stderr,
                     "delmesh: warning: %s: %zu non-planar polygon%s split into triangles "
                     "(--strict-planar refuses them instead)\n",
                     command.inputs[i].c_str(), split, split == 1 ? "" : "s");
      }
      nonplanar_split += split;
    }
    ranges.push_back({command.inputs[i], plc.num_facets()});
    if (i == 0) {
      plc = std::move(part);
    } else {
      int offset = 0;
      if (!part.facet_markers.empty()) {
        const auto [lo, hi] =
            std::minmax_element(part.facet_markers.begin(), part.facet_markers.end());
        const long long shift = static_cast<long long>(max_marker) + 1 - *lo;
        if (shift + *hi > INT_MAX || shift + *lo < INT_MIN) {
          throw Failure{kExitBadInput, command.inputs[i] +
                                           ": facet markers too large to be shifted after the "
                                           "previous inputs' markers"};
        }
        offset = static_cast<int>(shift);
      }
      append_plc(plc, part, offset);
    }
    for (int m : plc.facet_markers) max_marker = std::max(max_marker, m);
  }
  for (const std::string& extra : command.extra) io::read_extra_points(extra, plc);
  run.before.push_back({"read", read_watch.seconds()});

  GenerateOptions options;
  options.fill = command.fill == "front" ? FillMethod::Front : FillMethod::Insert;
  options.feature_angle = command.feature_angle;
  options.max_steiner_points = command.max_steiner;
  options.input_check.check_intersections = command.check_input_intersections;
  options.radius_edge = command.radius_edge;
  options.max_volume = command.max_volume;
  options.delaunay = !command.improve || command.delaunay;
  options.min_dihedral = command.min_dihedral;
  options.improve_time = command.improve_time;
  options.sliver_angle = command.sliver_angle;
  options.check = command.check;
  const std::string source = join(command.inputs, " + ");
  if (!command.size_file.empty()) {
    // A positive number is one target everywhere; anything else names a .mtr file.
    char* end = nullptr;
    const double h = std::strtod(command.size_file.c_str(), &end);
    if (end == command.size_file.c_str() + command.size_file.size() && std::isfinite(h) && h > 0) {
      options.size = h;
    } else {
      options.sizes = io::read_sizes(command.size_file);
      if (options.sizes.size() != plc.num_points()) {
        throw Failure{kExitBadInput, source + ": --size gives " +
                                         std::to_string(options.sizes.size()) + " sizes for " +
                                         std::to_string(plc.num_points()) + " input points"};
      }
    }
  }
  run.mesh = run_generate(plc, std::move(options), source, ranges, log);

  if (!command.outputs.empty()) {
    log.stage("write");
    Stopwatch write_watch;
    for (const std::string& out : command.outputs) {
      for (std::string& f : run.mesh.write(out)) run.written.push_back(std::move(f));
    }
    run.after.push_back({"write", write_watch.seconds()});
  }
  log.finish();

  if (command.json) {
    JsonObject json;
    json.add("command", "mesh")
        .add_raw("inputs", json_array(command.inputs))
        .add_raw("extra", json_array(command.extra))
        .add("fill", command.fill)
        .add("feature_angle", command.feature_angle)
        .add("radius_edge", command.radius_edge)
        .add("max_volume", command.max_volume)
        .add_bool("improve", command.improve && !command.delaunay)
        .add("min_dihedral", command.min_dihedral)
        .add("nonplanar_polygons_split", static_cast<std::uint64_t>(nonplanar_split));
    add_mesh_json(json, run);
    std::printf("%s\n", json.str().c_str());
  } else {
    TextTable table;
    if (nonplanar_split > 0) {
      table.row("non-planar",
                std::to_string(nonplanar_split) + " non-planar polygons split into triangles");
    }
    add_mesh_rows(table, run);
    // The mesh is written only where asked (docs/cli.md): say so, and how.
    if (command.outputs.empty()) {
      table.row("output", "none written (-o OUT.vtu writes the mesh; also .msh, .mesh, .node)");
    }
    std::printf("delmesh mesh %s (fill %s)\n%s", source.c_str(), command.fill.c_str(),
                table.str().c_str());
  }
  std::fflush(stdout);
  if (const std::string problems = check_problems(run); !problems.empty()) {
    throw Failure{kExitCheckFailed, source + ": the conformity check failed:\n" + problems};
  }
  return kExitOk;
}

}  // namespace delmesh::cli
