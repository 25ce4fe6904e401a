/// Point-set readers: valid files of each format, and malformed ones whose messages must name
/// the file, the line and what was expected.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "delmesh/geom/predicates.hpp"
#include "delmesh/io/error.hpp"
#include "delmesh/io/points.hpp"
#include "io/temp_dir.hpp"

namespace delmesh::io {
namespace {

using delmesh::testing::TempDir;

/// The ReadError message of reading `path`, or "" when it reads without error.
std::string read_error(const std::string& path) {
  try {
    read_points(path);
  } catch (const ReadError& e) {
    return e.what();
  }
  return "";
}

const std::vector<double> kTet = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};

TEST(ReadNode, OneBasedWithCommentsAttributesAndMarkers) {
  TempDir dir;
  std::string p = dir.write("a.node",
                            "# points\n"
                            "4 3 1 1   # header\n"
                            "\n"
                            "1 0 0 0 7.5 1\n"
                            "2 1 0 0 7.5 0\n"
                            "  3 0 1 0 7.5 0 # comment\n"
                            "4 0 0 1 7.5 2\n");
  EXPECT_EQ(read_points(p), kTet);
}

TEST(ReadNode, ZeroBasedMinimalHeaderCrlf) {
  TempDir dir;
  std::string p = dir.write("a.node", "4\r\n0 0 0 0\r\n1 1 0 0\r\n2 0 1 0\r\n3 0 0 1\r\n");
  EXPECT_EQ(read_points(p), kTet);
}

TEST(ReadNode, ShortestRoundTripDigitsAreExact) {
  TempDir dir;
  std::string p = dir.write("a.node", "1 3 0 0\n1 0.1 -2.5e-7 123456789.123456789\n");
  std::vector<double> xyz = read_points(p);
  ASSERT_EQ(xyz.size(), 3u);
  EXPECT_EQ(xyz[0], 0.1);
  EXPECT_EQ(xyz[1], -2.5e-7);
  EXPECT_EQ(xyz[2], 123456789.123456789);
}

TEST(ReadNode, Malformed) {
  TempDir dir;
  struct Case {
    const char* content;
    const char* message;  // after "<path>:"
  };
  const Case cases[] = {
      {"", " expected a header"},
      {"3 2 0 0\n", "1: expected dimension 3, got 2"},
      {"x 3 0 0\n", "1: expected the point count as a non-negative integer, got 'x'"},
      {"2 3 0 0\n1 0 0 0\n2 1\n", "3: expected 4 numbers (index x y z), got 2"},
      {"2 3 1 0\n1 0 0 0 5\n2 1 0\n", "3: expected 5 numbers (index x y z, 1 attribute), got 3"},
      {"2 3 0 1\n1 0 0 0 1\n2 1 0 0\n",
       "3: expected 5 numbers (index x y z, boundary marker), got 4"},
      {"2 3 0 0\n1 0 0 0\n", "2: expected 2 points, file ends after 1"},
      {"2 3 0 0\n5 0 0 0\n6 0 0 1\n", "2: expected the first point index to be 0 or 1, got 5"},
      {"2 3 0 0\n1 0 0 0\n3 0 0 1\n", "3: expected point index 2, got 3"},
      {"2 3 0 0\n1 0 0 0\n2 0 abc 1\n", "3: expected a coordinate, got 'abc'"},
      {"2 3 0 0\n1 0 0 0\n2 0 nan 1\n", "3: coordinate nan is not a finite number"},
      {"2 3 0 0\n1 0 0 0\n2 0 -inf 1\n", "3: coordinate -inf is not a finite number"},
      {"2 3 0 0\n1 0 0 0\n2 0 1e300 1\n", "3: coordinate 1e300 is outside the supported range"},
      {"2 3 0 0\n1 0 0 0\n2 0 1e-300 1\n", "3: coordinate 1e-300 is outside the supported range"},
      {"2 3 0 0\n1 0 0 0\n2 0 1e999 1\n", "3: coordinate 1e999 is outside the supported range"},
      {"0 3 0 0\n", "1: point count is 0"},
  };
  int i = 0;
  for (const Case& c : cases) {
    std::string p = dir.write("bad" + std::to_string(i++) + ".node", c.content);
    std::string m = read_error(p);
    EXPECT_EQ(m.rfind(p + ":" + c.message, 0), 0u) << "file: " << c.content << "\nmessage: " << m;
  }
}

TEST(ReadNode, RangeMessageShowsTheAllowedRange) {
  TempDir dir;
  std::string p = dir.write("r.node", "1 3 0 0\n1 0 0 1e70\n");
  std::string m = read_error(p);
  char range[100];
  std::snprintf(range, sizeof range, "(0 or %.3g <= |x| <= %.3g)", geom::kMinNonzeroCoordinate,
                geom::kMaxCoordinate);
  EXPECT_EQ(m, p + ":2: coordinate 1e70 is outside the supported range " + range) << m;
}

TEST(ReadPoints, MissingFileAndUnknownExtension) {
  TempDir dir;
  std::string missing = dir.file("missing.node");
  std::string m = read_error(missing);
  EXPECT_EQ(m, missing + ": cannot open: No such file or directory");
  const std::string folder = dir.file("folder.node");
  std::filesystem::create_directory(folder);
  EXPECT_EQ(read_error(folder), folder + ": cannot read: Is a directory");
  std::string p = dir.write("a.obj", "v 0 0 0\n");
  m = read_error(p);
  EXPECT_EQ(m.rfind(p + ": unknown point format '.obj'", 0), 0u) << m;
}

TEST(ReadXyz, BlanksCommasHeaderAndComments) {
  TempDir dir;
  EXPECT_EQ(read_points(dir.write("a.xyz", "0 0 0\n1\t0 0\n\n0 0 1e0 # c\n0 +0 1\n")),
            (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 1}));
  EXPECT_EQ(read_points(dir.write("a.csv", "x,y,z\n0,0,0\n1, 0, 0\n0,1,0\n0,0,1\n")), kTet);
  EXPECT_EQ(read_points(dir.write("a.txt", "0 0 0\n1 0 0\n0 1 0\n0 0 1")), kTet);
}

TEST(ReadXyz, QhullFormat) {
  TempDir dir;
  EXPECT_EQ(read_points(dir.write("q.txt", "3 rbox 4 D3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n")), kTet);
  EXPECT_EQ(read_points(dir.write("q2.xyz", "3\n4\n0 0 0 1 0 0\n0 1 0 0 0 1\n")), kTet);
  EXPECT_EQ(read_points(dir.write("q3.xyz", "3 4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n")), kTet);
}

TEST(ReadXyz, Malformed) {
  TempDir dir;
  struct Case {
    const char* name;
    const char* content;
    const char* message;
  };
  const Case cases[] = {
      {"a.xyz", "0 0 0\n1 0\n", "2: expected 3 numbers (x y z), got 2"},
      {"b.xyz", "0 0 0\n1 0 0 0\n", "2: expected 3 numbers (x y z), got 4"},
      {"c.csv", "x,y,z\n0,0,0\n1,0,zz\n", "3: expected a coordinate, got 'zz'"},
      {"d.txt", "0 0 0\n0 0 inf\n", "2: coordinate inf is not a finite number"},
      {"e.xyz", "2\n3\n0 0\n1 0\n0 1\n", "1: qhull format: expected dimension 3, got 2"},
      {"f.xyz", "3\n4\n0 0 0\n1 0 0\n", "4: qhull format: expected 4 points, file ends after 2"},
      {"g.xyz", "3\n1\n0 0 0\n1 0 0\n", "4: qhull format: more coordinates than the 1 points"},
      {"h.xyz", "3\nmany\n", "2: qhull format: expected the point count"},
  };
  for (const Case& c : cases) {
    std::string p = dir.write(c.name, c.content);
    std::string m = read_error(p);
    EXPECT_EQ(m.rfind(p + ":" + c.message, 0), 0u) << "file: " << c.content << "\nmessage: " << m;
  }
}

/// A PLY file with a `face` element before `vertex` (so it must be skipped), extra vertex
/// properties and a list, in the given encoding.
std::string make_ply(const std::string& format, const std::vector<double>& xyz) {
  const std::size_t n = xyz.size() / 3;
  std::string s = "ply\nformat " + format + " 1.0\ncomment made by a test\n";
  s += "element face 2\nproperty list uchar int vertex_indices\nproperty uchar flag\n";
  s += "element vertex " + std::to_string(n) + "\n";
  s += "property float nx\nproperty double x\nproperty double y\nproperty float z\n";
  s += "property list uint8 int32 tags\nproperty uchar red\n";
  s += "element edge 1\nproperty int a\n";
  s += "end_header\n";
  if (format == "ascii") {
    s += "3 0 1 2 9\n4 0 1 2 3 9\n";
    for (std::size_t i = 0; i < n; ++i) {
      char line[200];
      std::snprintf(line, sizeof line, "0.5 %.17g %.17g %.9g 2 7 8 255\n", xyz[3 * i],
                    xyz[3 * i + 1], xyz[3 * i + 2]);
      s += line;
    }
    s += "1\n";
    return s;
  }
  const bool big = format == "binary_big_endian";
  auto put = [&s, big](const void* p, std::size_t size) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < size; ++i) {
      bool swap = big == (std::endian::native == std::endian::little);
      s.push_back(static_cast<char>(b[swap ? size - 1 - i : i]));
    }
  };
  for (int f = 0; f < 2; ++f) {
    std::uint8_t count = static_cast<std::uint8_t>(3 + f);
    put(&count, 1);
    for (int k = 0; k < count; ++k) {
      std::int32_t v = k;
      put(&v, 4);
    }
    std::uint8_t flag = 9;
    put(&flag, 1);
  }
  for (std::size_t i = 0; i < n; ++i) {
    float nx = 0.5f;
    put(&nx, 4);
    put(&xyz[3 * i], 8);
    put(&xyz[3 * i + 1], 8);
    float z = static_cast<float>(xyz[3 * i + 2]);
    put(&z, 4);
    std::uint8_t tags = 2;
    put(&tags, 1);
    std::int32_t t0 = 7, t1 = 8;
    put(&t0, 4);
    put(&t1, 4);
    std::uint8_t red = 255;
    put(&red, 1);
  }
  std::int32_t a = 1;
  put(&a, 4);
  return s;
}

TEST(ReadPly, AsciiAndBinaryBothEndians) {
  TempDir dir;
  const std::vector<double> xyz = {0.1, -2, 3, 1e-10, 0, 0.25, 7, 8, 9, 1, 1, 1};
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    std::string p = dir.write(std::string(format) + ".ply", make_ply(format, xyz));
    std::vector<double> got = read_points(p);
    ASSERT_EQ(got.size(), xyz.size()) << format;
    for (std::size_t i = 0; i < xyz.size(); ++i) {
      // z is stored as float.
      double expected = i % 3 == 2 ? double(float(xyz[i])) : xyz[i];
      EXPECT_EQ(got[i], expected) << format << " value " << i;
    }
  }
}

TEST(ReadPly, Malformed) {
  TempDir dir;
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  struct Case {
    std::string content;
    const char* message;
  };
  const Case cases[] = {
      {"plx\n", "1: expected the magic line 'ply'"},
      {"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n", "4: expected 'end_header'"},
      {"ply\nformat utf8 1.0\nend_header\n", "2: expected format ascii, binary_little_endian or"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n",
       "3: vertex element has no property 'z'"},
      {"ply\nformat ascii 1.0\nelement face 1\nproperty float x\nend_header\n",
       "5: no 'vertex' element in the header"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty flot x\nend_header\n",
       "4: expected 'property <type> <name>'"},
      {"ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n", "3: unknown header keyword"},
      {header + "0 0 0\n1 0\n", "9: expected more values for vertex 1 (property 'z')"},
      {header + "0 0 0\n1 0 0 4\n", "9: expected 3 values for vertex 1, got 4"},
      {header + "0 0 0\n", "8: expected 2 vertex lines, file ends after 1"},
      {header + "0 0 0\n1 nan 0\n", "9: coordinate nan is not a finite number"},
      {header + "0 0 0\n1 0 1e300\n", "9: coordinate 1e300 is outside the supported range"},
  };
  int i = 0;
  for (const Case& c : cases) {
    std::string p = dir.write("bad" + std::to_string(i++) + ".ply", c.content);
    std::string m = read_error(p);
    EXPECT_EQ(m.rfind(p + ":" + c.message, 0), 0u) << "file: " << c.content << "\nmessage: " << m;
  }
}

TEST(ReadPly, BinaryTruncatedAndNonFinite) {
  TempDir dir;
  std::string good = make_ply("binary_little_endian", {0, 0, 0, 1, 1, 1});
  std::string p = dir.write("t.ply", good.substr(0, good.size() - 20));
  std::string m = read_error(p);
  EXPECT_EQ(m.rfind(p + ": unexpected end of file in vertex 1", 0), 0u) << m;

  std::string bad = make_ply("binary_little_endian", {0, 0, 0, 1, std::nan(""), 1});
  p = dir.write("n.ply", bad);
  m = read_error(p);
  EXPECT_EQ(m.rfind(p + ": vertex 1: coordinate nan is not a finite number", 0), 0u) << m;
}

}  // namespace
}  // namespace delmesh::io
