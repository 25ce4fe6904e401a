/// `delmesh quality MESH [--json] [--svg FILE]`: the quality report of a mesh file delmesh can
/// read, as text or JSON, and optionally its histograms drawn as SVG.

#include <cstdio>
#include <filesystem>

#include "apps/cli/commands.hpp"
#include "apps/cli/quality_svg.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "delmesh/mesh/quality.hpp"

namespace delmesh::cli {

int run_quality(const QualityCommand& command) {
  TetMesh mesh = io::read_mesh(command.input);
  QualityReport report = quality_report(mesh);
  if (!command.svg.empty()) {
    write_quality_svg(report, std::filesystem::path(command.input).filename().string(),
                      command.svg);
  }
  if (command.json) {
    std::printf("%s\n", quality_report_json(report).c_str());
  } else {
    std::printf("delmesh quality %s\n%s", command.input.c_str(),
                format_quality_report(report).c_str());
  }
  return 0;
}

}  // namespace delmesh::cli
