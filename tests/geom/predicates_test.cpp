/// \file
/// The exact predicates against GMP: sign conventions, the documented input range, the expansion
/// primitives, and at least 10^6 cases per predicate (DELMESH_PREDICATE_CASES overrides) drawn from
/// uniform, scaled, mixed-magnitude, exactly degenerate, near-degenerate (1-2 ulp) and
/// nearly-on-surface inputs. Zero disagreements are required.

#include "delmesh/geom/predicates.hpp"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "geom/expansion.hpp"
#include "geom/predicates_reference.hpp"

namespace delmesh::geom {
namespace {

using testing::Case;
using testing::Generator;
using testing::Kind;
using testing::RationalReference;
using testing::Reference;

constexpr long kDefaultCases = 1000000;

TEST(PredicateConventions, UnitSimplices) {
  const double o[3] = {0, 0, 0}, x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1};
  EXPECT_EQ(orient2d(o, x, y), Sign::Positive);
  EXPECT_EQ(orient2d(o, y, x), Sign::Negative);
  EXPECT_EQ(orient2d(o, x, x), Sign::Zero);
  EXPECT_EQ(orient3d(o, x, y, z), Sign::Positive);
  EXPECT_EQ(orient3d(o, y, x, z), Sign::Negative);
  EXPECT_EQ(orient3d(o, x, y, o), Sign::Zero);
  const double c2[2] = {0.25, 0.25}, far2[2] = {5, 5}, on2[2] = {1, 1};
  EXPECT_EQ(incircle(o, x, y, c2), Sign::Positive);
  EXPECT_EQ(incircle(o, y, x, c2), Sign::Negative);
  EXPECT_EQ(incircle(o, x, y, far2), Sign::Negative);
  EXPECT_EQ(incircle(o, x, y, on2), Sign::Zero);
  const double c3[3] = {0.25, 0.25, 0.25}, far3[3] = {5, 5, 5}, on3[3] = {1, 1, 1};
  EXPECT_EQ(insphere(o, x, y, z, c3), Sign::Positive);
  EXPECT_EQ(insphere(o, y, x, z, c3), Sign::Negative);
  EXPECT_EQ(insphere(o, x, y, z, far3), Sign::Negative);
  EXPECT_EQ(insphere(o, x, y, z, on3), Sign::Zero);
}

TEST(PredicateConventions, ValuesMatchSigns) {
  const double a[3] = {0.1, 0.2, 0.3}, b[3] = {1.3, 0.1, -0.2}, c[3] = {0.2, 1.1, 0.4},
               d[3] = {0.3, 0.2, 1.5}, e[3] = {0.5, 0.5, 0.5};
  EXPECT_EQ(sign_of(orient2d_value(a, b, c)), orient2d(a, b, c));
  EXPECT_EQ(sign_of(incircle_value(a, b, c, e)), incircle(a, b, c, e));
  EXPECT_EQ(sign_of(orient3d_value(a, b, c, d)), orient3d(a, b, c, d));
  EXPECT_EQ(sign_of(insphere_value(a, b, c, d, e)), insphere(a, b, c, d, e));
}

TEST(PredicateRange, CoordinateInRange) {
  EXPECT_TRUE(coordinate_in_range(0.0));
  EXPECT_TRUE(coordinate_in_range(-0.0));
  EXPECT_TRUE(coordinate_in_range(1.0));
  EXPECT_TRUE(coordinate_in_range(kMaxCoordinate));
  EXPECT_TRUE(coordinate_in_range(-kMaxCoordinate));
  EXPECT_TRUE(coordinate_in_range(kMinNonzeroCoordinate));
  EXPECT_TRUE(coordinate_in_range(-kMinNonzeroCoordinate));
  EXPECT_FALSE(coordinate_in_range(std::nextafter(kMaxCoordinate, HUGE_VAL)));
  EXPECT_FALSE(coordinate_in_range(std::nextafter(kMinNonzeroCoordinate, 0.0)));
  EXPECT_FALSE(coordinate_in_range(1e-300));
  EXPECT_FALSE(coordinate_in_range(1e300));
  EXPECT_FALSE(coordinate_in_range(HUGE_VAL));
  EXPECT_FALSE(coordinate_in_range(-HUGE_VAL));
  EXPECT_FALSE(coordinate_in_range(std::nan("")));
  EXPECT_FALSE(coordinate_in_range(4.9e-324));
  // The derivation in predicates.hpp: degree 5, 5 (m + 52) <= 1074 and 5 k + 12 <= 1023.
  EXPECT_LE(5 * (160 + 52), 1074);
  EXPECT_LE(5 * 200 + 12, 1023);
}

/// The extreme corners of the range, where the exact stage runs with the largest and the smallest
/// exponents the documentation allows.
TEST(PredicateRange, ExtremeCorners) {
  Reference ref;
  const double big = kMaxCoordinate, small = kMinNonzeroCoordinate;
  const double vals[] = {
      0.0, small, -small, big, -big, std::nextafter(big, 0.0), std::nextafter(small, 1.0),
      1.0, -1.0};
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> pick(0, 8);
  long bad = 0;
  for (int it = 0; it < 20000; ++it) {
    double p[5][3];
    for (auto& q : p)
      for (double& x : q) x = vals[pick(rng)];
    bad += to_int(orient2d(p[0], p[1], p[2])) != ref.orient2d(p[0], p[1], p[2]);
    bad += to_int(orient3d(p[0], p[1], p[2], p[3])) != ref.orient3d(p[0], p[1], p[2], p[3]);
    bad += to_int(incircle(p[0], p[1], p[2], p[3])) != ref.incircle(p[0], p[1], p[2], p[3]);
    bad += to_int(insphere(p[0], p[1], p[2], p[3], p[4])) !=
           ref.insphere(p[0], p[1], p[2], p[3], p[4]);
  }
  EXPECT_EQ(bad, 0);
}

/// Expansion primitives against exact rationals.
TEST(PredicateExpansion, PrimitivesAreExact) {
  using namespace expansion;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> ex(-100, 100);
  auto value = [](const auto& e) {
    mpq_class s = 0;
    for (int i = 0; i < e.n; ++i) s += mpq_class(e.c[i]);
    return s;
  };
  auto well_formed = [](const auto& e) {
    // Increasing magnitude, no zero components, and nonoverlapping: each component is smaller
    // than the lowest set bit of the next one.
    for (int i = 0; i < e.n; ++i) {
      if (e.c[i] == 0) return false;
      if (i + 1 < e.n) {
        int ex_next;
        const double next = std::fabs(e.c[i + 1]);
        std::frexp(next, &ex_next);
        // lowest set bit of next
        double low = std::ldexp(1.0, ex_next - 53);
        while (std::fmod(next, 2 * low) == 0) low *= 2;
        if (!(std::fabs(e.c[i]) < low)) return false;
      }
    }
    return true;
  };
  for (int it = 0; it < 20000; ++it) {
    const double a = std::ldexp(u(rng), ex(rng)), b = std::ldexp(u(rng), ex(rng));
    const double c = std::ldexp(u(rng), ex(rng)), d = std::ldexp(u(rng), ex(rng));
    const Expansion<2> pab = product(a, b);
    ASSERT_EQ(value(pab), mpq_class(a) * mpq_class(b));
    const Expansion<4> m = two_by_two(a, b, c, d);
    ASSERT_TRUE(well_formed(m));
    ASSERT_EQ(value(m), mpq_class(a) * b - mpq_class(c) * d);
    const Expansion<8> s = m * c;
    ASSERT_TRUE(well_formed(s));
    ASSERT_EQ(value(s), value(m) * c);
    const Expansion<12> t = s - m;
    ASSERT_TRUE(well_formed(t));
    ASSERT_EQ(value(t), value(s) - value(m));
    ASSERT_EQ(to_int(t.sign()), sgn(value(t)));
    const Expansion<32> w = (t * d) + (m * a);
    ASSERT_TRUE(well_formed(w));
    ASSERT_EQ(value(w), value(t) * d + value(m) * a);
    const Expansion<4> diff = difference(a, b) + difference(c, d);
    ASSERT_EQ(value(diff), mpq_class(a) - b + mpq_class(c) - d);
    // Cancellation to exactly zero eliminates every component.
    ASSERT_EQ((m - m).n, 0);
    // Compression keeps the value and the form, and never lengthens.
    const Expansion<32> cw = compress(w);
    ASSERT_TRUE(well_formed(cw));
    ASSERT_LE(cw.n, w.n);
    ASSERT_EQ(value(cw), value(w));
    ASSERT_EQ(to_int(cw.sign()), sgn(value(w)));
    // Expansion times expansion.
    const Expansion<2 * 12 * 4> pw = t * m;
    ASSERT_TRUE(well_formed(pw));
    ASSERT_EQ(value(pw), value(t) * value(m));
  }
}

TEST(PredicateReference, IntegerReferenceMatchesRationals) {
  Reference ref;
  long bad = 0, n = 0;
  for (int k = 0; k < static_cast<int>(Kind::kCount); ++k) {
    const Kind kind = static_cast<Kind>(k);
    Generator g2(4, 2, 11 + k), g3(5, 3, 17 + k);
    for (int it = 0; it < 1500; ++it, ++n) {
      const Case c = g2.next(kind), s = g3.next(kind);
      bad += ref.orient2d(c.a(), c.b(), c.c()) != RationalReference::orient2d(c.a(), c.b(), c.c());
      bad += ref.incircle(c.a(), c.b(), c.c(), c.d()) !=
             RationalReference::incircle(c.a(), c.b(), c.c(), c.d());
      bad += ref.orient3d(s.a(), s.b(), s.c(), s.d()) !=
             RationalReference::orient3d(s.a(), s.b(), s.c(), s.d());
      bad += ref.insphere(s.a(), s.b(), s.c(), s.d(), s.e()) !=
             RationalReference::insphere(s.a(), s.b(), s.c(), s.d(), s.e());
    }
  }
  EXPECT_EQ(bad, 0) << "over " << n << " cases per predicate";
}

/// Runs `count` cases of one predicate, cycling through the input kinds, and reports per kind the
/// number of cases, of exact zeros and of disagreements.
template <class Pred, class Ref>
void run_against_reference(const char* name, int npts, int dim, std::uint64_t seed, long count,
                           Pred pred, Ref refpred) {
  constexpr int nk = static_cast<int>(Kind::kCount);
  long cases[nk] = {}, zeros[nk] = {}, bad[nk] = {};
  Generator gen(npts, dim, seed);
  Reference ref;
  int reported = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long it = 0; it < count; ++it) {
    const int k = static_cast<int>(it % nk);
    const Case c = gen.next(static_cast<Kind>(k));
    const int got = to_int(pred(c));
    const int want = refpred(ref, c);
    ++cases[k];
    zeros[k] += want == 0;
    if (got != want) {
      ++bad[k];
      if (reported++ < 5)
        ADD_FAILURE() << name << " (" << testing::kind_name(static_cast<Kind>(k)) << ") got " << got
                      << " want " << want << " for\n"
                      << c.str(npts, dim);
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  long total_bad = 0;
  std::printf("%s: %ld cases in %.1f s\n", name, count, secs);
  for (int k = 0; k < nk; ++k) {
    std::printf("  %-18s %9ld cases %9ld exact zeros %ld disagreements\n",
                testing::kind_name(static_cast<Kind>(k)), cases[k], zeros[k], bad[k]);
    total_bad += bad[k];
  }
  EXPECT_EQ(total_bad, 0);
}

TEST(PredicateExact, Orient2dAgainstGmp) {
  run_against_reference(
      "orient2d", 3, 2, 101, testing::case_count(kDefaultCases),
      [](const Case& c) { return orient2d(c.a(), c.b(), c.c()); },
      [](Reference& r, const Case& c) { return r.orient2d(c.a(), c.b(), c.c()); });
}

TEST(PredicateExact, Orient3dAgainstGmp) {
  run_against_reference(
      "orient3d", 4, 3, 202, testing::case_count(kDefaultCases),
      [](const Case& c) { return orient3d(c.a(), c.b(), c.c(), c.d()); },
      [](Reference& r, const Case& c) { return r.orient3d(c.a(), c.b(), c.c(), c.d()); });
}

TEST(PredicateExact, IncircleAgainstGmp) {
  run_against_reference(
      "incircle", 4, 2, 303, testing::case_count(kDefaultCases),
      [](const Case& c) { return incircle(c.a(), c.b(), c.c(), c.d()); },
      [](Reference& r, const Case& c) { return r.incircle(c.a(), c.b(), c.c(), c.d()); });
}

TEST(PredicateExact, InsphereAgainstGmp) {
  run_against_reference(
      "insphere", 5, 3, 404, testing::case_count(kDefaultCases),
      [](const Case& c) { return insphere(c.a(), c.b(), c.c(), c.d(), c.e()); },
      [](Reference& r, const Case& c) { return r.insphere(c.a(), c.b(), c.c(), c.d(), c.e()); });
}

/// The exact stages on their own (bypassing the filter), so that the stage that the filter
/// rarely leaves to them is tested on every kind of input too.
TEST(PredicateExact, ExactStagesAlone) {
  const long count = testing::case_count(kDefaultCases) / 10;
  run_against_reference(
      "orient2d_exact", 3, 2, 505, count,
      [](const Case& c) { return detail::orient2d_exact(c.a(), c.b(), c.c()); },
      [](Reference& r, const Case& c) { return r.orient2d(c.a(), c.b(), c.c()); });
  run_against_reference(
      "orient3d_exact", 4, 3, 606, count,
      [](const Case& c) { return detail::orient3d_exact(c.a(), c.b(), c.c(), c.d()); },
      [](Reference& r, const Case& c) { return r.orient3d(c.a(), c.b(), c.c(), c.d()); });
  run_against_reference(
      "incircle_exact", 4, 2, 707, count,
      [](const Case& c) { return detail::incircle_exact(c.a(), c.b(), c.c(), c.d()); },
      [](Reference& r, const Case& c) { return r.incircle(c.a(), c.b(), c.c(), c.d()); });
  run_against_reference(
      "insphere_exact", 5, 3, 808, count,
      [](const Case& c) { return detail::insphere_exact(c.a(), c.b(), c.c(), c.d(), c.e()); },
      [](Reference& r, const Case& c) { return r.insphere(c.a(), c.b(), c.c(), c.d(), c.e()); });
}

/// Exact differences whose integer range (bits between the lowest set bit and the top of the
/// largest) lies around the limits of the exact stages' integer paths (41 bits for orient3d and
/// 24 for insphere in 128 bits; 62 for both in several limbs): cospherical and coplanar lattice
/// points scaled by an integer (cocircular ones for incircle, whose limits are 30 and 62 bits),
/// the same with one coordinate moved by one unit of the lattice,
/// random integers of a given width, and integers of mixed magnitudes around the 62-bit limit;
/// each set scaled by 2^s and (but the last) translated by a multiple of its unit.
TEST(PredicateExact, IntegerRangeLimits) {
  std::mt19937_64 rng(909);
  auto int_in = [&](long lo, long hi) { return std::uniform_int_distribution<long>(lo, hi)(rng); };
  const auto& spheres = testing::lattice_spheres(3);
  const auto& circles = testing::lattice_spheres(2);
  Reference ref;
  long bad = 0, zeros = 0, n = 0;
  for (int it = 0; it < 60000; ++it) {
    const bool sphere = it % 2 == 0;
    const int bits = static_cast<int>(int_in(sphere ? 18 : 36, sphere ? 30 : 46));
    const int npts = sphere ? 5 : 4;
    Case c;
    long v[5][3];
    const int variant = static_cast<int>(int_in(0, 3));
    if (variant == 3) {
      // Integers of 20 bits times 2^0..2^42: exact differences up to about 63 bits wide (and
      // inexact ones), around the limit of the multi-limb paths; sometimes a repeated point.
      for (int i = 0; i < npts; ++i)
        for (int k = 0; k < 3; ++k) v[i][k] = int_in(-(1L << 20), 1L << 20) << int_in(0, 42);
      if (int_in(0, 2) == 0) {
        const long i = int_in(0, npts - 1), j = int_in(0, npts - 1);
        for (int k = 0; k < 3; ++k) v[i][k] = v[j][k];
      }
    } else if (variant == 2) {
      for (int i = 0; i < npts; ++i)
        for (int k = 0; k < 3; ++k) v[i][k] = int_in(-(1L << (bits - 1)), 1L << (bits - 1));
    } else if (sphere) {
      // Every fourth case: incircle on a circle of the plane (the first four points' x, y).
      const auto& set = it % 4 == 2 ? circles : spheres;
      const auto& pts = set[static_cast<std::size_t>(int_in(0, long(set.size()) - 1))];
      const long scale = int_in(1L << (bits - 7), 1L << (bits - 5));
      for (int i = 0; i < npts; ++i) {
        const auto& q = pts[static_cast<std::size_t>(int_in(0, long(pts.size()) - 1))];
        for (int k = 0; k < 3; ++k) v[i][k] = scale * q[k];
      }
    } else {
      // o + s u + t v: coplanar.
      const long big = 1L << (bits / 2 - 1);
      long o[3], u[3], w[3];
      for (int k = 0; k < 3; ++k) {
        o[k] = int_in(-big, big);
        u[k] = int_in(-big, big);
        w[k] = int_in(-big, big);
      }
      for (int i = 0; i < npts; ++i) {
        const long s = int_in(-big, big), t = int_in(-big, big);
        for (int k = 0; k < 3; ++k) v[i][k] = o[k] + s * u[k] + t * w[k];
      }
    }
    if (variant == 1) v[int_in(0, npts - 1)][int_in(0, 2)] += int_in(0, 1) ? 1 : -1;
    const int e = static_cast<int>(int_in(-100, 60));
    const long shift = variant == 3 ? 0 : int_in(-(1L << 20), 1L << 20);
    for (int i = 0; i < npts; ++i)
      for (int k = 0; k < 3; ++k) c.p[i][k] = std::ldexp(static_cast<double>(v[i][k] + shift), e);
    int got, want;
    if (sphere && it % 4 == 2) {
      // incircle of the first four points' (x, y): integer paths below 2^30 and 2^62.
      const double* q[4];
      double xy[4][2];
      for (int i = 0; i < 4; ++i) {
        xy[i][0] = c.p[i][0];
        xy[i][1] = c.p[i][1];
        q[i] = xy[i];
      }
      want = ref.incircle(q[0], q[1], q[2], q[3]);
      got = to_int(detail::incircle_exact(q[0], q[1], q[2], q[3]));
      bad += to_int(incircle(q[0], q[1], q[2], q[3])) != want;
    } else if (sphere) {
      want = ref.insphere(c.a(), c.b(), c.c(), c.d(), c.e());
      got = to_int(detail::insphere_exact(c.a(), c.b(), c.c(), c.d(), c.e()));
      bad += to_int(insphere(c.a(), c.b(), c.c(), c.d(), c.e())) != want;
    } else {
      want = ref.orient3d(c.a(), c.b(), c.c(), c.d());
      got = to_int(detail::orient3d_exact(c.a(), c.b(), c.c(), c.d()));
      bad += to_int(orient3d(c.a(), c.b(), c.c(), c.d())) != want;
    }
    zeros += want == 0;
    ++n;
    if (got != want) {
      if (bad++ < 5) {
        const char* name = !sphere ? "orient3d" : (it % 4 == 2 ? "incircle" : "insphere");
        ADD_FAILURE() << name << " got " << got << " want " << want << " for\n" << c.str(npts, 3);
      }
    }
  }
  std::printf("integer-range limits: %ld cases, %ld exact zeros\n", n, zeros);
  EXPECT_EQ(bad, 0);
  EXPECT_GT(zeros, n / 10);  // the degenerate sets do reach the zeros
}

/// The largest determinants each integer path must hold: every difference from the reference
/// point (a for orient3d, d for incircle, e for insphere) in {-M, 0, M} with M = 2^B - 1 or
/// 2^B - 2 (and a unit moved), at B on both sides of each limit (orient3d 41, incircle 30,
/// insphere 24 in 128 bits; 62 in limbs; 63 takes the expansions), scaled by 2^s. Vertices of
/// the box [-M, M] come near the bounds the limits are derived from (orient3d's 4 M^3 needs
/// 3B + 2 bits and a sign); each path scales its integers up to its limit, so a limit too wide
/// or a limb too few gets wrong signs at every width (incircle's 30 has one bit of slack against
/// the vertices: 8 M^4 at 31 bits still fits, 32 does not; docs/predicates.md §4).
TEST(PredicateExact, IntegerRangeWorstCases) {
  std::mt19937_64 rng(2417);
  auto int_in = [&](long lo, long hi) { return std::uniform_int_distribution<long>(lo, hi)(rng); };
  Reference ref;
  long bad = 0, n = 0;
  const int widths[] = {23, 24, 25, 29, 30, 31, 40, 41, 42, 61, 62, 63};
  for (int b : widths) {
    for (int it = 0; it < 3000; ++it) {
      const long m = static_cast<long>((1UL << b) - 1 - static_cast<unsigned long>(int_in(0, 1)));
      long v[4][3];
      for (auto& row : v)
        for (long& x : row) x = m * int_in(-1, 1);
      if (int_in(0, 2) == 0 && b < 63) v[int_in(0, 3)][int_in(0, 2)] -= int_in(0, 1) ? 1 : -1;
      const int e = static_cast<int>(int_in(-60, 60));
      double pts[5][3] = {};  // pts[0] is the reference point, the origin
      for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k) pts[i + 1][k] = std::ldexp(static_cast<double>(v[i][k]), e);
      const double* o = pts[0];
      int got, want;
      const char* name;
      switch (it % 3) {
        case 0:
          name = "orient3d";
          want = ref.orient3d(o, pts[1], pts[2], pts[3]);
          got = to_int(detail::orient3d_exact(o, pts[1], pts[2], pts[3]));
          break;
        case 1: {
          name = "incircle";
          double xy[4][2];
          for (int i = 0; i < 4; ++i) xy[i][0] = pts[i][0], xy[i][1] = pts[i][1];
          want = ref.incircle(xy[1], xy[2], xy[3], xy[0]);
          got = to_int(detail::incircle_exact(xy[1], xy[2], xy[3], xy[0]));
          break;
        }
        default:
          name = "insphere";
          want = ref.insphere(pts[1], pts[2], pts[3], pts[4], o);
          got = to_int(detail::insphere_exact(pts[1], pts[2], pts[3], pts[4], o));
          break;
      }
      ++n;
      if (got != want && bad++ < 5) {
        Case c;
        for (int i = 0; i < 5; ++i)
          for (int k = 0; k < 3; ++k) c.p[i][k] = pts[i][k];
        ADD_FAILURE() << name << " at " << b << " bits: got " << got << " want " << want
                      << " for (origin first)\n"
                      << c.str(5, 3);
      }
    }
  }
  std::printf("integer-range worst cases: %ld cases\n", n);
  EXPECT_EQ(bad, 0);
}

}  // namespace
}  // namespace delmesh::geom
