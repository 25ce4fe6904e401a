#pragma once
/// \file
/// The part shared by `mesh` and `demo`: run the meshing pipeline (delmesh::mesh) with progress
/// lines, the quality report and the conformity check, write the outputs, and report all of it
/// as text or JSON.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "apps/cli/report.hpp"
#include "apps/cli/triangulate.hpp"
#include "delmesh/improve/improve.hpp"
#include "delmesh/mesh/quality.hpp"
#include "delmesh/refine/refine.hpp"
#include "delmesh/surface/plc.hpp"
#include "delmesh/volume/mesh.hpp"

namespace delmesh::cli {

/// One line per stage on standard error, `delmesh: <stage>`, each printed once when the stage
/// starts, with the seconds since the first one; nothing when quiet.
class StageLog {
 public:
  explicit StageLog(bool quiet) : quiet_(quiet) {}
  void stage(const char* name);
  /// A MeshOptions::progress callback printing through this log (which must outlive it).
  std::function<void(const char*, std::size_t, std::size_t)> callback();

 private:
  bool quiet_;
  Stopwatch watch_;
  std::string last_;
};

/// Everything one meshing run produced.
struct MeshRun {
  MeshResult result;
  QualityReport quality;
  Phases phases;         ///< read (when given), check, surface, classify, fill, quality, ...
  bool refined = false;  ///< refinement ran (refine_stats is filled)
  RefineStats refine_stats;
  bool improved = false;  ///< improvement ran (improve_stats is filled)
  ImproveStats improve_stats;
  /// The mesh is still Delaunay: false once improvement changed it (then the conformity check
  /// skips the Delaunay test).
  bool delaunay = true;
  bool checked = false;  ///< the conformity check ran
  std::string problems;  ///< its errors, "" when valid
  std::vector<std::string> written;
};

/// Where each input file's facets start, for naming facets of an appended Plc in messages.
struct InputRange {
  std::string file;
  std::size_t first_facet = 0;
};

/// What to refine after meshing: no refinement unless a bound is set. Improvement follows
/// refinement unless switched off.
struct RefineRequest {
  double radius_edge = 0;    ///< 0: no ratio bound
  double max_volume = -1;    ///< negative: no volume bound
  bool improve = true;       ///< run improve() after refine() (when the improve layer is built)
  double min_dihedral = 15;  ///< ImproveOptions::min_dihedral_degrees
  double improve_time = -1;  ///< ImproveOptions::time_budget_seconds
  /// Target edge length per input point (--size; empty: none), given to refine() through the
  /// mesh's input_vertex map.
  std::vector<double> input_sizes;
  double sliver_angle = 0;  ///< RefineOptions::sliver_dihedral_degrees
  bool any() const { return radius_edge > 0 || max_volume > 0 || !input_sizes.empty(); }
};

/// mesh(plc, options), then (when `refine.any()`) refine() and (when `refine.improve`)
/// improve(), then the quality report, then (with `check`) check_mesh_conformity, without the
/// Delaunay test when improvement changed the mesh. Refinement in a build without the refine layer,
/// or with a bound refine() rejects, is a Failure with exit code 2. MeshError becomes a Failure
/// whose message starts with `source` (exit code 2 for an invalid or empty input or a failed
/// surface, 5 for a failed fill) and, for invalid input, lists the PlcCheckReport summary and which
/// file each facet range came from (`ranges`, when more than one).
void run_pipeline(const Plc& plc, const MeshOptions& options, const RefineRequest& refine,
                  bool check, const std::string& source, const std::vector<InputRange>& ranges,
                  StageLog& log, MeshRun& run);

/// Throws Failure (exit code 3) unless `path`'s extension is a mesh format delmesh writes.
void require_mesh_format(const std::string& path);

/// Writes `result` to `path` (format by extension: .vtu with the boundary triangles, .msh,
/// .mesh, or .node/.ele/.face, all three); returns the files written.
std::vector<std::string> write_mesh_result(const MeshResult& result, const std::string& path);

/// Optional region names for the reports ("substrate"); "" for none.
using RegionNamer = std::function<std::string(int)>;

/// Text rows: input counts, pipeline counts, regions, quality, phases, memory, outputs, check.
void add_mesh_rows(TextTable& table, const Plc& plc, const MeshRun& run,
                   const RegionNamer& name = {});
/// The same as JSON members.
void add_mesh_json(JsonObject& json, const Plc& plc, const MeshRun& run,
                   const RegionNamer& name = {});

}  // namespace delmesh::cli
