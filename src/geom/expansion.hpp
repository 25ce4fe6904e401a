#pragma once
/// \file
/// Floating-point expansion arithmetic (Shewchuk 1997, "Adaptive precision floating-point
/// arithmetic and fast robust geometric predicates", §2).
///
/// An expansion is a sum of doubles, stored in increasing order of magnitude, no two of which
/// overlap (strongly nonoverlapping, Shewchuk §2.3); its value is the exact sum of its components
/// and its sign is the sign of its last (largest) component. Zero components are eliminated, so an
/// expansion of length 0 is zero. Capacities are compile-time template arguments derived from the
/// operations, so no expansion can outgrow its storage.
///
/// Exactness needs IEEE-754 round-to-nearest-even without fused contraction (the build sets
/// -ffp-contract=off) and no overflow; two_product's error term is exact when the product of the
/// inputs' lowest set bits is at least 2^-1074 (see docs/predicates.md §3).

#include <cmath>

#include "delmesh/geom/sign.hpp"

namespace delmesh::geom::expansion {

/// Knuth's TwoSum: s = fl(a + b) and s + e = a + b exactly, for any a, b.
inline void two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bv = s - a;
  const double av = s - bv;
  e = (a - av) + (b - bv);
}

/// Dekker's FastTwoSum: s = fl(a + b), s + e = a + b exactly, provided exponent(a) >= exponent(b)
/// (in particular when |a| >= |b|).
inline void fast_two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  e = b - (s - a);
}

/// p = fl(a b) and p + e = a b exactly; the error term by one fused multiply-add.
inline void two_product(double a, double b, double& p, double& e) {
  p = a * b;
  e = std::fma(a, b, -p);
}

/// A fixed-capacity expansion.
template <int N>
struct Expansion {
  static constexpr int kCapacity = N;
  int n = 0;
  double c[N];

  Sign sign() const { return n == 0 ? Sign::Zero : sign_of(c[n - 1]); }
  /// An approximation of the value (the sum of the components, largest last).
  double estimate() const {
    double s = 0;
    for (int i = 0; i < n; ++i) s += c[i];
    return s;
  }
};

/// h = e + s f with s = +1 or -1, zero-eliminating (Shewchuk's FAST-EXPANSION-SUM-ZEROELIM,
/// Theorem 13: requires strongly nonoverlapping inputs and round-to-even; the output is strongly
/// nonoverlapping). h must hold ne + nf components and must not alias e or f. Returns the length.
inline int sum_raw(int ne, const double* e, int nf, const double* f, bool negate_f, double* h) {
  const double sf = negate_f ? -1.0 : 1.0;
  if (nf == 0) {
    for (int i = 0; i < ne; ++i) h[i] = e[i];
    return ne;
  }
  if (ne == 0) {
    for (int i = 0; i < nf; ++i) h[i] = sf * f[i];
    return nf;
  }
  int i = 0, j = 0;
  // Merge by increasing magnitude on the fly.
  auto next = [&]() -> double {
    if (j >= nf || (i < ne && std::fabs(e[i]) < std::fabs(f[j]))) return e[i++];
    return sf * f[j++];
  };
  double q = next();
  int n = 0;
  const double g = next();
  double hh;
  fast_two_sum(g, q, q, hh);
  if (hh != 0) h[n++] = hh;
  while (i < ne || j < nf) {
    const double gi = next();
    two_sum(q, gi, q, hh);
    if (hh != 0) h[n++] = hh;
  }
  if (q != 0) h[n++] = q;
  return n;
}

/// h = b e, zero-eliminating (Shewchuk's SCALE-EXPANSION-ZEROELIM, Theorem 19). h must hold 2 ne
/// components and must not alias e. Returns the length.
inline int scale_raw(int ne, const double* e, double b, double* h) {
  if (ne == 0) return 0;
  int n = 0;
  double q, hh;
  two_product(e[0], b, q, hh);
  if (hh != 0) h[n++] = hh;
  for (int i = 1; i < ne; ++i) {
    double p1, p0, s;
    two_product(e[i], b, p1, p0);
    two_sum(q, p0, s, hh);
    if (hh != 0) h[n++] = hh;
    fast_two_sum(p1, s, q, hh);
    if (hh != 0) h[n++] = hh;
  }
  if (q != 0) h[n++] = q;
  return n;
}

/// Shewchuk's COMPRESS (§2.8): the same value in as few components as the two sweeps find (the
/// largest component then approximates the value to within its ulp), nonoverlapping, increasing.
/// h must hold ne components and must not alias e. Returns the length.
inline int compress_raw(int ne, const double* e, double* h) {
  if (ne == 0) return 0;
  // Downward sweep: accumulate from the largest component, emitting where a sum is inexact.
  int bottom = ne - 1;
  double q = e[ne - 1];
  for (int i = ne - 2; i >= 0; --i) {
    double sum, err;
    fast_two_sum(q, e[i], sum, err);
    if (err != 0) {
      h[bottom--] = sum;
      q = err;
    } else {
      q = sum;
    }
  }
  h[bottom] = q;
  // Upward sweep over h[bottom..ne-1], writing the result to the front of h.
  int top = 0;
  q = h[bottom];
  for (int i = bottom + 1; i < ne; ++i) {
    double sum, err;
    fast_two_sum(h[i], q, sum, err);
    if (err != 0) h[top++] = err;
    q = sum;
  }
  if (q != 0) h[top++] = q;
  return top;
}

/// The exact product a b as an expansion of at most two components.
inline Expansion<2> product(double a, double b) {
  Expansion<2> r;
  double p, e;
  two_product(a, b, p, e);
  if (e != 0) r.c[r.n++] = e;
  if (p != 0) r.c[r.n++] = p;
  return r;
}

/// The exact difference a - b as an expansion of at most two components.
inline Expansion<2> difference(double a, double b) {
  Expansion<2> r;
  double s, e;
  two_sum(a, -b, s, e);
  if (e != 0) r.c[r.n++] = e;
  if (s != 0) r.c[r.n++] = s;
  return r;
}

template <int A, int B>
Expansion<A + B> operator+(const Expansion<A>& e, const Expansion<B>& f) {
  Expansion<A + B> h;
  h.n = sum_raw(e.n, e.c, f.n, f.c, false, h.c);
  return h;
}

template <int A, int B>
Expansion<A + B> operator-(const Expansion<A>& e, const Expansion<B>& f) {
  Expansion<A + B> h;
  h.n = sum_raw(e.n, e.c, f.n, f.c, true, h.c);
  return h;
}

template <int A>
Expansion<2 * A> operator*(const Expansion<A>& e, double b) {
  Expansion<2 * A> h;
  h.n = scale_raw(e.n, e.c, b, h.c);
  return h;
}

/// The same value with fewer components (COMPRESS).
template <int A>
Expansion<A> compress(const Expansion<A>& e) {
  Expansion<A> h;
  h.n = compress_raw(e.n, e.c, h.c);
  return h;
}

/// e f, exactly: the sum over the components of f of e scaled by each.
template <int A, int B>
Expansion<2 * A * B> operator*(const Expansion<A>& e, const Expansion<B>& f) {
  Expansion<2 * A * B> acc[2];
  int cur = 0;
  double t[2 * A];
  for (int k = 0; k < f.n; ++k) {
    const int nt = scale_raw(e.n, e.c, f.c[k], t);
    acc[1 - cur].n = sum_raw(acc[cur].n, acc[cur].c, nt, t, false, acc[1 - cur].c);
    cur = 1 - cur;
  }
  return acc[cur];
}

/// a b - c d, exactly.
inline Expansion<4> two_by_two(double a, double b, double c, double d) {
  return product(a, b) - product(c, d);
}

}  // namespace delmesh::geom::expansion
