#include "delmesh/geom/constructions.hpp"

#include <algorithm>
#include <cmath>

#include "geom/simplex_frame.hpp"

namespace delmesh::geom {

namespace {

/// Offset of the circumcenter of a triangle from its frame's origin, in scaled units:
/// ((|u|^2 v - |v|^2 u) x (u x v)) / (2 |u x v|^2).
Vec3 triangle_circumcenter_offset(const detail::TriangleFrame& f) {
  const Vec3 n = cross(f.u, f.v);
  const double lu = norm2(f.u), lv = norm2(f.v);
  const Vec3 m = {lu * f.v[0] - lv * f.u[0], lu * f.v[1] - lv * f.u[1], lu * f.v[2] - lv * f.u[2]};
  const Vec3 mn = cross(m, n);
  const double d = 2.0 * norm2(n);
  return {mn[0] / d, mn[1] / d, mn[2] / d};
}

struct Frame2d {
  const double* origin;
  double ux, uy, vx, vy;  ///< scaled by the power of two 1/inv_scale
  double inv_scale;
};

/// 2D analogue of detail::triangle_frame: origin opposite the longest edge, cyclic order,
/// edges scaled by a power of two to length about 1.
Frame2d frame_2d(const double* a, const double* b, const double* c) {
  double abx = b[0] - a[0], aby = b[1] - a[1];
  double bcx = c[0] - b[0], bcy = c[1] - b[1];
  double cax = a[0] - c[0], cay = a[1] - c[1];
  const double s =
      detail::pow2_scale_for(std::max({std::fabs(abx), std::fabs(aby), std::fabs(bcx),
                                       std::fabs(bcy), std::fabs(cax), std::fabs(cay)}));
  abx *= s, aby *= s, bcx *= s, bcy *= s, cax *= s, cay *= s;
  const double lab = abx * abx + aby * aby, lbc = bcx * bcx + bcy * bcy,
               lca = cax * cax + cay * cay;
  const double inv = 1.0 / s;
  // Reversed edges recomputed, not negated (see detail::triangle_frame).
  if (lab >= lbc && lab >= lca) return {c, cax, cay, (b[0] - c[0]) * s, (b[1] - c[1]) * s, inv};
  if (lbc >= lca) return {a, abx, aby, (c[0] - a[0]) * s, (c[1] - a[1]) * s, inv};
  return {b, bcx, bcy, (a[0] - b[0]) * s, (a[1] - b[1]) * s, inv};
}

Vec2 circumcenter_offset_2d(const Frame2d& f) {
  const double lu = f.ux * f.ux + f.uy * f.uy, lv = f.vx * f.vx + f.vy * f.vy;
  const double d = 2.0 * (f.ux * f.vy - f.uy * f.vx);
  return {(f.vy * lu - f.uy * lv) / d, (f.ux * lv - f.vx * lu) / d};
}

/// o + x * t (t a power of two: the product is exact).
Vec3 add_scaled(const double* o, const Vec3& x, double t) {
  return {o[0] + x[0] * t, o[1] + x[1] * t, o[2] + x[2] * t};
}

}  // namespace

Vec3 midpoint(const double* a, const double* b) {
  return {a[0] * 0.5 + b[0] * 0.5, a[1] * 0.5 + b[1] * 0.5, a[2] * 0.5 + b[2] * 0.5};
}

Sphere diametral_sphere(const double* a, const double* b) {
  const Vec3 d = sub(b, a);
  const double s = detail::pow2_scale_for(detail::max_abs(d));
  return {midpoint(a, b), 0.5 * norm(scale(d, s)) * (1.0 / s)};
}

Vec3 triangle_circumcenter(const double* a, const double* b, const double* c) {
  const auto f = detail::triangle_frame(a, b, c);
  return add_scaled(f.origin, triangle_circumcenter_offset(f), f.inv_scale);
}

namespace {
/// |offset| in input units, or +inf for a degenerate triangle (whose offset is 0/0 or x/0).
double radius_of(const Vec3& off, double inv_scale) {
  const double r = norm(off) * inv_scale;
  return std::isnan(r) ? HUGE_VAL : r;
}
}  // namespace

double triangle_circumradius(const double* a, const double* b, const double* c) {
  const auto f = detail::triangle_frame(a, b, c);
  return radius_of(triangle_circumcenter_offset(f), f.inv_scale);
}

Sphere diametral_sphere(const double* a, const double* b, const double* c) {
  const auto f = detail::triangle_frame(a, b, c);
  const Vec3 off = triangle_circumcenter_offset(f);
  return {add_scaled(f.origin, off, f.inv_scale), radius_of(off, f.inv_scale)};
}

Vec2 triangle_circumcenter_2d(const double* a, const double* b, const double* c) {
  const auto f = frame_2d(a, b, c);
  const Vec2 off = circumcenter_offset_2d(f);
  return {f.origin[0] + off[0] * f.inv_scale, f.origin[1] + off[1] * f.inv_scale};
}

double triangle_circumradius_2d(const double* a, const double* b, const double* c) {
  const auto f = frame_2d(a, b, c);
  const Vec2 off = circumcenter_offset_2d(f);
  const double r = std::hypot(off[0], off[1]) * f.inv_scale;
  return std::isnan(r) ? HUGE_VAL : r;
}

double triangle_conditioning(const double* a, const double* b, const double* c) {
  const auto f = detail::triangle_frame(a, b, c);
  const double n = norm(cross(f.u, f.v));
  return n == 0 ? HUGE_VAL : norm(f.u) * norm(f.v) / n;
}

Vec3 tet_circumcenter(const double* a, const double* b, const double* c, const double* d) {
  return detail::tet_circumcenter_of(detail::tet_frame(a, b, c, d));
}

double tet_circumradius(const double* a, const double* b, const double* c, const double* d) {
  return detail::tet_circumradius_of(detail::tet_frame(a, b, c, d));
}

Sphere tet_circumsphere(const double* a, const double* b, const double* c, const double* d) {
  const auto f = detail::tet_frame(a, b, c, d);
  return {detail::tet_circumcenter_of(f), detail::tet_circumradius_of(f)};
}

Sphere tet_insphere(const double* a, const double* b, const double* c, const double* d) {
  const auto f = detail::tet_frame(a, b, c, d);
  Vec3 n[4];
  detail::tet_face_normals(f, n);
  const double nl[4] = {norm(n[0]), norm(n[1]), norm(n[2]), norm(n[3])};
  const double s = nl[0] + nl[1] + nl[2] + nl[3];
  if (s == 0) return {{a[0], a[1], a[2]}, 0.0};
  // Barycentric weights are the face areas: centre = a + sum_i A_i (p_i - a) / sum A.
  Vec3 off;
  for (int k = 0; k < 3; ++k)
    off[k] = (nl[1] * f.e[0][k] + nl[2] * f.e[1][k] + nl[3] * f.e[2][k]) / s;
  return {add_scaled(a, off, f.inv_scale), detail::tet_inradius_of(f, nl)};
}

double tet_inradius(const double* a, const double* b, const double* c, const double* d) {
  const auto f = detail::tet_frame(a, b, c, d);
  Vec3 n[4];
  detail::tet_face_normals(f, n);
  const double nl[4] = {norm(n[0]), norm(n[1]), norm(n[2]), norm(n[3])};
  return detail::tet_inradius_of(f, nl);
}

double tet_conditioning(const double* a, const double* b, const double* c, const double* d) {
  const auto f = detail::tet_frame(a, b, c, d);
  if (f.det == 0) return HUGE_VAL;
  return norm(f.u) * norm(f.v) * norm(f.w) / std::fabs(f.det);
}

}  // namespace delmesh::geom
