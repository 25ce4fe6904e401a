#pragma once
/// \file
/// Quality statistics of a tetrahedral mesh: element counts, extreme and mean shape measures,
/// histograms, per-region summaries; as a struct, as TetGen-style text (the `-V` statistics
/// block users know: smallest/largest dihedral, ratios, histograms) and as JSON.
///
/// One pass over the tet slots, skipping deleted and ghost tets; per tet one
/// `geom::tet_quality` call. The only per-tet storage is one double per tet (its smallest
/// dihedral angle) for the percentiles, selected in linear time. Shape measures are computed in
/// plain double arithmetic (measures.hpp has their error bounds); the counts of inverted and flat
/// tets use the sign of that floating-point volume, so they are diagnostics, not exact orientation
/// tests (the validity checker, check.hpp, does those exactly).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "delmesh/error.hpp"
#include "delmesh/mesh/tet_mesh.hpp"

namespace delmesh {

/// Per-region summary (only when `TetMesh::tet_region` is in use).
struct RegionQuality {
  std::int32_t region = 0;  ///< the tag in tet_region
  std::size_t num_tets = 0;
  double volume = 0;        ///< sum of signed volumes
  double min_dihedral = 0;  ///< degrees
  double max_dihedral = 0;  ///< degrees
  double max_radius_edge = 0;
};

struct QualityReport {
  // --- counts -------------------------------------------------------------------------------
  std::size_t num_vertices = 0;       ///< mesh.num_vertices(): every stored vertex
  std::size_t num_used_vertices = 0;  ///< vertices of at least one real tet
  std::size_t num_tets = 0;           ///< real tets: live, not ghost
  std::size_t num_ghost_tets = 0;     ///< live ghost tets (hull closure), not in any statistic
  std::size_t num_inverted = 0;       ///< real tets with negative computed volume
  std::size_t num_flat = 0;           ///< real tets with zero computed volume
  /// Live non-ghost slots with a vertex id >= num_vertices (a malformed mesh): skipped.
  std::size_t num_invalid_tets = 0;
  /// Sorted by region tag; empty when the mesh has no region tags.
  std::vector<RegionQuality> regions;

  // --- extremes and means over the real tets (all zero for a mesh without tets) -------------
  double min_volume = 0, max_volume = 0, total_volume = 0;  ///< signed volumes
  double shortest_edge = 0, longest_edge = 0;               ///< over all edges of real tets
  double min_dihedral = 0, max_dihedral = 0;                ///< degrees
  /// Circumradius / shortest edge. A flat tet's ratio is +inf: it counts in the maximum and in
  /// the last histogram bin but not in the mean (the mean is over non-flat tets).
  double min_radius_edge = 0, max_radius_edge = 0, mean_radius_edge = 0;
  /// 3 r_in / R_circ in [0, 1], 1 for the regular tet (flat tets contribute 0).
  double min_radius_ratio = 0, mean_radius_ratio = 0;

  // --- low tail of the per-tet smallest dihedral angle (the numbers compared across meshers) --
  /// Nearest-rank percentiles of the per-tet smallest dihedral angle, degrees: the p-th
  /// percentile of n tets is the k-th smallest value with k = ceil(p n / 100), so at least p% of
  /// the tets have a smallest angle at or below it. With fewer than 100 tets the 1st percentile
  /// is the minimum. A NaN angle (non-finite coordinates) ranks as 0.
  double min_dihedral_p1 = 0, min_dihedral_p5 = 0;
  /// Thresholds, degrees, of `num_min_dihedral_below`.
  static constexpr std::array<double, 3> kLowAngleThresholds = {5, 10, 15};
  /// num_min_dihedral_below[i]: tets whose smallest dihedral angle is below
  /// kLowAngleThresholds[i] (strictly; NaN counts as below).
  std::array<std::size_t, kLowAngleThresholds.size()> num_min_dihedral_below{};

  // --- histograms -----------------------------------------------------------------------------
  /// 5-degree bins [0,5), [5,10), ..., [175,180]: bin i counts tets whose angle is in
  /// [5i, 5i+5). A tet's smallest dihedral is at most 70.53° (acos 1/3), its largest at least
  /// that, so the two histograms occupy the low and the high bins.
  static constexpr int kAngleBins = 36;
  std::array<std::size_t, kAngleBins> min_dihedral_histogram{};  ///< per-tet smallest angle
  std::array<std::size_t, kAngleBins> max_dihedral_histogram{};  ///< per-tet largest angle

  /// Radius-edge bins: bin 0 is [sqrt(6)/4, 0.7) (sqrt(6)/4 = 0.612 is the minimum), bin i is
  /// [kRadiusEdgeBounds[i-1], kRadiusEdgeBounds[i]), the last bin is [10, inf].
  static constexpr std::array<double, 10> kRadiusEdgeBounds = {0.7, 0.8, 0.9, 1.0, 1.2,
                                                               1.5, 2.0, 3.0, 5.0, 10.0};
  std::array<std::size_t, kRadiusEdgeBounds.size() + 1> radius_edge_histogram{};

  /// Radius-ratio bins of width 0.1: bin i is [0.1 i, 0.1 i + 0.1), the last one includes 1.
  static constexpr int kRadiusRatioBins = 10;
  std::array<std::size_t, kRadiusRatioBins> radius_ratio_histogram{};
};

/// Quality statistics of the real tets of `mesh`. O(slots + vertices) time; one double per
/// real tet of scratch memory (for the percentiles).
/// Throws delmesh::Error (InvalidArgument) when the per-tet arrays disagree in size (tet_vertices
/// shorter than 4 per slot, or tet_region non-empty with a size other than the slot count).
QualityReport quality_report(const TetMesh& mesh);

/// A multi-line, human-readable summary in the style of TetGen's quality statistics.
std::string format_quality_report(const QualityReport& report);

/// The report as one JSON object (keys as the struct fields; histograms as arrays with their
/// bin bounds; non-finite numbers as null).
std::string quality_report_json(const QualityReport& report);

}  // namespace delmesh
