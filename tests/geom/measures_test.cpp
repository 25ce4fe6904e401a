#include "delmesh/geom/measures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "geom/simplex_samples.hpp"

namespace {

using namespace delmesh::geom;
using namespace delmesh::test;

constexpr double kU = 0x1p-53;
constexpr double kK = 64;
constexpr long double kPiL = 3.141592653589793238462643383279502884L;

/// Conditioning of vertex i of tet t (product of its incident edge lengths / |6V|), in doubles.
double vertex_kappa(const Tet& t, int i) {
  const double vol6 = std::fabs(6 * tet_signed_volume(t[0], t[1], t[2], t[3]));
  double p = 1;
  for (int j = 0; j < 4; ++j)
    if (j != i) p *= norm(sub(t[j], t[i]));
  return p / vol6;
}

TEST(Measures, RegularTetrahedron) {
  const Vec3 a{1, -1, -1}, b{1, 1, 1}, c{-1, 1, -1}, d{-1, -1, 1};
  ASSERT_GT(tet_signed_volume(a, b, c, d), 0);
  // Edge 2 sqrt 2: V = L^3 / (6 sqrt 2) = 8/3.
  EXPECT_NEAR(tet_signed_volume(a, b, c, d), 8.0 / 3.0, 1e-15);
  EXPECT_NEAR(tet_signed_volume(b, a, c, d), -8.0 / 3.0, 1e-15);
  for (double x : tet_dihedral_angles(a, b, c, d)) EXPECT_NEAR(x, kRegularTetDihedral, 1e-12);
  EXPECT_NEAR(kRegularTetDihedral, std::acos(1.0 / 3.0) * 180 / M_PI, 1e-13);
  EXPECT_NEAR(tet_min_dihedral(a, b, c, d), 70.5288, 1e-4);
  EXPECT_NEAR(tet_max_dihedral(a, b, c, d), 70.5288, 1e-4);
  EXPECT_NEAR(tet_radius_edge_ratio(a, b, c, d), std::sqrt(6.0) / 4, 1e-15);
  EXPECT_NEAR(kRegularTetRadiusEdge, std::sqrt(6.0) / 4, 1e-16);
  EXPECT_NEAR(tet_radius_ratio(a, b, c, d), 1.0, 1e-15);
  EXPECT_NEAR(tet_radius_ratio(b, a, c, d), 1.0, 1e-15);
  for (double x : tet_face_areas(a, b, c, d)) EXPECT_NEAR(x, 2 * std::sqrt(3.0), 1e-14);
  EXPECT_NEAR(tet_shortest_edge(a, b, c, d), 2 * std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(tet_longest_edge(a, b, c, d), 2 * std::sqrt(2.0), 1e-15);
}

TEST(Measures, RightCornerDihedralOrder) {
  // Edges 01, 02, 03 meet at the right corner (90°); 12, 13, 23 have acos(1/sqrt 3).
  const Vec3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  const auto t = tet_dihedral_angles(o, x, y, z);
  const double other = std::acos(1 / std::sqrt(3.0)) * 180 / M_PI;
  const double want[6] = {90, 90, 90, other, other, other};
  for (int e = 0; e < 6; ++e) EXPECT_NEAR(t[e], want[e], 1e-12) << "edge " << e;
  EXPECT_NEAR(tet_min_dihedral(o, x, y, z), other, 1e-12);
  EXPECT_NEAR(tet_max_dihedral(o, x, y, z), 90, 1e-12);
  EXPECT_DOUBLE_EQ(tet_signed_volume(o, x, y, z), 1.0 / 6);
  // Mirror image: same angles, negative volume.
  const auto m = tet_dihedral_angles(x, o, y, z);
  EXPECT_NEAR(m[0], 90, 1e-12);  // edge (x, o)
  EXPECT_DOUBLE_EQ(tet_signed_volume(x, o, y, z), -1.0 / 6);
}

TEST(Measures, OneEdgeDihedralMatchesFaces) {
  // Stretching along z leaves the dihedral angle at edge 01 (on the x axis) at 90° and makes
  // the one at edge 23 tend to 0: check a wedge with a known angle at edge 01.
  for (double deg : {1e-6, 0.001, 1.0, 30.0, 89.0, 135.0, 179.0, 179.999}) {
    const double r = deg * M_PI / 180;
    const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0.3, 1, 0}, d{0.6, std::cos(r), std::sin(r)};
    const auto t = tet_dihedral_angles(a, b, c, d);
    EXPECT_NEAR(t[0], deg, 1e-12 * std::max(1.0, deg)) << deg;
  }
}

TEST(Measures, SliverHasSmallDihedralAndRadiusRatio) {
  const double h = 1e-4;
  const Vec3 a{1, 0, -h}, b{0, 1, h}, c{-1, 0, -h}, d{0, -1, h};
  const auto q = tet_quality(a, b, c, d);
  EXPECT_LT(q.min_dihedral, 0.02);
  EXPECT_GT(q.max_dihedral, 179.97);
  EXPECT_LT(q.radius_edge_ratio, 0.75);  // radius-edge ratio does not see slivers
  EXPECT_LT(q.radius_ratio, 1e-3);
}

TEST(Measures, FlatTet) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0}, d{1, 1, 0};
  const auto q = tet_quality(a, b, c, d);
  EXPECT_EQ(q.volume, 0);
  EXPECT_EQ(q.radius_ratio, 0);
  EXPECT_TRUE(std::isinf(q.radius_edge_ratio));
  EXPECT_EQ(q.min_dihedral, 0);
  EXPECT_EQ(q.max_dihedral, 180);
}

TEST(Measures, TriangleBasics) {
  const Vec3 a{0, 0, 0}, b{4, 0, 0}, c{0, 3, 0};
  EXPECT_DOUBLE_EQ(triangle_area(a, b, c), 6);
  EXPECT_EQ(triangle_area_vector(a, b, c), (Vec3{0, 0, 6}));
  EXPECT_EQ(triangle_area_vector(b, c, a), (Vec3{0, 0, 6}));
  EXPECT_EQ(triangle_area_vector(a, c, b), (Vec3{0, 0, -6}));
  const auto t = triangle_angles(a, b, c);
  EXPECT_DOUBLE_EQ(t[0], 90);
  EXPECT_NEAR(t[1], std::atan2(3.0, 4.0) * 180 / M_PI, 1e-13);
  EXPECT_NEAR(t[2], std::atan2(4.0, 3.0) * 180 / M_PI, 1e-13);
  EXPECT_NEAR(t[0] + t[1] + t[2], 180, 1e-12);
  EXPECT_DOUBLE_EQ(triangle_max_angle(a, b, c), 90);
  EXPECT_NEAR(triangle_min_angle(a, b, c), t[1], 0);
  const auto col = triangle_angles(a, b, Vec3{8, 0, 0});
  EXPECT_EQ(col[0], 0);
  EXPECT_EQ(col[1], 180);
  EXPECT_EQ(col[2], 0);
}

TEST(Measures, VolumeAndAreaAgainstRationals) {
  SimplexSampler sm(2024);
  for (Family fam : kAllFamilies) {
    double worst_v = 0, worst_a = 0;
    for (int it = 0; it < 5000; ++it) {
      const Tet t = sm.tet(fam);
      const Q3 a = q3(t[0]);
      const mpq_class det = qdet(qsub(q3(t[1]), a), qsub(q3(t[2]), a), qsub(q3(t[3]), a));
      const double v_exact = mpq_class(det / 6).get_d();
      const double v = tet_signed_volume(t[0], t[1], t[2], t[3]);
      const double kappa = tet_conditioning(t[0], t[1], t[2], t[3]);
      if (det == 0) {
        EXPECT_EQ(v, 0);
        continue;
      }
      if (!std::isfinite(kappa) || kappa > 1e12) continue;
      const double unit = kU * kappa * std::fabs(v_exact);
      ASSERT_LE(std::fabs(v - v_exact), kK * unit + kU * std::fabs(v_exact))
          << family_name(fam) << " " << it;
      worst_v = std::max(worst_v, std::fabs(v - v_exact) / unit);

      const Tri tr{t[0], t[1], t[2]};
      const Q3 n = qcross(qsub(q3(tr[1]), a), qsub(q3(tr[2]), a));
      const double a_exact = qsqrt(qdot(n, n) / 4);
      const double ka = triangle_conditioning(tr[0], tr[1], tr[2]);
      if (!std::isfinite(ka) || ka > 1e12) continue;
      const double area = triangle_area(tr[0], tr[1], tr[2]);
      const double unit_a = kU * ka * a_exact;
      ASSERT_LE(std::fabs(area - a_exact), kK * unit_a + kU * a_exact)
          << family_name(fam) << " " << it;
      worst_a = std::max(worst_a, std::fabs(area - a_exact) / unit_a);
    }
    std::printf(
        "[volume/area] %-16s worst |V-V*|/(u kappa V) %.2f   worst |A-A*|/(u kappa A) %.2f\n",
        family_name(fam), worst_v, worst_a);
  }
}

TEST(Measures, TriangleAnglesAgainstRationals) {
  SimplexSampler sm(31337);
  double worst = 0;
  for (Family fam : kAllFamilies) {
    for (int it = 0; it < 3000; ++it) {
      const Tri t = sm.tri(fam);
      const auto ang = triangle_angles(t[0], t[1], t[2]);
      for (int i = 0; i < 3; ++i) {
        const Q3 o = q3(t[i]);
        const Q3 u = qsub(q3(t[(i + 1) % 3]), o), v = qsub(q3(t[(i + 2) % 3]), o);
        const Q3 n = qcross(u, v);
        const long double ref = std::atan2(sqrt_ld(qdot(n, n)), to_ld(qdot(u, v))) * 180.0L / kPiL;
        const double err_rad = static_cast<double>(std::fabs(ang[i] - ref) * kPiL / 180.0L);
        ASSERT_LE(err_rad, kK * kU + 1e-17 * std::fabs(ang[i])) << family_name(fam) << " " << it;
        worst = std::max(worst, err_rad / kU);
      }
    }
  }
  std::printf("[triangle angles] worst error %.2f u radians\n", worst);
}

TEST(Measures, DihedralAnglesAgainstRationals) {
  SimplexSampler sm(555);
  for (Family fam : kAllFamilies) {
    double worst = 0;
    int n = 0;
    for (int it = 0; it < 3000; ++it) {
      const Tet t = sm.tet(fam);
      const Q3 p[4] = {q3(t[0]), q3(t[1]), q3(t[2]), q3(t[3])};
      const mpq_class det = qdet(qsub(p[1], p[0]), qsub(p[2], p[0]), qsub(p[3], p[0]));
      if (det == 0) continue;
      const double kappa = std::max(vertex_kappa(t, 0), vertex_kappa(t, 1));
      if (!std::isfinite(kappa) || kappa > 1e12) continue;
      ++n;
      // Outward normals (for positive orientation), face f opposite vertex f.
      const Q3 nq[4] = {
          qcross(qsub(p[2], p[1]), qsub(p[3], p[1])), qcross(qsub(p[3], p[0]), qsub(p[2], p[0])),
          qcross(qsub(p[1], p[0]), qsub(p[3], p[0])), qcross(qsub(p[2], p[0]), qsub(p[1], p[0]))};
      const auto ang = tet_dihedral_angles(t[0], t[1], t[2], t[3]);
      const long double adet = std::fabs(to_ld(det));
      long double lo = 1e9L, hi = -1;
      for (int e = 0; e < 6; ++e) {
        const Q3 ev = qsub(p[kTetEdges[e][1]], p[kTetEdges[e][0]]);
        const mpq_class c = -qdot(nq[kTetEdgeFaces[e][0]], nq[kTetEdgeFaces[e][1]]);
        const long double ref = std::atan2(adet * sqrt_ld(qdot(ev, ev)), to_ld(c)) * 180.0L / kPiL;
        lo = std::min(lo, ref);
        hi = std::max(hi, ref);
        const double err_rad = static_cast<double>(std::fabs(ang[e] - ref) * kPiL / 180.0L);
        ASSERT_LE(err_rad, kK * kU * kappa + 1e-17 * ang[e])
            << family_name(fam) << " it " << it << " edge " << e << " kappa " << kappa;
        worst = std::max(worst, err_rad / (kU * kappa));
      }
      // Sum of the six angles of a tet lies strictly between 360 and 540 degrees.
      double sum = 0;
      for (double x : ang) sum += x;
      EXPECT_GT(sum, 360 - 1e-6);
      EXPECT_LT(sum, 540 + 1e-6);
      // Min/max helpers pick the extreme edges (up to rounding in near-ties).
      const auto q = tet_quality(t[0], t[1], t[2], t[3]);
      const double tol = (kK * kU * kappa + 1e-15) * 180 / M_PI;
      EXPECT_NEAR(q.min_dihedral, static_cast<double>(lo), tol) << family_name(fam) << " " << it;
      EXPECT_NEAR(q.max_dihedral, static_cast<double>(hi), tol) << family_name(fam) << " " << it;
      EXPECT_EQ(q.min_dihedral, tet_min_dihedral(t[0], t[1], t[2], t[3]));
      EXPECT_EQ(q.max_dihedral, tet_max_dihedral(t[0], t[1], t[2], t[3]));
    }
    EXPECT_GT(n, 1000);
    std::printf("[dihedral] %-16s worst error / (u max(kappa0, kappa1)) %.2f radians\n",
                family_name(fam), worst);
  }
}

TEST(Measures, QualityMatchesIndividualFunctions) {
  SimplexSampler sm(8);
  for (Family fam : kAllFamilies) {
    for (int it = 0; it < 500; ++it) {
      const Tet t = sm.tet(fam);
      const auto q = tet_quality(t[0], t[1], t[2], t[3]);
      EXPECT_EQ(q.volume, tet_signed_volume(t[0], t[1], t[2], t[3]));
      EXPECT_EQ(q.circumradius, tet_circumradius(t[0], t[1], t[2], t[3]));
      EXPECT_EQ(q.inradius, tet_inradius(t[0], t[1], t[2], t[3]));
      EXPECT_EQ(q.shortest_edge, tet_shortest_edge(t[0], t[1], t[2], t[3]));
      EXPECT_EQ(q.longest_edge, tet_longest_edge(t[0], t[1], t[2], t[3]));
      EXPECT_EQ(q.radius_edge_ratio, tet_radius_edge_ratio(t[0], t[1], t[2], t[3]));
      EXPECT_EQ(q.radius_ratio, tet_radius_ratio(t[0], t[1], t[2], t[3]));
      EXPECT_GE(q.radius_ratio, 0);
      EXPECT_LE(q.radius_ratio, 1 + 1e-12);
      if (fam == Family::Uniform) {
        EXPECT_GE(q.radius_edge_ratio, kRegularTetRadiusEdge - 1e-12);
      }
    }
  }
}

TEST(Measures, RadiusRatioAgainstRationals) {
  // 3 r / R with exact r = |6V| / sum |n_f| and exact R, evaluated through mpf.
  SimplexSampler sm(4711);
  for (int it = 0; it < 2000; ++it) {
    const Tet t = sm.tet(Family::Uniform);
    Q3 ce;
    if (!exact_tet_circumcenter(t, ce)) continue;
    const Q3 p[4] = {q3(t[0]), q3(t[1]), q3(t[2]), q3(t[3])};
    const mpq_class det = qdet(qsub(p[1], p[0]), qsub(p[2], p[0]), qsub(p[3], p[0]));
    const Q3 nq[4] = {
        qcross(qsub(p[2], p[1]), qsub(p[3], p[1])), qcross(qsub(p[3], p[0]), qsub(p[2], p[0])),
        qcross(qsub(p[1], p[0]), qsub(p[3], p[0])), qcross(qsub(p[2], p[0]), qsub(p[1], p[0]))};
    mpf_class s(0, 200);
    for (const auto& n : nq) s += sqrt(mpf_class(qdot(n, n), 200));
    const Q3 da = qsub(p[0], ce);
    const mpf_class r_circ = sqrt(mpf_class(qdot(da, da), 200));
    const mpf_class rho = 3 * abs(mpf_class(det, 200)) / s / r_circ;
    const double kappa = tet_conditioning(t[0], t[1], t[2], t[3]);
    ASSERT_NEAR(tet_radius_ratio(t[0], t[1], t[2], t[3]), rho.get_d(), 4 * kK * kU * kappa) << it;
  }
}

}  // namespace

namespace {

/// Scaling the input by a power of two scales every result exactly (the implementation works
/// on power-of-two-normalised edges), far beyond the range where degree-4 polynomials of the
/// coordinates would overflow or underflow.
TEST(Measures, ScaleInvariantBitForBit) {
  SimplexSampler sm(2718);
  for (Family fam : kAllFamilies) {
    for (int it = 0; it < 300; ++it) {
      const Tet t = sm.tet(fam);
      const auto q = tet_quality(t[0], t[1], t[2], t[3]);
      const auto dih = tet_dihedral_angles(t[0], t[1], t[2], t[3]);
      const Sphere cs = tet_circumsphere(t[0], t[1], t[2], t[3]);
      const Sphere is = tet_insphere(t[0], t[1], t[2], t[3]);
      const Sphere ts = diametral_sphere(t[0], t[1], t[2]);
      const auto ta = triangle_angles(t[0], t[1], t[2]);
      const double area = triangle_area(t[0], t[1], t[2]);
      const auto fa = tet_face_areas(t[0], t[1], t[2], t[3]);
      for (int k : {-900, -300, 300, 900}) {
        Tet s;
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 3; ++j) s[i][j] = std::ldexp(t[i][j], k);
        const auto qs = tet_quality(s[0], s[1], s[2], s[3]);
        const auto x = [k](double v) { return std::ldexp(v, k); };
        SCOPED_TRACE(testing::Message() << family_name(fam) << " it " << it << " k " << k);
        EXPECT_EQ(qs.circumradius, x(q.circumradius));
        EXPECT_EQ(qs.inradius, x(q.inradius));
        EXPECT_EQ(qs.shortest_edge, x(q.shortest_edge));
        EXPECT_EQ(qs.longest_edge, x(q.longest_edge));
        EXPECT_EQ(qs.min_dihedral, q.min_dihedral);
        EXPECT_EQ(qs.max_dihedral, q.max_dihedral);
        EXPECT_EQ(qs.radius_edge_ratio, q.radius_edge_ratio);
        EXPECT_EQ(qs.radius_ratio, q.radius_ratio);
        EXPECT_EQ(tet_dihedral_angles(s[0], s[1], s[2], s[3]), dih);
        EXPECT_EQ(triangle_angles(s[0], s[1], s[2]), ta);
        EXPECT_EQ(tet_conditioning(s[0], s[1], s[2], s[3]),
                  tet_conditioning(t[0], t[1], t[2], t[3]));
        const Sphere css = tet_circumsphere(s[0], s[1], s[2], s[3]);
        const Sphere iss = tet_insphere(s[0], s[1], s[2], s[3]);
        const Sphere tss = diametral_sphere(s[0], s[1], s[2]);
        EXPECT_EQ(css.radius, x(cs.radius));
        EXPECT_EQ(iss.radius, x(is.radius));
        EXPECT_EQ(tss.radius, x(ts.radius));
        for (int j = 0; j < 3; ++j) {
          EXPECT_EQ(css.center[j], x(cs.center[j]));
          EXPECT_EQ(iss.center[j], x(is.center[j]));
          EXPECT_EQ(tss.center[j], x(ts.center[j]));
        }
        if (std::abs(k) <= 300) {  // V ~ L^3 and A ~ L^2 stay representable
          EXPECT_EQ(qs.volume, std::ldexp(q.volume, 3 * k));
          EXPECT_EQ(triangle_area(s[0], s[1], s[2]), std::ldexp(area, 2 * k));
          const auto fas = tet_face_areas(s[0], s[1], s[2], s[3]);
          for (int f = 0; f < 4; ++f) EXPECT_EQ(fas[f], std::ldexp(fa[f], 2 * k));
        } else if (k > 0) {
          EXPECT_TRUE(std::isinf(qs.volume) || qs.volume == 0) << qs.volume;
        }
      }
    }
  }
  // Segments too.
  const Vec3 a{1e300, -1e300, 3e299}, b{-1e300, 1e300, 0};
  const Sphere d = diametral_sphere(a, b);
  EXPECT_TRUE(std::isfinite(d.radius));
  EXPECT_NEAR(d.radius, 0.5 * std::sqrt(8.0 + 0.09) * 1e300, 1e285);
  EXPECT_EQ(midpoint(a, b), (Vec3{0, 0, 1.5e299}));
}

}  // namespace
