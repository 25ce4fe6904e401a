#pragma once
/// \file
/// Private pieces of the conforming Delaunay surface (conforming_surface*.cpp): the planar
/// patches, the subsegments of the feature edges, and a uniform grid over points for the local
/// (floating-point) encroachment pass.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "delmesh/surface/cdt2d.hpp"

namespace delmesh::conforming {

using u32 = std::uint32_t;
inline constexpr u32 kNo = surface::kNoIndex;
/// High bit of a patch's subsegment entry: the subsegment toggles inside/outside parity.
inline constexpr u32 kToggleBit = 0x80000000u;

/// The orthonormal frame of a tilted patch's plane: xy = ((p - origin)·e1, (p - origin)·e2),
/// rounded.
struct Frame {
  std::array<double, 3> origin{0, 0, 0}, e1{1, 0, 0}, e2{0, 1, 0};
};

/// How a patch maps 3D points to its 2D plane.
struct Projection {
  /// Near-flat or tilted patch (`general`): its Frame, an index into the frames of the patches.
  u32 frame = kNo;
  /// Exact projection: drop coordinate `axis`, keep ((axis+1)%3, (axis+2)%3).
  int axis = 2;
  bool general = false;
  /// True when counterclockwise in 2D is clockwise around the patch's reference normal.
  bool flip = false;

  /// `frames` holds the Frame of a general projection.
  void apply(const std::vector<Frame>& frames, const double* p, double* xy) const {
    if (!general) {
      xy[0] = p[(axis + 1) % 3];
      xy[1] = p[(axis + 2) % 3];
      return;
    }
    const Frame& f = frames[frame];
    const double d[3] = {p[0] - f.origin[0], p[1] - f.origin[1], p[2] - f.origin[2]};
    xy[0] = d[0] * f.e1[0] + d[1] * f.e1[1] + d[2] * f.e1[2];
    xy[1] = d[0] * f.e2[0] + d[1] * f.e2[1] + d[2] * f.e2[2];
  }
};

/// The input triangles of a patch of several facets and a grid over them, to find the facet
/// of each output triangle.
struct FacetLocator {
  std::vector<u32> in_tri, in_tri_facet;
  std::vector<double> in_xy;  ///< the input triangles' projected corners, 6 per triangle
  // Uniform 2D grid (CSR): per cell the input triangles meeting it.
  double lo[2] = {0, 0}, inv = 1;
  int dims[2] = {1, 1};
  std::vector<u32> start, ids;
};

/// The last local test of a triangle: its circumcentre and radius, and when it was found Safe
/// (`since` = the number of points then, else kNo), the stage that decided: 0 the empty
/// circumball, 1 the k = 1 ball, 2 the wide search with its sphere centre offset `s` along the
/// unit normal.
struct SafeMemo {
  std::array<double, 3> cc{0, 0, 0};
  double r = 0;
  double s = 0;
  u32 since = kNo;
  int stage = 3;
};

/// A planar patch: facets triangulated together. Triangles use cdt2d's local numbering
/// (counterclockwise in the projection; edge e opposite vertex e; adjacency 3t'+e'). One per
/// patch, so kept small (most patches are one input triangle).
struct Patch {
  std::vector<u32> facets;
  Projection proj;
  u32 holes = kNo;  ///< holes mode with hole points: its projected seeds (an index), else kNo
  std::vector<u32> segs;        ///< subsegment ids, kToggleBit when crossing it flips parity
  std::vector<u32> points;  ///< vertices of the facets and interior points (input, extra, Steiner)
  // Current triangulation.
  std::vector<u32> tri;   ///< 3 per triangle, global point ids
  std::vector<u32> adj;   ///< 3 per triangle, 3t'+e' or kNo
  std::vector<u32> tseg;  ///< 3 per triangle, subsegment id on that edge or kNo
  std::vector<u32> tri_facet;
  std::vector<SafeMemo> memo;  ///< per triangle, the last local test (kept for triangles a
                               ///< re-triangulation keeps)
  std::array<double, 3> reach_lo{0, 0, 0}, reach_hi{0, 0, 0};
  std::size_t steiner = 0;  ///< facet Steiner points inserted into this patch
  u32 locator = kNo;        ///< its FacetLocator (more than one facet), else kNo
  /// One facet with several polygons or hole points: cdt2d's hole seeds decide the region.
  /// Otherwise the region is found by parity of patch-boundary crossings.
  bool holes_mode = false;
  bool dirty = true;
  /// Every triangle passed the local test and no point was added near it since: the local
  /// pass skips the patch. `reach` bounds the balls the test looked into.
  bool checked = false;
};

/// A piece of a feature edge between two consecutive points on it.
struct Subseg {
  u32 u = kNo, v = kNo;
  u32 edge = kNo;  ///< feature edge it belongs to
};

/// Uniform grid over points, rebuilt when points are added (CSR buckets).
class PointGrid {
 public:
  void build(const std::vector<double>& xyz, const double lo[3], const double hi[3]);
  /// Room for builds over up to `points` points: the arrays, rebuilt as points are added, then
  /// stay in memory already touched instead of moving to fresh pages at each larger size.
  void reserve(std::size_t points);
  /// Calls f(point id) for points possibly within `radius` of `c` (a superset), until f
  /// returns false. Returns false when stopped early.
  template <class F>
  bool visit(const double* c, double radius, F&& f) const;
  /// The same for the points possibly in the box [lo, hi].
  template <class F>
  bool visit_box(const double lo[3], const double hi[3], F&& f) const;
  /// The points that visit_box(lo, hi) would visit and that lie in the cells of the box
  /// [lo2, hi2] (which hold every point in that box).
  template <class F>
  bool visit_cells_of_both(const double lo[3], const double hi[3], const double lo2[3],
                           const double hi2[3], F&& f) const;

 private:
  int cell_coord(double x, int axis) const;
  double lo_[3] = {0, 0, 0};
  double inv_h_ = 1;
  int dims_[3] = {1, 1, 1};
  std::vector<u32> start_, ids_;
  std::vector<u32> cell_of_, fill_;  ///< scratch of build()
  std::size_t n_ = 0;
};

inline int PointGrid::cell_coord(double x, int axis) const {
  const double f = (x - lo_[axis]) * inv_h_;
  if (!(f > 0)) return 0;
  if (f >= dims_[axis] - 1) return dims_[axis] - 1;
  return static_cast<int>(f);
}

template <class F>
bool PointGrid::visit(const double* c, double radius, F&& f) const {
  const double lo[3] = {c[0] - radius, c[1] - radius, c[2] - radius};
  const double hi[3] = {c[0] + radius, c[1] + radius, c[2] + radius};
  return visit_box(lo, hi, f);
}

template <class F>
bool PointGrid::visit_box(const double lo[3], const double hi[3], F&& f) const {
  int a[3], b[3];
  std::size_t cells = 1;
  for (int k = 0; k < 3; ++k) {
    a[k] = cell_coord(lo[k], k);
    b[k] = cell_coord(hi[k], k);
    if (b[k] < a[k]) return true;  // an empty box
    cells *= std::size_t(b[k] - a[k] + 1);
  }
  if (cells > n_) {
    for (u32 i : ids_) {
      if (!f(i)) return false;
    }
    return true;
  }
  for (int z = a[2]; z <= b[2]; ++z) {
    for (int y = a[1]; y <= b[1]; ++y) {
      // The cells of a row are consecutive in ids_: one run, in cell order.
      const std::size_t row = (std::size_t(z) * dims_[1] + y) * dims_[0];
      const u32 end = start_[row + b[0] + 1];
      for (u32 k = start_[row + a[0]]; k < end; ++k) {
        if (!f(ids_[k])) return false;
      }
    }
  }
  return true;
}

template <class F>
bool PointGrid::visit_cells_of_both(const double lo[3], const double hi[3], const double lo2[3],
                                    const double hi2[3], F&& f) const {
  int a[3], b[3];
  std::size_t cells = 1;
  for (int k = 0; k < 3; ++k) {
    a[k] = cell_coord(lo[k], k);
    b[k] = cell_coord(hi[k], k);
    cells *= std::size_t(b[k] - a[k] + 1);
  }
  if (cells > n_) return visit_box(lo2, hi2, f);  // visit_box(lo, hi) would visit every point
  for (int k = 0; k < 3; ++k) {
    a[k] = std::max(a[k], cell_coord(lo2[k], k));
    b[k] = std::min(b[k], cell_coord(hi2[k], k));
    if (b[k] < a[k]) return true;
  }
  for (int z = a[2]; z <= b[2]; ++z) {
    for (int y = a[1]; y <= b[1]; ++y) {
      // The cells of a row are consecutive in ids_: one run, in cell order.
      const std::size_t row = (std::size_t(z) * dims_[1] + y) * dims_[0];
      const u32 end = start_[row + b[0] + 1];
      for (u32 k = start_[row + a[0]]; k < end; ++k) {
        if (!f(ids_[k])) return false;
      }
    }
  }
  return true;
}

}  // namespace delmesh::conforming
