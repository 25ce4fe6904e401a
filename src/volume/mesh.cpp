// The mesh() pipeline: input check, conforming surface, classification, fill (mesh.hpp).

#include "delmesh/volume/mesh.hpp"

#include <chrono>
#include <cstring>
#include <numeric>
#include <string>

#include "delmesh/delaunay/delaunay.hpp"
#include "delmesh/surface/conforming_surface.hpp"
#include "mesh/stopwatch.hpp"
#include "volume/volume_detail.hpp"

namespace delmesh {
MeshResult mesh(const Plc& plc, const MeshOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  MeshResult res;
  res.stats.input_points = plc.num_points();

  // 1. check: the caller's Plc is checked as given, so the report names its own indices; the
  // checks compare vertices after merging exact duplicates and skip repeated facets.
  auto t0 = std::chrono::steady_clock::now();
  if (options.progress) options.progress("check", 0, 0);
  try {
    res.input_report = require_valid_plc(plc, options.plc_check);
  } catch (const PlcError& e) {
    throw MeshError(MeshError::Kind::InvalidInput, std::string("invalid input: ") + e.what(),
                    e.report());
  }
  volume_detail::InputMaps maps;
  // The check counted every exact duplicate vertex and repeated facet: without any, merging and
  // removing would copy the input unchanged (two copies of every array, in fresh memory).
  Plc cleaned;
  const Plc* clean_ptr = &plc;
  if (res.input_report.count(PlcProblemKind::DuplicateVertex) == 0 &&
      res.input_report.count(PlcProblemKind::DuplicateFacet) == 0) {
    maps.caller_facet.resize(plc.num_facets());
    std::iota(maps.caller_facet.begin(), maps.caller_facet.end(), 0u);
    maps.caller_point.resize(plc.num_points());
    std::iota(maps.caller_point.begin(), maps.caller_point.end(), 0u);
  } else {
    MergedPlc merged = merge_duplicate_vertices(plc);
    std::vector<std::uint32_t> kept;
    cleaned = remove_duplicate_facets(merged.plc, &kept);
    clean_ptr = &cleaned;
    maps.caller_facet = std::move(kept);
    maps.caller_point = std::move(merged.old_to_new);
    res.stats.merged_duplicates = merged.num_merged;
  }
  const Plc& clean = *clean_ptr;
  maps.caller_facet_marker = plc.facet_markers;
  res.stats.removed_facets = plc.num_facets() - clean.num_facets();
  res.stats.check_seconds = seconds_since(t0);

  // 2. surface.
  t0 = std::chrono::steady_clock::now();
  if (options.progress) options.progress("surface", 0, 0);
  ConformingOptions copt;
  copt.feature_angle_degrees = options.feature_angle_degrees;
  copt.max_steiner_points = options.max_steiner_points;
  if (options.progress) {
    // The conforming surface reports its local passes ("conform": iteration, Steiner points so
    // far), its Delaunay rounds ("conform": round, 0) and batches of facet triangulations; the
    // stage reports (Steiner points so far, round) on every one of them.
    copt.progress = [&options, steiner = std::size_t{0}, round = std::size_t{0}](
                        const char* step, std::size_t done, std::size_t total) mutable {
      if (std::strcmp(step, "conform") == 0) {
        if (total > 0) {
          steiner = total;
        } else {
          round = done;
        }
      }
      options.progress("surface", steiner, round);
    };
  }
  ConformingSurface surface;
  try {
    surface = conforming_surface(clean, copt);
  } catch (const ConformingError& e) {
    throw MeshError(MeshError::Kind::Surface, std::string("conforming surface: ") + e.what());
  } catch (const DegenerateInputError& e) {
    throw MeshError(MeshError::Kind::Surface, std::string("conforming surface: ") + e.what());
  } catch (const InvalidInputError& e) {
    throw MeshError(MeshError::Kind::Surface, std::string("conforming surface: ") + e.what());
  }
  res.stats.surface_seconds = seconds_since(t0);

  // 3-4. classify and fill.
  volume_detail::classify_and_fill(surface, clean, maps, options, res);
  res.stats.total_seconds = seconds_since(t_start);
  return res;
}

}  // namespace delmesh
