/// `delmesh demo [-o DIR] [--fill insert|front] [--json] [--no-check] [--quiet] [--poly FILE]`:
/// the meshing pipeline on the built-in MOS transistor (mosfet.hpp), checked, reported per
/// region, and written to DIR/mosfet.vtu and DIR/mosfet.msh.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "apps/cli/commands.hpp"
#include "apps/cli/mesh_report.hpp"
#include "apps/cli/mosfet.hpp"

namespace delmesh::cli {

namespace {

/// `plc` as a TetGen .poly file (1-based; every part: nodes, facets with their polygons and hole
/// points, volume holes, regions), so other meshers (`tetgen -p`) can read the same input.
void write_poly(const Plc& plc, const std::string& path) {
  std::string text = "# the MOS transistor of `delmesh demo`\n";
  char buf[160];
  auto add = [&text, &buf](int n) { text.append(buf, static_cast<std::size_t>(n)); };
  add(std::snprintf(buf, sizeof buf, "%zu 3 0 0\n", plc.num_points()));
  for (std::size_t i = 0; i < plc.num_points(); ++i) {
    const double* p = plc.point(i);
    add(std::snprintf(buf, sizeof buf, "%zu %.17g %.17g %.17g\n", i + 1, p[0], p[1], p[2]));
  }
  add(std::snprintf(buf, sizeof buf, "%zu 1\n", plc.num_facets()));
  for (std::size_t f = 0; f < plc.num_facets(); ++f) {
    add(std::snprintf(buf, sizeof buf, "%zu %zu %d\n", plc.facet_num_polygons(f),
                      plc.facet_num_holes(f), plc.facet_markers[f]));
    for (std::size_t q = plc.facet_first_polygon(f);
         q < plc.facet_first_polygon(f) + plc.facet_num_polygons(f); ++q) {
      text += std::to_string(plc.polygon(q).size());
      for (std::uint32_t v : plc.polygon(q)) text.append(" ").append(std::to_string(v + 1));
      text += '\n';
    }
    for (std::size_t k = 0; k < plc.facet_num_holes(f); ++k) {
      const double* h = plc.facet_hole(f, k);
      add(std::snprintf(buf, sizeof buf, "%zu %.17g %.17g %.17g\n", k + 1, h[0], h[1], h[2]));
    }
  }
  add(std::snprintf(buf, sizeof buf, "%zu\n", plc.num_holes()));
  for (std::size_t i = 0; i < plc.num_holes(); ++i) {
    const double* h = plc.holes.data() + 3 * i;
    add(std::snprintf(buf, sizeof buf, "%zu %.17g %.17g %.17g\n", i + 1, h[0], h[1], h[2]));
  }
  add(std::snprintf(buf, sizeof buf, "%zu\n", plc.regions.size()));
  for (std::size_t i = 0; i < plc.regions.size(); ++i) {
    const PlcRegion& r = plc.regions[i];
    add(std::snprintf(buf, sizeof buf, "%zu %.17g %.17g %.17g %.17g %.17g\n", i + 1, r.point[0],
                      r.point[1], r.point[2], r.attribute, r.max_volume));
  }
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw Failure{kExitWriteError, path + ": cannot write"};
}

}  // namespace

int run_demo(const DemoCommand& command) {
  StageLog log(command.quiet);
  MeshRun run;
  log.stage("generate");
  Stopwatch generate_watch;
  const Plc plc = mosfet_plc();
  run.before.push_back({"generate", generate_watch.seconds()});
  if (!command.poly.empty()) write_poly(plc, command.poly);

  GenerateOptions options;
  options.fill = command.fill == "front" ? FillMethod::Front : FillMethod::Insert;
  options.radius_edge = command.radius_edge;
  options.max_volume = command.max_volume;
  options.delaunay = !command.improve;
  options.check = command.check;
  run.mesh = run_generate(plc, std::move(options), "demo", {}, log);

  if (!command.output_dir.empty()) {
    log.stage("write");
    Stopwatch write_watch;
    std::error_code ec;
    std::filesystem::create_directories(command.output_dir, ec);
    if (ec) {
      throw Failure{kExitWriteError,
                    command.output_dir + ": cannot create the directory: " + ec.message()};
    }
    const std::string base = (std::filesystem::path(command.output_dir) / "mosfet").string();
    for (const char* ext : {".vtu", ".msh"}) {
      for (std::string& f : run.mesh.write(base + ext)) run.written.push_back(std::move(f));
    }
    run.after.push_back({"write", write_watch.seconds()});
  }
  log.finish();

  // Surface triangles per facet marker: the contacts and interfaces as the mesh has them.
  std::map<int, std::size_t> per_marker;
  for (std::uint32_t f : run.mesh.result().surface_facet) ++per_marker[plc.facet_markers[f]];

  const RegionNamer region_name = [](int id) -> std::string {
    for (const MosfetRegionInfo& r : mosfet_regions()) {
      if (r.id == id) return r.name;
    }
    return "";
  };
  if (command.json) {
    JsonObject json;
    json.add("command", "demo").add("fill", command.fill);
    add_mesh_json(json, run, region_name);
    std::string markers = "[";
    for (const auto& [marker, n] : per_marker) {
      JsonObject o;
      o.add_raw("marker", std::to_string(marker))
          .add("name", mosfet_marker_name(marker))
          .add("triangles", std::uint64_t{n});
      if (markers.size() > 1) markers += ',';
      markers += o.str();
    }
    json.add_raw("markers", markers + "]");
    std::printf("%s\n", json.str().c_str());
  } else {
    TextTable table;
    add_mesh_rows(table, run, region_name);
    TextTable boundary;
    for (const auto& [marker, n] : per_marker) {
      boundary.row("marker " + std::to_string(marker),
                   std::to_string(n) + " triangles  (" + mosfet_marker_name(marker) + ")");
    }
    std::printf(
        "delmesh demo: a MOS transistor (substrate, source and drain wells, gate oxide, gate) "
        "meshed with fill %s\n%s\nboundary triangles per facet marker:\n%s",
        command.fill.c_str(), table.str().c_str(), boundary.str().c_str());
  }
  std::fflush(stdout);
  if (const std::string problems = check_problems(run); !problems.empty()) {
    throw Failure{kExitCheckFailed, "demo: the conformity check failed:\n" + problems};
  }
  return kExitOk;
}

}  // namespace delmesh::cli
