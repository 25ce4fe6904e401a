/// report_json_members(): the report of a generated mesh as JSON (the keys of
/// `delmesh mesh --json`, docs/cli.md).

#include <array>
#include <string>

#include "delmesh/pipeline/generate.hpp"
#include "pipeline/json.hpp"

namespace delmesh {

namespace {

const RegionQuality* region_quality(const QualityReport& q, int id) {
  for (const RegionQuality& r : q.regions) {
    if (r.region == id) return &r;
  }
  return nullptr;
}

std::string counts_array(const std::array<std::size_t, 3>& b) {
  std::string text = "[";
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (i) text += ',';
    text += std::to_string(b[i]);
  }
  return text + "]";
}

std::string refine_json(const RefineStats& rs) {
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
  return o.str();
}

std::string improve_json(const ImproveStats& is) {
  JsonObject o;
  o.add("min_dihedral_before", is.min_dihedral_before)
      .add("min_dihedral_after", is.min_dihedral_after)
      .add_raw("below_5_10_15_before", counts_array(is.below_before))
      .add_raw("below_5_10_15_after", counts_array(is.below_after))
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
  return o.str();
}

}  // namespace

std::string report_json_members(const Mesh& mesh, const ReportExtras& extras) {
  const GenerateReport& rep = mesh.report();
  const MeshStats& st = rep.surface;
  JsonObject json;
  json.add("points", std::uint64_t{rep.input_points})
      .add("facets", std::uint64_t{rep.input_facets})
      .add("segments", std::uint64_t{rep.input_segments})
      .add("region_seeds", std::uint64_t{rep.region_seeds})
      .add("holes", std::uint64_t{rep.holes})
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
  if (rep.refined) json.add_raw("refine", refine_json(rep.refine));
  if (rep.improved) json.add_raw("improvement", improve_json(rep.improve));
  json.add_bool("delaunay", rep.delaunay);

  std::string regions = "[";
  for (const RegionSummary& reg : mesh.regions()) {
    JsonObject o;
    o.add_raw("id", std::to_string(reg.id)).add("attribute", reg.attribute);
    if (extras.region_name) {
      const std::string n = extras.region_name(reg.id);
      if (!n.empty()) o.add("name", n);
    }
    o.add("tets", std::uint64_t{reg.tets}).add("volume", reg.volume);
    if (const RegionQuality* rq = region_quality(rep.quality, reg.id)) {
      o.add("min_dihedral", rq->min_dihedral)
          .add("max_dihedral", rq->max_dihedral)
          .add("max_radius_edge", rq->max_radius_edge);
    }
    if (regions.size() > 1) regions += ',';
    regions += o.str();
  }
  json.add_raw("regions", regions + "]");

  JsonObject quality;
  quality.add("min_dihedral", rep.quality.min_dihedral)
      .add("max_dihedral", rep.quality.max_dihedral)
      .add("max_radius_edge", rep.quality.max_radius_edge)
      .add("mean_radius_edge", rep.quality.mean_radius_edge)
      .add("min_radius_ratio", rep.quality.min_radius_ratio);
  json.add_raw("quality", quality.str());

  JsonObject seconds;
  double total = 0;
  for (const auto* list : {&extras.stages_before, &rep.stages, &extras.stages_after}) {
    for (const StageTime& s : *list) {
      seconds.add(s.stage, s.seconds);
      total += s.seconds;
    }
  }
  seconds.add("total", total);
  json.add_raw("seconds", seconds.str());
  json.add("peak_rss_bytes", peak_memory_bytes());

  JsonObject input_warnings;
  for (std::size_t k = 0; k < kNumPlcProblemKinds; ++k) {
    if (const std::size_t n = rep.input_report.counts[k]) {
      input_warnings.add(to_string(static_cast<PlcProblemKind>(k)), std::uint64_t{n});
    }
  }
  json.add_raw("input_warnings", input_warnings.str());
  json.add("triple_lines", std::uint64_t{rep.input_report.triple_lines});
  json.add_raw("warnings", json_array(rep.warnings));
  json.add_raw("outputs", json_array(extras.outputs));
  if (rep.checked) json.add_bool("valid", rep.valid());
  return json.members();
}

}  // namespace delmesh
