#include "delmesh/geom/constructions.hpp"

#include <cmath>

#include "geom/simplex_frame.hpp"

namespace delmesh::geom {

namespace {

/// Offset of the circumcenter of a triangle from its frame's origin:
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
  double ux, uy, vx, vy;
};

/// 2D analogue of detail::triangle_frame: origin opposite the longest edge, cyclic order.
Frame2d frame_2d(const double* a, const double* b, const double* c) {
  const double abx = b[0] - a[0], aby = b[1] - a[1];
  const double bcx = c[0] - b[0], bcy = c[1] - b[1];
  const double cax = a[0] - c[0], cay = a[1] - c[1];
  const double lab = abx * abx + aby * aby, lbc = bcx * bcx + bcy * bcy,
               lca = cax * cax + cay * cay;
  if (lab >= lbc && lab >= lca) return {c, cax, cay, -bcx, -bcy};
  if (lbc >= lca) return {a, abx, aby, -cax, -cay};
  return {b, bcx, bcy, -abx, -aby};
}

Vec2 circumcenter_offset_2d(const Frame2d& f) {
  const double lu = f.ux * f.ux + f.uy * f.uy, lv = f.vx * f.vx + f.vy * f.vy;
  const double d = 2.0 * (f.ux * f.vy - f.uy * f.vx);
  return {(f.vy * lu - f.uy * lv) / d, (f.ux * lv - f.vx * lu) / d};
}

Vec3 add_to(const double* o, const Vec3& x) { return {o[0] + x[0], o[1] + x[1], o[2] + x[2]}; }

}  // namespace

Vec3 midpoint(const double* a, const double* b) {
  return {(a[0] + b[0]) * 0.5, (a[1] + b[1]) * 0.5, (a[2] + b[2]) * 0.5};
}

Sphere diametral_sphere(const double* a, const double* b) {
  return {midpoint(a, b), 0.5 * distance(a, b)};
}

Vec3 triangle_circumcenter(const double* a, const double* b, const double* c) {
  const auto f = detail::triangle_frame(a, b, c);
  return add_to(f.origin, triangle_circumcenter_offset(f));
}

namespace {
/// |offset|, or +inf for a degenerate triangle (whose offset is 0/0 or x/0).
double radius_of(const Vec3& off) {
  const double r = norm(off);
  return std::isnan(r) ? HUGE_VAL : r;
}
}  // namespace

double triangle_circumradius(const double* a, const double* b, const double* c) {
  return radius_of(triangle_circumcenter_offset(detail::triangle_frame(a, b, c)));
}

Sphere diametral_sphere(const double* a, const double* b, const double* c) {
  const auto f = detail::triangle_frame(a, b, c);
  const Vec3 off = triangle_circumcenter_offset(f);
  return {add_to(f.origin, off), radius_of(off)};
}

Vec2 triangle_circumcenter_2d(const double* a, const double* b, const double* c) {
  const auto f = frame_2d(a, b, c);
  const Vec2 off = circumcenter_offset_2d(f);
  return {f.origin[0] + off[0], f.origin[1] + off[1]};
}

double triangle_circumradius_2d(const double* a, const double* b, const double* c) {
  const Vec2 off = circumcenter_offset_2d(frame_2d(a, b, c));
  const double r = std::hypot(off[0], off[1]);
  return std::isnan(r) ? HUGE_VAL : r;
}

double triangle_conditioning(const double* a, const double* b, const double* c) {
  const auto f = detail::triangle_frame(a, b, c);
  const double n = norm(cross(f.u, f.v));
  return n == 0 ? HUGE_VAL : norm(f.u) * norm(f.v) / n;
}

Vec3 tet_circumcenter(const double* a, const double* b, const double* c, const double* d) {
  const auto f = detail::tet_frame(a, b, c, d);
  return add_to(f.p[f.origin], detail::tet_circumcenter_offset(f));
}

double tet_circumradius(const double* a, const double* b, const double* c, const double* d) {
  return detail::tet_circumradius_of(detail::tet_frame(a, b, c, d));
}

Sphere tet_circumsphere(const double* a, const double* b, const double* c, const double* d) {
  const auto f = detail::tet_frame(a, b, c, d);
  const Vec3 off = detail::tet_circumcenter_offset(f);
  return {add_to(f.p[f.origin], off), f.det == 0 ? HUGE_VAL : norm(off)};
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
  for (int k = 0; k < 3; ++k) off[k] = (nl[1] * f.e[0][k] + nl[2] * f.e[1][k] + nl[3] * f.e[2][k]) / s;
  return {add_to(a, off), detail::tet_inradius_of(f, nl)};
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
