#pragma once
/// \file
/// The part shared by `mesh` and `demo`: generate() with progress lines, its errors as
/// command failures, and its report as text or JSON.

#include <string>
#include <vector>

#include "apps/cli/report.hpp"
#include "apps/cli/triangulate.hpp"
#include "delmesh/pipeline/generate.hpp"
#include "delmesh/surface/plc.hpp"

namespace delmesh::cli {

/// One line per stage on standard error, `delmesh: <stage>`, each printed once when the stage
/// starts, with the seconds since the first one; nothing when quiet.
class StageLog {
 public:
  explicit StageLog(bool quiet) : quiet_(quiet) {}
  void stage(const char* name);
  /// A progress callback printing through this log (which must outlive it).
  ProgressCallback callback();

 private:
  bool quiet_;
  Stopwatch watch_;
  std::string last_;
};

/// Everything one meshing run produced.
struct MeshRun {
  Mesh mesh;
  std::vector<StageTime> before;  ///< stages before generate() (read, ...)
  std::vector<StageTime> after;   ///< stages after it (write)
  std::vector<std::string> written;
};

/// Where each input file's facets start, for naming facets of an appended Plc in messages.
struct InputRange {
  std::string file;
  std::size_t first_facet = 0;
};

/// generate(plc, options) with progress through `log`. Its errors become a Failure whose
/// message starts with `source`: exit code 2 for an invalid or empty input, a failed surface or
/// an option out of range, 5 for anything else; for invalid input the message lists the
/// PlcCheckReport summary and which file each facet range came from (`ranges`, when more than
/// one). Cancellation propagates.
Mesh run_generate(const Plc& plc, GenerateOptions options, const std::string& source,
                  const std::vector<InputRange>& ranges, StageLog& log);

/// Throws Failure (exit code 3) unless `path`'s extension is a mesh format delmesh writes.
void require_mesh_format(const std::string& path);

/// Text rows: input counts, pipeline counts, regions, quality, phases, memory, outputs, check.
void add_mesh_rows(TextTable& table, const MeshRun& run, const RegionNamer& name = {});
/// The same as JSON members.
void add_mesh_json(JsonObject& json, const MeshRun& run, const RegionNamer& name = {});

/// The conformity check's errors, one per line ("" when valid or not checked).
std::string check_problems(const MeshRun& run);

}  // namespace delmesh::cli
