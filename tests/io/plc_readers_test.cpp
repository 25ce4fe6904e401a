// Tests of the boundary-description readers (include/delmesh/io/read_plc.hpp): the real files of
// ../shared/data, and small files written here for every error message.

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "delmesh/io/read_plc.hpp"

namespace fs = std::filesystem;
using delmesh::Plc;
using namespace delmesh::io;

namespace {

const fs::path kShared = DELMESH_SHARED_DATA;

#define REQUIRE_SHARED()                                                                \
  do {                                                                                  \
    if (!fs::exists(kShared)) GTEST_SKIP() << "shared data folder absent: " << kShared; \
  } while (0)

/// A scratch directory per test binary run.
fs::path scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("delmesh_plc_readers_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string write_file(const std::string& name, const std::string& content) {
  fs::path p = scratch() / name;
  std::ofstream(p, std::ios::binary) << content;
  return p.string();
}

/// The message of the ReadError that reading `path` throws ("" when none is thrown).
std::string read_error(const std::string& path) {
  try {
    read_plc(path);
  } catch (const ReadError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// --- TetGen .poly / .smesh --------------------------------------------------------------------

TEST(PlcReadPoly, TetgenExample) {
  REQUIRE_SHARED();
  Plc plc = read_plc((kShared / "tetgen-tests/tetgen/example.poly").string());
  plc.validate_indices();
  EXPECT_EQ(plc.num_points(), 28u);
  EXPECT_EQ(plc.num_facets(), 23u);
  EXPECT_EQ(plc.num_polygons(), 24u);
  EXPECT_EQ(plc.point_markers.size(), 28u);
  EXPECT_EQ(plc.point_markers[4], 9);
  // Facet 3 (index 2): two polygons and one hole point.
  EXPECT_EQ(plc.facet_num_polygons(2), 2u);
  ASSERT_EQ(plc.facet_num_holes(2), 1u);
  EXPECT_EQ(plc.facet_hole(2, 0)[2], 2.25);
  EXPECT_EQ(plc.facet_markers[0], 1);
  EXPECT_EQ(plc.facet_markers[1], 9);
  EXPECT_EQ(plc.facet_markers[2], 3);
  // 1-based file: vertex "1" is index 0.
  EXPECT_EQ(plc.polygon(0)[0], 0u);
  EXPECT_EQ(plc.polygon(0)[3], 3u);
  ASSERT_EQ(plc.num_holes(), 2u);
  EXPECT_EQ(plc.holes[5], 0.75);
  ASSERT_EQ(plc.regions.size(), 2u);
  EXPECT_EQ(plc.regions[0].attribute, 10);
  EXPECT_EQ(plc.regions[0].id, 10);
  EXPECT_EQ(plc.regions[0].max_volume, 0.001);
  EXPECT_EQ(plc.regions[1].id, 20);
  EXPECT_EQ(plc.regions[1].point[2], 4);
}

TEST(PlcReadSmesh, AllTestingDrafts) {
  REQUIRE_SHARED();
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(kShared / "tetgen-tests/testingdrafts")) {
    if (entry.path().extension() != ".smesh") continue;
    SCOPED_TRACE(entry.path().string());
    Plc plc = read_plc(entry.path().string());
    plc.validate_indices();
    EXPECT_GE(plc.num_points(), 4u);
    EXPECT_GE(plc.num_facets(), 4u);
    ++files;
  }
  EXPECT_EQ(files, 20u);
}

TEST(PlcReadSmesh, StanfordBunnyRegion) {
  REQUIRE_SHARED();
  Plc plc = read_plc((kShared / "tetgen-tests/testingdrafts/stanfordbunny.smesh").string());
  EXPECT_EQ(plc.num_points(), 1520u);
  EXPECT_EQ(plc.num_facets(), 3036u);
  EXPECT_EQ(plc.polygon(0).size(), 3u);
  EXPECT_EQ(plc.facet_markers[0], 1);
  ASSERT_EQ(plc.regions.size(), 1u);
  EXPECT_EQ(plc.regions[0].attribute, 3.0);
  EXPECT_EQ(plc.regions[0].id, 3);
  EXPECT_EQ(plc.regions[0].max_volume, 1.0);
}

TEST(PlcReadSmesh, SlitMarkersZeroBased) {
  REQUIRE_SHARED();
  Plc plc = read_plc((kShared / "tetgen-tests/testingdrafts/slit-1.smesh").string());
  EXPECT_EQ(plc.num_points(), 14u);
  ASSERT_EQ(plc.num_facets(), 13u);
  EXPECT_EQ(plc.polygon(0)[0], 0u);
  EXPECT_EQ(plc.facet_markers[0], 1);
  EXPECT_EQ(plc.facet_markers[12], 2);
  EXPECT_EQ(plc.polygon(7).size(), 3u);
}

TEST(PlcReadPoly, NodesFromNodeFile) {
  write_file("twofiles.node", "4 3 0 1\n0 0 0 0 5\n1 1 0 0 5\n2 0 1 0 5\n3 0 0 1 6\n");
  std::string poly = write_file("twofiles.poly",
                                "# nodes are in twofiles.node\n0 3 0 1\n4 1\n1 0 7\n3 0 1 2\n"
                                "1 0 7\n3 0 1 3\n1\n3 1 2 3\n1 0\n3 0 2 3\n0\n0\n");
  Plc plc = read_plc(poly);
  EXPECT_EQ(plc.num_points(), 4u);
  EXPECT_EQ(plc.point_markers[3], 6);
  EXPECT_EQ(plc.num_facets(), 4u);
  EXPECT_EQ(plc.facet_markers[0], 7);
  EXPECT_EQ(plc.facet_markers[2], 0);
  EXPECT_EQ(plc.polygon(3)[2], 3u);
}

TEST(PlcReadPoly, LongPolygonContinuesOnNextLine) {
  std::string path = write_file("wrap.poly",
                                "5 3\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n5 0.5 1.5 0\n"
                                "1 0\n1\n5 1 2 3\n 5 4\n0\n");
  Plc plc = read_plc(path);
  ASSERT_EQ(plc.num_polygons(), 1u);
  EXPECT_EQ(plc.polygon(0).size(), 5u);
  EXPECT_EQ(plc.polygon(0)[4], 3u);
}

TEST(PlcReadPoly, Errors) {
  std::string e = read_error(write_file("bad1.poly", "3 2 0 0\n"));
  EXPECT_NE(e.find("bad1.poly:1: expected dimension 3"), std::string::npos) << e;
  e = read_error(write_file("bad2.poly", "2 3\n0 0 0 0\n1 1 0\n"));
  EXPECT_NE(e.find("bad2.poly:3: expected 4 values"), std::string::npos) << e;
  e = read_error(write_file("bad3.poly", "2 3\n0 0 0 0\n2 1 0 0\n"));
  EXPECT_NE(e.find("bad3.poly:3: expected node index 1, got 2"), std::string::npos) << e;
  e = read_error(write_file("bad4.poly", "3 3\n0 0 0 0\n1 1 0 0\n2 0 1 0\n1\n1\n3 0 1 3\n"));
  EXPECT_NE(e.find("bad4.poly:7: vertex index 3 is out of range"), std::string::npos) << e;
  e = read_error(write_file("bad5.poly", "3 3\n0 0 0 0\n1 nan 0 0\n2 0 1 0\n"));
  EXPECT_NE(e.find("bad5.poly:3: coordinate nan is not a finite number"), std::string::npos) << e;
  e = read_error(write_file("bad6.poly", "3 3\n0 0 0 0\n1 1e300 0 0\n2 0 1 0\n"));
  EXPECT_NE(
      e.find("bad6.poly:3: coordinate 1.0000000000000001e+300 is outside the supported range"),
      std::string::npos)
      << e;
  e = read_error(write_file("bad7.poly", "3 3\n0 0 0 0\n1 1 0 0\n2 0 1 0\n2\n1\n3 0 1 2\n"));
  EXPECT_NE(e.find("bad7.poly:7: unexpected end of file, expected facet 2 of 2"), std::string::npos)
      << e;
  e = read_error(write_file("bad8.poly", "0 3\n"));
  EXPECT_NE(e.find("bad8.node: cannot open"), std::string::npos) << e;
  e = read_error(write_file("bad9.smesh", "3 3\n0 0 0 0\n1 1 0 0\n2 0 1 0\n1 0\n3 0 1 x\n"));
  EXPECT_NE(e.find("bad9.smesh:6: expected a vertex index (a non-negative integer), got 'x'"),
            std::string::npos)
      << e;
}

// --- OFF --------------------------------------------------------------------------------------

TEST(PlcReadOff, CgalAndMeshlabFiles) {
  REQUIRE_SHARED();
  struct Case {
    const char* file;
    std::size_t v, f;
  } cases[] = {{"cgal/am.off", 3662, 7320},
               {"cgal/cubes.off", 14, 24},
               {"cgal/step.off", 10, 16},
               {"cgal/u_arch.off", 12365, 24726},
               {"meshlab/casting.off", 5096, 10224}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    Plc plc = read_plc((kShared / "tetgen-tests" / c.file).string());
    plc.validate_indices();
    EXPECT_EQ(plc.num_points(), c.v);
    EXPECT_EQ(plc.num_facets(), c.f);
  }
}

TEST(PlcReadOff, HeaderVariantsAndPolygons) {
  Plc plc = read_plc(write_file("quad.off",
                                "# a comment\nOFF 5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n"
                                "4 0 1 2 3\n3 1 4 2  255 0 0\n"));
  ASSERT_EQ(plc.num_facets(), 2u);
  EXPECT_EQ(plc.polygon(0).size(), 4u);
  EXPECT_EQ(plc.polygon(1)[1], 4u);
  plc = read_plc(
      write_file("c.off", "COFF\n3 1 0\n0 0 0 1 0 0 1\n1 0 0 1 0 0 1\n0 1 0 1 0 0 1\n3 0 1 2\n"));
  EXPECT_EQ(plc.num_points(), 3u);
  std::string e = read_error(write_file("bad.off", "OFX\n"));
  EXPECT_NE(e.find("bad.off:1: expected the header OFF"), std::string::npos) << e;
  e = read_error(write_file("bad2.off", "OFF\n3 1 0\n0 0 0\n1 0\n"));
  EXPECT_NE(e.find("bad2.off:4: expected 3 coordinates"), std::string::npos) << e;
  e = read_error(write_file("bad3.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n"));
  EXPECT_NE(e.find("bad3.off:6: vertex index 5 is out of range (3 vertices"), std::string::npos)
      << e;
  e = read_error(write_file("bad4.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  EXPECT_NE(e.find("unexpected end of file, expected face 2 of 2"), std::string::npos) << e;
  e = read_error(write_file("bad5.off", "OFF\n3 1 0\n0 0 inf\n"));
  EXPECT_NE(e.find("bad5.off:3: coordinate inf is not a finite number"), std::string::npos) << e;
}

// --- STL --------------------------------------------------------------------------------------

namespace {

struct StatsRow {
  std::size_t v = 0, f = 0;
};

std::map<std::string, StatsRow> thingi_stats() {
  std::map<std::string, StatsRow> rows;
  std::ifstream in(kShared / "thingi10k-small/stats.txt");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string name, size, v, f;
    ls >> name >> size >> v >> f;
    if (v.rfind("V=", 0) != 0 || f.rfind("F=", 0) != 0) continue;
    rows[name] = {std::stoul(v.substr(2)), std::stoul(f.substr(2))};
  }
  return rows;
}

std::string binary_stl(const std::string& header, const std::vector<std::array<float, 9>>& tris) {
  std::string data(80, '\0');
  std::memcpy(data.data(), header.data(), std::min<std::size_t>(80, header.size()));
  auto put32 = [&](std::uint32_t u) {
    for (int i = 0; i < 4; ++i) data.push_back(static_cast<char>((u >> (8 * i)) & 0xFF));
  };
  put32(static_cast<std::uint32_t>(tris.size()));
  for (const auto& t : tris) {
    for (int i = 0; i < 3; ++i) put32(0);  // normal
    for (float c : t) put32(std::bit_cast<std::uint32_t>(c));
    data.push_back(0);
    data.push_back(0);
  }
  return data;
}

}  // namespace

TEST(PlcReadStl, AllThingiFilesMatchStats) {
  REQUIRE_SHARED();
  auto stats = thingi_stats();
  ASSERT_GE(stats.size(), 150u);
  std::size_t files = 0;
  for (const auto& [name, row] : stats) {
    SCOPED_TRACE(name);
    Plc plc = read_plc((kShared / "thingi10k-small" / name).string());
    plc.validate_indices();
    EXPECT_EQ(plc.num_points(), row.v);
    EXPECT_EQ(plc.num_facets(), row.f);
    ++files;
  }
  EXPECT_EQ(files, 160u);
}

TEST(PlcReadStl, MeshlabKnotBinary) {
  REQUIRE_SHARED();
  Plc plc = read_plc((kShared / "tetgen-tests/meshlab/knot_max_simplified.stl").string());
  EXPECT_EQ(plc.num_facets(), 1600u);
  EXPECT_LT(plc.num_points(), 3 * 1600u);
  EXPECT_EQ(plc.facet_markers[0], 1);
}

TEST(PlcReadStl, MultiRegionSolidsGiveMarkers) {
  REQUIRE_SHARED();
  Plc plc = read_plc((kShared / "multi-region-gmsh/multi_solid.stl").string());
  EXPECT_EQ(plc.num_facets(), 376u);
  int max_marker = 0;
  for (int m : plc.facet_markers) max_marker = std::max(max_marker, m);
  EXPECT_EQ(max_marker, 5);  // five solid blocks, one without its own `solid` line
  EXPECT_EQ(plc.facet_markers.front(), 1);
  EXPECT_EQ(plc.facet_markers.back(), 5);
  for (const char* f : {"sp2tmp01_1.stl", "sp2tmp01_2.stl", "sp2tmp01_3.stl"}) {
    Plc part = read_plc((kShared / "multi-region-gmsh" / f).string());
    EXPECT_GT(part.num_facets(), 0u) << f;
  }
}

TEST(PlcReadStl, BinaryWithSolidHeaderAndMerging) {
  std::vector<std::array<float, 9>> tris = {{0, 0, 0, 1, 0, 0, 0, 1, 0},
                                            {1, 0, 0, -0.0f, 1, 0, 0, 0, 1}};
  Plc plc =
      read_plc(write_file("solidheader.stl", binary_stl("solid pretending to be text", tris)));
  EXPECT_EQ(plc.num_facets(), 2u);
  EXPECT_EQ(plc.num_points(), 4u);  // (1,0,0) and (0,1,0) = (-0,1,0) shared
  EXPECT_EQ(plc.polygon(1)[0], 1u);
  EXPECT_EQ(plc.polygon(1)[1], 2u);
  std::string data = binary_stl("binary", tris);
  data.pop_back();
  std::string e = read_error(write_file("short.stl", data));
  EXPECT_NE(e.find("binary STL of the wrong size: the header announces 2 triangles"),
            std::string::npos)
      << e;
  tris[0][4] = std::numeric_limits<float>::infinity();
  e = read_error(write_file("inf.stl", binary_stl("x", tris)));
  EXPECT_NE(e.find("triangle 1 of 2"), std::string::npos) << e;
}

TEST(PlcReadStl, AsciiSolidsAndErrors) {
  const std::string tri =
      "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n"
      " endloop\nendfacet\n";
  Plc plc = read_plc(
      write_file("two.stl", "solid a\n" + tri + "endsolid a\nSOLID b\n" + tri + "ENDSOLID b\n"));
  ASSERT_EQ(plc.num_facets(), 2u);
  EXPECT_EQ(plc.num_points(), 3u);
  EXPECT_EQ(plc.facet_markers[0], 1);
  EXPECT_EQ(plc.facet_markers[1], 2);
  std::string e = read_error(write_file("bad.stl",
                                        "solid a\nfacet normal 0 0 1\n outer loop\n"
                                        "  vertex 0 0\n"));
  EXPECT_NE(e.find("bad.stl:4: expected `vertex x y z`"), std::string::npos) << e;
  e = read_error(write_file("bad2.stl",
                            "solid a\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n"
                            "  vertex 1 0 0\n endloop\nendfacet\n"));
  EXPECT_NE(e.find("bad2.stl:6: a facet loop has 2 vertices, expected 3"), std::string::npos) << e;
  e = read_error(write_file("bad3.stl", "solid a\nfacet normal 0 0 1\n inner loop\n"));
  EXPECT_NE(e.find("bad3.stl:3: expected `outer loop`"), std::string::npos) << e;
  e = read_error(write_file("bad4.stl", "hello"));
  EXPECT_NE(e.find("too short for binary STL"), std::string::npos) << e;
}

// --- PLY --------------------------------------------------------------------------------------

TEST(PlcReadPly, MeshlabScrewdriverAscii) {
  REQUIRE_SHARED();
  Plc plc = read_plc((kShared / "tetgen-tests/meshlab/ascii-screwdriver.ply").string());
  plc.validate_indices();
  EXPECT_EQ(plc.num_points(), 6789u);
  EXPECT_EQ(plc.num_facets(), 13574u);
  EXPECT_FLOAT_EQ(plc.points[0], 0.0105630001053214073f);
}

namespace {

std::string ply_binary(bool big) {
  std::string h = std::string("ply\nformat ") +
                  (big ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\ncomment test\nelement vertex 4\nproperty double x\nproperty float y\n"
                  "property float z\nproperty uchar red\nelement face 2\n"
                  "property list uchar int vertex_indices\nproperty int flags\nend_header\n";
  auto put = [&](std::uint64_t u, int n) {
    for (int i = 0; i < n; ++i) {
      int shift = big ? 8 * (n - 1 - i) : 8 * i;
      h.push_back(static_cast<char>((u >> shift) & 0xFF));
    }
  };
  const double xs[4] = {0, 1, 0, 0};
  const float ys[4] = {0, 0, 1, 0}, zs[4] = {0, 0, 0, 1.5f};
  for (int i = 0; i < 4; ++i) {
    put(std::bit_cast<std::uint64_t>(xs[i]), 8);
    put(std::bit_cast<std::uint32_t>(ys[i]), 4);
    put(std::bit_cast<std::uint32_t>(zs[i]), 4);
    put(200, 1);
  }
  put(3, 1), put(0, 4), put(1, 4), put(2, 4), put(7, 4);
  put(4, 1), put(0, 4), put(1, 4), put(3, 4), put(2, 4), put(9, 4);
  return h;
}

}  // namespace

TEST(PlcReadPly, BinaryBothEndians) {
  for (bool big : {false, true}) {
    Plc plc = read_plc(write_file(big ? "be.ply" : "le.ply", ply_binary(big)));
    ASSERT_EQ(plc.num_points(), 4u);
    EXPECT_EQ(plc.points[3], 1.0);
    EXPECT_EQ(plc.points[11], 1.5);
    ASSERT_EQ(plc.num_facets(), 2u);
    EXPECT_EQ(plc.polygon(1).size(), 4u);
    EXPECT_EQ(plc.polygon(1)[3], 2u);
  }
  std::string data = ply_binary(false);
  data.resize(data.size() - 3);
  std::string e = read_error(write_file("cut.ply", data));
  EXPECT_NE(e.find("unexpected end of binary data in face 2 of 2"), std::string::npos) << e;
}

TEST(PlcReadPly, AsciiErrors) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  Plc plc = read_plc(write_file("ok.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  EXPECT_EQ(plc.num_facets(), 1u);
  std::string e = read_error(write_file("bad.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"));
  EXPECT_NE(e.find("bad.ply:13: face 1: vertex index 3 is out of range"), std::string::npos) << e;
  e = read_error(write_file("bad2.ply", head + "0 0 0\n1 zz 0\n"));
  EXPECT_NE(e.find("bad2.ply:11: expected a coordinate, got 'zz'"), std::string::npos) << e;
  e = read_error(write_file("bad3.ply",
                            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                            "property float y\nend_header\n"));
  EXPECT_NE(e.find("bad3.ply:3: element `vertex` lacks one of the properties x, y, z"),
            std::string::npos)
      << e;
  e = read_error(write_file("bad4.ply", "ply\nformat xml 1.0\n"));
  EXPECT_NE(e.find("bad4.ply:2: expected ascii, binary_little_endian or binary_big_endian"),
            std::string::npos)
      << e;
}

// --- OBJ --------------------------------------------------------------------------------------

TEST(PlcReadObj, CornerFormsAndNegativeIndices) {
  Plc plc = read_plc(write_file("a.obj",
                                "# cube corner\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                "vt 0 0\nvn 0 0 1\nf 1 2 3\nv 0 0 1 1.0\ng side\nusemtl m\n"
                                "f 1/1 2/1/1 4//1\nf -4 -2 -1\ns off\n"));
  ASSERT_EQ(plc.num_points(), 4u);
  ASSERT_EQ(plc.num_facets(), 3u);
  EXPECT_EQ(plc.polygon(1)[2], 3u);
  EXPECT_EQ(plc.polygon(2)[0], 0u);
  EXPECT_EQ(plc.polygon(2)[1], 2u);
  EXPECT_EQ(plc.polygon(2)[2], 3u);
  std::string e = read_error(write_file("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"));
  EXPECT_NE(e.find("bad.obj:4: vertex index 9 is out of range (3 vertices)"), std::string::npos)
      << e;
  e = read_error(write_file("bad2.obj", "v 0 0 0\nf 1 -3 1\n"));
  EXPECT_NE(e.find("bad2.obj:2: relative vertex index -3"), std::string::npos) << e;
  e = read_error(write_file("bad3.obj", "v 0 0\n"));
  EXPECT_NE(e.find("bad3.obj:1: expected `v x y z`"), std::string::npos) << e;
  e = read_error(write_file("bad4.obj", "v 0 0 0\nf 1 2\n"));
  EXPECT_NE(e.find("bad4.obj:2: a face needs at least 3 vertices"), std::string::npos) << e;
}

// --- Medit ------------------------------------------------------------------------------------

TEST(PlcReadMedit, CgalElephant) {
  REQUIRE_SHARED();
  Plc plc = read_plc((kShared / "tetgen-tests/cgal/elephant.mesh").string());
  plc.validate_indices();
  EXPECT_EQ(plc.num_points(), 1028u);
  EXPECT_EQ(plc.num_facets(), 1871u);
  EXPECT_EQ(plc.polygon(0)[0], 777u);
  EXPECT_EQ(plc.facet_markers[0], 2);
  EXPECT_EQ(plc.point_markers[8], -1);
}

TEST(PlcReadMedit, CaseInsensitiveAndErrors) {
  Plc plc =
      read_plc(write_file("a.mesh",
                          "meshversionformatted 2\ndimension\n3\nvertices 4\n0 0 0 1\n1 0 0 1\n"
                          "0 1 0 1\n0 0 1 1\nEdges 1 1 2 0\nTRIANGLES 2\n1 2 3 7\n1 2 4 8\n"
                          "Quadrilaterals 1\n1 2 3 4 9\nTetrahedra 1\n1 2 3 4 0\nEnd\n"));
  EXPECT_EQ(plc.num_points(), 4u);
  ASSERT_EQ(plc.num_facets(), 3u);
  EXPECT_EQ(plc.facet_markers[1], 8);
  EXPECT_EQ(plc.polygon(2).size(), 4u);
  std::string e = read_error(write_file("bad.mesh", "MeshVersionFormatted 1\nDimension 2\n"));
  EXPECT_NE(e.find("bad.mesh:2: expected Dimension 3, got 2"), std::string::npos) << e;
  e = read_error(
      write_file("bad2.mesh", "Dimension 3\nVertices 1\n0 0 0 0\nTriangles 1\n1 1 2 0\n"));
  EXPECT_NE(e.find("bad2.mesh:5: vertex index 2 is out of range"), std::string::npos) << e;
  e = read_error(write_file("bad3.mesh", "Dimension 3\nFoo 1\n"));
  EXPECT_NE(e.find("bad3.mesh:2: unknown or unsupported Medit keyword 'Foo'"), std::string::npos)
      << e;
}

TEST(PlcReadPlc, ExtraPointsFromNodeFile) {
  Plc plc;
  read_extra_points(write_file("extra.a.node", "2 3 0 0\n1 0.5 0.5 0.5\n2 0.25 0.5 0.5\n"), plc);
  ASSERT_EQ(plc.num_extra_points(), 2u);
  EXPECT_EQ(plc.extra_points[3], 0.25);
  EXPECT_THROW(read_extra_points(write_file("bad.a.node", "1 3 0 0\n1 0 0\n"), plc), ReadError);
}

TEST(PlcReadPlc, UnknownExtension) {
  std::string e = read_error(write_file("x.abc", ""));
  EXPECT_NE(e.find("unknown boundary format .abc"), std::string::npos) << e;
}

// --- robustness: damaged files give a ReadError, nothing else ---------------------------------

TEST(PlcReadRobustness, TruncatedAndCorruptedFiles) {
  std::vector<std::pair<std::string, std::string>> samples;  // extension, content
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  if (fs::exists(kShared)) {
    samples.push_back({".poly", slurp(kShared / "tetgen-tests/tetgen/example.poly")});
    samples.push_back({".smesh", slurp(kShared / "tetgen-tests/testingdrafts/slit-1.smesh")});
    samples.push_back({".off", slurp(kShared / "tetgen-tests/cgal/cubes.off")});
    samples.push_back({".stl", slurp(kShared / "thingi10k-small/clean/37620.stl")});
    samples.push_back({".stl", slurp(kShared / "thingi10k-small/holes/567029.stl")});  // binary
  }
  samples.push_back({".ply", ply_binary(false)});
  samples.push_back({".ply",
                     "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                     "property float y\nproperty float z\nelement face 1\n"
                     "property list uchar int vertex_indices\nend_header\n"
                     "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"});
  samples.push_back(
      {".obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf -1 -2 -3\n"});
  samples.push_back({".mesh",
                     "MeshVersionFormatted 1\nDimension 3\nVertices 3\n0 0 0 1\n1 0 0 1\n"
                     "0 1 0 1\nTriangles 1\n1 2 3 4\nEnd\n"});
  std::uint64_t state = 12345;
  auto next = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return state >> 33;
  };
  std::size_t cases = 0, errors = 0;
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const auto& [ext, content] = samples[s];
    ASSERT_NO_THROW(read_plc(write_file("sample" + std::to_string(s) + ext, content))) << s;
    for (int k = 0; k < 60; ++k) {
      std::string damaged = content;
      if (k < 30) {
        damaged.resize(content.size() * static_cast<std::size_t>(k) / 30);
      } else {
        const char junk[] = {'\0', '-', '9', ' ', '\n', 'e', '#', '\xff', '.', 'x'};
        for (int j = 0; j < 1 + k % 4; ++j)
          damaged[next() % damaged.size()] = junk[next() % sizeof junk];
      }
      const std::string path = write_file("damaged" + ext, damaged);
      ++cases;
      try {
        Plc plc = read_plc(path);
        plc.validate_indices();  // whatever was read is consistent
      } catch (const ReadError&) {
        ++errors;
      } catch (const std::exception& e) {
        ADD_FAILURE() << "sample " << s << " variant " << k << ": " << e.what();
      }
    }
  }
  EXPECT_GT(errors, cases / 3);
}
