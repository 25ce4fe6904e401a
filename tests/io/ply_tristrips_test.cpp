// PLY files whose surface is stored as triangle strips (`element tristrips`, Stanford's scanner
// files): strips become consistently oriented triangles, degenerate joins are dropped, and a
// PLY without faces or strips is refused by name.

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <string>

#include "delmesh/io/read_plc.hpp"
#include "io/temp_dir.hpp"

namespace {

using delmesh::Plc;
using delmesh::testing::TempDir;

/// Signed volume enclosed by the triangles of `plc` (divergence theorem): positive when every
/// triangle is counterclockwise seen from outside.
double signed_volume(const Plc& plc) {
  double v = 0;
  for (std::size_t q = 0; q < plc.num_polygons(); ++q) {
    auto loop = plc.polygon(q);
    const double* a = plc.point(loop[0]);
    for (std::size_t k = 1; k + 1 < loop.size(); ++k) {
      const double* b = plc.point(loop[k]);
      const double* c = plc.point(loop[k + 1]);
      v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
            a[2] * (b[0] * c[1] - b[1] * c[0])) /
           6;
    }
  }
  return v;
}

std::string read_error(const std::string& path) {
  try {
    (void)delmesh::io::read_plc(path);
  } catch (const delmesh::io::ReadError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PlyTristrips, AsciiBoxFromTestData) {
  Plc plc = delmesh::io::read_plc(std::string(DELMESH_TEST_DATA) + "/tristrip_box.ply");
  plc.validate_indices();
  EXPECT_EQ(plc.num_points(), 8u);
  // 6 sides x 2 triangles; the four degenerate triangles of the join are dropped.
  ASSERT_EQ(plc.num_facets(), 12u);
  for (std::size_t q = 0; q < plc.num_polygons(); ++q) {
    auto t = plc.polygon(q);
    ASSERT_EQ(t.size(), 3u);
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) << q;
  }
  EXPECT_DOUBLE_EQ(signed_volume(plc), 2.0);
}

TEST(PlyTristrips, BinaryStripsBothEndians) {
  TempDir dir;
  for (bool big : {false, true}) {
    std::string h = std::string("ply\nformat ") +
                    (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                    "property float z\nelement tristrips 2\n"
                    "property list int int vertex_indices\nend_header\n";
    auto put = [&](std::uint32_t u) {
      for (int i = 0; i < 4; ++i)
        h.push_back(static_cast<char>((u >> (big ? 24 - 8 * i : 8 * i)) & 0xFF));
    };
    // A tetrahedron. Strip 1 gives (0 1 2) and (2 1 3), the second with its first two
    // vertices swapped; strip 2 gives (0 2 3), then after the restart a strip that starts with
    // two repeated vertices: its two degenerate triangles are dropped but still count for the
    // alternation, so (0 3 1) keeps the outward orientation.
    const float p[4][3] = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}};
    for (const auto& v : p)
      for (float c : v) put(std::bit_cast<std::uint32_t>(c));
    const int s1[] = {0, 1, 2, 3};
    const int s2[] = {0, 2, 3, -1, 0, 0, 0, 3, 1};
    put(4);
    for (int v : s1) put(static_cast<std::uint32_t>(v));
    put(9);
    for (int v : s2) put(static_cast<std::uint32_t>(v));
    const std::string path = dir.write(big ? "be.ply" : "le.ply", h);
    Plc plc = delmesh::io::read_plc(path);
    plc.validate_indices();
    ASSERT_EQ(plc.num_facets(), 4u);
    EXPECT_NEAR(signed_volume(plc), 1.0 / 6, 1e-12) << (big ? "big" : "little");
  }
}

TEST(PlyTristrips, RefusesAPlyWithoutFacesOrStrips) {
  TempDir dir;
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\n";
  std::string e = read_error(dir.write("points.ply", head + "end_header\n0 0 0\n1 0 0\n0 1 0\n"));
  EXPECT_NE(e.find("neither a `face` nor a `tristrips` element"), std::string::npos) << e;
  e = read_error(dir.write("nostrips.ply", head +
                                               "element tristrips 1\nproperty list int int "
                                               "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                                               "4 0 1 1 2\n"));
  EXPECT_NE(e.find("`tristrips` element holds no triangle"), std::string::npos) << e;
  e = read_error(dir.write("range.ply", head + "element tristrips 1\nproperty list int int "
                                               "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                                               "4 0 1 2 -5\n"));
  EXPECT_NE(e.find("range.ply:13: tristrips 1: vertex index -5"), std::string::npos) << e;
}
