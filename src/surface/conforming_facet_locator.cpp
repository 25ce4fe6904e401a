/// \file
/// Conforming surface: which input facet of a patch of several facets an output triangle
/// belongs to (FacetLocator, a grid over the patch's input triangles).

#include <algorithm>
#include <cmath>
#include <limits>

#include "delmesh/geom/predicates.hpp"
#include "surface/conforming_surface_impl.hpp"

namespace delmesh::conforming {

void Conformer::build_locator(const Patch& p, FacetLocator& loc) {
  const std::size_t nt = loc.in_tri.size() / 3;
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  loc.in_xy.resize(6 * nt);
  for (std::size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      double* xy = &loc.in_xy[6 * t + 2 * k];
      xy_of(p, loc.in_tri[3 * t + k], xy);
      lo[0] = std::min(lo[0], xy[0]), lo[1] = std::min(lo[1], xy[1]);
      hi[0] = std::max(hi[0], xy[0]), hi[1] = std::max(hi[1], xy[1]);
    }
  }
  const double w = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  const int side = std::max(1, int(std::sqrt(double(nt))));
  const double h = w > 0 ? w / side : 1;
  loc.lo[0] = lo[0], loc.lo[1] = lo[1];
  loc.inv = 1 / h;
  for (int k = 0; k < 2; ++k) {
    loc.dims[k] = std::min(side, int(((k == 0 ? hi[0] : hi[1]) - lo[k]) * loc.inv) + 1);
  }
  auto cell = [&](double x, int k) {
    const int c = int((x - loc.lo[k]) * loc.inv);
    return std::clamp(c, 0, loc.dims[k] - 1);
  };
  // Each triangle goes into the cells of its bounding box that the triangle itself meets (a
  // box would put the long thin triangles of a fan into nearly every cell). The test is
  // conservative: a row is a slab widened by a margin far above rounding, and the triangle's
  // x-range in it is widened by the same margin, so a cell that holds a point of the closed
  // triangle (by the query's own cell function) always lists it.
  const double scale =
      std::max({std::abs(lo[0]), std::abs(lo[1]), std::abs(hi[0]), std::abs(hi[1])});
  const double margin = 0.05 * h + 1e-12 * scale;
  const std::size_t cells = std::size_t(loc.dims[0]) * loc.dims[1];
  loc.start.assign(cells + 1, 0);
  auto row_range = [&](const double* v, int y, int bx0, int bx1, int& x0, int& x1) {
    const double ya = loc.lo[1] + y * h - margin, yb = loc.lo[1] + (y + 1) * h + margin;
    double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
    for (int k = 0; k < 3; ++k) {
      const double* a = v + 2 * k;
      const double* b = v + 2 * ((k + 1) % 3);
      if (a[1] >= ya && a[1] <= yb) xmin = std::min(xmin, a[0]), xmax = std::max(xmax, a[0]);
      if (a[1] == b[1]) continue;
      for (const double yl : {ya, yb}) {
        if (yl < std::min(a[1], b[1]) || yl > std::max(a[1], b[1])) continue;
        const double x = a[0] + (yl - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
        xmin = std::min(xmin, x), xmax = std::max(xmax, x);
      }
    }
    if (!(xmin <= xmax)) {
      x0 = bx0, x1 = bx1;  // nothing found (cannot happen for a row of the box): the box row
      return;
    }
    x0 = std::max(bx0, cell(xmin - margin, 0));
    x1 = std::min(bx1, cell(xmax + margin, 0));
  };
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<u32> fill;
    if (pass == 1) {
      for (std::size_t c = 0; c < cells; ++c) loc.start[c + 1] += loc.start[c];
      loc.ids.resize(loc.start[cells]);
      fill.assign(loc.start.begin(), loc.start.end() - 1);
    }
    for (std::size_t t = 0; t < nt; ++t) {
      const double* v = &loc.in_xy[6 * t];
      const int bx0 = cell(std::min({v[0], v[2], v[4]}), 0);
      const int bx1 = cell(std::max({v[0], v[2], v[4]}), 0);
      const int by0 = cell(std::min({v[1], v[3], v[5]}), 1);
      const int by1 = cell(std::max({v[1], v[3], v[5]}), 1);
      for (int y = by0; y <= by1; ++y) {
        int x0 = bx0, x1 = bx1;
        if (by0 != by1 && bx0 != bx1) row_range(v, y, bx0, bx1, x0, x1);
        for (int x = x0; x <= x1; ++x) {
          const std::size_t c = std::size_t(y) * loc.dims[0] + x;
          if (pass == 0) {
            ++loc.start[c + 1];
          } else {
            loc.ids[fill[c]++] = u32(t);
          }
        }
      }
    }
  }
}

u32 Conformer::locate_facet(const Patch& p, const double* q) const {
  if (p.locator == kNo) return p.facets[0];
  const FacetLocator& loc = locators_[p.locator];
  // The input triangle containing q (closed; the first in input order), from the cell of q in
  // the patch's grid, which lists every input triangle meeting it. When none contains q (a
  // centroid in a crack of rounding), the last input triangle whose box holds q.
  const int cx = std::clamp(int((q[0] - loc.lo[0]) * loc.inv), 0, loc.dims[0] - 1);
  const int cy = std::clamp(int((q[1] - loc.lo[1]) * loc.inv), 0, loc.dims[1] - 1);
  const std::size_t cell = std::size_t(cy) * loc.dims[0] + cx;
  auto in_box = [&](const double* v) {
    return !(q[0] < std::min({v[0], v[2], v[4]}) || q[0] > std::max({v[0], v[2], v[4]}) ||
             q[1] < std::min({v[1], v[3], v[5]}) || q[1] > std::max({v[1], v[3], v[5]}));
  };
  for (u32 k = loc.start[cell]; k < loc.start[cell + 1]; ++k) {
    const u32 t = loc.ids[k];
    const double* v = &loc.in_xy[6 * std::size_t(t)];
    if (!in_box(v)) continue;
    const Sign s0 = geom::orient2d(v, v + 2, q), s1 = geom::orient2d(v + 2, v + 4, q),
               s2 = geom::orient2d(v + 4, v, q);
    const bool neg = s0 == Sign::Negative || s1 == Sign::Negative || s2 == Sign::Negative;
    const bool pos = s0 == Sign::Positive || s1 == Sign::Positive || s2 == Sign::Positive;
    if (!(neg && pos)) return loc.in_tri_facet[t];
  }
  for (std::size_t t = loc.in_tri_facet.size(); t-- > 0;) {
    if (in_box(&loc.in_xy[6 * t])) return loc.in_tri_facet[t];
  }
  return p.facets[0];
}

void Conformer::assign_facets(Patch& p, std::size_t first_tri) {
  for (std::size_t t = first_tri; 3 * t < p.tri.size(); ++t) {
    double a[2], b[2], c[2];
    xy_of(p, p.tri[3 * t], a);
    xy_of(p, p.tri[3 * t + 1], b);
    xy_of(p, p.tri[3 * t + 2], c);
    const double q[2] = {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3};
    p.tri_facet[t] = locate_facet(p, q);
  }
}

}  // namespace delmesh::conforming
