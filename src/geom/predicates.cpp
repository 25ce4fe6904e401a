/// \file
/// Exact stages of the predicates and their plain floating-point values.
///
/// Two exact paths per predicate (docs/predicates.md §2):
///  - the differences of the coordinates (relative to one point) are computed with two-sum; when
///    all of them are exact doubles (the common case for degenerate input: lattice points, points
///    that share exponents), the determinant of the differences is evaluated in expansion
///    arithmetic with double entries;
///  - otherwise the determinant of the raw coordinates with a column of ones (and of lifts) is
///    evaluated in expansion arithmetic, so no difference needs to be exact.

#include <cmath>

#include "delmesh/geom/predicates.hpp"
#include "geom/expansion.hpp"

namespace delmesh::geom {

using expansion::difference;
using expansion::Expansion;
using expansion::product;
using expansion::two_by_two;

namespace {

/// det[u; v; w] for rows of doubles, expanded along the z column through the (x, y) minors:
/// u_z m(v,w) - v_z m(u,w) + w_z m(u,v), m(u,v) = u_x v_y - u_y v_x.
Expansion<24> det3(const double* u, const double* v, const double* w) {
  const Expansion<4> mvw = two_by_two(v[0], w[1], v[1], w[0]);
  const Expansion<4> muw = two_by_two(u[0], w[1], u[1], w[0]);
  const Expansion<4> muv = two_by_two(u[0], v[1], u[1], v[0]);
  return (mvw * u[2] - muw * v[2]) + muv * w[2];
}

/// l * e with l = x^2 + y^2 (+ z^2 for dim 3), by scaling twice per coordinate.
template <int N>
Expansion<8 * N> lift_times_2d(const Expansion<N>& e, const double* p) {
  return (e * p[0]) * p[0] + (e * p[1]) * p[1];
}
template <int N>
Expansion<12 * N> lift_times_3d(const Expansion<N>& e, const double* p) {
  return ((e * p[0]) * p[0] + (e * p[1]) * p[1]) + (e * p[2]) * p[2];
}

/// orient2d of raw coordinates: det[[a,1],[b,1],[c,1]] = m(b,c) - m(a,c) + m(a,b).
Expansion<12> orient2d_raw(const double* a, const double* b, const double* c) {
  return (two_by_two(b[0], c[1], b[1], c[0]) - two_by_two(a[0], c[1], a[1], c[0])) +
         two_by_two(a[0], b[1], a[1], b[0]);
}

/// orient3d of raw coordinates: -det[[a,1],[b,1],[c,1],[d,1]]
///   = det3(b,c,d) - det3(a,c,d) + det3(a,b,d) - det3(a,b,c).
Expansion<96> orient3d_raw(const double* a, const double* b, const double* c, const double* d) {
  return (det3(b, c, d) - det3(a, c, d)) + (det3(a, b, d) - det3(a, b, c));
}

/// All differences p[i] - q exact? Fills out[i] = p[i] - q rounded.
template <int Dim>
bool exact_differences(const double* p, const double* q, double* out) {
  bool exact = true;
  for (int k = 0; k < Dim; ++k) {
    const Expansion<2> e = difference(p[k], q[k]);
    out[k] = e.n == 0 ? 0.0 : e.c[e.n - 1];
    exact = exact && e.n <= 1;
  }
  return exact;
}

/// |p|^2 exactly, compressed.
template <int Dim>
Expansion<2 * Dim> lift_of(const double* p) {
  if constexpr (Dim == 2) {
    return expansion::compress(product(p[0], p[0]) + product(p[1], p[1]));
  } else {
    return expansion::compress((product(p[0], p[0]) + product(p[1], p[1])) + product(p[2], p[2]));
  }
}

/// insphere of raw coordinates: -det[[p, |p|^2, 1]] over a..e
///   = sum_r (-1)^(r+1) l_r orient3d(the other four, in order).
/// Each orient3d and each lift is compressed before their product (which keeps the products short:
/// a few components each instead of up to 96 and 6), and the terms are accumulated in two
/// alternating buffers. Out of line, so that the exact stage on exact differences (the common
/// case) does not pay for this path's stack.
[[gnu::noinline]] Sign insphere_raw(const double* a, const double* b, const double* c,
                                    const double* d, const double* e) {
  const double* p[5] = {a, b, c, d, e};
  static constexpr int kTerm = 2 * 96 * 6;
  Expansion<5 * kTerm> acc[2];
  int cur = 0;
  for (int r = 0; r < 5; ++r) {
    const double* o[4];
    for (int i = 0, j = 0; i < 5; ++i)
      if (i != r) o[j++] = p[i];
    const Expansion<96> o3 = expansion::compress(orient3d_raw(o[0], o[1], o[2], o[3]));
    const Expansion<kTerm> t = o3 * lift_of<3>(p[r]);
    acc[1 - cur].n = expansion::sum_raw(acc[cur].n, acc[cur].c, t.n, t.c, r % 2 == 0,
                                        acc[1 - cur].c);
    cur = 1 - cur;
  }
  return acc[cur].sign();
}

/// incircle of raw coordinates: det[[p, |p|^2, 1]] over a..d = sum_r (-1)^r l_r orient2d(others).
Sign incircle_raw(const double* a, const double* b, const double* c, const double* d) {
  const double* p[4] = {a, b, c, d};
  static constexpr int kTerm = 2 * 12 * 4;
  Expansion<4 * kTerm> acc[2];
  int cur = 0;
  for (int r = 0; r < 4; ++r) {
    const double* o[3];
    for (int i = 0, j = 0; i < 4; ++i)
      if (i != r) o[j++] = p[i];
    const Expansion<12> o2 = expansion::compress(orient2d_raw(o[0], o[1], o[2]));
    const Expansion<kTerm> t = o2 * lift_of<2>(p[r]);
    acc[1 - cur].n = expansion::sum_raw(acc[cur].n, acc[cur].c, t.n, t.c, r % 2 == 1,
                                        acc[1 - cur].c);
    cur = 1 - cur;
  }
  return acc[cur].sign();
}

}  // namespace

namespace detail {

Sign orient2d_exact(const double* a, const double* b, const double* c) {
  double p[2], q[2];
  const bool ep = exact_differences<2>(b, a, p);
  const bool eq = exact_differences<2>(c, a, q);
  if (ep && eq) return two_by_two(p[0], q[1], p[1], q[0]).sign();
  return orient2d_raw(a, b, c).sign();
}

Sign orient3d_exact(const double* a, const double* b, const double* c, const double* d) {
  double p[3], q[3], r[3];
  const bool ep = exact_differences<3>(b, a, p);
  const bool eq = exact_differences<3>(c, a, q);
  const bool er = exact_differences<3>(d, a, r);
  if (ep && eq && er) return det3(p, q, r).sign();
  return orient3d_raw(a, b, c, d).sign();
}

Sign incircle_exact(const double* a, const double* b, const double* c, const double* d) {
  double p[2], q[2], r[2];
  const bool ep = exact_differences<2>(a, d, p);
  const bool eq = exact_differences<2>(b, d, q);
  const bool er = exact_differences<2>(c, d, r);
  if (ep && eq && er) {
    // lp m(q,r) - lq m(p,r) + lr m(p,q), relative to d (docs/predicates.md §1).
    const Expansion<4> mqr = two_by_two(q[0], r[1], q[1], r[0]);
    const Expansion<4> mpr = two_by_two(p[0], r[1], p[1], r[0]);
    const Expansion<4> mpq = two_by_two(p[0], q[1], p[1], q[0]);
    return ((lift_times_2d(mqr, p) - lift_times_2d(mpr, q)) + lift_times_2d(mpq, r)).sign();
  }
  return incircle_raw(a, b, c, d);
}

Sign insphere_exact(const double* a, const double* b, const double* c, const double* d,
                    const double* e) {
  double p[3], q[3], r[3], s[3];
  const bool ep = exact_differences<3>(a, e, p);
  const bool eq = exact_differences<3>(b, e, q);
  const bool er = exact_differences<3>(c, e, r);
  const bool es = exact_differences<3>(d, e, s);
  if (ep && eq && er && es) {
    // lp det3(q,r,s) - lq det3(p,r,s) + lr det3(p,q,s) - ls det3(p,q,r), relative to e.
    const auto tp = lift_times_3d(det3(q, r, s), p);
    const auto tq = lift_times_3d(det3(p, r, s), q);
    const auto tr = lift_times_3d(det3(p, q, s), r);
    const auto ts = lift_times_3d(det3(p, q, r), s);
    return ((tp - tq) + (tr - ts)).sign();
  }
  return insphere_raw(a, b, c, d, e);
}

}  // namespace detail

double orient2d_value(const double* a, const double* b, const double* c) {
  const double px = b[0] - a[0], py = b[1] - a[1];
  const double qx = c[0] - a[0], qy = c[1] - a[1];
  return px * qy - py * qx;
}

double orient3d_value(const double* a, const double* b, const double* c, const double* d) {
  const double px = b[0] - a[0], py = b[1] - a[1], pz = b[2] - a[2];
  const double qx = c[0] - a[0], qy = c[1] - a[1], qz = c[2] - a[2];
  const double rx = d[0] - a[0], ry = d[1] - a[1], rz = d[2] - a[2];
  return (px * (qy * rz - qz * ry) - py * (qx * rz - qz * rx)) + pz * (qx * ry - qy * rx);
}

double incircle_value(const double* a, const double* b, const double* c, const double* d) {
  const double px = a[0] - d[0], py = a[1] - d[1];
  const double qx = b[0] - d[0], qy = b[1] - d[1];
  const double rx = c[0] - d[0], ry = c[1] - d[1];
  const double lp = px * px + py * py, lq = qx * qx + qy * qy, lr = rx * rx + ry * ry;
  return (lp * (qx * ry - qy * rx) - lq * (px * ry - py * rx)) + lr * (px * qy - py * qx);
}

double insphere_value(const double* a, const double* b, const double* c, const double* d,
                      const double* e) {
  const double px = a[0] - e[0], py = a[1] - e[1], pz = a[2] - e[2];
  const double qx = b[0] - e[0], qy = b[1] - e[1], qz = b[2] - e[2];
  const double rx = c[0] - e[0], ry = c[1] - e[1], rz = c[2] - e[2];
  const double sx = d[0] - e[0], sy = d[1] - e[1], sz = d[2] - e[2];
  const double mpq = px * qy - py * qx, mpr = px * ry - py * rx, mps = px * sy - py * sx;
  const double mqr = qx * ry - qy * rx, mqs = qx * sy - qy * sx, mrs = rx * sy - ry * sx;
  const double dqrs = (qz * mrs - rz * mqs) + sz * mqr;
  const double dprs = (pz * mrs - rz * mps) + sz * mpr;
  const double dpqs = (pz * mqs - qz * mps) + sz * mpq;
  const double dpqr = (pz * mqr - qz * mpr) + rz * mpq;
  const double lp = (px * px + py * py) + pz * pz;
  const double lq = (qx * qx + qy * qy) + qz * qz;
  const double lr = (rx * rx + ry * ry) + rz * rz;
  const double ls = (sx * sx + sy * sy) + sz * sz;
  return (lp * dqrs - lq * dprs) + (lr * dpqs - ls * dpqr);
}

}  // namespace delmesh::geom
