/// \file
/// Exact stages of the predicates and their plain floating-point values.
///
/// Four paths per predicate (docs/predicates.md §4):
///  - the differences of the coordinates (relative to one point) are computed with two-sum,
///    d = D + t exactly with D the rounded difference and |t| <= u|D|; when every tail t is zero
///    and the differences span a narrow integer range (at most 41 bits for orient3d, 30 for
///    incircle, 24 for insphere; 62 for all three in several 64-bit limbs), they are scaled to
///    integers and the determinant is evaluated in 128-bit or multi-limb integer arithmetic;
///  - other exact differences (the common case for degenerate input: lattice points, points that
///    share exponents): the determinant of the differences in expansion arithmetic;
///  - otherwise (orient3d and insphere) an adaptive stage in the manner of Shewchuk's stages B
///    and C: the determinant of the rounded differences D exactly, plus the first-order effect of
///    the tails in floating point, accepted when it exceeds a bound on everything neglected
///    (second-order tail terms and all rounding errors, in units of u^2 times the permanent);
///  - when that is not decisive, the determinant of the raw coordinates with a column of ones
///    (and of lifts) in expansion arithmetic, so no difference needs to be exact.

#include "delmesh/geom/predicates.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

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

/// l * e with l = x^2 + y^2, by scaling twice per coordinate.
template <int N>
Expansion<8 * N> lift_times_2d(const Expansion<N>& e, const double* p) {
  return (e * p[0]) * p[0] + (e * p[1]) * p[1];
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

/// Rounded differences and their tails: p[k] - q[k] = hi[k] + lo[k] exactly, |lo[k]| <= u|hi[k]|.
/// Returns true when every tail is zero.
template <int Dim>
bool split_differences(const double* p, const double* q, double* hi, double* lo) {
  bool exact = true;
  for (int k = 0; k < Dim; ++k) {
    expansion::two_sum(p[k], -q[k], hi[k], lo[k]);
    exact = exact && lo[k] == 0;
  }
  return exact;
}

constexpr double kU = 0x1p-53;  // unit roundoff

__extension__ typedef __int128 Int128;
__extension__ typedef unsigned __int128 UInt128;

/// Exact doubles as integers on one scale: with hi the least h such that |x_i| < 2^h for all i,
/// when every x_i is an integer multiple of 2^(hi - max_bits), writes out[i] = x_i 2^(max_bits -
/// hi) (exact integers, |out[i]| < 2^max_bits) and returns true. Equivalently: with x_i = m_i
/// 2^(e_i), m_i odd, the integer range hi - min e_i is at most max_bits. False otherwise, and
/// when the largest |x_i| or the scale factor is not a normal double (the exact stages then take
/// their expansion paths). In floating point, so that the loops vectorize: the scaling by a power
/// of two is exact unless its result is subnormal (then not an integer) or zero (checked).
template <int N>
bool to_integers(const double* x, int max_bits, std::int64_t* out) {
  double m = 0;
  for (int i = 0; i < N; ++i) m = std::max(m, std::fabs(x[i]));
  if (m == 0) {
    for (int i = 0; i < N; ++i) out[i] = 0;
    return true;
  }
  std::uint64_t u;
  std::memcpy(&u, &m, sizeof u);
  const int biased = static_cast<int>(u >> 52);  // m > 0: no sign bit
  if (biased == 0 || biased == 0x7ff) return false;
  // m < 2^hi with hi = biased - 1022; the scale is 2^(max_bits - hi).
  const int scale_biased = max_bits - (biased - 1022) + 1023;
  if (scale_biased <= 0 || scale_biased >= 0x7ff) return false;
  const std::uint64_t su = static_cast<std::uint64_t>(scale_biased) << 52;
  double scale;
  std::memcpy(&scale, &su, sizeof scale);
  double y[N];
  bool integral = true;
  for (int i = 0; i < N; ++i) {
    y[i] = x[i] * scale;
    integral = integral & (y[i] == std::trunc(y[i])) & ((y[i] != 0) | (x[i] == 0));
  }
  if (!integral) return false;
  for (int i = 0; i < N; ++i) out[i] = static_cast<std::int64_t>(y[i]);
  return true;
}

/// det[u; v; w] of integer rows as det3 (the same expansion), for |entries| < 2^41: the minors
/// stay below 2^83 and the result below 2^126.
Int128 det3_integers(const std::int64_t* u, const std::int64_t* v, const std::int64_t* w) {
  const Int128 mvw = Int128(v[0]) * w[1] - Int128(v[1]) * w[0];
  const Int128 muw = Int128(u[0]) * w[1] - Int128(u[1]) * w[0];
  const Int128 muv = Int128(u[0]) * v[1] - Int128(u[1]) * v[0];
  return (mvw * u[2] - muw * v[2]) + muv * w[2];
}

Sign sign_of_integer(Int128 x) {
  return x > 0 ? Sign::Positive : (x < 0 ? Sign::Negative : Sign::Zero);
}

/// Widest integer range (bits) of the differences for which the integer stages cannot overflow.
/// orient3d: |det3| < 3 2^(3B+1) <= 2^126 for B = 41.
/// insphere: minors < 2^(2B+1) and lifts < 2^(2B+2) in 64 bits, the 3x3 minors < 2^(3B+3),
/// each term < 2^(5B+5) and the sum of four < 2^(5B+7) <= 2^127 for B = 24.
constexpr int kOrient3dIntegerBits = 41;
constexpr int kInsphereIntegerBits = 24;

/// Signed integers of N 64-bit limbs (least significant first) in two's complement: the exact
/// stages' integer paths for differences up to 62 bits wide. Sums and products are taken modulo
/// 2^(64N), which is exact for values that fit.
template <int N>
struct Wide {
  std::uint64_t w[N];
};

template <int N>
Wide<N> wide(Int128 x) {
  Wide<N> r;
  const auto u = static_cast<UInt128>(x);
  r.w[0] = static_cast<std::uint64_t>(u);
  if constexpr (N > 1) r.w[1] = static_cast<std::uint64_t>(u >> 64);
  const std::uint64_t fill = x < 0 ? ~std::uint64_t{0} : 0;
  for (int i = 2; i < N; ++i) r.w[i] = fill;
  return r;
}

/// x sign-extended to M >= N limbs.
template <int M, int N>
Wide<M> widen(const Wide<N>& x) {
  Wide<M> r;
  const std::uint64_t fill = (x.w[N - 1] >> 63) ? ~std::uint64_t{0} : 0;
  for (int i = 0; i < M; ++i) r.w[i] = i < N ? x.w[i] : fill;
  return r;
}

template <int N>
Wide<N> operator+(const Wide<N>& a, const Wide<N>& b) {
  Wide<N> r;
  std::uint64_t carry = 0;
  for (int i = 0; i < N; ++i) {
    const UInt128 t = static_cast<UInt128>(a.w[i]) + b.w[i] + carry;
    r.w[i] = static_cast<std::uint64_t>(t);
    carry = static_cast<std::uint64_t>(t >> 64);
  }
  return r;
}

template <int N>
Wide<N> operator-(const Wide<N>& a, const Wide<N>& b) {
  Wide<N> r;
  std::uint64_t borrow = 0;
  for (int i = 0; i < N; ++i) {
    const UInt128 t = static_cast<UInt128>(a.w[i]) - b.w[i] - borrow;
    r.w[i] = static_cast<std::uint64_t>(t);
    borrow = static_cast<std::uint64_t>(t >> 64) & 1;
  }
  return r;
}

/// a b modulo 2^(64N) (the low N limbs of the product of the sign-extended operands).
template <int N>
Wide<N> operator*(const Wide<N>& a, const Wide<N>& b) {
  Wide<N> r;
  for (int i = 0; i < N; ++i) r.w[i] = 0;
  for (int i = 0; i < N; ++i) {
    std::uint64_t carry = 0;
    for (int j = 0; i + j < N; ++j) {
      const UInt128 t = static_cast<UInt128>(a.w[i]) * b.w[j] + r.w[i + j] + carry;
      r.w[i + j] = static_cast<std::uint64_t>(t);
      carry = static_cast<std::uint64_t>(t >> 64);
    }
  }
  return r;
}

template <int N>
Sign sign_of_wide(const Wide<N>& x) {
  if (x.w[N - 1] >> 63) return Sign::Negative;
  for (int i = 0; i < N; ++i)
    if (x.w[i] != 0) return Sign::Positive;
  return Sign::Zero;
}

/// Widest integer range of the differences for the multi-limb paths: below 2^62 every 2x2 minor
/// (< 2^125) and lift (< 2^126) fits in 128 bits, every 3x3 minor (< 2^189) in three limbs and
/// the insphere determinant (< 2^(5B+7) = 2^317) in five.
constexpr int kWideIntegerBits = 62;

/// det3 of integer rows (|entries| < 2^62) in three limbs, the same expansion as det3.
Wide<3> det3_wide(const std::int64_t* u, const std::int64_t* v, const std::int64_t* w) {
  const Int128 mvw = Int128(v[0]) * w[1] - Int128(v[1]) * w[0];
  const Int128 muw = Int128(u[0]) * w[1] - Int128(u[1]) * w[0];
  const Int128 muv = Int128(u[0]) * v[1] - Int128(u[1]) * v[0];
  return (wide<3>(mvw) * wide<3>(u[2]) - wide<3>(muw) * wide<3>(v[2])) +
         wide<3>(muv) * wide<3>(w[2]);
}

/// insphere of integer differences (|entries| < 2^62) in five limbs, the expansion of
/// insphere_integers.
Sign insphere_wide(const std::int64_t* p, const std::int64_t* q, const std::int64_t* r,
                   const std::int64_t* s) {
  auto lift = [](const std::int64_t* u) {
    return wide<5>((Int128(u[0]) * u[0] + Int128(u[1]) * u[1]) + Int128(u[2]) * u[2]);
  };
  auto term = [&](const std::int64_t* u, const std::int64_t* v, const std::int64_t* w,
                  const std::int64_t* x) { return widen<5>(det3_wide(u, v, w)) * lift(x); };
  return sign_of_wide((term(q, r, s, p) - term(p, r, s, q)) +
                      (term(p, q, s, r) - term(p, q, r, s)));
}

/// incircle of integer differences p, q, r (2 each) from the fourth point, with the expansion of
/// incircle_exact: lp m(q,r) - lq m(p,r) + lr m(p,q). Below 2^30 the minors and lifts (< 2^61)
/// fit in 64 bits and the sum (< 2^124) in 128; below 2^62 they fit in 128 bits and the sum
/// (< 2^(4B+4) = 2^252) in four limbs.
Sign incircle_integers(const std::int64_t* p, const std::int64_t* q, const std::int64_t* r,
                       int bits) {
  if (bits <= 30) {
    auto minor = [](const std::int64_t* u, const std::int64_t* v) {
      return u[0] * v[1] - u[1] * v[0];
    };
    auto lift = [](const std::int64_t* u) { return u[0] * u[0] + u[1] * u[1]; };
    const Int128 det = (Int128(lift(p)) * minor(q, r) - Int128(lift(q)) * minor(p, r)) +
                       Int128(lift(r)) * minor(p, q);
    return sign_of_integer(det);
  }
  auto minor = [](const std::int64_t* u, const std::int64_t* v) {
    return wide<4>(Int128(u[0]) * v[1] - Int128(u[1]) * v[0]);
  };
  auto lift = [](const std::int64_t* u) {
    return wide<4>(Int128(u[0]) * u[0] + Int128(u[1]) * u[1]);
  };
  return sign_of_wide((lift(p) * minor(q, r) - lift(q) * minor(p, r)) + lift(r) * minor(p, q));
}

/// insphere of integer differences p, q, r, s (3 each, |entries| < 2^24) from the fifth point,
/// with the expansion of insphere_exact: lp det3(q,r,s) - lq det3(p,r,s) + lr det3(p,q,s)
/// - ls det3(p,q,r).
Sign insphere_integers(const std::int64_t* p, const std::int64_t* q, const std::int64_t* r,
                       const std::int64_t* s) {
  auto minor = [](const std::int64_t* u, const std::int64_t* v) {
    return u[0] * v[1] - u[1] * v[0];
  };
  auto lift = [](const std::int64_t* u) { return (u[0] * u[0] + u[1] * u[1]) + u[2] * u[2]; };
  const std::int64_t mpq = minor(p, q), mpr = minor(p, r), mps = minor(p, s);
  const std::int64_t mqr = minor(q, r), mqs = minor(q, s), mrs = minor(r, s);
  const Int128 dqrs = (Int128(mrs) * q[2] - Int128(mqs) * r[2]) + Int128(mqr) * s[2];
  const Int128 dprs = (Int128(mrs) * p[2] - Int128(mps) * r[2]) + Int128(mpr) * s[2];
  const Int128 dpqs = (Int128(mqs) * p[2] - Int128(mps) * q[2]) + Int128(mpq) * s[2];
  const Int128 dpqr = (Int128(mqr) * p[2] - Int128(mpr) * q[2]) + Int128(mpq) * r[2];
  const Int128 det = (dqrs * lift(p) - dprs * lift(q)) + (dpqs * lift(r) - dpqr * lift(s));
  return sign_of_integer(det);
}

/// det[u; v; w] in floating point, the same expansion as det3.
double det3_value(const double* u, const double* v, const double* w) {
  const double mvw = v[0] * w[1] - v[1] * w[0];
  const double muw = u[0] * w[1] - u[1] * w[0];
  const double muv = u[0] * v[1] - u[1] * v[0];
  return (u[2] * mvw - v[2] * muw) + w[2] * muv;
}

/// The permanent of det3: every product in absolute value.
double det3_permanent(const double* u, const double* v, const double* w) {
  using std::fabs;
  const double mvw = fabs(v[0] * w[1]) + fabs(v[1] * w[0]);
  const double muw = fabs(u[0] * w[1]) + fabs(u[1] * w[0]);
  const double muv = fabs(u[0] * v[1]) + fabs(u[1] * v[0]);
  return (fabs(u[2]) * mvw + fabs(v[2]) * muw) + fabs(w[2]) * muv;
}

/// Bound on the error of an expansion's estimate(): n u sum|c_i|.
template <int N>
double estimate_error(const Expansion<N>& e) {
  double a = 0;
  for (int i = 0; i < e.n; ++i) a += std::fabs(e.c[i]);
  return e.n * kU * a;
}

/// Decides sign(x) from an estimate s of x when |x - s| <= err (err computed in floating point
/// from nonnegative terms, so a relative margin covers its own rounding). Zero when undecided.
/// The permanent must be normal and far from underflow for the bounds to hold.
Sign decided(double s, double err, double permanent) {
  if (!(permanent >= 0x1p-800) || !std::isfinite(permanent)) return Sign::Zero;
  if (std::fabs(s) > err * (1 + 0x1p-20)) return sign_of(s);
  return Sign::Zero;
}

/// Double-word ("double-double") numbers h + l, |l| <= u|h|, with the operations of Joldes,
/// Muller & Popescu (2017, "Tight and rigorous error bounds for basic building blocks of
/// double-word arithmetic"). Relative error bounds of the results: add (their Algorithm 6,
/// AccurateDWPlusDW) 3u^2/(1-4u); times a double (Algorithm 7, DWTimesFP1) 1.5u^2 + 4u^3;
/// times a double-word (Algorithm 10, DWTimesDW1) 7u^2. No underflow or overflow assumed.
struct Dw {
  double h = 0, l = 0;
};

Dw dw_product(double a, double b) {
  Dw r;
  expansion::two_product(a, b, r.h, r.l);
  return r;
}

Dw dw_add(Dw x, Dw y) {
  double sh, sl, th, tl, vh, vl;
  expansion::two_sum(x.h, y.h, sh, sl);
  expansion::two_sum(x.l, y.l, th, tl);
  const double c = sl + th;
  expansion::fast_two_sum(sh, c, vh, vl);
  const double w = tl + vl;
  Dw z;
  expansion::fast_two_sum(vh, w, z.h, z.l);
  return z;
}

Dw dw_neg(Dw x) {
  return {-x.h, -x.l};
}
Dw dw_sub(Dw x, Dw y) {
  return dw_add(x, dw_neg(y));
}

Dw dw_scale(Dw x, double y) {
  double ch, cl1, th, tl1;
  expansion::two_product(x.h, y, ch, cl1);
  const double cl2 = x.l * y;
  expansion::fast_two_sum(ch, cl2, th, tl1);
  const double tl2 = tl1 + cl1;
  Dw z;
  expansion::fast_two_sum(th, tl2, z.h, z.l);
  return z;
}

Dw dw_mul(Dw x, Dw y) {
  double ch, cl1;
  expansion::two_product(x.h, y.h, ch, cl1);
  const double tl1 = x.h * y.l, tl2 = x.l * y.h;
  const double cl2 = tl1 + tl2;
  const double cl3 = cl1 + cl2;
  Dw z;
  expansion::fast_two_sum(ch, cl3, z.h, z.l);
  return z;
}

/// m(u,v) = u_x v_y - u_y v_x: error <= 3.01 u^2 (|u_x v_y| + |u_y v_x|).
Dw dw_minor(const double* u, const double* v) {
  return dw_sub(dw_product(u[0], v[1]), dw_product(u[1], v[0]));
}

/// det[u;v;w] from the minors of its rows' (x,y) parts, as det3: error <= 11.04 u^2 perm.
/// (Each minor 3.01, times a coordinate +2.01, two additions +3.01 each.)
Dw dw_det3(const double* u, const double* v, const double* w, Dw mvw, Dw muw, Dw muv) {
  return dw_add(dw_sub(dw_scale(mvw, u[2]), dw_scale(muw, v[2])), dw_scale(muv, w[2]));
}

/// |x|^2: exact squares, two additions: error <= 6.02 u^2 |x|^2.
Dw dw_lift(const double* x) {
  return dw_add(dw_add(dw_product(x[0], x[0]), dw_product(x[1], x[1])), dw_product(x[2], x[2]));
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
    acc[1 - cur].n =
        expansion::sum_raw(acc[cur].n, acc[cur].c, t.n, t.c, r % 2 == 0, acc[1 - cur].c);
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
    acc[1 - cur].n =
        expansion::sum_raw(acc[cur].n, acc[cur].c, t.n, t.c, r % 2 == 1, acc[1 - cur].c);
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
  double p[3], q[3], r[3], tp[3], tq[3], tr[3];
  const bool ep = split_differences<3>(b, a, p, tp);
  const bool eq = split_differences<3>(c, a, q, tq);
  const bool er = split_differences<3>(d, a, r, tr);
  if (ep && eq && er) {
    // Exact differences spanning few bits (lattice and CAD coordinates): integers.
    const double x[9] = {p[0], p[1], p[2], q[0], q[1], q[2], r[0], r[1], r[2]};
    std::int64_t n[9];
    if (to_integers<9>(x, kOrient3dIntegerBits, n)) {
      return sign_of_integer(det3_integers(n, n + 3, n + 6));
    }
    if (to_integers<9>(x, kWideIntegerBits, n)) return sign_of_wide(det3_wide(n, n + 3, n + 6));
  }
  // det(p+tp, q+tq, r+tr) = det(p,q,r) + [det(tp,q,r) + det(p,tq,r) + det(p,q,tr)] + R, with
  // |R| <= (3u^2 + u^3) perm(p,q,r) since |t| <= u|D| entrywise. The first-order sum is
  // evaluated in floating point: each det3_value errs by at most 6u of its permanent, which is
  // at most u perm(p,q,r), and the two additions by 2u of the sum (<= 3u perm): in all below
  // 32 u^2 perm; with the estimate's own error and the final addition, 64 u^2 perm is safe.
  const double first = (det3_value(tp, q, r) + det3_value(p, tq, r)) + det3_value(p, q, tr);
  const double perm = det3_permanent(p, q, r);
  // First try: det(p,q,r) in double-word arithmetic, error below 11.04 u^2 perm (dw_det3); with
  // the rest of the bound above and the final roundings, 128 u^2 perm + 2u|s| is safe.
  const Dw wdet = dw_det3(p, q, r, dw_minor(q, r), dw_minor(p, r), dw_minor(p, q));
  const double wsum = wdet.h + (wdet.l + first);
  const Sign wsign = decided(wsum, 2 * kU * std::fabs(wsum) + 128 * kU * kU * perm, perm);
  if (wsign != Sign::Zero) return wsign;
  const Expansion<24> det = det3(p, q, r);
  if (ep && eq && er) return det.sign();
  const double s = det.estimate() + first;
  const double err = estimate_error(det) + kU * std::fabs(s) + 64 * kU * kU * perm;
  const Sign sign = decided(s, err, perm);
  if (sign != Sign::Zero) return sign;
  return orient3d_raw(a, b, c, d).sign();
}

Sign incircle_exact(const double* a, const double* b, const double* c, const double* d) {
  double p[2], q[2], r[2];
  const bool ep = exact_differences<2>(a, d, p);
  const bool eq = exact_differences<2>(b, d, q);
  const bool er = exact_differences<2>(c, d, r);
  if (ep && eq && er) {
    const double x[6] = {p[0], p[1], q[0], q[1], r[0], r[1]};
    std::int64_t n[6];
    if (to_integers<6>(x, 30, n)) return incircle_integers(n, n + 2, n + 4, 30);
    if (to_integers<6>(x, kWideIntegerBits, n)) {
      return incircle_integers(n, n + 2, n + 4, kWideIntegerBits);
    }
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
  double p[3], q[3], r[3], s[3], xp[3], xq[3], xr[3], xs[3];
  const bool ep = split_differences<3>(a, e, p, xp);
  const bool eq = split_differences<3>(b, e, q, xq);
  const bool er = split_differences<3>(c, e, r, xr);
  const bool es = split_differences<3>(d, e, s, xs);
  if (ep && eq && er && es) {
    // Exact differences spanning few bits (lattice and CAD coordinates, where most calls are
    // exact zeros: cospherical points): integers.
    const double x[12] = {p[0], p[1], p[2], q[0], q[1], q[2], r[0], r[1], r[2], s[0], s[1], s[2]};
    std::int64_t n[12];
    if (to_integers<12>(x, kInsphereIntegerBits, n)) {
      return insphere_integers(n, n + 3, n + 6, n + 9);
    }
    if (to_integers<12>(x, kWideIntegerBits, n)) return insphere_wide(n, n + 3, n + 6, n + 9);
  }
  // lp det3(q,r,s) - lq det3(p,r,s) + lr det3(p,q,s) - ls det3(p,q,r), relative to e.
  // Adaptive stage: the value at the rounded differences plus the first-order effect of the
  // tails, d(l_x) = 2 x.xt and d(det3) = one row replaced by its tails at a time.
  // The polynomial has degree 5 and |tail| <= u|D| entrywise, so the neglected higher orders are
  // at most ((1+u)^5 - 1 - 5u) perm <= 10.01 u^2 perm. Each first-order term is evaluated with
  // relative error below 16u of its own permanent, and those permanents sum to at most 5u perm;
  // the eight-term sum adds 8u of at most 5u perm: below 128 u^2 perm in all. With the
  // exact value (second try below), 256 u^2 perm plus the estimate's error and the final
  // rounding is safe.
  auto dot = [](const double* x, const double* y) {
    return (x[0] * y[0] + x[1] * y[1]) + x[2] * y[2];
  };
  auto lift = [&](const double* x) { return dot(x, x); };
  const double dqrs = det3_value(q, r, s), dprs = det3_value(p, r, s);
  const double dpqs = det3_value(p, q, s), dpqr = det3_value(p, q, r);
  const double ddqrs = (det3_value(xq, r, s) + det3_value(q, xr, s)) + det3_value(q, r, xs);
  const double ddprs = (det3_value(xp, r, s) + det3_value(p, xr, s)) + det3_value(p, r, xs);
  const double ddpqs = (det3_value(xp, q, s) + det3_value(p, xq, s)) + det3_value(p, q, xs);
  const double ddpqr = (det3_value(xp, q, r) + det3_value(p, xq, r)) + det3_value(p, q, xr);
  const double first =
      ((2 * dot(p, xp) * dqrs + lift(p) * ddqrs) - (2 * dot(q, xq) * dprs + lift(q) * ddprs)) +
      ((2 * dot(r, xr) * dpqs + lift(r) * ddpqs) - (2 * dot(s, xs) * dpqr + lift(s) * ddpqr));
  const double perm = (lift(p) * det3_permanent(q, r, s) + lift(q) * det3_permanent(p, r, s)) +
                      (lift(r) * det3_permanent(p, q, s) + lift(s) * det3_permanent(p, q, r));
  // Adaptive stage, first try: the value at the rounded differences in double-word arithmetic.
  // Each term l_x det3 errs by at most (7 + 6.02 + 11.04) u^2 of its permanent (the product's
  // own error plus the factors' errors), and the three additions add 3.01 u^2 each of the total
  // permanent: below 34 u^2 perm. With the neglected higher tail orders (10.01), the first-order
  // sum's evaluation (128) and the final two roundings (u|s| plus below 7 u^2 perm), everything
  // neglected is below 180 u^2 perm + u|s|; 512 u^2 perm + 2u|s| is safe.
  const Dw mpq = dw_minor(p, q), mpr = dw_minor(p, r), mps = dw_minor(p, s);
  const Dw mqr = dw_minor(q, r), mqs = dw_minor(q, s), mrs = dw_minor(r, s);
  const Dw wqrs = dw_det3(q, r, s, mrs, mqs, mqr), wprs = dw_det3(p, r, s, mrs, mps, mpr);
  const Dw wpqs = dw_det3(p, q, s, mqs, mps, mpq), wpqr = dw_det3(p, q, r, mqr, mpr, mpq);
  const Dw wdet = dw_add(dw_sub(dw_mul(dw_lift(p), wqrs), dw_mul(dw_lift(q), wprs)),
                         dw_sub(dw_mul(dw_lift(r), wpqs), dw_mul(dw_lift(s), wpqr)));
  const double wsum = wdet.h + (wdet.l + first);
  const Sign wsign = decided(wsum, 2 * kU * std::fabs(wsum) + 512 * kU * kU * perm, perm);
  if (wsign != Sign::Zero) return wsign;
  // The value at the rounded differences exactly. Full-precision differences make long minors:
  // compress each determinant and lift before their product (a few components each instead of
  // 24 and 6).
  auto term = [](const double* u, const double* v, const double* w, const double* x) {
    return expansion::compress(det3(u, v, w)) * lift_of<3>(x);
  };
  const auto det = (term(q, r, s, p) - term(p, r, s, q)) + (term(p, q, s, r) - term(p, q, r, s));
  // No tails: that value is the answer.
  if (ep && eq && er && es) return det.sign();
  // Second try: that value plus the first-order effect of the tails.
  const double sum = det.estimate() + first;
  const double err = estimate_error(det) + kU * std::fabs(sum) + 256 * kU * kU * perm;
  const Sign sign = decided(sum, err, perm);
  if (sign != Sign::Zero) return sign;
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
