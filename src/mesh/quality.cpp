#include "delmesh/mesh/quality.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>
#include <unordered_map>

#include "delmesh/error.hpp"
#include "delmesh/geom/measures.hpp"

namespace delmesh {

namespace {

/// Histogram bins; the range checks come before the conversion to int, which is undefined for
/// NaN and out-of-range values (non-finite coordinates).
int angle_bin(double deg) {
  if (!(deg > 0)) return 0;
  if (!(deg < 180)) return QualityReport::kAngleBins - 1;
  return std::min(static_cast<int>(deg / 5.0), QualityReport::kAngleBins - 1);
}

int radius_edge_bin(double r) {
  const auto& ub = QualityReport::kRadiusEdgeBounds;
  int b = 0;
  while (b < static_cast<int>(ub.size()) && !(r < ub[b])) ++b;  // NaN lands in the last bin
  return b;
}

int radius_ratio_bin(double r) {
  if (!(r > 0)) return 0;
  if (!(r < 1)) return QualityReport::kRadiusRatioBins - 1;
  return std::min(static_cast<int>(r * QualityReport::kRadiusRatioBins),
                  QualityReport::kRadiusRatioBins - 1);
}

/// Region tag -> index into the report's region list. Consecutive tets usually share a
/// region, so the last hit is checked before the hash map.
class RegionIndex {
 public:
  RegionQuality& get(std::vector<RegionQuality>& regions, std::int32_t tag) {
    if (last_ != kNoIndex && regions[last_].region == tag) return regions[last_];
    auto [it, inserted] = index_.try_emplace(tag, regions.size());
    if (inserted) {
      RegionQuality r;
      r.region = tag;
      r.min_dihedral = HUGE_VAL;
      r.max_dihedral = -HUGE_VAL;
      regions.push_back(r);
    }
    last_ = it->second;
    return regions[last_];
  }

 private:
  static constexpr std::size_t kNoIndex = ~std::size_t(0);
  std::unordered_map<std::int32_t, std::size_t> index_;
  std::size_t last_ = kNoIndex;
};

void appendf(std::string& s, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
void appendf(std::string& s, const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (n > 0) s.append(buf, std::min<std::size_t>(static_cast<std::size_t>(n), sizeof buf - 1));
}

/// A JSON number, or null for inf/NaN (JSON has neither).
std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

template <std::size_t N>
std::string json_array(const std::array<std::size_t, N>& a) {
  std::string s = "[";
  for (std::size_t i = 0; i < N; ++i) {
    if (i) s += ',';
    s += std::to_string(a[i]);
  }
  return s + "]";
}

}  // namespace

QualityReport quality_report(const TetMesh& mesh) {
  QualityReport r;
  r.num_vertices = mesh.num_vertices();
  std::vector<std::uint8_t> used(r.num_vertices, 0);
  const std::size_t slots = mesh.num_tet_slots();
  const bool with_regions = !mesh.tet_region.empty();
  if (with_regions && mesh.tet_region.size() != slots)
    throw Error(ErrorKind::InvalidArgument,
                "quality_report: tet_region has " + std::to_string(mesh.tet_region.size()) +
                    " entries for " + std::to_string(slots) + " tet slots");
  if (mesh.tet_vertices.size() < 4 * slots)
    throw Error(ErrorKind::InvalidArgument,
                "quality_report: tet_vertices has " + std::to_string(mesh.tet_vertices.size()) +
                    " entries for " + std::to_string(slots) + " tet slots");
  const std::size_t nv = r.num_vertices;
  RegionIndex region_index;

  double min_vol = HUGE_VAL, max_vol = -HUGE_VAL, total_vol = 0;
  double min_edge = HUGE_VAL, max_edge = 0;
  double min_dih = HUGE_VAL, max_dih = -HUGE_VAL;
  double min_re = HUGE_VAL, max_re = 0, sum_re = 0;
  double min_rr = HUGE_VAL, sum_rr = 0;
  std::size_t finite_re = 0;
  std::vector<double> min_angles;  // per real tet, for the percentiles
  min_angles.reserve(slots);

  for (std::size_t t = 0; t < slots; ++t) {
    if (mesh.tet_flags[t] & kTetDeleted) continue;
    const VertexId* v = &mesh.tet_vertices[4 * t];
    if (v[3] == kGhost) {
      ++r.num_ghost_tets;
      continue;
    }
    if (v[0] >= nv || v[1] >= nv || v[2] >= nv || v[3] >= nv) {
      ++r.num_invalid_tets;
      continue;
    }
    ++r.num_tets;
    used[v[0]] = used[v[1]] = used[v[2]] = used[v[3]] = 1;
    const auto q =
        geom::tet_quality(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3]));

    if (q.volume < 0) ++r.num_inverted;
    if (q.volume == 0) ++r.num_flat;
    min_vol = std::min(min_vol, q.volume);
    max_vol = std::max(max_vol, q.volume);
    total_vol += q.volume;
    min_edge = std::min(min_edge, q.shortest_edge);
    max_edge = std::max(max_edge, q.longest_edge);
    min_dih = std::min(min_dih, q.min_dihedral);
    max_dih = std::max(max_dih, q.max_dihedral);
    min_re = std::min(min_re, q.radius_edge_ratio);
    max_re = std::max(max_re, q.radius_edge_ratio);
    if (std::isfinite(q.radius_edge_ratio)) {
      sum_re += q.radius_edge_ratio;
      ++finite_re;
    }
    min_rr = std::min(min_rr, q.radius_ratio);
    sum_rr += q.radius_ratio;
    // NaN would break the strict weak order of the selection below; it ranks as the worst.
    min_angles.push_back(std::isnan(q.min_dihedral) ? 0.0 : q.min_dihedral);
    for (std::size_t i = 0; i < QualityReport::kLowAngleThresholds.size(); ++i)
      if (!(q.min_dihedral >= QualityReport::kLowAngleThresholds[i])) ++r.num_min_dihedral_below[i];

    ++r.min_dihedral_histogram[angle_bin(q.min_dihedral)];
    ++r.max_dihedral_histogram[angle_bin(q.max_dihedral)];
    ++r.radius_edge_histogram[radius_edge_bin(q.radius_edge_ratio)];
    ++r.radius_ratio_histogram[radius_ratio_bin(q.radius_ratio)];

    if (with_regions) {
      RegionQuality& g = region_index.get(r.regions, mesh.tet_region[t]);
      ++g.num_tets;
      g.volume += q.volume;
      g.min_dihedral = std::min(g.min_dihedral, q.min_dihedral);
      g.max_dihedral = std::max(g.max_dihedral, q.max_dihedral);
      g.max_radius_edge = std::max(g.max_radius_edge, q.radius_edge_ratio);
    }
  }

  for (std::uint8_t u : used) r.num_used_vertices += u;
  std::sort(r.regions.begin(), r.regions.end(),
            [](const RegionQuality& a, const RegionQuality& b) { return a.region < b.region; });
  if (r.num_tets == 0) return r;
  r.min_volume = min_vol;
  r.max_volume = max_vol;
  r.total_volume = total_vol;
  r.shortest_edge = min_edge;
  r.longest_edge = max_edge;
  r.min_dihedral = min_dih;
  r.max_dihedral = max_dih;
  r.min_radius_edge = min_re;
  r.max_radius_edge = max_re;
  r.mean_radius_edge = finite_re ? sum_re / static_cast<double>(finite_re) : HUGE_VAL;
  r.min_radius_ratio = min_rr;
  r.mean_radius_ratio = sum_rr / static_cast<double>(r.num_tets);

  // Nearest rank k = ceil(p n / 100) in 1..n; the 5th percentile's selection leaves the k1 - 1
  // smaller values in front of it, so the 1st percentile is selected among those.
  const std::size_t n = min_angles.size();
  const std::size_t k5 = std::max<std::size_t>(1, (5 * n + 99) / 100);
  const std::size_t k1 = std::max<std::size_t>(1, (n + 99) / 100);
  std::nth_element(min_angles.begin(), min_angles.begin() + static_cast<std::ptrdiff_t>(k5 - 1),
                   min_angles.end());
  r.min_dihedral_p5 = min_angles[k5 - 1];
  std::nth_element(min_angles.begin(), min_angles.begin() + static_cast<std::ptrdiff_t>(k1 - 1),
                   min_angles.begin() + static_cast<std::ptrdiff_t>(k5));
  r.min_dihedral_p1 = min_angles[k1 - 1];
  return r;
}

std::string format_quality_report(const QualityReport& r) {
  std::string s;
  s += "Mesh quality statistics:\n\n";
  appendf(s, "  Vertices: %zu (%zu used by tetrahedra)\n", r.num_vertices, r.num_used_vertices);
  appendf(s, "  Tetrahedra: %zu", r.num_tets);
  if (r.num_inverted || r.num_flat)
    appendf(s, "  (%zu inverted, %zu flat)", r.num_inverted, r.num_flat);
  s += '\n';
  if (r.num_invalid_tets)
    appendf(s, "  Skipped %zu tets with out-of-range vertex ids\n", r.num_invalid_tets);
  if (r.num_tets == 0) return s;
  s += '\n';
  appendf(s, "  Smallest volume:    %14.6g   |  Largest volume:     %14.6g\n", r.min_volume,
          r.max_volume);
  appendf(s, "  Total volume:       %14.6g\n", r.total_volume);
  appendf(s, "  Shortest edge:      %14.6g   |  Longest edge:       %14.6g\n", r.shortest_edge,
          r.longest_edge);
  appendf(s, "  Smallest dihedral:  %14.6g   |  Largest dihedral:   %14.6g\n", r.min_dihedral,
          r.max_dihedral);
  appendf(s, "  Smallest dihedral, 1st percentile: %.6g   |  5th percentile: %.6g\n",
          r.min_dihedral_p1, r.min_dihedral_p5);
  s += "  Tets with smallest dihedral";
  for (std::size_t i = 0; i < QualityReport::kLowAngleThresholds.size(); ++i)
    appendf(s, "%s < %g: %zu", i ? "  |" : "", QualityReport::kLowAngleThresholds[i],
            r.num_min_dihedral_below[i]);
  s += '\n';
  appendf(s, "  Smallest radius-edge ratio: %.6g   |  Largest: %.6g   |  Mean: %.6g\n",
          r.min_radius_edge, r.max_radius_edge, r.mean_radius_edge);
  appendf(s, "  Smallest radius ratio:      %.6g   |  Mean: %.6g\n", r.min_radius_ratio,
          r.mean_radius_ratio);

  // Two-column histogram of the bins [first, last].
  const auto angle_histogram = [&s](const char* title,
                                    const std::array<std::size_t, QualityReport::kAngleBins>& h,
                                    int first, int last) {
    appendf(s, "\n  %s:\n", title);
    const int n = last - first + 1;
    const int rows = (n + 1) / 2;
    for (int i = 0; i < rows; ++i) {
      const int a = first + i, b = first + rows + i;
      appendf(s, "    %3d - %3d degrees: %10zu", 5 * a, 5 * a + 5, h[a]);
      if (b <= last) appendf(s, "   |  %3d - %3d degrees: %10zu", 5 * b, 5 * b + 5, h[b]);
      s += '\n';
    }
  };
  angle_histogram("Smallest dihedral angle per tet, histogram", r.min_dihedral_histogram, 0, 14);
  angle_histogram("Largest dihedral angle per tet, histogram", r.max_dihedral_histogram, 14,
                  QualityReport::kAngleBins - 1);

  s += "\n  Radius-edge ratio histogram:\n";
  {
    const auto& ub = QualityReport::kRadiusEdgeBounds;
    const int n = static_cast<int>(r.radius_edge_histogram.size());
    const int rows = (n + 1) / 2;
    const auto label = [&ub, n](int i) {
      char buf[32];
      if (i == 0)
        std::snprintf(buf, sizeof buf, "       < %5.2f", ub[0]);
      else if (i == n - 1)
        std::snprintf(buf, sizeof buf, "      >= %5.2f", ub[i - 1]);
      else
        std::snprintf(buf, sizeof buf, "%5.2f - %5.2f", ub[i - 1], ub[i]);
      return std::string(buf);
    };
    for (int i = 0; i < rows; ++i) {
      appendf(s, "    %s: %10zu", label(i).c_str(), r.radius_edge_histogram[i]);
      if (i + rows < n)
        appendf(s, "   |  %s: %10zu", label(i + rows).c_str(), r.radius_edge_histogram[i + rows]);
      s += '\n';
    }
  }

  s += "\n  Radius ratio histogram:\n";
  for (int i = 0; i < QualityReport::kRadiusRatioBins / 2; ++i) {
    const int b = i + QualityReport::kRadiusRatioBins / 2;
    appendf(s, "    %.1f - %.1f: %10zu   |  %.1f - %.1f: %10zu\n", 0.1 * i, 0.1 * i + 0.1,
            r.radius_ratio_histogram[i], 0.1 * b, 0.1 * b + 0.1, r.radius_ratio_histogram[b]);
  }

  if (!r.regions.empty()) {
    s += "\n  Regions:\n";
    s += "        region         tets          volume    min dihedral    max dihedral  "
         "max radius-edge\n";
    for (const auto& g : r.regions)
      appendf(s, "    %10d %12zu  %14.6g  %14.6g  %14.6g  %14.6g\n", g.region, g.num_tets, g.volume,
              g.min_dihedral, g.max_dihedral, g.max_radius_edge);
  }
  return s;
}

std::string quality_report_json(const QualityReport& r) {
  std::string s = "{";
  const auto key = [&s](const char* k) {
    if (s.size() > 1) s += ',';
    s += '"';
    s += k;
    s += "\":";
  };
  const auto num = [&](const char* k, double x) {
    key(k);
    s += json_number(x);
  };
  const auto count = [&](const char* k, std::size_t x) {
    key(k);
    s += std::to_string(x);
  };
  count("num_vertices", r.num_vertices);
  count("num_used_vertices", r.num_used_vertices);
  count("num_tets", r.num_tets);
  count("num_ghost_tets", r.num_ghost_tets);
  count("num_inverted", r.num_inverted);
  count("num_flat", r.num_flat);
  count("num_invalid_tets", r.num_invalid_tets);
  num("min_volume", r.min_volume);
  num("max_volume", r.max_volume);
  num("total_volume", r.total_volume);
  num("shortest_edge", r.shortest_edge);
  num("longest_edge", r.longest_edge);
  num("min_dihedral", r.min_dihedral);
  num("max_dihedral", r.max_dihedral);
  num("min_dihedral_p1", r.min_dihedral_p1);
  num("min_dihedral_p5", r.min_dihedral_p5);
  key("low_angle_thresholds");
  s += '[';
  for (std::size_t i = 0; i < QualityReport::kLowAngleThresholds.size(); ++i) {
    if (i) s += ',';
    s += json_number(QualityReport::kLowAngleThresholds[i]);
  }
  s += ']';
  key("num_min_dihedral_below");
  s += json_array(r.num_min_dihedral_below);
  num("min_radius_edge", r.min_radius_edge);
  num("max_radius_edge", r.max_radius_edge);
  num("mean_radius_edge", r.mean_radius_edge);
  num("min_radius_ratio", r.min_radius_ratio);
  num("mean_radius_ratio", r.mean_radius_ratio);
  key("dihedral_bin_width");
  s += "5";
  key("min_dihedral_histogram");
  s += json_array(r.min_dihedral_histogram);
  key("max_dihedral_histogram");
  s += json_array(r.max_dihedral_histogram);
  key("radius_edge_bounds");
  s += '[';
  for (std::size_t i = 0; i < QualityReport::kRadiusEdgeBounds.size(); ++i) {
    if (i) s += ',';
    s += json_number(QualityReport::kRadiusEdgeBounds[i]);
  }
  s += ']';
  key("radius_edge_histogram");
  s += json_array(r.radius_edge_histogram);
  key("radius_ratio_histogram");
  s += json_array(r.radius_ratio_histogram);
  key("regions");
  s += '[';
  for (std::size_t i = 0; i < r.regions.size(); ++i) {
    const auto& g = r.regions[i];
    if (i) s += ',';
    s += "{\"region\":" + std::to_string(g.region) + ",\"num_tets\":" + std::to_string(g.num_tets) +
         ",\"volume\":" + json_number(g.volume) +
         ",\"min_dihedral\":" + json_number(g.min_dihedral) +
         ",\"max_dihedral\":" + json_number(g.max_dihedral) +
         ",\"max_radius_edge\":" + json_number(g.max_radius_edge) + "}";
  }
  s += "]}";
  return s;
}

}  // namespace delmesh
