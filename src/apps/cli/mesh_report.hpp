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

/// Progress on standard error, nothing when quiet. On a pipe or file: one plain line per
/// stage, `delmesh: <stage> <seconds since the first stage>`, printed when the stage starts.
/// On a terminal (isatty(stderr), TERM not "dumb"): the current stage's line is drawn live
/// from its Progress reports (points inserted and bad tets left, passes, rounds and Steiner
/// points, tets) with the stage's elapsed time, rewritten in place (`\r`, clear to the end of
/// the line) at most every 0.2 s (DELMESH_PROGRESS_INTERVAL seconds, when set), and finished
/// with its final numbers and a newline when the next stage starts or finish() is called.
class StageLog {
 public:
  explicit StageLog(bool quiet);
  ~StageLog() { finish(); }
  StageLog(const StageLog&) = delete;
  StageLog& operator=(const StageLog&) = delete;

  void stage(const char* name);
  /// A report from inside generate(): starts its stage, or redraws the live line.
  void progress(const Progress& p);
  /// Ends the open live line (before the report is printed, or on an error).
  void finish();
  /// A progress callback printing through this log (which must outlive it). It returns false
  /// once SIGINT has arrived (interrupted()), which cancels generate().
  ProgressCallback callback();
  bool live() const { return live_; }

 private:
  void draw(bool final);

  bool quiet_;
  bool live_ = false;
  double interval_ = 0.2;
  Stopwatch watch_;
  std::string last_;
  std::string detail_;         ///< the current stage's numbers, as text
  double stage_start_ = 0;     ///< watch_ seconds when the current stage started
  double last_draw_ = -1e300;  ///< watch_ seconds of the last redraw
  bool open_ = false;          ///< a live line is on the screen without its newline
};

/// SIGINT while generate() runs: the first one sets a flag that makes StageLog's callback
/// return false (generate() throws CancelledError and nothing is written); a second one ends
/// the process at once. Installed by run_generate() for the duration of generate().
bool interrupted();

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
/// one). Cancellation propagates; a SIGINT during generate() cancels it (interrupted()).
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
