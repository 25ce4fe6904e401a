#include "apps/cli/triangulate.hpp"

#include <span>

#include "apps/cli/commands.hpp"
#include "delmesh/front/delaunay_front.hpp"
#include "delmesh/mesh/check.hpp"

namespace delmesh::cli {

DelaunayResult triangulate(const std::vector<double>& xyz, const std::string& algorithm,
                           const std::string& source, Phases& phases) {
  const std::size_t n = xyz.size() / 3;
  if (n < 4) {
    throw Failure{kExitBadInput, source + ": " + std::to_string(n) +
                                     (n == 1 ? " point" : " points") +
                                     "; a tetrahedralization needs at least 4"};
  }
  try {
    DelaunayResult result;
    if (algorithm == "front") {
      FrontStats front;
      result = delaunay_front(std::span<const double>(xyz), {}, {}, &front);
      phases.add("sort", result.stats.sort_seconds);
      phases.add("insert", result.stats.insert_seconds);
      phases.add("octree", front.octree_seconds);
      phases.add("front", front.fill_seconds);
    } else {
      result = delaunay(std::span<const double>(xyz));
      phases.add("sort", result.stats.sort_seconds);
      phases.add("insert", result.stats.insert_seconds);
    }
    return result;
  } catch (const DegenerateInputError& e) {
    throw Failure{kExitBadInput, source + ": " + e.what()};
  }
}

Counts count(const DelaunayResult& result) {
  Counts c;
  const TetMesh& m = result.mesh;
  c.points = m.num_vertices();
  for (std::size_t i = 0; i < result.duplicate_of.size(); ++i) {
    c.duplicates += result.duplicate_of[i] != i;
  }
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t)) continue;
    if (m.is_ghost(t)) {
      ++c.hull_faces;
    } else {
      ++c.tets;
    }
  }
  return c;
}

std::string check_result(const DelaunayResult& result, Phases& phases) {
  Stopwatch watch;
  CheckResult r = check(result.mesh, CheckLevel::Delaunay);
  if (r.ok()) r = check_point_set_triangulation(result.mesh, result.duplicate_of);
  phases.add("check", watch.seconds());
  return r.ok() ? std::string() : r.message();
}

void add_rows(TextTable& table, const Counts& counts, const Phases& phases) {
  table.row("points", std::to_string(counts.points));
  table.row("duplicates", std::to_string(counts.duplicates));
  table.row("tetrahedra", std::to_string(counts.tets));
  table.row("hull faces", std::to_string(counts.hull_faces));
  for (const auto& [name, seconds] : phases.list) table.row(name, format_seconds(seconds));
  table.row("total", format_seconds(phases.total()));
  table.row("peak memory", format_bytes(peak_rss_bytes()));
}

void add_json(JsonObject& json, const Counts& counts, const Phases& phases) {
  json.add("points", std::uint64_t(counts.points))
      .add("duplicates", std::uint64_t(counts.duplicates))
      .add("tets", std::uint64_t(counts.tets))
      .add("hull_faces", std::uint64_t(counts.hull_faces));
  JsonObject seconds;
  for (const auto& [name, s] : phases.list) seconds.add(name, s);
  seconds.add("total", phases.total());
  json.add_raw("seconds", seconds.str());
  json.add("peak_rss_bytes", peak_rss_bytes());
}

}  // namespace delmesh::cli
