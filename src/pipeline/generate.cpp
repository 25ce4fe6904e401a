/// generate(): the stages of include/delmesh/pipeline/generate.hpp in order, with one progress
/// callback, one error type, and the hand-over of the fill's whole tetrahedralization to the
/// refinement kept inside.

#include "delmesh/pipeline/generate.hpp"

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "delmesh/io/mesh_io.hpp"
#include "delmesh/volume/check_mesh.hpp"
#include "mesh/stopwatch.hpp"

namespace delmesh {

namespace {

/// Forwards stage reports to the caller's callback, throwing CancelledError when it asks to
/// stop (the stage that is running unwinds; generate() has changed nothing the caller owns).
class Reporter {
 public:
  explicit Reporter(const ProgressCallback& callback) : callback_(callback) {}
  bool active() const { return static_cast<bool>(callback_); }
  void operator()(Progress p) const {
    if (!callback_) return;
    p.seconds = seconds_since(start_);
    if (!callback_(p)) throw CancelledError();
  }
  void stage(const char* name) const { (*this)(Progress{name}); }

 private:
  const ProgressCallback& callback_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// `stage()`, with the standard exceptions the stage throws for a bad option
/// (std::invalid_argument) or a broken invariant (std::logic_error) as delmesh::Error.
template <class Stage>
auto as_error(const char* name, Stage&& stage) {
  try {
    return stage();
  } catch (const Error&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw Error(ErrorKind::InvalidArgument, std::string(name) + ": " + e.what());
  } catch (const std::logic_error& e) {
    throw Error(ErrorKind::Internal, std::string(name) + ": " + e.what());
  }
}

bool wants_refinement(const GenerateOptions& o) {
  return o.radius_edge > 0 || o.max_volume > 0 || !o.sizes.empty() || o.size > 0;
}

/// The target edge length of every mesh vertex for RefineOptions::vertex_size: per input
/// point from `sizes` (mapped through input_vertex), elsewhere `size`; empty for none.
std::vector<double> vertex_sizes(const GenerateOptions& o, const MeshResult& r) {
  std::vector<double> out;
  if (o.sizes.empty() && !(o.size > 0)) return out;
  out.assign(r.mesh.num_vertices(), o.size > 0 ? o.size : 0.0);
  if (!o.sizes.empty()) {
    for (std::size_t i = 0; i < r.input_vertex.size(); ++i) {
      const VertexId v = r.input_vertex[i];
      if (v != kNone && v < out.size() && o.sizes[i] > 0) out[v] = o.sizes[i];
    }
  }
  return out;
}

}  // namespace

Mesh generate(const Plc& plc, const GenerateOptions& options) {
  if (!options.sizes.empty() && options.sizes.size() != plc.num_points()) {
    throw Error(ErrorKind::InvalidArgument, "sizes: " + std::to_string(options.sizes.size()) +
                                                " sizes for " + std::to_string(plc.num_points()) +
                                                " input points");
  }
  const Reporter report(options.progress);
  const bool refining = wants_refinement(options);

  Mesh out;
  out.input_ = std::make_shared<const Plc>(plc);
  GenerateReport& rep = out.report_;
  rep.input_points = plc.num_points();
  rep.input_facets = plc.num_facets();
  rep.input_segments = plc.num_segments();
  rep.region_seeds = plc.regions.size();
  rep.holes = plc.num_holes();

  MeshOptions mo;
  mo.fill = options.fill;
  mo.feature_angle_degrees = options.feature_angle;
  mo.plc_check = options.input_check;
  mo.max_steiner_points = options.max_steiner_points;
  // Refinement starts from the fill's whole tetrahedralization instead of computing it again.
  mo.keep_full_triangulation = refining;
  if (report.active()) {
    mo.progress = [&report](const char* stage, std::size_t done, std::size_t total) {
      // The surface's second number is its round (Progress::left, progress.hpp).
      if (std::strcmp(stage, "surface") == 0) {
        report(Progress{stage, done, 0, total});
      } else {
        report(Progress{stage, done, total});
      }
    };
  }
  out.result_ = mesh(plc, mo);
  MeshResult& result = out.result_;
  {
    const MeshStats& st = result.stats;
    rep.stages.push_back({"check", st.check_seconds});
    rep.stages.push_back({"surface", st.surface_seconds});
    rep.stages.push_back({"classify", st.classify_seconds});
    rep.stages.push_back({"fill", st.fill_seconds});
  }

  if (refining) {
    report.stage("refine");
    RefineOptions ro;
    ro.radius_edge_bound = options.radius_edge;
    ro.max_volume = options.max_volume;
    ro.region_max_volume = options.region_max_volume;
    ro.sliver_dihedral_degrees = options.sliver_angle;
    ro.vertex_size = vertex_sizes(options, result);
    if (report.active()) {
      ro.progress = [&report](std::size_t inserted, std::size_t queued) {
        report(Progress{"refine", inserted, 0, queued});
      };
    }
    const auto t0 = std::chrono::steady_clock::now();
    rep.refine = as_error("refinement", [&] { return refine(result, ro); });
    rep.refined = true;
    rep.stages.push_back({"refine", seconds_since(t0)});
  }

  if (rep.refined && !options.delaunay) {
    report.stage("improve");
    ImproveOptions io;
    io.min_dihedral_degrees = options.min_dihedral;
    io.time_budget_seconds = options.improve_time;
    if (report.active()) {
      const int passes = io.max_passes;
      io.progress = [&report, passes](int pass, std::size_t bad, double worst) {
        report(Progress{"improve", static_cast<std::size_t>(pass), static_cast<std::size_t>(passes),
                        bad, worst});
      };
    }
    const auto t0 = std::chrono::steady_clock::now();
    rep.improve = as_error("improvement", [&] { return improve(result, io); });
    rep.improved = true;
    const ImproveStats& is = rep.improve;
    rep.delaunay = is.flips23 + is.flips32 + is.flips44 + is.edge_removals +
                       is.multi_face_removals + is.smoothed + is.perturbed + is.inserted ==
                   0;
    rep.stages.push_back({"improve", seconds_since(t0)});
  }
  rep.surface = result.stats;
  rep.input_report = result.input_report;
  rep.warnings = result.warnings;
  // The boundary triangles with their markers, once, for the writers and the arrays.
  out.faces_ = io::boundary_faces(result.mesh, result.face_marker);
  // Refinement took the handed-over tetrahedralization; without refinement nothing needs it.
  result.full_triangulation = TetMesh();

  report.stage("quality");
  {
    const auto t0 = std::chrono::steady_clock::now();
    rep.quality = quality_report(result.mesh);
    rep.stages.push_back({"quality", seconds_since(t0)});
  }

  if (options.check) {
    report.stage("verify");
    const auto t0 = std::chrono::steady_clock::now();
    rep.verdict = out.check();
    rep.checked = true;
    rep.stages.push_back({"verify", seconds_since(t0)});
  }
  return out;
}

CheckResult Mesh::check() const {
  ConformityCheckOptions co;
  co.check_delaunay = report_.delaunay;
  return check_mesh_conformity(result_, *input_, co);
}

std::vector<std::string> Mesh::write(const std::string& path) const {
  return io::write_mesh(result_.mesh, path, &faces_);
}

}  // namespace delmesh
