// Conforming Delaunay surface on small PLCs built here: cubes as quads and as triangles, two
// boxes sharing an interface, a facet with a hole, rotated cubes, segments and extra points,
// two boxes whose Steiner points met.

#include "delmesh/surface/conforming_surface.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "surface/conforming_surface_verify.hpp"

using delmesh::conforming_surface;
using delmesh::ConformingError;
using delmesh::ConformingOptions;
using delmesh::Plc;

namespace {

/// Box [x0,x1]x[y0,y1]x[z0,z1], outward quads; returns the 8 corner indices.
std::array<std::uint32_t, 8> add_box_points(Plc& plc, double x0, double y0, double z0, double x1,
                                            double y1, double z1) {
  std::array<std::uint32_t, 8> v{};
  for (int i = 0; i < 8; ++i) {
    v[i] = plc.add_point(i & 1 ? x1 : x0, i & 2 ? y1 : y0, i & 4 ? z1 : z0);
  }
  return v;
}

// Quads of a box with corners v (bit 0 = x, bit 1 = y, bit 2 = z), counterclockwise outside.
const int kBoxQuads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

Plc cube_quads(double s = 1) {
  Plc plc;
  const auto v = add_box_points(plc, 0, 0, 0, s, s, s);
  for (const auto& q : kBoxQuads) plc.add_facet({v[q[0]], v[q[1]], v[q[2]], v[q[3]]}, 1);
  return plc;
}

Plc cube_triangles(bool other_diagonal) {
  Plc plc;
  const auto v = add_box_points(plc, 0, 0, 0, 1, 1, 1);
  for (const auto& q : kBoxQuads) {
    if (!other_diagonal) {
      plc.add_triangle(v[q[0]], v[q[1]], v[q[2]], 1);
      plc.add_triangle(v[q[0]], v[q[2]], v[q[3]], 1);
    } else {
      plc.add_triangle(v[q[0]], v[q[1]], v[q[3]], 1);
      plc.add_triangle(v[q[1]], v[q[2]], v[q[3]], 1);
    }
  }
  return plc;
}

void rotate(Plc& plc, double ax, double ay, double az) {
  const double cx = std::cos(ax), sx = std::sin(ax), cy = std::cos(ay), sy = std::sin(ay),
               cz = std::cos(az), sz = std::sin(az);
  for (std::size_t i = 0; i < plc.num_points(); ++i) {
    double* p = &plc.points[3 * i];
    double x = p[0], y = p[1], z = p[2];
    double y1 = cx * y - sx * z, z1 = sx * y + cx * z;
    double x2 = cy * x + sy * z1, z2 = -sy * x + cy * z1;
    double x3 = cz * x2 - sz * y1, y3 = sz * x2 + cz * y1;
    p[0] = x3, p[1] = y3, p[2] = z2;
  }
}

/// An L-shaped prism of height h: arms of length len and width 1 along x and y.
Plc l_prism(double len, double h) {
  Plc plc;
  const double xs[6] = {0, len, len, 1, 1, 0}, ys[6] = {0, 0, 1, 1, len, len};
  std::uint32_t lo[6], hi[6];
  for (int i = 0; i < 6; ++i) lo[i] = plc.add_point(xs[i], ys[i], 0);
  for (int i = 0; i < 6; ++i) hi[i] = plc.add_point(xs[i], ys[i], h);
  plc.add_facet({lo[5], lo[4], lo[3], lo[2], lo[1], lo[0]}, 1);
  plc.add_facet({hi[0], hi[1], hi[2], hi[3], hi[4], hi[5]}, 2);
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    plc.add_facet({lo[i], lo[j], hi[j], hi[i]}, 3);
  }
  return plc;
}

/// Two pyramids of height h on both sides of the unit square (the interface, marker 3).
Plc flat_bipyramid(double h) {
  Plc plc;
  const std::uint32_t q[4] = {plc.add_point(0, 0, 0), plc.add_point(1, 0, 0),
                              plc.add_point(1, 1, 0), plc.add_point(0, 1, 0)};
  const std::uint32_t up = plc.add_point(0.5, 0.5, h), down = plc.add_point(0.5, 0.5, -h);
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    plc.add_triangle(q[i], q[j], up, 1);
    plc.add_triangle(q[j], q[i], down, 2);
  }
  plc.add_facet({q[0], q[1], q[2], q[3]}, 3);
  return plc;
}

/// The same PLC with its points renumbered by a random permutation.
Plc permuted(const Plc& plc, std::mt19937_64& rng) {
  std::vector<std::uint32_t> perm(plc.num_points());
  for (std::uint32_t i = 0; i < perm.size(); ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), rng);
  Plc out = plc;
  for (std::size_t i = 0; i < perm.size(); ++i) {
    for (int k = 0; k < 3; ++k) out.points[3 * perm[i] + k] = plc.points[3 * i + k];
  }
  for (auto& v : out.polygon_vertices) v = perm[v];
  for (auto& v : out.segments) v = perm[v];
  return out;
}

}  // namespace

TEST(ConformingSurface, CubeOfQuadsNeedsNoSteinerPoints) {
  const Plc plc = cube_quads();
  const auto s = conforming_surface(plc);
  conforming_test::verify(plc, s);
  EXPECT_EQ(s.triangles.size(), 3u * 12);
  EXPECT_EQ(s.points.size(), 3u * 8);
  EXPECT_EQ(s.segments.size(), 2u * 12);
  EXPECT_EQ(s.stats.patches, 6u);
  EXPECT_EQ(s.stats.feature_edges, 12u);
}

TEST(ConformingSurface, CubeOfTrianglesFollowsTheKernelsDiagonals) {
  for (bool other : {false, true}) {
    SCOPED_TRACE(other);
    const Plc plc = cube_triangles(other);
    const auto s = conforming_surface(plc);
    conforming_test::verify(plc, s);
    // Every square face is one patch; its diagonal is free, so no Steiner point is needed.
    EXPECT_EQ(s.stats.patches, 6u);
    EXPECT_EQ(s.points.size(), 3u * 8);
    EXPECT_EQ(s.triangles.size(), 3u * 12);
  }
  // Renumbered points change the tie-breaks (the kernel's SoS decides each square's
  // diagonal): whatever it chooses, the surface follows, by its 2D triangulation (ordered like
  // the kernel) or by a flip.
  std::mt19937_64 rng(7);
  std::size_t flips = 0;
  for (int rep = 0; rep < 24; ++rep) {
    const Plc plc = permuted(cube_triangles(rep % 2 == 1), rng);
    const auto s = conforming_surface(plc);
    conforming_test::verify(plc, s);
    EXPECT_EQ(s.points.size(), 3u * 8);
    flips += s.stats.flips;
  }
  RecordProperty("flips", int(flips));
}

TEST(ConformingSurface, TwoBoxesSharingAnInterface) {
  // A box and a thin slab on top of it; the interface is one facet (used by both regions), its
  // edges are triple lines.
  Plc plc;
  const auto a = add_box_points(plc, 0, 0, 0, 1, 1, 1);
  std::array<std::uint32_t, 8> b{};
  for (int i = 0; i < 4; ++i) b[i] = a[i + 4];
  for (int i = 4; i < 8; ++i) b[i] = plc.add_point(i & 1 ? 1 : 0, i & 2 ? 1 : 0, 1.05);
  for (int q = 0; q < 6; ++q) {
    if (q == 1) continue;  // the top of box a is the interface, added once below
    const auto* v = kBoxQuads[q];
    plc.add_facet({a[v[0]], a[v[1]], a[v[2]], a[v[3]]}, 1);
  }
  plc.add_facet({a[4], a[5], a[7], a[6]}, 3);
  for (int q = 1; q < 6; ++q) {
    const auto* v = kBoxQuads[q];
    plc.add_facet({b[v[0]], b[v[1]], b[v[2]], b[v[3]]}, 2);
  }
  const auto s = conforming_surface(plc);
  conforming_test::verify(plc, s);
  // The interface's triangles lie in both regions' boundaries: one triangle each, not two.
  std::size_t interface = 0;
  for (auto f : s.triangle_facet) interface += f == 5;
  EXPECT_EQ(interface, 2u + 2 * s.stats.facet_splits);
}

TEST(ConformingSurface, FacetWithAHole) {
  // A box whose top is a square ring (outer loop, inner loop, hole point), closed by a
  // rectangular tube going down to a floor inside the box.
  Plc plc;
  const auto o = add_box_points(plc, 0, 0, 0, 4, 4, 2);
  std::array<std::uint32_t, 4> in{}, fl{};
  const double xs[4] = {1, 3, 3, 1}, ys[4] = {1, 1, 3, 3};
  for (int i = 0; i < 4; ++i) in[i] = plc.add_point(xs[i], ys[i], 2);
  for (int i = 0; i < 4; ++i) fl[i] = plc.add_point(xs[i], ys[i], 1);
  for (int q = 0; q < 6; ++q) {
    const auto* v = kBoxQuads[q];
    if (q == 1) {
      plc.begin_facet(7);
      plc.add_polygon({o[v[0]], o[v[1]], o[v[2]], o[v[3]]});
      plc.add_polygon({in[0], in[1], in[2], in[3]});
      plc.add_facet_hole(2, 2, 2);
    } else {
      plc.add_facet({o[v[0]], o[v[1]], o[v[2]], o[v[3]]}, 1);
    }
  }
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    plc.add_facet({in[i], fl[i], fl[j], in[j]}, 2);  // tube walls, facing into the tube
  }
  plc.add_facet({fl[0], fl[1], fl[2], fl[3]}, 3);
  const auto s = conforming_surface(plc);
  conforming_test::verify(plc, s);
  // Nothing of the hole is covered: the ring's area is 16 - 4 (verify checks the sum).
  double ring = 0;
  for (std::size_t t = 0; t < s.triangle_facet.size(); ++t) {
    if (s.triangle_facet[t] != 1) continue;
    const double* a = &s.points[3 * std::size_t(s.triangles[3 * t])];
    const double* b = &s.points[3 * std::size_t(s.triangles[3 * t + 1])];
    const double* c = &s.points[3 * std::size_t(s.triangles[3 * t + 2])];
    ring += 0.5 * std::abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
  }
  EXPECT_DOUBLE_EQ(ring, 12.0);
}

TEST(ConformingSurface, CoplanarTrianglesAroundAHoleKeepTheHole) {
  // The ring of the test above made of 8 triangles (no hole point): the patch of the 8
  // coplanar triangles is not convex and not simply connected; parity must keep the hole.
  Plc plc;
  const auto o = add_box_points(plc, 0, 0, 0, 4, 4, 2);
  std::array<std::uint32_t, 4> in{}, fl{};
  const double xs[4] = {1, 3, 3, 1}, ys[4] = {1, 1, 3, 3};
  for (int i = 0; i < 4; ++i) in[i] = plc.add_point(xs[i], ys[i], 2);
  for (int i = 0; i < 4; ++i) fl[i] = plc.add_point(xs[i], ys[i], 1);
  for (int q = 0; q < 6; ++q) {
    if (q == 1) continue;
    const auto* v = kBoxQuads[q];
    plc.add_facet({o[v[0]], o[v[1]], o[v[2]], o[v[3]]}, 1);
  }
  const std::uint32_t top[4] = {o[4], o[5], o[7], o[6]};  // counterclockwise from +z
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    plc.add_triangle(top[i], top[j], in[j], 7);
    plc.add_triangle(top[i], in[j], in[i], 7);
  }
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    plc.add_facet({in[i], fl[i], fl[j], in[j]}, 2);
  }
  plc.add_facet({fl[0], fl[1], fl[2], fl[3]}, 3);
  const auto s = conforming_surface(plc);
  conforming_test::verify(plc, s);
  EXPECT_EQ(s.stats.patches, 6u + 4u + 1u);
}

TEST(ConformingSurface, RotatedCubes) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> angle(0, 6.283185307179586);
  for (int rep = 0; rep < 6; ++rep) {
    SCOPED_TRACE(rep);
    Plc plc = rep % 2 ? cube_triangles(false) : cube_quads();
    rotate(plc, angle(rng), angle(rng), angle(rng));
    const auto s = conforming_surface(plc);
    conforming_test::verify(plc, s);
  }
}

TEST(ConformingSurface, BoxesNeedNoSteinerPoints) {
  // Every face triangle of a box has an empty sphere through it (not its diametral ball, which
  // holds other corners of a long box): no split.
  Plc plc;
  const auto v = add_box_points(plc, 0, 0, 0, 10, 1, 0.5);
  for (const auto& q : kBoxQuads) plc.add_facet({v[q[0]], v[q[1]], v[q[2]], v[q[3]]}, 1);
  const auto s = conforming_surface(plc);
  conforming_test::verify(plc, s);
  EXPECT_EQ(s.stats.segment_splits + s.stats.facet_splits, 0u);
}

TEST(ConformingSurface, LPrisms) {
  for (double h : {1.0, 0.1, 5.0}) {
    SCOPED_TRACE(h);
    const Plc plc = l_prism(10, h);
    conforming_test::verify(plc, conforming_surface(plc));
  }
}

TEST(ConformingSurface, FlatBipyramidInterfaceGetsSplit) {
  // The square interface of two flat pyramids has points close to its middle on both sides:
  // no sphere through one of its triangles is empty, so Steiner points are needed.
  for (double h : {0.05, 0.01, 0.2}) {
    SCOPED_TRACE(h);
    const Plc plc = flat_bipyramid(h);
    const auto s = conforming_surface(plc);
    conforming_test::verify(plc, s);
    EXPECT_GT(s.stats.segment_splits + s.stats.facet_splits, 0u);
  }
}

TEST(ConformingSurface, FreeSegmentsAndExtraPoints) {
  Plc plc = cube_quads(2);
  // a segment through the inside of the cube, from corner to corner
  plc.segments = {0, 7};
  // extra points inside (one repeated, one equal to a corner)
  plc.extra_points = {1, 1, 0.1, 0.5, 0.7, 1.9, 1, 1, 0.1, 2, 2, 2};
  const auto s = conforming_surface(plc);
  conforming_test::verify(plc, s);
  EXPECT_EQ(s.num_extra_points, 2u);
  ASSERT_EQ(s.extra_vertex.size(), 4u);
  EXPECT_EQ(s.extra_vertex[0], 8u);
  EXPECT_EQ(s.extra_vertex[1], 9u);
  EXPECT_EQ(s.extra_vertex[2], 8u);
  EXPECT_EQ(s.extra_vertex[3], 7u);
  EXPECT_EQ(s.point_kind[8], delmesh::SurfacePointKind::Extra);
}

TEST(ConformingSurface, ExtraPointsOnFacetsBecomeSurfaceVertices) {
  Plc plc = cube_quads(2);
  plc.extra_points = {1, 1, 0, 0.5, 1.5, 2, 1, 1, 1};
  const auto s = conforming_surface(plc);
  conforming_test::verify(plc, s);
  std::size_t used = 0;
  for (auto v : s.triangles) used += v == 8;
  EXPECT_GT(used, 0u);
  used = 0;
  for (auto v : s.triangles) used += v == 9;
  EXPECT_GT(used, 0u);
  for (auto v : s.triangles) EXPECT_NE(v, 10u);  // the point inside the cube is not
}

TEST(ConformingSurface, CircumcentresOfOneBatchDoNotMeet) {
  // Two boxes 0.5 apart (tests/data/coinciding_circumcentres.off). The near face y = 8 of the
  // lower box gets points at 4 and 10 from its corner (0, 8, 0) on two of its edges (a
  // concentric-shell point and a midpoint): the two triangles of that isosceles trapezoid share
  // their circumcircle, whose centre (7, 8, 7) lies in a third triangle. Both centres went into
  // one batch (the cavity of the first did not reach the second triangle), and the patch's
  // triangulation refused the two equal points.
  Plc plc;
  // clang-format off
  const double p[] = {0, 0, 0,   20, 0, 0,    20, 8, 0,    0, 8, 0,
                      0, 0, 20,  20, 0, 20,   20, 8, 20,   0, 8, 20,
                      -1, 8.5, -3,  9, 8.5, -3,  9, 32.5, -3,  -1, 32.5, -3,
                      -1, 8.5, 27,  9, 8.5, 27,  9, 32.5, 27,  -1, 32.5, 27};
  const std::uint32_t t[] = {0, 3, 2,     0, 2, 1,     4, 5, 6,     4, 6, 7,
                             0, 1, 5,     0, 5, 4,     1, 2, 6,     1, 6, 5,
                             2, 3, 7,     2, 7, 6,     3, 0, 4,     3, 4, 7,
                             8, 11, 10,   8, 10, 9,    12, 13, 14,  12, 14, 15,
                             8, 9, 13,    8, 13, 12,   9, 10, 14,   9, 14, 13,
                             10, 11, 15,  10, 15, 14,  11, 8, 12,   11, 12, 15};
  // clang-format on
  for (std::size_t i = 0; i < std::size(p); i += 3) plc.add_point(p[i], p[i + 1], p[i + 2]);
  for (std::size_t i = 0; i < std::size(t); i += 3) plc.add_triangle(t[i], t[i + 1], t[i + 2], 0);
  const auto s = conforming_surface(plc);
  conforming_test::verify(plc, s);
  EXPECT_GT(s.stats.facet_splits, 0u);
  // No two points of the surface coincide.
  std::vector<std::array<double, 3>> xyz;
  for (std::size_t i = 0; i < s.points.size(); i += 3) {
    xyz.push_back({s.points[i], s.points[i + 1], s.points[i + 2]});
  }
  std::sort(xyz.begin(), xyz.end());
  EXPECT_EQ(std::adjacent_find(xyz.begin(), xyz.end()), xyz.end());
}

TEST(ConformingSurface, SteinerLimitRaisesWithAPlace) {
  // A small box floating 1e-3 above a unit cube: the gap needs a few hundred Steiner points.
  Plc plc;
  for (int b = 0; b < 2; ++b) {
    const auto v = b == 0 ? add_box_points(plc, 0, 0, 0, 1, 1, 1)
                          : add_box_points(plc, 0.3, 0.3, 1.001, 0.7, 0.7, 1.5);
    for (const auto& q : kBoxQuads) plc.add_facet({v[q[0]], v[q[1]], v[q[2]], v[q[3]]}, b + 1);
  }
  ConformingOptions opt;
  opt.max_steiner_points = 10;  // 0 would mean the automatic limit
  try {
    conforming_surface(plc, opt);
    FAIL() << "no ConformingError";
  } catch (const ConformingError& e) {
    EXPECT_NE(std::string(e.what()).find("Steiner"), std::string::npos) << e.what();
  }
}

TEST(ConformingSurface, NearFlatFacetsJoinWithAFeatureAngle) {
  // A cube whose top is a slightly folded pair of triangles (apex raised by 1e-3): with a
  // feature angle they form one patch, without they are two.
  Plc plc;
  const auto v = add_box_points(plc, 0, 0, 0, 1, 1, 1);
  plc.points[3 * v[7] + 2] = 1.001;
  for (int q = 0; q < 6; ++q) {
    const auto* c = kBoxQuads[q];
    if (q == 1) {
      plc.add_triangle(v[4], v[5], v[7], 1);
      plc.add_triangle(v[4], v[7], v[6], 1);
    } else if (q == 3 || q == 5) {
      // side quads touching corner 7 are no longer planar: split into triangles
      plc.add_triangle(v[c[0]], v[c[1]], v[c[2]], 1);
      plc.add_triangle(v[c[0]], v[c[2]], v[c[3]], 1);
    } else {
      plc.add_facet({v[c[0]], v[c[1]], v[c[2]], v[c[3]]}, 1);
    }
  }
  const auto exact = conforming_surface(plc);
  conforming_test::verify(plc, exact);
  ConformingOptions opt;
  opt.feature_angle_degrees = 1;
  const auto near = conforming_surface(plc, opt);
  EXPECT_LT(near.stats.patches, exact.stats.patches);
  conforming_test::verify(plc, near, 1e-2, false);
}
