/// \file
/// Conforming surface: Steiner points on feature edges (midpoints, concentric shells), the
/// Steiner limit and the message that names where the points went.
/// docs/surface.md, "Refinement" 2.

#include <algorithm>
#include <cmath>
#include <string>

#include "delmesh/geom/constructions.hpp"
#include "delmesh/geom/predicates.hpp"
#include "surface/conforming_surface_impl.hpp"

namespace delmesh::conforming {

u32 Conformer::add_point(const double* p, SurfacePointKind kind) {
  const u32 id = u32(xyz_.size() / 3);
  xyz_.insert(xyz_.end(), p, p + 3);
  out_.point_kind.push_back(kind);
  stamp_.push_back(0);
  local_.push_back(0);
  ++steiner_;
  return id;
}

void Conformer::check_limit() {
  if (steiner_limit_ == 0) {
    // Automatic: generous for real inputs (they need a fraction of their size), yet reached in
    // seconds where splitting cannot end (surfaces closer than rounding, folds at tiny angles).
    steiner_limit_ =
        opt_.max_steiner_points != 0
            ? opt_.max_steiner_points
            : std::max<std::size_t>(20000, 20 * (plc_.num_points() + plc_.num_facets()));
  }
  if (steiner_ > steiner_limit_) {
    throw ConformingError("conforming_surface: more than " + std::to_string(steiner_limit_) +
                          " Steiner points; " + concentration() +
                          "; splitting that does not end means surfaces that nearly touch or "
                          "meet at a tiny angle there");
  }
}

std::string Conformer::concentration() const {
  std::string s;
  std::size_t best = 0;
  u32 where = kNo;
  for (u32 pid = 0; pid < patches_.size(); ++pid) {
    if (patches_[pid].steiner > best) best = patches_[pid].steiner, where = pid;
  }
  if (where != kNo) {
    s += "most facet points (" + std::to_string(best) + ") in facet " +
         std::to_string(patches_[where].facets[0]) + " near " +
         point_text(&xyz_[3 * std::size_t(patches_[where].facets.empty()
                                              ? 0
                                              : plc_.polygon(plc_.facet_first_polygon(
                                                    patches_[where].facets[0]))[0])]);
  }
  best = 0;
  where = kNo;
  for (u32 e = 0; e < edge_splits_.size(); ++e) {
    if (edge_splits_[e] > best) best = edge_splits_[e], where = e;
  }
  if (where != kNo) {
    if (!s.empty()) s += "; ";
    s += "most segment splits (" + std::to_string(best) + ") on the edge " +
         std::to_string(edge_ends_[2 * where]) + "-" + std::to_string(edge_ends_[2 * where + 1]) +
         " from " + point_text(&xyz_[3 * std::size_t(edge_ends_[2 * where])]) + " to " +
         point_text(&xyz_[3 * std::size_t(edge_ends_[2 * where + 1])]);
  }
  return s;
}

void Conformer::split_subseg(u32 s) {
  const u32 u = subs_[s].u, v = subs_[s].v;
  const double* pu = &xyz_[3 * std::size_t(u)];
  const double* pv = &xyz_[3 * std::size_t(v)];
  const bool iu = out_.point_kind[u] == SurfacePointKind::Input;
  const bool iv = out_.point_kind[v] == SurfacePointKind::Input;
  geom::Vec3 m;
  if (iu == iv) {
    m = geom::midpoint(pu, pv);
  } else {
    // Concentric shells (Ruppert 1995; Shewchuk 2002): split at a power-of-two distance from
    // the input vertex, the one nearest to half the length, so that subsegments near a vertex
    // where several feature edges meet at a small angle end at equal distances from it.
    const double* o = iu ? pu : pv;
    const double* w = iu ? pv : pu;
    const double len = geom::distance(o, w);
    const double d = std::ldexp(1.0, int(std::lround(std::log2(0.5 * len))));
    const double f = d / len;
    m = {o[0] + (w[0] - o[0]) * f, o[1] + (w[1] - o[1]) * f, o[2] + (w[2] - o[2]) * f};
  }
  for (int k = 0; k < 3; ++k) {
    if (std::abs(m[k]) < geom::kMinNonzeroCoordinate) m[k] = 0;
  }
  if ((m[0] == pu[0] && m[1] == pu[1] && m[2] == pu[2]) ||
      (m[0] == pv[0] && m[1] == pv[1] && m[2] == pv[2])) {
    throw ConformingError("conforming_surface: the subsegment " + point_text(pu) + " - " +
                          point_text(pv) + " is too short to split; " + concentration());
  }
  const u32 id = add_point(m.data(), SurfacePointKind::Segment);
  const u32 e = subs_[s].edge;
  ++edge_splits_[e];
  // deviation from the feature edge's line
  {
    const double* a = &xyz_[3 * std::size_t(edge_ends_[2 * e])];
    const double* b = &xyz_[3 * std::size_t(edge_ends_[2 * e + 1])];
    const geom::Vec3 ab = geom::sub(b, a), am = geom::sub(m.data(), a);
    const double dev = geom::norm(geom::cross(ab, am)) / geom::norm(ab);
    out_.stats.max_deviation = std::max(out_.stats.max_deviation, dev);
  }
  const u32 s2 = u32(subs_.size());
  subs_[s].v = id;
  subs_.push_back({id, v, e});
  for (u32 k = edge_patch_start_[e]; k < edge_patch_start_[e + 1]; ++k) {
    Patch& p = patches_[edge_patch_[k] & ~kToggleBit];
    p.segs.push_back(s2 | (edge_patch_[k] & kToggleBit));
    p.dirty = true;
  }
  ++out_.stats.segment_splits;
}

void Conformer::apply_splits(std::vector<u32>& subsegs) {
  std::sort(subsegs.begin(), subsegs.end());
  subsegs.erase(std::unique(subsegs.begin(), subsegs.end()), subsegs.end());
  for (u32 s : subsegs) split_subseg(s);
  subsegs.clear();
  check_limit();
}

}  // namespace delmesh::conforming
