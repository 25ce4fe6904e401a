/// `delmesh demo [-o DIR] [--points N] [--json]`: the Delaunay kernel on the built-in graded
/// point set, with the validity check and the quality report.

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "apps/cli/commands.hpp"
#include "apps/cli/demo_points.hpp"
#include "apps/cli/report.hpp"
#include "apps/cli/triangulate.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "delmesh/mesh/quality.hpp"

namespace delmesh::cli {

int run_demo(const DemoCommand& command) {
  Phases phases;
  Stopwatch generate_watch;
  std::vector<double> xyz = demo_points(command.points);
  phases.add("generate", generate_watch.seconds());

  DelaunayResult result = triangulate(xyz, "insert", "demo", phases);
  xyz = {};
  const Counts counts = count(result);
  std::string problems;
  if (command.check) problems = check_result(result, phases);

  Stopwatch quality_watch;
  const QualityReport quality = quality_report(result.mesh);
  phases.add("quality", quality_watch.seconds());

  std::vector<std::string> written;
  if (!command.output_dir.empty()) {
    Stopwatch write_watch;
    std::error_code ec;
    std::filesystem::create_directories(command.output_dir, ec);
    if (ec) {
      throw Failure{kExitWriteError,
                    command.output_dir + ": cannot create the directory: " + ec.message()};
    }
    const std::string base = (std::filesystem::path(command.output_dir) / "demo").string();
    io::write_vtu(result.mesh, base + ".vtu");
    io::write_tetgen(result.mesh, base);
    written = {base + ".vtu", base + ".node", base + ".ele"};
    phases.add("write", write_watch.seconds());
  }

  if (command.json) {
    JsonObject json;
    json.add("command", "demo").add("algorithm", "insert");
    add_json(json, counts, phases);
    json.add_raw("outputs", json_array(written));
    if (command.check) json.add_bool("valid", problems.empty());
    json.add_raw("quality", quality_report_json(quality));
    std::printf("%s\n", json.str().c_str());
  } else {
    TextTable table;
    add_rows(table, counts, phases);
    for (const std::string& f : written) table.row("wrote", f);
    if (command.check) table.row("valid", problems.empty() ? "yes" : "NO");
    std::printf(
        "delmesh demo: Delaunay tetrahedralization of %zu points (uniform in the unit cube plus "
        "a Gaussian cluster)\n%s\n%s",
        counts.points, table.str().c_str(), format_quality_report(quality).c_str());
  }
  std::fflush(stdout);
  if (!problems.empty()) {
    throw Failure{kExitCheckFailed, "demo: the validity check failed:\n" + problems};
  }
  return kExitOk;
}

}  // namespace delmesh::cli
