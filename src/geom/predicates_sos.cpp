/// \file
/// Simulation of Simplicity (Edelsbrunner & Mücke 1990, "Simulation of Simplicity: a technique to
/// cope with degenerate cases in geometric algorithms", ACM TOG 9(1)).
///
/// Each predicate is the sign of a determinant with one row per point. The points are sorted by
/// index (lowest first: rank 0 has the largest perturbation), which multiplies the determinant by
/// the parity of the sorting permutation; the perturbed determinant of the sorted rows is a
/// polynomial in epsilon whose coefficients are determinants of the matrix with some rows replaced
/// by unit vectors, and its sign for epsilon -> 0+ is the sign of the first non-zero coefficient
/// in the order of increasing exponent. The sequences of coefficients below are derived in
/// docs/predicates.md §4; the tests check them against a brute-force expansion in rationals.

#include <cstdint>
#include <utility>

#include "delmesh/geom/predicates.hpp"

namespace delmesh::geom {

namespace {

/// Sorts (point, index) pairs by increasing index; returns the parity of the permutation applied
/// (+1 even, -1 odd). Insertion sort: each swap is a transposition.
template <int N>
int sort_by_index(const double* (&p)[N], std::uint64_t (&id)[N]) {
  int parity = 1;
  for (int i = 1; i < N; ++i) {
    for (int j = i; j > 0 && id[j] < id[j - 1]; --j) {
      std::swap(id[j], id[j - 1]);
      std::swap(p[j], p[j - 1]);
      parity = -parity;
    }
  }
  return parity;
}

Sign sign_of_difference(double a, double b) {
  return a > b ? Sign::Positive : (a < b ? Sign::Negative : Sign::Zero);
}

/// orient2d of the points u, v, w projected by dropping coordinate `drop` (0, 1 or 2).
Sign orient2d_projected(const double* u, const double* v, const double* w, int drop) {
  const int i = drop == 0 ? 1 : 0;
  const int j = drop == 2 ? 1 : 2;
  const double pu[2] = {u[i], u[j]}, pv[2] = {v[i], v[j]}, pw[2] = {w[i], w[j]};
  return orient2d(pu, pv, pw);
}

}  // namespace

/// orient2d(p0,p1,p2) = det[[p_i, 1]]. Perturbation of coordinate j of rank i: eps^(2^(2i+j)).
/// Sequence (c_S: the determinant with row i replaced by e_j for (i,j) in S):
///   D;  (0,x): y1 - y2;  (0,y): x2 - x1;  (1,x): y2 - y0;  {(0,y),(1,x)}: -1.
Sign orient2d_sos(const double* a, const double* b, const double* c, std::uint64_t ia,
                  std::uint64_t ib, std::uint64_t ic) {
  const Sign s = orient2d(a, b, c);
  if (s != Sign::Zero) return s;
  const double* p[3] = {a, b, c};
  std::uint64_t id[3] = {ia, ib, ic};
  const Sign parity = sort_by_index(p, id) > 0 ? Sign::Positive : Sign::Negative;
  Sign t = sign_of_difference(p[1][1], p[2][1]);
  if (t != Sign::Zero) return parity * t;
  t = sign_of_difference(p[2][0], p[1][0]);
  if (t != Sign::Zero) return parity * t;
  t = sign_of_difference(p[2][1], p[0][1]);
  if (t != Sign::Zero) return parity * t;
  return -parity;
}

/// orient3d(p0..p3) = -det[[p_i, 1]]. Perturbation of coordinate j of rank i: eps^(2^(3i+j)).
/// Sequence of the coefficients of det[[p_i, 1]] (the result is minus the first non-zero one);
/// o_j(r,s,t) is orient2d of p_r, p_s, p_t with coordinate j dropped:
///   (0,0) +o_x(1,2,3)   (0,1) -o_y(1,2,3)   (0,2) +o_z(1,2,3)   (1,0) -o_x(0,2,3)
///   {(0,1),(1,0)} -(z2-z3)   {(0,2),(1,0)} +(y2-y3)   (1,1) +o_y(0,2,3)
///   {(0,0),(1,1)} +(z2-z3)   {(0,2),(1,1)} -(x2-x3)   (1,2) -o_z(0,2,3)
///   {(0,0),(1,2)} -(y2-y3)   {(0,1),(1,2)} +(x2-x3)   (2,0) +o_x(0,1,3)
///   {(0,1),(2,0)} +(z1-z3)   {(0,2),(2,0)} -(y1-y3)   {(1,1),(2,0)} -(z0-z3)
///   {(0,2),(1,1),(2,0)} -1
Sign orient3d_sos(const double* a, const double* b, const double* c, const double* d,
                  std::uint64_t ia, std::uint64_t ib, std::uint64_t ic, std::uint64_t id) {
  const Sign s = orient3d(a, b, c, d);
  if (s != Sign::Zero) return s;
  const double* p[4] = {a, b, c, d};
  std::uint64_t ids[4] = {ia, ib, ic, id};
  // The result is -parity * (first non-zero coefficient of det[[p_i, 1]]).
  const Sign k = sort_by_index(p, ids) > 0 ? Sign::Negative : Sign::Positive;
  Sign t;
  if ((t = orient2d_projected(p[1], p[2], p[3], 0)) != Sign::Zero) return k * t;
  if ((t = orient2d_projected(p[1], p[2], p[3], 1)) != Sign::Zero) return -k * t;
  if ((t = orient2d_projected(p[1], p[2], p[3], 2)) != Sign::Zero) return k * t;
  if ((t = orient2d_projected(p[0], p[2], p[3], 0)) != Sign::Zero) return -k * t;
  if ((t = sign_of_difference(p[2][2], p[3][2])) != Sign::Zero) return -k * t;
  if ((t = sign_of_difference(p[2][1], p[3][1])) != Sign::Zero) return k * t;
  if ((t = orient2d_projected(p[0], p[2], p[3], 1)) != Sign::Zero) return k * t;
  // (z2 - z3) is zero here (tested above); (x2 - x3) follows.
  if ((t = sign_of_difference(p[2][0], p[3][0])) != Sign::Zero) return -k * t;
  if ((t = orient2d_projected(p[0], p[2], p[3], 2)) != Sign::Zero) return -k * t;
  // (y2 - y3) and (x2 - x3) are zero here.
  if ((t = orient2d_projected(p[0], p[1], p[3], 0)) != Sign::Zero) return k * t;
  if ((t = sign_of_difference(p[1][2], p[3][2])) != Sign::Zero) return k * t;
  if ((t = sign_of_difference(p[1][1], p[3][1])) != Sign::Zero) return -k * t;
  if ((t = sign_of_difference(p[0][2], p[3][2])) != Sign::Zero) return -k * t;
  return -k;
}

/// incircle(p0..p3) = det[[p_i, |p_i|^2, 1]]. Only the lifted coordinate of rank r is perturbed,
/// by eps^(r+1); its coefficient is (-1)^r orient2d(the other three, in rank order).
Sign incircle_sos(const double* a, const double* b, const double* c, const double* d,
                  std::uint64_t ia, std::uint64_t ib, std::uint64_t ic, std::uint64_t id) {
  const Sign s = incircle(a, b, c, d);
  if (s != Sign::Zero) return s;
  const double* p[4] = {a, b, c, d};
  std::uint64_t ids[4] = {ia, ib, ic, id};
  const Sign parity = sort_by_index(p, ids) > 0 ? Sign::Positive : Sign::Negative;
  Sign t;
  if ((t = orient2d(p[1], p[2], p[3])) != Sign::Zero) return parity * t;
  if ((t = orient2d(p[0], p[2], p[3])) != Sign::Zero) return -parity * t;
  if ((t = orient2d(p[0], p[1], p[3])) != Sign::Zero) return parity * t;
  if ((t = orient2d(p[0], p[1], p[2])) != Sign::Zero) return -parity * t;
  return Sign::Zero;
}

/// insphere(p0..p4) = -det[[p_i, |p_i|^2, 1]]. Only the lifted coordinate of rank r is perturbed,
/// by eps^(r+1); its coefficient in insphere is (-1)^(r+1) orient3d(the other four, in rank order).
Sign insphere_sos(const double* a, const double* b, const double* c, const double* d,
                  const double* e, std::uint64_t ia, std::uint64_t ib, std::uint64_t ic,
                  std::uint64_t id, std::uint64_t ie) {
  const Sign s = insphere(a, b, c, d, e);
  if (s != Sign::Zero) return s;
  return detail::insphere_sos_tie(a, b, c, d, e, ia, ib, ic, id, ie);
}

Sign detail::insphere_sos_exact(const double* a, const double* b, const double* c, const double* d,
                                const double* e, std::uint64_t ia, std::uint64_t ib,
                                std::uint64_t ic, std::uint64_t id, std::uint64_t ie) {
  const Sign s = insphere_exact(a, b, c, d, e);
  if (s != Sign::Zero) return s;
  return insphere_sos_tie(a, b, c, d, e, ia, ib, ic, id, ie);
}

Sign detail::insphere_sos_tie(const double* a, const double* b, const double* c, const double* d,
                              const double* e, std::uint64_t ia, std::uint64_t ib, std::uint64_t ic,
                              std::uint64_t id, std::uint64_t ie) {
  const double* p[5] = {a, b, c, d, e};
  std::uint64_t ids[5] = {ia, ib, ic, id, ie};
  const Sign parity = sort_by_index(p, ids) > 0 ? Sign::Positive : Sign::Negative;
  Sign t;
  if ((t = orient3d(p[1], p[2], p[3], p[4])) != Sign::Zero) return -parity * t;
  if ((t = orient3d(p[0], p[2], p[3], p[4])) != Sign::Zero) return parity * t;
  if ((t = orient3d(p[0], p[1], p[3], p[4])) != Sign::Zero) return -parity * t;
  if ((t = orient3d(p[0], p[1], p[2], p[4])) != Sign::Zero) return parity * t;
  if ((t = orient3d(p[0], p[1], p[2], p[3])) != Sign::Zero) return -parity * t;
  return Sign::Zero;
}

}  // namespace delmesh::geom
