/// \file
/// Conforming surface: the local pass, floating point and no tetrahedralization: which
/// triangles cannot be Delaunay faces (no sphere through them is empty of nearby points), the
/// Safe verdicts kept between iterations, and the Gabriel test of free segments.
/// docs/surface.md, "Refinement" 1.

#include <algorithm>
#include <cmath>
#include <limits>

#include "delmesh/geom/constructions.hpp"
#include "delmesh/geom/predicates.hpp"
#include "surface/conforming_surface_impl.hpp"

namespace delmesh::conforming {
namespace {

/// Largest centre offset (in circumradii) the local triangle test tries.
constexpr double kWideSearch = 8;
/// Patches whose tests passed are skipped while at most this many points were added since.
constexpr std::size_t kFewNewPoints = 512;

}  // namespace

void Conformer::rebuild_grids() {
  if (grid_points_ != xyz_.size()) {
    grid_.build(xyz_, lo_, hi_);
    grid_points_ = xyz_.size();
  }
  seg_mid_.resize(3 * subs_.size());
  max_seg_radius_ = 0;
  for (std::size_t s = 0; s < subs_.size(); ++s) {
    const double* a = &xyz_[3 * std::size_t(subs_[s].u)];
    const double* b = &xyz_[3 * std::size_t(subs_[s].v)];
    const geom::Vec3 m = geom::midpoint(a, b);
    std::copy(m.begin(), m.end(), &seg_mid_[3 * s]);
    max_seg_radius_ = std::max(max_seg_radius_, 0.5 * geom::distance(a, b));
  }
  seg_grid_.build(seg_mid_, lo_, hi_);
}

bool Conformer::subseg_encroached(u32 s) const {
  const u32 u = subs_[s].u, v = subs_[s].v;
  const double* a = &xyz_[3 * std::size_t(u)];
  const double* b = &xyz_[3 * std::size_t(v)];
  const geom::Vec3 m = geom::midpoint(a, b);
  const double l2 = geom::norm2(geom::sub(a, b));
  const double r = 0.5 * std::sqrt(l2);
  bool hit = false;
  grid_.visit(m.data(), r, [&](u32 i) {
    if (i == u || i == v) return true;
    const double* p = &xyz_[3 * std::size_t(i)];
    if (geom::dot(geom::sub(a, p), geom::sub(b, p)) < -1e-12 * l2) {
      hit = true;
      return false;
    }
    return true;
  });
  return hit;
}

/// Some sphere through a, b, c with centre within R of the circumcentre along the normal is
/// empty (floating point): the triangle is almost surely a Delaunay face. Centres c + t n;
/// a point p is outside sphere(t) iff 2 t (n·(p-c)) <= |p-c|^2 - R^2, a half-line in t.
Local Conformer::triangle_safe(u32 a, u32 b, u32 c, SafeMemo& memo) const {
  const double* pa = &xyz_[3 * std::size_t(a)];
  const double* pb = &xyz_[3 * std::size_t(b)];
  const double* pc = &xyz_[3 * std::size_t(c)];
  geom::Vec3& cc = memo.cc;
  double& r = memo.r;
  cc = geom::triangle_circumcenter(pa, pb, pc);
  const double r2 = geom::norm2(geom::sub(pa, cc.data()));
  r = std::sqrt(r2);
  memo.stage = 3;
  if (!std::isfinite(r2)) return Local::Unknown;
  geom::Vec3 n = geom::cross(geom::sub(pb, pa), geom::sub(pc, pa));
  n = geom::scale(n, 1 / geom::norm(n));
  const double tol = 1e-10 * r2;
  bool empty_ball = true;
  grid_.visit(cc.data(), r, [&](u32 i) {
    if (i == a || i == b || i == c) return true;
    const geom::Vec3 d = geom::sub(&xyz_[3 * std::size_t(i)], cc.data());
    if (geom::norm2(d) < r2 - tol) {
      empty_ball = false;
      return false;
    }
    return true;
  });
  memo.stage = 0;
  if (empty_ball) return Local::Safe;
  // Centres within k R of the circumcentre: the spheres lie in the ball of radius
  // (k + sqrt(1 + k^2)) R around it. Small k first (cheap), then a wider search for near-flat
  // folds, whose empty spheres are large. The constraints of the points seen bound the
  // interval over all t: when that is already empty, no sphere can be empty (Unsafe); when it
  // is not but misses [-kR, kR], only the exact tetrahedralization can tell (Unknown).
  const double eps = 1e-9 * r;
  double tmin = -std::numeric_limits<double>::infinity();
  double tmax = std::numeric_limits<double>::infinity();
  // One point's constraint on the interval; false once the interval is empty.
  auto bound = [&](u32 i) {
    if (i == a || i == b || i == c) return true;
    const geom::Vec3 d = geom::sub(&xyz_[3 * std::size_t(i)], cc.data());
    const double q = geom::norm2(d) - r2;
    const double h = geom::dot(n, d);
    if (std::abs(h) <= 1e-12 * r) {
      if (q < -tol) tmin = std::numeric_limits<double>::infinity();
    } else if (h > 0) {
      tmax = std::min(tmax, q / (2 * h));
    } else {
      tmin = std::max(tmin, q / (2 * h));
    }
    return tmax - tmin > eps;
  };
  grid_.visit(cc.data(), (1 + std::sqrt(2.0)) * r * 1.001, bound);
  memo.stage = 1;
  if (!(tmax - tmin > eps)) return Local::Unsafe;
  if (std::min(tmax, r) - std::max(tmin, -r) > eps) return Local::Safe;
  // The wide search, k = 8: the points within (k + sqrt(1 + k^2)) R (1.001) of the circumcentre
  // further bound the interval. It lies on one side, t > R (or t < -R), and only its far end
  // can move: a point that raises the near end lies below the plane (above, for t < -R) and
  // inside the circumsphere, and was seen. When the near end is within [-kR, kR], only whether
  // the far end comes within eps of it decides (Safe or Unsafe), and a point moves it that far
  // only when it lies inside the sphere centred at the near end (plus eps), which lies inside
  // the wide ball; so the search is that sphere (widened by 1e-3 relative, far above rounding).
  // Otherwise only Unsafe or Unknown remain, decided by the same sphere among the points of
  // the wide ball's cells.
  const double k = kWideSearch;
  const double wide = (k + std::sqrt(1 + k * k)) * r * 1.001;
  const bool up = tmin > 0;  // else tmax < 0: the interval is not empty and misses [-R, R]
  const double s = (std::abs(up ? tmin : tmax) + eps) * 1.001 + 1e-6 * r;
  const double sr = std::sqrt(r2 + s * s) * 1.001;
  const double sign = up ? 1 : -1;
  memo.stage = 2;
  memo.s = sign * s;
  double wide_lo[3], wide_hi[3], sphere_lo[3], sphere_hi[3];
  for (int m = 0; m < 3; ++m) {
    const double centre = cc[m] + sign * s * n[m];
    sphere_lo[m] = centre - sr, sphere_hi[m] = centre + sr;
    wide_lo[m] = cc[m] - wide, wide_hi[m] = cc[m] + wide;
  }
  if (up ? tmin < k * r : tmax > -k * r) {
    double lo[3], hi[3];
    for (int m = 0; m < 3; ++m) {
      lo[m] = std::max(sphere_lo[m], wide_lo[m]);
      hi[m] = std::min(sphere_hi[m], wide_hi[m]);
    }
    grid_.visit_box(lo, hi, bound);
  } else {
    grid_.visit_cells_of_both(wide_lo, wide_hi, sphere_lo, sphere_hi, bound);
  }
  if (!(tmax - tmin > eps)) return Local::Unsafe;
  if (std::min(tmax, k * r) - std::max(tmin, -k * r) > eps) return Local::Safe;
  return Local::Unknown;
}

/// A triangle found Safe at the previous test is still Safe when none of the points added since
/// lies in the region its verdict depended on: the circumball (empty-ball stage), the k = 1 ball
/// (k = 1 stage), or that ball and the sphere at the near end (wide stage); the proofs are in
/// triangle_safe's comments (points elsewhere cannot cut the part of the interval that made the
/// verdict). The points added since are those of the local pass's grid of new points.
bool Conformer::memo_still_safe(const u32* v, const SafeMemo& m) const {
  const double* cc = m.cc.data();
  double lo[3], hi[3];
  const double reach = m.stage == 0 ? m.r : (1 + std::sqrt(2.0)) * m.r * 1.001;
  for (int k = 0; k < 3; ++k) lo[k] = cc[k] - reach, hi[k] = cc[k] + reach;
  if (m.stage == 2) {
    const double* pa = &xyz_[3 * std::size_t(v[0])];
    geom::Vec3 n = geom::cross(geom::sub(&xyz_[3 * std::size_t(v[1])], pa),
                               geom::sub(&xyz_[3 * std::size_t(v[2])], pa));
    n = geom::scale(n, 1 / geom::norm(n));
    const double sr = std::sqrt(m.r * m.r + m.s * m.s) * 1.001;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], cc[k] + m.s * n[k] - sr);
      hi[k] = std::max(hi[k], cc[k] + m.s * n[k] + sr);
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (!(lo[k] <= new_hi_[k] && hi[k] >= new_lo_[k])) return true;  // misses the new points
  }
  bool hit = false;
  visit_new_points(lo, hi, [&](const double* x) {
    hit = x[0] >= lo[0] && x[0] <= hi[0] && x[1] >= lo[1] && x[1] <= hi[1] && x[2] >= lo[2] &&
          x[2] <= hi[2];
    return !hit;
  });
  return !hit;
}

void Conformer::local_pass() {
  std::vector<u32> splits;
  std::vector<std::pair<u32, u32>> candidates;
  for (std::size_t iter = 0; iter < 10000; ++iter) {
    ++iterations_;
    if (opt_.progress) opt_.progress("conform", iterations_, steiner_);
    triangulate_dirty();
    rebuild_grids();
    // Subsegments on the surface need no test of their own: a triangle that is a Delaunay
    // face brings its edges. Free segments must be Gabriel edges.
    for (u32 s = 0; s < subs_.size(); ++s) {
      if (edge_gabriel_[subs_[s].edge] && subseg_encroached(s)) splits.push_back(s);
    }
    if (!splits.empty()) {
      apply_splits(splits);
      continue;
    }
    candidates.clear();
    // Only patches changed, or with a new point within the reach of their tests, are tested
    // again (after a few new points only: the reach box does not hold the wide searches'
    // spheres, so a patch skipped after many new points could miss a change they would see).
    const std::size_t np = xyz_.size() / 3;
    for (int k = 0; k < 3; ++k) {
      new_lo_[k] = std::numeric_limits<double>::infinity();
      new_hi_[k] = -std::numeric_limits<double>::infinity();
    }
    for (std::size_t i = checked_points_; i < np; ++i) {
      for (int k = 0; k < 3; ++k) {
        new_lo_[k] = std::min(new_lo_[k], xyz_[3 * i + k]);
        new_hi_[k] = std::max(new_hi_[k], xyz_[3 * i + k]);
      }
    }
    // The new points in a uniform grid over their box, so that a patch looks only at the
    // cells its reach box meets (patches x new points would dominate on large inputs).
    new_xyz_.assign(xyz_.begin() + 3 * std::ptrdiff_t(checked_points_), xyz_.end());
    if (np > checked_points_) new_grid_.build(new_xyz_, new_lo_, new_hi_);
    for (u32 pid = 0; pid < patches_.size(); ++pid) {
      Patch& p = patches_[pid];
      if (p.checked && np - checked_points_ <= kFewNewPoints) {
        bool overlap = true;
        for (int k = 0; k < 3; ++k) {
          overlap = overlap && new_lo_[k] <= p.reach_hi[k] && new_hi_[k] >= p.reach_lo[k];
        }
        if (!overlap) continue;
        bool near = false;
        visit_new_points(p.reach_lo.data(), p.reach_hi.data(), [&](const double* x) {
          near = x[0] >= p.reach_lo[0] && x[0] <= p.reach_hi[0] && x[1] >= p.reach_lo[1] &&
                 x[1] <= p.reach_hi[1] && x[2] >= p.reach_lo[2] && x[2] <= p.reach_hi[2];
          return !near;
        });
        if (!near) continue;
      }
      const std::size_t before = candidates.size();
      std::size_t unknown = 0;
      for (int k = 0; k < 3; ++k) {
        p.reach_lo[k] = std::numeric_limits<double>::infinity();
        p.reach_hi[k] = -std::numeric_limits<double>::infinity();
      }
      // Triangles found Safe at the previous test (the same triangle, kept by a
      // re-triangulation or not; no new point where their verdict was decided) are Safe again
      // without a search, however many points were added.
      const std::size_t nt = p.tri.size() / 3;
      if (p.memo.size() != nt) p.memo.assign(nt, SafeMemo{});
      for (u32 t = 0; t < nt; ++t) {
        const u32* v = &p.tri[3 * t];
        SafeMemo& memo = p.memo[t];
        Local verdict = Local::Safe;
        if (!(memo.since == checked_points_ && memo_still_safe(v, memo))) {
          verdict = triangle_safe(v[0], v[1], v[2], memo);
        }
        memo.since = verdict == Local::Safe ? u32(np) : kNo;
        if (verdict == Local::Unsafe) candidates.push_back({pid, t});
        unknown += verdict == Local::Unknown;
        const double r = 2.5 * memo.r;
        for (int k = 0; k < 3; ++k) {
          p.reach_lo[k] = std::min(p.reach_lo[k], memo.cc[k] - r);
          p.reach_hi[k] = std::max(p.reach_hi[k], memo.cc[k] + r);
        }
      }
      p.checked = candidates.size() == before && unknown == 0 &&
                  std::isfinite(p.reach_lo[0] + p.reach_lo[1] + p.reach_lo[2] + p.reach_hi[0] +
                                p.reach_hi[1] + p.reach_hi[2]);
    }
    checked_points_ = np;
    if (candidates.empty()) return;
    const std::size_t before = steiner_;
    insert_facet_points(candidates, splits);
    apply_splits(splits);
    if (steiner_ == before) return;  // nothing the local pass can do; the exact rounds decide
  }
}

}  // namespace delmesh::conforming
