/// Robustness of the point and mesh readers: thousands of deterministic mutations (byte flips,
/// insertions, deletions, truncations) of valid files must each either read or throw ReadError,
/// never crash or throw anything else. A cheap stand-in for fuzzing (DESIGN.md §12); run it
/// under -DDELMESH_SANITIZE=ON to catch out-of-bounds reads.

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "delmesh/io/error.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "delmesh/io/points.hpp"
#include "io/temp_dir.hpp"

namespace delmesh::io {
namespace {

using delmesh::testing::TempDir;

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    s_ ^= s_ << 13;
    s_ ^= s_ >> 7;
    s_ ^= s_ << 17;
    return s_;
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : next() % n; }

 private:
  std::uint64_t s_;
};

std::string mutate(const std::string& s, Rng& rng) {
  std::string m = s;
  const char kBytes[] = {'0', '1', '9', '-', '.', 'e', ' ', '\n', '#', ',', 'x', '\0', '\xff', '+'};
  int edits = 1 + static_cast<int>(rng.below(3));
  for (int e = 0; e < edits && !m.empty(); ++e) {
    std::size_t at = rng.below(m.size());
    switch (rng.below(5)) {
      case 0:
        m[at] = kBytes[rng.below(sizeof kBytes)];
        break;
      case 1:
        m.insert(m.begin() + static_cast<std::ptrdiff_t>(at), kBytes[rng.below(sizeof kBytes)]);
        break;
      case 2:
        m.erase(at, 1 + rng.below(4));
        break;
      case 3:
        m.resize(at);
        break;
      default:
        m[at] = static_cast<char>(rng.next());
        break;
    }
  }
  return m;
}

/// Reads `path` with `read`; fails the test on anything but success or ReadError.
template <class Read>
void expect_clean(const std::string& path, Read read, const std::string& content) {
  try {
    read(path);
  } catch (const ReadError&) {
  } catch (const std::exception& e) {
    ADD_FAILURE() << "unexpected exception " << e.what() << " for content:\n" << content;
  }
}

std::string ply_binary() {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uchar int vi\n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property list uchar uint8 t\nend_header\n";
  s += std::string("\x03\x00\x00\x00\x00\x01\x00\x00\x00\x02\x00\x00\x00", 13);
  for (int v = 0; v < 3; ++v) {
    float c[3] = {float(v), 0.5f, -1.0f};
    s.append(reinterpret_cast<const char*>(c), sizeof c);
    s += std::string("\x02\x07\x08", 3);
  }
  return s;
}

TEST(ReaderMutations, PointFormats) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> seeds = {
      {"a.node", "# c\n4 3 1 1\n1 0 0 0 2.5 1\n2 1 0 0 2.5 0\n3 0 1 0 1 0\n4 0 0 1 1 1\n"},
      {"a.xyz", "0 0 0\n1 0 0\n0 1e-3 0\n0 0 1.5\n"},
      {"a.csv", "x,y,z\n0,0,0\n1,0,0\n0,1,0\n"},
      {"q.txt", "3 rbox\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"},
      {"a.ply",
       "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vi\nelement vertex 2\n"
       "property double x\nproperty double y\nproperty double z\nend_header\n3 0 1 2\n0 0 0\n"
       "1 2 3\n"},
      {"b.ply", ply_binary()},
  };
  Rng rng(12345);
  for (const auto& [name, content] : seeds) {
    // The unmutated file reads.
    EXPECT_NO_THROW(read_points(dir.write(name, content))) << name;
    for (int i = 0; i < 400; ++i) {
      std::string m = mutate(content, rng);
      std::string p = dir.write(name, m);
      expect_clean(
          p, [](const std::string& f) { return read_points(f); }, m);
    }
  }
}

TEST(ReaderMutations, MeshFormats) {
  TempDir dir;
  TetMesh mesh;
  const double p[5][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  for (const auto& q : p) mesh.add_vertex(q);
  mesh.new_tet(0, 1, 2, 3);
  mesh.new_tet(1, 4, 2, 3);
  mesh.tet_region.assign(2, 5);
  write_vtu(mesh, dir.file("m.vtu"));
  write_tetgen(mesh, dir.file("m"));
  auto slurp = [&](const std::string& n) {
    std::ifstream in(dir.file(n), std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string vtu = slurp("m.vtu"), node = slurp("m.node"), ele = slurp("m.ele");
  Rng rng(777);
  for (int i = 0; i < 600; ++i) {
    std::string m = mutate(vtu, rng);
    expect_clean(
        dir.write("x.vtu", m), [](const std::string& f) { return read_mesh(f); }, m);
  }
  dir.write("y.node", node);
  for (int i = 0; i < 400; ++i) {
    std::string m = mutate(ele, rng);
    dir.write("y.ele", m);
    expect_clean(
        dir.file("y.ele"), [](const std::string& f) { return read_mesh(f); }, m);
  }
}

}  // namespace
}  // namespace delmesh::io
