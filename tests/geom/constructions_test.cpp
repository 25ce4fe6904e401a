#include "delmesh/geom/constructions.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "geom/simplex_samples.hpp"

namespace {

using namespace delmesh::geom;
using namespace delmesh::test;

constexpr double kU = 0x1p-53;  // unit roundoff
constexpr double kK = 64;       // the constant of the documented bound

/// Worst observed error, in units of the documented bound's u-multiple (bound/K).
struct Worst {
  double ratio = 0;
  void add(double err, double unit) {
    if (unit > 0) ratio = std::max(ratio, err / unit);
  }
};

TEST(Constructions, RegularTetrahedron) {
  // Vertices of a cube's alternate corners: edge 2 sqrt 2, centre 0, R = sqrt 3.
  const Vec3 a{1, 1, 1}, b{1, -1, -1}, c{-1, 1, -1}, d{-1, -1, 1};
  const Vec3 cc = tet_circumcenter(a, b, c, d);
  for (double x : cc) EXPECT_NEAR(x, 0.0, 1e-15);
  EXPECT_NEAR(tet_circumradius(a, b, c, d), std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(tet_inradius(a, b, c, d), 1 / std::sqrt(3.0), 1e-15);
  const Sphere in = tet_insphere(a, b, c, d);
  for (double x : in.center) EXPECT_NEAR(x, 0.0, 1e-15);
  EXPECT_NEAR(tet_conditioning(a, b, c, d), std::sqrt(2.0), 1e-14);
  // Orientation does not matter.
  EXPECT_NEAR(tet_circumradius(b, a, c, d), std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(tet_inradius(b, a, c, d), 1 / std::sqrt(3.0), 1e-15);
}

TEST(Constructions, RightCornerTet) {
  const Vec3 o{0, 0, 0}, x{2, 0, 0}, y{0, 2, 0}, z{0, 0, 2};
  const Sphere s = tet_circumsphere(o, x, y, z);
  EXPECT_EQ(s.center, (Vec3{1, 1, 1}));
  EXPECT_DOUBLE_EQ(s.radius, std::sqrt(3.0));
  // Inradius of the corner tet with legs l: l / (3 + sqrt 3).
  EXPECT_NEAR(tet_inradius(o, x, y, z), 2 / (3 + std::sqrt(3.0)), 1e-15);
  const Sphere in = tet_insphere(o, x, y, z);
  for (double c : in.center) EXPECT_NEAR(c, 2 / (3 + std::sqrt(3.0)), 1e-15);
}

TEST(Constructions, FlatTetIsNotFinite) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0}, d{1, 1, 0};
  EXPECT_TRUE(std::isinf(tet_circumradius(a, b, c, d)));
  EXPECT_TRUE(std::isinf(tet_circumsphere(a, b, c, d).radius));
  EXPECT_EQ(tet_inradius(a, b, c, d), 0.0);
  EXPECT_TRUE(std::isinf(tet_conditioning(a, b, c, d)));
  const Vec3 cc = tet_circumcenter(a, b, c, d);
  EXPECT_FALSE(std::isfinite(cc[0]) && std::isfinite(cc[1]) && std::isfinite(cc[2]));
}

TEST(Constructions, Triangles) {
  const Vec3 a{0, 0, 0}, b{4, 0, 0}, c{0, 2, 0};
  EXPECT_EQ(triangle_circumcenter(a, b, c), (Vec3{2, 1, 0}));
  EXPECT_DOUBLE_EQ(triangle_circumradius(a, b, c), std::sqrt(5.0));
  const Sphere ds = diametral_sphere(a, b, c);
  EXPECT_EQ(ds.center, (Vec3{2, 1, 0}));
  EXPECT_DOUBLE_EQ(ds.radius, std::sqrt(5.0));
  // Equilateral in a tilted plane: the centroid.
  const Vec3 p{1, 0, 0}, q{0, 1, 0}, r{0, 0, 1};
  for (double x : triangle_circumcenter(p, q, r)) EXPECT_NEAR(x, 1.0 / 3, 1e-16);
  EXPECT_NEAR(triangle_circumradius(p, q, r), std::sqrt(2.0 / 3.0), 1e-15);
  EXPECT_NEAR(triangle_conditioning(p, q, r), 2 / std::sqrt(3.0), 1e-15);
  // 2D.
  const Vec2 a2{1, 1}, b2{5, 1}, c2{1, 3};
  EXPECT_EQ(triangle_circumcenter_2d(a2, b2, c2), (Vec2{3, 2}));
  EXPECT_DOUBLE_EQ(triangle_circumradius_2d(a2, b2, c2), std::sqrt(5.0));
  // Collinear and coincident.
  EXPECT_TRUE(std::isinf(triangle_conditioning(a, b, Vec3{8, 0, 0})));
  EXPECT_TRUE(std::isinf(triangle_circumradius(a, b, Vec3{8, 0, 0})));
  EXPECT_TRUE(std::isinf(triangle_circumradius(a, a, a)));
  EXPECT_TRUE(std::isinf(diametral_sphere(a, b, Vec3{8, 0, 0}).radius));
  EXPECT_TRUE(std::isinf(triangle_circumradius_2d(a2, b2, Vec2{9, 1})));
  EXPECT_TRUE(std::isinf(tet_circumradius(a, a, a, a)));
}

TEST(Constructions, Segments) {
  const Vec3 a{1, 2, 3}, b{3, 6, -1};
  EXPECT_EQ(midpoint(a, b), (Vec3{2, 4, 1}));
  EXPECT_EQ(midpoint(a, b), midpoint(b, a));
  const Sphere s = diametral_sphere(a, b);
  EXPECT_EQ(s.center, (Vec3{2, 4, 1}));
  EXPECT_DOUBLE_EQ(s.radius, 3.0);
}

TEST(Constructions, CircumcenterIsPermutationInvariant) {
  SimplexSampler sm(7);
  for (int it = 0; it < 2000; ++it) {
    const Tet t = sm.tet(Family::Uniform);
    const Vec3 c0 = tet_circumcenter(t[0], t[1], t[2], t[3]);
    const Vec3 c1 = tet_circumcenter(t[2], t[0], t[3], t[1]);
    const double r = tet_circumradius(t[0], t[1], t[2], t[3]);
    const double tol =
        4 * kK * kU * tet_conditioning(t[0], t[1], t[2], t[3]) * r + 4 * kU * norm(c0);
    EXPECT_LE(norm(sub(c0, c1)), tol);
  }
}

/// The documented bound |c - c*| <= K u kappa R + u |c| and |R - R*| <= K u kappa R, checked
/// against GMP rational circumcenters on every family.
TEST(Constructions, TetCircumcenterAgainstRationals) {
  SimplexSampler sm(12345);
  for (Family fam : kAllFamilies) {
    Worst wc, wr;
    double worst_kappa = 0;
    int n = 0;
    for (int it = 0; it < 4000; ++it) {
      const Tet t = sm.tet(fam);
      Q3 ce;
      if (!exact_tet_circumcenter(t, ce)) continue;
      const Sphere s = tet_circumsphere(t[0], t[1], t[2], t[3]);
      const double kappa = tet_conditioning(t[0], t[1], t[2], t[3]);
      if (!std::isfinite(kappa) || kappa > 1e12) continue;  // bound meaningless (kappa u ~ 1)
      ++n;
      worst_kappa = std::max(worst_kappa, kappa);
      const double err_c = qdist(s.center, ce);
      // Exact R^2 = |a - c*|^2.
      const Q3 da = qsub(q3(t[0]), ce);
      const double r_exact = qsqrt(qdot(da, da));
      const double err_r = std::fabs(s.radius - r_exact);
      const double unit_c = kU * kappa * r_exact;
      ASSERT_LE(err_c, kK * unit_c + kU * norm(s.center))
          << family_name(fam) << " it " << it << " kappa " << kappa;
      ASSERT_LE(err_r, kK * unit_c) << family_name(fam) << " it " << it << " kappa " << kappa;
      wc.add(std::max(0.0, err_c - kU * norm(s.center)), unit_c);
      wr.add(err_r, unit_c);
    }
    EXPECT_GT(n, 1000) << family_name(fam);
    std::printf(
        "[tet circumcenter] %-16s n=%5d  max kappa %.2e  worst |c-c*|/(u kappa R) %.2f"
        "  worst |R-R*|/(u kappa R) %.2f\n",
        family_name(fam), n, worst_kappa, wc.ratio, wr.ratio);
  }
}

TEST(Constructions, TriangleCircumcenterAgainstRationals) {
  SimplexSampler sm(777);
  for (Family fam : kAllFamilies) {
    Worst wc, wr;
    double worst_kappa = 0;
    int n = 0;
    for (int it = 0; it < 4000; ++it) {
      const Tri t = sm.tri(fam);
      Q3 ce;
      if (!exact_triangle_circumcenter(t, ce)) continue;
      const Sphere s = diametral_sphere(t[0], t[1], t[2]);
      const double kappa = triangle_conditioning(t[0], t[1], t[2]);
      if (!std::isfinite(kappa) || kappa > 1e12) continue;
      ++n;
      worst_kappa = std::max(worst_kappa, kappa);
      const double err_c = qdist(s.center, ce);
      const Q3 da = qsub(q3(t[0]), ce);
      const double r_exact = qsqrt(qdot(da, da));
      const double err_r = std::fabs(s.radius - r_exact);
      const double unit_c = kU * kappa * r_exact;
      ASSERT_LE(err_c, kK * unit_c + kU * norm(s.center))
          << family_name(fam) << " it " << it << " kappa " << kappa;
      ASSERT_LE(err_r, kK * unit_c) << family_name(fam) << " it " << it;
      EXPECT_EQ(s.center, triangle_circumcenter(t[0], t[1], t[2]));
      EXPECT_EQ(s.radius, triangle_circumradius(t[0], t[1], t[2]));
      wc.add(std::max(0.0, err_c - kU * norm(s.center)), unit_c);
      wr.add(err_r, unit_c);
    }
    EXPECT_GT(n, 1000) << family_name(fam);
    std::printf(
        "[tri circumcenter] %-16s n=%5d  max kappa %.2e  worst |c-c*|/(u kappa R) %.2f"
        "  worst |R-R*|/(u kappa R) %.2f\n",
        family_name(fam), n, worst_kappa, wc.ratio, wr.ratio);
  }
}

TEST(Constructions, Triangle2dAgainstRationals) {
  SimplexSampler sm(4242);
  Worst wc;
  for (Family fam : kAllFamilies) {
    for (int it = 0; it < 3000; ++it) {
      Tri t3 = sm.tri(fam);
      // Project to the xy plane (the families are rotated in 3D; the projection keeps shapes
      // random enough, and may be flatter).
      Tri t = t3;
      for (auto& p : t) p[2] = 0;
      Q3 ce;
      if (!exact_triangle_circumcenter(t, ce)) continue;
      const double pa[2] = {t[0][0], t[0][1]}, pb[2] = {t[1][0], t[1][1]},
                   pc[2] = {t[2][0], t[2][1]};
      const double kappa = triangle_conditioning(t[0], t[1], t[2]);
      if (!std::isfinite(kappa) || kappa > 1e12) continue;
      const Vec2 c = triangle_circumcenter_2d(pa, pb, pc);
      const double r = triangle_circumradius_2d(pa, pb, pc);
      const double err_c = qdist({c[0], c[1], 0.0}, ce);
      const Q3 da = qsub(q3(t[0]), ce);
      const double r_exact = qsqrt(qdot(da, da));
      const double unit = kU * kappa * r_exact;
      ASSERT_LE(err_c, kK * unit + kU * std::hypot(c[0], c[1])) << family_name(fam) << " " << it;
      ASSERT_LE(std::fabs(r - r_exact), kK * unit) << family_name(fam) << " " << it;
      wc.add(std::max(0.0, err_c - kU * std::hypot(c[0], c[1])), unit);
    }
  }
  std::printf("[2d circumcenter] worst |c-c*|/(u kappa R) %.2f\n", wc.ratio);
}

/// The insphere centre is equidistant (= r) from the four face planes; checked exactly.
TEST(Constructions, InsphereAgainstRationals) {
  SimplexSampler sm(99);
  for (Family fam : {Family::Uniform, Family::Needle, Family::FarFromOrigin}) {
    for (int it = 0; it < 1000; ++it) {
      const Tet t = sm.tet(fam);
      const double kappa = tet_conditioning(t[0], t[1], t[2], t[3]);
      if (!std::isfinite(kappa) || kappa > 1e6) continue;
      const Sphere s = tet_insphere(t[0], t[1], t[2], t[3]);
      const Q3 c = q3(s.center);
      const double scale = tet_circumradius(t[0], t[1], t[2], t[3]);
      for (int f = 0; f < 4; ++f) {
        const Q3 a = q3(t[(f + 1) % 4]), b = q3(t[(f + 2) % 4]), d = q3(t[(f + 3) % 4]);
        const Q3 n = qcross(qsub(b, a), qsub(d, a));
        const mpq_class h = qdot(qsub(c, a), n);
        const double dist = std::sqrt(mpq_class(h * h / qdot(n, n)).get_d());
        ASSERT_NEAR(dist, s.radius, 1e3 * kU * kappa * kappa * scale + 4 * kU * norm(s.center))
            << family_name(fam) << " " << it << " face " << f;
      }
    }
  }
}

}  // namespace
