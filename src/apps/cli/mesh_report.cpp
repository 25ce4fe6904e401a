#include "apps/cli/mesh_report.hpp"

#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "delmesh/io/mesh_io.hpp"

namespace delmesh::cli {

namespace {

std::string number(double v, const char* format = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string count_of(std::size_t n, const char* what) {
  return std::to_string(n) + " " + what;
}

/// "facets 0..11 are from a.poly, 12..40 from b.stl".
std::string describe_ranges(const std::vector<InputRange>& ranges, std::size_t num_facets) {
  std::string s = "facets ";
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const std::size_t end = i + 1 < ranges.size() ? ranges[i + 1].first_facet : num_facets;
    if (i) s += ", ";
    s += std::to_string(ranges[i].first_facet) + ".." + std::to_string(end == 0 ? 0 : end - 1) +
         (i == 0 ? " are from " : " from ") + ranges[i].file;
  }
  return s;
}

}  // namespace

namespace {

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free);

void on_sigint(int) {
  if (g_interrupted.load()) {
    // The second Ctrl-C: the running stage has not reported since the first; stop at once.
    std::signal(SIGINT, SIG_DFL);
    std::raise(SIGINT);
    return;
  }
  g_interrupted.store(true);
}

/// SIGINT handled by on_sigint while it lives; the previous disposition is restored after.
class SigintGuard {
 public:
  SigintGuard() { previous_ = std::signal(SIGINT, on_sigint); }
  ~SigintGuard() {
    if (previous_ != SIG_ERR) std::signal(SIGINT, previous_);
  }
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;

 private:
  void (*previous_)(int) = SIG_ERR;
};

/// The numbers of one report, as the live line shows them ("" for a stage start).
std::string progress_detail(const Progress& p) {
  const std::string stage = p.stage;
  char buf[160];
  if (stage == "refine") {
    if (p.done == 0 && p.left == 0) return "";
    std::snprintf(buf, sizeof buf, "%zu points inserted, %zu bad tets queued", p.done, p.left);
  } else if (stage == "improve") {
    if (p.done == 0) return "";
    std::snprintf(buf, sizeof buf, "pass %zu, %zu tets below the target left, worst %.2f deg",
                  p.done, p.left, p.value);
  } else if (stage == "surface") {
    if (p.done == 0 && p.left == 0) return "";
    std::snprintf(buf, sizeof buf, "round %zu, %zu Steiner points", p.left, p.done);
  } else if (stage == "fill") {
    if (p.done == 0) return "";
    std::snprintf(buf, sizeof buf, "%zu tets", p.done);
  } else {
    return "";
  }
  return buf;
}

}  // namespace

bool interrupted() {
  return g_interrupted.load();
}

StageLog::StageLog(bool quiet) : quiet_(quiet) {
  if (quiet_) return;
  const char* term = std::getenv("TERM");
  live_ = ::isatty(STDERR_FILENO) == 1 && !(term && std::strcmp(term, "dumb") == 0);
  if (const char* s = std::getenv("DELMESH_PROGRESS_INTERVAL")) {
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    if (end != s && v >= 0) interval_ = v;
  }
}

void StageLog::draw(bool final) {
  const double now = watch_.seconds();
  std::string line = "delmesh: ";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%-10s %s", last_.c_str(), format_seconds(stage_start_).c_str());
  line += buf;
  if (!detail_.empty()) line.append("  ").append(detail_);
  std::snprintf(buf, sizeof buf, "  (%.1f s)", now - stage_start_);
  line += buf;
  // Carriage return, the line, clear to the end of the line: a shorter line leaves no rest.
  std::fprintf(stderr, "\r%s\033[K%s", line.c_str(), final ? "\n" : "");
  std::fflush(stderr);
  last_draw_ = now;
  open_ = !final;
}

void StageLog::stage(const char* name) {
  if (quiet_ || last_ == name) return;
  if (live_) {
    if (open_) draw(true);
    last_ = name;
    detail_.clear();
    stage_start_ = watch_.seconds();
    draw(false);
    return;
  }
  last_ = name;
  std::fprintf(stderr, "delmesh: %-10s %s\n", name, format_seconds(watch_.seconds()).c_str());
  std::fflush(stderr);
}

void StageLog::progress(const Progress& p) {
  if (quiet_) return;
  stage(p.stage);
  if (!live_) return;
  if (std::string d = progress_detail(p); !d.empty()) detail_ = std::move(d);
  if (watch_.seconds() - last_draw_ >= interval_) draw(false);
}

void StageLog::finish() {
  if (open_) draw(true);
}

ProgressCallback StageLog::callback() {
  return [this](const Progress& p) {
    if (g_interrupted.load()) return false;
    progress(p);
    return true;
  };
}

Mesh run_generate(const Plc& plc, GenerateOptions options, const std::string& source,
                  const std::vector<InputRange>& ranges, StageLog& log) {
  if (!options.progress) options.progress = log.callback();
  try {
    const SigintGuard guard;
    Mesh mesh = generate(plc, options);
    // A SIGINT after the last report: nothing of this run is written either.
    if (g_interrupted.load()) throw CancelledError();
    return mesh;
  } catch (const CancelledError&) {
    log.finish();
    throw;
  } catch (const Error& e) {
    std::string message = source + ": " + e.what();
    switch (e.kind()) {
      case ErrorKind::InvalidInput: {
        if (const PlcCheckReport* report = e.input_report()) {
          const std::string summary = report->summary();
          if (!summary.empty() && message.find(summary) == std::string::npos) {
            message.append("\n").append(summary);
          }
        }
        while (!message.empty() && message.back() == '\n') message.pop_back();
        if (ranges.size() > 1)
          message.append("\n").append(describe_ranges(ranges, plc.num_facets()));
        throw Failure{kExitBadInput, message};
      }
      case ErrorKind::Empty:
      case ErrorKind::Surface:
      case ErrorKind::InvalidArgument:
      case ErrorKind::Degenerate:
        throw Failure{kExitBadInput, message};
      default:
        throw Failure{kExitInternal, message};
    }
  }
}

void require_mesh_format(const std::string& path) {
  if (!io::mesh_format_for(path)) {
    throw Failure{kExitWriteError,
                  path + ": unknown mesh format; expected .vtu, .msh, .mesh, .node, .ele or .face"};
  }
}

std::string check_problems(const MeshRun& run) {
  const GenerateReport& rep = run.mesh.report();
  return rep.checked && !rep.valid() ? rep.verdict.message() : std::string();
}

void add_mesh_rows(TextTable& table, const MeshRun& run, const RegionNamer& name) {
  const Mesh& mesh = run.mesh;
  const GenerateReport& rep = mesh.report();
  const MeshStats& st = rep.surface;
  table.row("input", count_of(rep.input_points, "points, ") +
                         count_of(rep.input_facets, "facets, ") +
                         count_of(rep.input_segments, "segments"));
  table.row("", count_of(rep.region_seeds, "region seeds, ") + count_of(rep.holes, "holes, ") +
                    count_of(mesh.input().num_extra_points(), "extra points"));
  table.row("merged", count_of(st.merged_duplicates, "duplicate points, ") +
                          count_of(st.removed_facets, "repeated facets"));
  if (const std::size_t n = rep.input_report.triple_lines) {
    table.row("triple lines", count_of(n, "edges in three or more facets"));
  }
  if (st.extra_points) {
    table.row("extra points", std::to_string(st.extra_points_used) + " of " +
                                  std::to_string(st.extra_points) + " inside the domain");
  }
  table.row("Steiner points", count_of(st.segment_steiner, "on segments, ") +
                                  count_of(st.facet_steiner, "in facets"));
  table.row("surface",
            count_of(st.surface_triangles, "triangles, ") + count_of(st.delaunay_rounds, "rounds"));
  if (rep.refined) {
    const RefineStats& rs = rep.refine;
    table.row("refinement", count_of(rs.volume_points, "circumcentres, ") +
                                count_of(rs.facet_points, "facet and ") +
                                count_of(rs.segment_points, "segment splits"));
    table.row("", count_of(rs.remaining_bad, "tets left above the bound") +
                      (rs.steiner_limit_reached ? " (Steiner point limit reached)" : ""));
  }
  if (rep.improved) {
    const ImproveStats& is = rep.improve;
    auto below = [](const std::array<std::size_t, 3>& b) {
      std::string text;
      for (std::size_t i = 0; i < b.size(); ++i) {
        if (i) text += " / ";
        text += std::to_string(b[i]);
      }
      return text;
    };
    table.row("improvement", "min dihedral " + number(is.min_dihedral_before, "%.2f") + " -> " +
                                 number(is.min_dihedral_after, "%.2f") + " degrees");
    table.row("", "tets below 5 / 10 / 15 degrees: " + below(is.below_before) + " -> " +
                      below(is.below_after));
    table.row("", count_of(is.flips23, "2-3, ") + count_of(is.flips32, "3-2, ") +
                      count_of(is.flips44, "4-4 flips, ") +
                      count_of(is.edge_removals, "edge removals, ") +
                      count_of(is.multi_face_removals, "multi-face removals"));
    table.row("", count_of(is.smoothed, "smoothed, ") + count_of(is.perturbed, "perturbed, ") +
                      count_of(is.inserted, "inserted; ") +
                      count_of(static_cast<std::size_t>(is.passes), "passes") +
                      (is.time_budget_reached ? " (time budget reached)" : ""));
  }
  table.row("vertices", std::to_string(st.vertices));
  table.row("tetrahedra", std::to_string(st.tets));
  for (const RegionSummary& reg : mesh.regions()) {
    std::string label = "region " + std::to_string(reg.id);
    std::string value = count_of(reg.tets, "tets, volume ") + number(reg.volume);
    if (name) {
      const std::string n = name(reg.id);
      if (!n.empty()) value += "  (" + n + ")";
    }
    table.row(std::move(label), std::move(value));
  }
  const QualityReport& q = rep.quality;
  table.row("dihedral",
            number(q.min_dihedral, "%.2f") + " .. " + number(q.max_dihedral, "%.2f") + " degrees");
  table.row("radius-edge", "max " + number(q.max_radius_edge, "%.4g") + ", mean " +
                               number(q.mean_radius_edge, "%.4g"));
  double total = 0;
  for (const auto* list : {&run.before, &rep.stages, &run.after}) {
    for (const StageTime& s : *list) {
      table.row(s.stage, format_seconds(s.seconds));
      total += s.seconds;
    }
  }
  table.row("total", format_seconds(total));
  table.row("peak memory", format_bytes(peak_rss_bytes()));
  for (std::size_t k = 0; k < kNumPlcProblemKinds; ++k) {
    if (const std::size_t n = rep.input_report.counts[k]) {
      table.row("input warning",
                std::to_string(n) + " " + to_string(static_cast<PlcProblemKind>(k)));
    }
  }
  for (const std::string& w : rep.warnings) table.row("warning", w);
  for (const std::string& f : run.written) table.row("wrote", f);
  if (!rep.delaunay)
    table.row("Delaunay", "no: improvement changed the mesh (mesh --delaunay keeps it)");
  if (rep.checked) table.row("valid", rep.valid() ? "yes" : "NO");
}

void add_mesh_json(JsonObject& json, const MeshRun& run, const RegionNamer& name) {
  ReportExtras extras;
  extras.region_name = name;
  extras.stages_before = run.before;
  extras.stages_after = run.after;
  extras.outputs = run.written;
  json.add_raw_members(report_json_members(run.mesh, extras));
}

}  // namespace delmesh::cli
