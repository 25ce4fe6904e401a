/// \file
/// Conforming surface: Steiner points inside patches: circumcentres located by a walk in the
/// patch's triangulation, redirected to the subsegments they encroach, one per 2D cavity in a
/// batch; extra points adopted as patch vertices.

#include <cmath>
#include <cstdio>
#include <string>

#include "delmesh/geom/constructions.hpp"
#include "delmesh/geom/predicates.hpp"
#include "surface/conforming_surface_impl.hpp"

namespace delmesh::conforming {
namespace {

/// A facet point is not inserted closer than this fraction of its triangle's circumradius to a
/// point inserted into the same patch earlier in its batch (docs/surface.md, "Points of one
/// batch").
constexpr double kBatchSeparation = 0x1p-20;

std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

}  // namespace

/// Walks from triangle t of patch p towards `target` (2D); returns the triangle containing it,
/// or kNo with `crossed` = the subsegment met on the way (or kNo when the walk gave up).
u32 Conformer::walk(const Patch& p, u32 t, const double* target, u32& crossed) const {
  crossed = kNo;
  double c0[2];
  {
    double a[2], b[2], c[2];
    xy_of(p, p.tri[3 * t], a);
    xy_of(p, p.tri[3 * t + 1], b);
    xy_of(p, p.tri[3 * t + 2], c);
    c0[0] = (a[0] + b[0] + c[0]) / 3;
    c0[1] = (a[1] + b[1] + c[1]) / 3;
  }
  const std::size_t limit = p.tri.size() + 16;
  for (std::size_t step = 0; step < limit; ++step) {
    double v[3][2];
    for (int k = 0; k < 3; ++k) xy_of(p, p.tri[3 * t + k], v[k]);
    int exit = -1, fallback = -1;
    for (int e = 0; e < 3; ++e) {
      const double* a = v[(e + 1) % 3];
      const double* b = v[(e + 2) % 3];
      if (geom::orient2d(a, b, target) != Sign::Negative) continue;
      fallback = e;
      const Sign sa = geom::orient2d(c0, target, a), sb = geom::orient2d(c0, target, b);
      if (sa != sb || sa == Sign::Zero) {
        exit = e;
        break;
      }
    }
    if (exit < 0) exit = fallback;
    if (exit < 0) return t;
    if (p.tseg[3 * t + exit] != kNo || p.adj[3 * t + exit] == kNo) {
      crossed = p.tseg[3 * t + exit];
      return kNo;
    }
    t = p.adj[3 * t + exit] / 3;
  }
  return kNo;
}

bool Conformer::adopt_extra_point(u32 pid, u32 t) {
  // An extra point exactly in the triangle's plane and strictly inside it can only be a vertex
  // of the surface: it joins the patch (no circumcentre would ever remove it).
  Patch& p = patches_[pid];
  const u32* v = &p.tri[3 * t];
  const double* a = &xyz_[3 * std::size_t(v[0])];
  const double* b = &xyz_[3 * std::size_t(v[1])];
  const double* c = &xyz_[3 * std::size_t(v[2])];
  const geom::Vec3 cc = geom::triangle_circumcenter(a, b, c);
  const double r = geom::distance(a, cc.data());
  if (!std::isfinite(r)) return false;
  const std::size_t e0 = out_.num_input_points, e1 = e0 + out_.num_extra_points;
  u32 found = kNo;
  grid_.visit(cc.data(), r, [&](u32 i) {
    if (i < e0 || i >= e1 || adopted_[i - e0]) return true;
    const double* q = &xyz_[3 * std::size_t(i)];
    if (geom::orient3d(a, b, c, q) != Sign::Zero) return true;
    double xa[2], xb[2], xc[2], xq[2];
    xy_of(p, v[0], xa);
    xy_of(p, v[1], xb);
    xy_of(p, v[2], xc);
    xy_of(p, i, xq);
    if (geom::orient2d(xa, xb, xq) == Sign::Positive &&
        geom::orient2d(xb, xc, xq) == Sign::Positive &&
        geom::orient2d(xc, xa, xq) == Sign::Positive) {
      found = i;
      return false;
    }
    return true;
  });
  if (found == kNo) return false;
  adopted_[found - e0] = 1;
  p.points.push_back(found);
  p.dirty = true;
  return true;
}

/// Whether a point inserted into patch pid earlier in this batch lies within kBatchSeparation
/// of the circumradius of triangle t from its circumcentre cc (floating point). Such a point
/// lies strictly inside t's circumcircle, which the exact incircle of the patch's 2D map
/// confirms: t is then no triangle of the patch's next triangulation (or, when the point is
/// hidden from t behind a constraint, t is tested again), so cc is not needed. Two circumcentres
/// of one batch can otherwise round to one point, or to points one ulp apart: triangles that
/// share their circumcircle (the isosceles trapezoids that concentric shells make), or whose
/// circumcentre falls into another point's cavity.
bool Conformer::batch_point_near(u32 pid, u32 t, const double* cc) const {
  const Patch& p = patches_[pid];
  const std::size_t from = batch_first_[pid];
  if (from == p.points.size()) return false;
  const u32* v = &p.tri[3 * t];
  const double r2 = geom::norm2(geom::sub(&xyz_[3 * std::size_t(v[0])], cc));
  const double near2 = kBatchSeparation * kBatchSeparation * r2;
  for (std::size_t k = from; k < p.points.size(); ++k) {
    const u32 w = p.points[k];
    const double* x = &xyz_[3 * std::size_t(w)];
    if (!(geom::norm2(geom::sub(x, cc)) < near2)) continue;
    double xa[2], xb[2], xc[2], xw[2];
    xy_of(p, v[0], xa);
    xy_of(p, v[1], xb);
    xy_of(p, v[2], xc);
    xy_of(p, w, xw);
    if (geom::incircle(xa, xb, xc, xw) != Sign::Positive) {
      // Only where the triangle is as small as the rounding of its coordinates.
      throw ConformingError(
          "conforming_surface: facet " + std::to_string(p.tri_facet[t]) +
          ": the refinement reached the resolution of the coordinates: the circumcentre " +
          point_text(cc) + " of a triangle of radius " + number_text(std::sqrt(r2)) +
          " is within 2^-20 of that radius of the point " + std::to_string(w) + " " +
          point_text(x) + " of the same pass, which the exact test does not find inside the " +
          "triangle's circle; " + concentration() +
          "; splitting that does not end means surfaces that nearly touch or meet at a tiny "
          "angle there");
    }
    return true;
  }
  return false;
}

void Conformer::insert_facet_points(const std::vector<std::pair<u32, u32>>& candidates,
                                    std::vector<u32>& splits) {
  // Per candidate patch, its triangles' marks: a slice of one array (scratch kept between
  // calls; fresh memory is expensive).
  std::vector<u32>& first = used_first_;
  first.resize(patches_.size(), kNo);
  // Per candidate patch, its number of points before the batch: the batch's points follow.
  std::vector<u32>& batch_first = batch_first_;
  batch_first.resize(patches_.size(), 0);
  used_.clear();
  for (auto [pid, t] : candidates) {
    if (first[pid] != kNo) continue;
    first[pid] = u32(used_.size());
    batch_first[pid] = u32(patches_[pid].points.size());
    used_.resize(used_.size() + patches_[pid].tri.size() / 3, 0);
  }
  std::vector<u32>& stack = used_stack_;
  for (auto [pid, t] : candidates) {
    Patch& p = patches_[pid];
    char* u = used_.data() + first[pid];
    if (u[t]) continue;
    if (out_.num_extra_points > 0 && adopt_extra_point(pid, t)) {
      u[t] = 1;
      continue;
    }
    const double* a = &xyz_[3 * std::size_t(p.tri[3 * t])];
    const double* b = &xyz_[3 * std::size_t(p.tri[3 * t + 1])];
    const double* c = &xyz_[3 * std::size_t(p.tri[3 * t + 2])];
    geom::Vec3 cc = geom::triangle_circumcenter(a, b, c);
    if (!std::isfinite(cc[0]) || !std::isfinite(cc[1]) || !std::isfinite(cc[2])) continue;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(cc[k]) < geom::kMinNonzeroCoordinate) cc[k] = 0;
    }
    double q[2];
    p.proj.apply(frames_, cc.data(), q);
    u32 crossed = kNo;
    const u32 s = walk(p, t, q, crossed);
    if (s == kNo) {
      if (crossed != kNo) splits.push_back(crossed);
      continue;
    }
    // On a constraint edge of the containing triangle: that subsegment is encroached.
    bool on_seg = false;
    for (int e = 0; e < 3; ++e) {
      if (p.tseg[3 * s + e] == kNo) continue;
      double x[2], y[2];
      xy_of(p, p.tri[3 * s + (e + 1) % 3], x);
      xy_of(p, p.tri[3 * s + (e + 2) % 3], y);
      if (geom::orient2d(x, y, q) == Sign::Zero) {
        splits.push_back(p.tseg[3 * s + e]);
        on_seg = true;
      }
    }
    if (on_seg) continue;
    // Encroachment redirect: the point must not lie in the diametral ball of any subsegment.
    bool enc = false;
    seg_grid_.visit(cc.data(), max_seg_radius_, [&](u32 k) {
      const double* x = &xyz_[3 * std::size_t(subs_[k].u)];
      const double* y = &xyz_[3 * std::size_t(subs_[k].v)];
      const double l2 = geom::norm2(geom::sub(x, y));
      if (geom::dot(geom::sub(x, cc.data()), geom::sub(y, cc.data())) < -1e-12 * l2) {
        splits.push_back(k);
        enc = true;
      }
      return true;
    });
    if (enc) continue;
    bool dup = false;
    grid_.visit(cc.data(), 0, [&](u32 i) {
      const double* x = &xyz_[3 * std::size_t(i)];
      if (x[0] == cc[0] && x[1] == cc[1] && x[2] == cc[2]) dup = true;
      return !dup;
    });
    if (dup) continue;
    if (batch_point_near(pid, t, cc.data())) continue;
    const u32 id = add_point(cc.data(), SurfacePointKind::Facet);
    p.points.push_back(id);
    p.dirty = true;
    ++p.steiner;
    ++out_.stats.facet_splits;
    {
      const u32 f = p.tri_facet[t];
      const auto& tr = facet_triples_[f];
      if (facet_has_triple_[f]) {
        const double* o = &xyz_[3 * std::size_t(tr[0])];
        const geom::Vec3 n = geom::cross(geom::sub(&xyz_[3 * std::size_t(tr[1])], o),
                                         geom::sub(&xyz_[3 * std::size_t(tr[2])], o));
        const double dev = std::abs(geom::dot(n, geom::sub(cc.data(), o))) / geom::norm(n);
        out_.stats.max_deviation = std::max(out_.stats.max_deviation, dev);
      }
    }
    // Mark the 2D cavity of the new point, so no other point of this batch lands in it.
    u[t] = 1;
    u[s] = 1;
    stack.assign(1, s);
    while (!stack.empty()) {
      const u32 x = stack.back();
      stack.pop_back();
      for (int e = 0; e < 3; ++e) {
        const u32 nb = p.adj[3 * x + e];
        if (nb == kNo || p.tseg[3 * x + e] != kNo || u[nb / 3]) continue;
        const u32 y = nb / 3;
        double v0[2], v1[2], v2[2];
        xy_of(p, p.tri[3 * y], v0);
        xy_of(p, p.tri[3 * y + 1], v1);
        xy_of(p, p.tri[3 * y + 2], v2);
        if (geom::incircle(v0, v1, v2, q) == Sign::Positive) {
          u[y] = 1;
          stack.push_back(y);
        }
      }
    }
  }
  for (auto [pid, t] : candidates) first[pid] = kNo;
}

}  // namespace delmesh::conforming
