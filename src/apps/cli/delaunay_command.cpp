/// `delmesh delaunay POINTS [-o OUT] [--json] [--algorithm insert|front] [--check]`.

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "apps/cli/commands.hpp"
#include "apps/cli/report.hpp"
#include "apps/cli/triangulate.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "delmesh/io/points.hpp"

namespace delmesh::cli {

namespace {

/// The files `delmesh delaunay -o path` writes.
std::vector<std::string> output_files(const std::string& path) {
  std::optional<io::MeshFormat> format = io::mesh_format_for(path);
  if (format == io::MeshFormat::TetGen) {
    std::string base = path.substr(0, path.rfind('.'));
    if (path.size() >= 5 && (path.compare(path.size() - 5, 5, ".face") == 0 ||
                             path.compare(path.size() - 5, 5, ".FACE") == 0)) {
      return {base + ".node", base + ".ele", base + ".face"};
    }
    return {base + ".node", base + ".ele"};
  }
  return {path};
}

}  // namespace

int run_delaunay(const DelaunayCommand& command) {
  // Refuse an unknown output extension before doing any work.
  if (!command.output.empty() && !io::mesh_format_for(command.output)) {
    throw Failure{
        kExitWriteError,
        command.output + ": unknown mesh format; expected .node, .ele, .face, .vtu, .msh or .mesh"};
  }
  Phases phases;
  Stopwatch read_watch;
  std::vector<double> xyz = io::read_points(command.input);
  phases.add("read", read_watch.seconds());

  DelaunayResult result = triangulate(xyz, command.algorithm, command.input, phases);
  xyz = {};  // the mesh holds its own copy of the coordinates
  const Counts counts = count(result);

  std::string problems;
  if (command.check) problems = check_result(result, phases);

  std::vector<std::string> written;
  if (!command.output.empty()) {
    Stopwatch write_watch;
    io::write_mesh(result.mesh, command.output);
    phases.add("write", write_watch.seconds());
    written = output_files(command.output);
  }

  if (command.json) {
    JsonObject json;
    json.add("command", "delaunay").add("input", command.input).add("algorithm", command.algorithm);
    add_json(json, counts, phases);
    json.add_raw("outputs", json_array(written));
    if (command.check) json.add_bool("valid", problems.empty());
    std::printf("%s\n", json.str().c_str());
  } else {
    TextTable table;
    add_rows(table, counts, phases);
    for (const std::string& f : written) table.row("wrote", f);
    if (command.check) table.row("valid", problems.empty() ? "yes" : "NO");
    std::printf("delmesh delaunay %s (%s)\n%s", command.input.c_str(), command.algorithm.c_str(),
                table.str().c_str());
  }
  std::fflush(stdout);
  if (!problems.empty()) {
    throw Failure{kExitCheckFailed, command.input + ": the validity check failed:\n" + problems};
  }
  return kExitOk;
}

}  // namespace delmesh::cli
