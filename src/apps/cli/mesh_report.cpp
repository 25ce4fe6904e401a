#include "apps/cli/mesh_report.hpp"

#include <array>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "delmesh/io/mesh_io.hpp"
#include "delmesh/io/mesh_writers.hpp"
#include "delmesh/volume/check_mesh.hpp"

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

const RegionQuality* region_quality(const QualityReport& q, int id) {
  for (const RegionQuality& r : q.regions) {
    if (r.region == id) return &r;
  }
  return nullptr;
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

void StageLog::stage(const char* name) {
  if (quiet_ || last_ == name) return;
  last_ = name;
  std::fprintf(stderr, "delmesh: %-10s %s\n", name, format_seconds(watch_.seconds()).c_str());
  std::fflush(stderr);
}

std::function<void(const char*, std::size_t, std::size_t)> StageLog::callback() {
  return [this](const char* stage_name, std::size_t, std::size_t) { stage(stage_name); };
}

bool have_refine() {
#ifdef DELMESH_HAVE_REFINE
  return true;
#else
  return false;
#endif
}

bool have_improve() {
#ifdef DELMESH_HAVE_IMPROVE
  return true;
#else
  return false;
#endif
}

void run_pipeline(const Plc& plc, const MeshOptions& options, const RefineRequest& refine_request,
                  bool check, const std::string& source, const std::vector<InputRange>& ranges,
                  StageLog& log, MeshRun& run) {
  if (refine_request.any() && !have_refine()) {
    throw Failure{kExitBadInput,
                  "--radius-edge / --max-volume: the refine layer is not part of this build"};
  }
  MeshOptions opts = options;
  if (!opts.progress) opts.progress = log.callback();
  // Refinement starts from the fill's whole tetrahedralization instead of computing it again.
  if (refine_request.any() && have_refine()) opts.keep_full_triangulation = true;
  try {
    run.result = mesh(plc, opts);
  } catch (const MeshError& e) {
    std::string message = source + ": " + e.what();
    switch (e.kind()) {
      case MeshError::Kind::InvalidInput: {
        const std::string summary = e.report().summary();
        if (!summary.empty() && message.find(summary) == std::string::npos) {
          message.append("\n").append(summary);
        }
        while (!message.empty() && message.back() == '\n') message.pop_back();
        if (ranges.size() > 1)
          message.append("\n").append(describe_ranges(ranges, plc.num_facets()));
        throw Failure{kExitBadInput, message};
      }
      case MeshError::Kind::Empty:
      case MeshError::Kind::Surface:
        throw Failure{kExitBadInput, message};
      case MeshError::Kind::Fill:
        throw Failure{kExitInternal, message};
    }
    throw Failure{kExitInternal, message};
  }
  const MeshStats& st = run.result.stats;
  run.phases.add("check", st.check_seconds);
  run.phases.add("surface", st.surface_seconds);
  run.phases.add("classify", st.classify_seconds);
  run.phases.add("fill", st.fill_seconds);

#ifdef DELMESH_HAVE_REFINE
  if (refine_request.any()) {
    log.stage("refine");
    RefineOptions ro;
    ro.radius_edge_bound = refine_request.radius_edge;
    ro.max_volume = refine_request.max_volume;
    ro.sliver_dihedral_degrees = refine_request.sliver_angle;
    if (!refine_request.input_sizes.empty()) {
      const std::vector<VertexId>& iv = run.result.input_vertex;
      if (refine_request.input_sizes.size() != iv.size())
        throw Failure{kExitBadInput, source + ": --size gives " +
                                         std::to_string(refine_request.input_sizes.size()) +
                                         " sizes for " + std::to_string(iv.size()) +
                                         " input points"};
      ro.vertex_size.assign(run.result.mesh.num_vertices(), 0);
      for (std::size_t i = 0; i < iv.size(); ++i)
        if (iv[i] != kNone && iv[i] < ro.vertex_size.size())
          ro.vertex_size[iv[i]] = refine_request.input_sizes[i];
    }
    Stopwatch refine_watch;
    try {
      run.refine_stats = refine(run.result, ro);
    } catch (const std::invalid_argument& e) {
      throw Failure{kExitBadInput, source + ": refinement: " + e.what()};
    }
    run.refined = true;
    run.phases.add("refine", refine_watch.seconds());
  }
#endif
#ifdef DELMESH_HAVE_IMPROVE
  if (run.refined && refine_request.improve) {
    log.stage("improve");
    ImproveOptions io;
    io.min_dihedral_degrees = refine_request.min_dihedral;
    io.time_budget_seconds = refine_request.improve_time;
    Stopwatch improve_watch;
    try {
      run.improve_stats = improve(run.result, io);
    } catch (const std::invalid_argument& e) {
      throw Failure{kExitBadInput, source + ": improvement: " + e.what()};
    }
    run.improved = true;
    const ImproveStats& is = run.improve_stats;
    run.delaunay = is.flips23 + is.flips32 + is.flips44 + is.edge_removals +
                       is.multi_face_removals + is.smoothed + is.perturbed + is.inserted ==
                   0;
    run.phases.add("improve", improve_watch.seconds());
  }
#endif

  log.stage("quality");
  Stopwatch quality_watch;
  run.quality = quality_report(run.result.mesh);
  run.phases.add("quality", quality_watch.seconds());

  if (check) {
    log.stage("verify");
    Stopwatch check_watch;
    ConformityCheckOptions co;
    co.check_delaunay = run.delaunay;
    const CheckResult r = check_mesh_conformity(run.result, plc, co);
    run.checked = true;
    run.problems = r.ok() ? "" : r.message();
    run.phases.add("verify", check_watch.seconds());
  }
}

void require_mesh_format(const std::string& path) {
  if (!io::mesh_format_for(path)) {
    throw Failure{kExitWriteError,
                  path + ": unknown mesh format; expected .vtu, .msh, .mesh, .node, .ele or .face"};
  }
}

std::vector<std::string> write_mesh_result(const MeshResult& result, const std::string& path) {
  const io::BoundaryFaces faces = io::boundary_faces(result.mesh, result.face_marker);
  switch (*io::mesh_format_for(path)) {
    case io::MeshFormat::Vtu:
      io::write_vtu(result.mesh, path, &faces);
      return {path};
    case io::MeshFormat::Gmsh:
      io::write_msh(result.mesh, path, &faces);
      return {path};
    case io::MeshFormat::Medit:
      io::write_medit(result.mesh, path, &faces);
      return {path};
    case io::MeshFormat::TetGen: {
      const std::string base = path.substr(0, path.rfind('.'));
      io::write_tetgen(result.mesh, base);
      io::write_tetgen_face(result.mesh, base + ".face", &faces);
      return {base + ".node", base + ".ele", base + ".face"};
    }
  }
  return {};
}

void add_mesh_rows(TextTable& table, const Plc& plc, const MeshRun& run, const RegionNamer& name) {
  const MeshResult& r = run.result;
  const MeshStats& st = r.stats;
  table.row("input", count_of(plc.num_points(), "points, ") +
                         count_of(plc.num_facets(), "facets, ") +
                         count_of(plc.num_segments(), "segments"));
  table.row("", count_of(plc.regions.size(), "region seeds, ") +
                    count_of(plc.num_holes(), "holes, ") +
                    count_of(plc.num_extra_points(), "extra points"));
  table.row("merged", count_of(st.merged_duplicates, "duplicate points, ") +
                          count_of(st.removed_facets, "repeated facets"));
  if (st.extra_points) {
    table.row("extra points", std::to_string(st.extra_points_used) + " of " +
                                  std::to_string(st.extra_points) + " inside the domain");
  }
  table.row("Steiner points", count_of(st.segment_steiner, "on segments, ") +
                                  count_of(st.facet_steiner, "in facets"));
  table.row("surface",
            count_of(st.surface_triangles, "triangles, ") + count_of(st.delaunay_rounds, "rounds"));
  if (run.refined) {
    const RefineStats& rs = run.refine_stats;
    table.row("refinement", count_of(rs.volume_points, "circumcentres, ") +
                                count_of(rs.facet_points, "facet and ") +
                                count_of(rs.segment_points, "segment splits"));
    table.row("", count_of(rs.remaining_bad, "tets left above the bound") +
                      (rs.steiner_limit_reached ? " (Steiner point limit reached)" : ""));
  }
  if (run.improved) {
    const ImproveStats& is = run.improve_stats;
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
  for (const RegionSummary& reg : r.regions) {
    std::string label = "region " + std::to_string(reg.id);
    std::string value = count_of(reg.tets, "tets, volume ") + number(reg.volume);
    if (name) {
      const std::string n = name(reg.id);
      if (!n.empty()) value += "  (" + n + ")";
    }
    table.row(std::move(label), std::move(value));
  }
  const QualityReport& q = run.quality;
  table.row("dihedral",
            number(q.min_dihedral, "%.2f") + " .. " + number(q.max_dihedral, "%.2f") + " degrees");
  table.row("radius-edge", "max " + number(q.max_radius_edge, "%.4g") + ", mean " +
                               number(q.mean_radius_edge, "%.4g"));
  for (const auto& [phase, seconds] : run.phases.list) table.row(phase, format_seconds(seconds));
  table.row("total", format_seconds(run.phases.total()));
  table.row("peak memory", format_bytes(peak_rss_bytes()));
  for (std::size_t k = 0; k < kNumPlcProblemKinds; ++k) {
    if (const std::size_t n = r.input_report.counts[k]) {
      table.row("input warning",
                std::to_string(n) + " " + to_string(static_cast<PlcProblemKind>(k)));
    }
  }
  for (const std::string& w : r.warnings) table.row("warning", w);
  for (const std::string& f : run.written) table.row("wrote", f);
  if (!run.delaunay)
    table.row("Delaunay", "no: improvement changed the mesh (mesh --delaunay keeps it)");
  if (run.checked) table.row("valid", run.problems.empty() ? "yes" : "NO");
}

void add_mesh_json(JsonObject& json, const Plc& plc, const MeshRun& run, const RegionNamer& name) {
  const MeshResult& r = run.result;
  const MeshStats& st = r.stats;
  json.add("points", std::uint64_t{plc.num_points()})
      .add("facets", std::uint64_t{plc.num_facets()})
      .add("segments", std::uint64_t{plc.num_segments()})
      .add("region_seeds", std::uint64_t{plc.regions.size()})
      .add("holes", std::uint64_t{plc.num_holes()})
      .add("extra_points", std::uint64_t{st.extra_points})
      .add("extra_points_used", std::uint64_t{st.extra_points_used})
      .add("merged_duplicates", std::uint64_t{st.merged_duplicates})
      .add("removed_facets", std::uint64_t{st.removed_facets})
      .add("segment_steiner", std::uint64_t{st.segment_steiner})
      .add("facet_steiner", std::uint64_t{st.facet_steiner})
      .add("surface_triangles", std::uint64_t{st.surface_triangles})
      .add("delaunay_rounds", std::uint64_t{st.delaunay_rounds})
      .add("max_surface_deviation", st.max_surface_deviation)
      .add("vertices", std::uint64_t{st.vertices})
      .add("tets", std::uint64_t{st.tets});
  if (run.refined) {
    const RefineStats& rs = run.refine_stats;
    JsonObject o;
    o.add("volume_points", std::uint64_t{rs.volume_points})
        .add("facet_points", std::uint64_t{rs.facet_points})
        .add("segment_points", std::uint64_t{rs.segment_points})
        .add("rejected", std::uint64_t{rs.rejected})
        .add("tets_before", std::uint64_t{rs.tets_before})
        .add("remaining_bad", std::uint64_t{rs.remaining_bad})
        .add("sliver_points", std::uint64_t{rs.sliver_points})
        .add("lost_subfacets", std::uint64_t{rs.lost_subfacets})
        .add("lost_subsegments", std::uint64_t{rs.lost_subsegments})
        .add_bool("crossing", rs.crossing)
        .add_bool("handed_over", rs.handed_over)
        .add_bool("restarted", rs.restarted)
        .add("seconds", rs.seconds)
        .add_bool("steiner_limit_reached", rs.steiner_limit_reached);
    json.add_raw("refine", o.str());
  }
  if (run.improved) {
    const ImproveStats& is = run.improve_stats;
    auto counts = [](const std::array<std::size_t, 3>& b) {
      std::string text = "[";
      for (std::size_t i = 0; i < b.size(); ++i) {
        if (i) text += ',';
        text += std::to_string(b[i]);
      }
      text += ']';
      return text;
    };
    JsonObject o;
    o.add("min_dihedral_before", is.min_dihedral_before)
        .add("min_dihedral_after", is.min_dihedral_after)
        .add_raw("below_5_10_15_before", counts(is.below_before))
        .add_raw("below_5_10_15_after", counts(is.below_after))
        .add("bad_before", std::uint64_t{is.bad_before})
        .add("bad_after", std::uint64_t{is.bad_after})
        .add("flips23", std::uint64_t{is.flips23})
        .add("flips32", std::uint64_t{is.flips32})
        .add("flips44", std::uint64_t{is.flips44})
        .add("edge_removals", std::uint64_t{is.edge_removals})
        .add("multi_face_removals", std::uint64_t{is.multi_face_removals})
        .add("smoothed", std::uint64_t{is.smoothed})
        .add("perturbed", std::uint64_t{is.perturbed})
        .add("inserted", std::uint64_t{is.inserted})
        .add("passes", std::uint64_t(is.passes))
        .add_bool("time_budget_reached", is.time_budget_reached)
        .add("tets_before", std::uint64_t{is.tets_before})
        .add("seconds", is.seconds);
    json.add_raw("improvement", o.str());
  }
  json.add_bool("delaunay", run.delaunay);
  std::string regions = "[";
  for (const RegionSummary& reg : r.regions) {
    JsonObject o;
    o.add_raw("id", std::to_string(reg.id)).add("attribute", reg.attribute);
    if (name) {
      const std::string n = name(reg.id);
      if (!n.empty()) o.add("name", n);
    }
    o.add("tets", std::uint64_t{reg.tets}).add("volume", reg.volume);
    if (const RegionQuality* rq = region_quality(run.quality, reg.id)) {
      o.add("min_dihedral", rq->min_dihedral)
          .add("max_dihedral", rq->max_dihedral)
          .add("max_radius_edge", rq->max_radius_edge);
    }
    if (regions.size() > 1) regions += ',';
    regions += o.str();
  }
  json.add_raw("regions", regions + "]");
  JsonObject quality;
  quality.add("min_dihedral", run.quality.min_dihedral)
      .add("max_dihedral", run.quality.max_dihedral)
      .add("max_radius_edge", run.quality.max_radius_edge)
      .add("mean_radius_edge", run.quality.mean_radius_edge)
      .add("min_radius_ratio", run.quality.min_radius_ratio);
  json.add_raw("quality", quality.str());
  JsonObject seconds;
  for (const auto& [phase, s] : run.phases.list) seconds.add(phase, s);
  seconds.add("total", run.phases.total());
  json.add_raw("seconds", seconds.str());
  json.add("peak_rss_bytes", peak_rss_bytes());
  JsonObject input_warnings;
  for (std::size_t k = 0; k < kNumPlcProblemKinds; ++k) {
    if (const std::size_t n = r.input_report.counts[k]) {
      input_warnings.add(to_string(static_cast<PlcProblemKind>(k)), std::uint64_t{n});
    }
  }
  json.add_raw("input_warnings", input_warnings.str());
  json.add_raw("warnings", json_array(r.warnings));
  json.add_raw("outputs", json_array(run.written));
  if (run.checked) json.add_bool("valid", run.problems.empty());
}

}  // namespace delmesh::cli
