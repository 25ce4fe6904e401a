/// `delmesh demo [-o DIR] [--fill insert|front] [--json] [--no-check] [--quiet]`: the meshing
/// pipeline on the built-in MOS transistor (mosfet.hpp), checked, reported per region, and
/// written to DIR/mosfet.vtu and DIR/mosfet.msh.

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <system_error>
#include <vector>

#include "apps/cli/commands.hpp"
#include "apps/cli/mesh_report.hpp"
#include "apps/cli/mosfet.hpp"

namespace delmesh::cli {

int run_demo(const DemoCommand& command) {
  StageLog log(command.quiet);
  MeshRun run;
  log.stage("generate");
  Stopwatch generate_watch;
  const Plc plc = mosfet_plc();
  run.phases.add("generate", generate_watch.seconds());

  MeshOptions options;
  options.fill = command.fill == "front" ? FillMethod::Front : FillMethod::Insert;
  run_pipeline(plc, options, command.check, "demo", {}, log, run);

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
      for (std::string& f : write_mesh_result(run.result, base + ext)) {
        run.written.push_back(f);
      }
    }
    run.phases.add("write", write_watch.seconds());
  }

  // Surface triangles per facet marker: the contacts and interfaces as the mesh has them.
  std::map<int, std::size_t> per_marker;
  for (std::uint32_t f : run.result.surface_facet) ++per_marker[plc.facet_markers[f]];

  const RegionNamer region_name = [](int id) -> std::string {
    for (const MosfetRegionInfo& r : mosfet_regions()) {
      if (r.id == id) return r.name;
    }
    return "";
  };
  if (command.json) {
    JsonObject json;
    json.add("command", "demo").add("fill", command.fill);
    add_mesh_json(json, plc, run, region_name);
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
    add_mesh_rows(table, plc, run, region_name);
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
  if (!run.problems.empty()) {
    throw Failure{kExitCheckFailed, "demo: the conformity check failed:\n" + run.problems};
  }
  return kExitOk;
}

}  // namespace delmesh::cli
