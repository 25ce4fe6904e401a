/// STL reader, ASCII and binary.
///
/// Binary or ASCII: a binary file is an 80-byte header, a little-endian uint32 triangle count n
/// and n records of 50 bytes; its header may well begin with "solid" (many exporters write
/// that), so the size decides: a file of exactly 84 + 50 n bytes is binary. Otherwise a file
/// that begins with "solid" is ASCII, and anything else is a binary file of the wrong size.
///
/// ASCII: `solid [name]`, then facets `facet normal nx ny nz / outer loop / vertex x y z (3 or
/// more) / endloop / endfacet`, then `endsolid [name]`; several solids may follow each other.
/// Keywords are case-insensitive. Solid k (1-based) gives its facets the marker k, so a file with
/// one solid per region surface carries the surfaces apart. A `facet` after `endsolid` without a
/// new `solid` line starts a new solid (some exporters omit it); text after the last `endsolid`
/// that is not a `solid` or `facet` (Gmsh appends its own commands to some files) ends the data.
///
/// STL has no shared vertices: vertices with exactly equal coordinates (-0 and +0 count as
/// equal) are merged into one point, in order of first appearance.

#include <bit>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

#include "delmesh/io/read_plc.hpp"
#include "io/read_plc_util.hpp"

namespace delmesh::io {

namespace {

struct Key {
  double x, y, z;
  bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct KeyHash {
  std::size_t operator()(const Key& k) const {
    auto h = [](double v) { return std::bit_cast<std::uint64_t>(v + 0.0); };  // -0 -> +0
    std::uint64_t a = h(k.x) * 0x9E3779B97F4A7C15ull;
    a ^= h(k.y) + 0x632BE59BD9B4E019ull + (a << 6) + (a >> 2);
    a ^= h(k.z) + 0x85EBCA77C2B2AE63ull + (a << 6) + (a >> 2);
    return static_cast<std::size_t>(a ^ (a >> 29));
  }
};

class VertexMerger {
 public:
  explicit VertexMerger(Plc& plc) : plc_(plc) {}
  std::uint32_t add(double x, double y, double z) {
    auto [it, inserted] = index_.try_emplace(Key{x + 0.0, y + 0.0, z + 0.0},
                                             static_cast<std::uint32_t>(plc_.num_points()));
    if (inserted) plc_.add_point(x, y, z);
    return it->second;
  }

 private:
  Plc& plc_;
  std::unordered_map<Key, std::uint32_t, KeyHash> index_;
};

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

Plc read_binary(const std::string& path, const std::string& data, std::uint32_t count) {
  Plc plc;
  VertexMerger merger(plc);
  plc.facet_markers.reserve(count);
  const char* p = data.data() + 84;
  for (std::uint32_t t = 0; t < count; ++t, p += 50) {
    std::uint32_t v[3];
    for (int k = 0; k < 3; ++k) {
      float c[3];
      for (int j = 0; j < 3; ++j) {
        c[j] = std::bit_cast<float>(plc_detail::load_u32(p + 12 + 12 * k + 4 * j, false));
        try {
          plc_detail::check_coordinate_value(c[j], path, 0);
        } catch (const ReadError&) {
          throw ReadError(path, 0,
                          "triangle " + std::to_string(t + 1) + " of " + std::to_string(count) +
                              ": coordinate " + std::to_string(c[j]) +
                              " is not finite or outside the supported range");
        }
      }
      v[k] = merger.add(c[0], c[1], c[2]);
    }
    plc.add_triangle(v[0], v[1], v[2], 1);
  }
  return plc;
}

Plc read_ascii(const std::string& path, const std::string& text) {
  plc_detail::TokenLines in(path, text, /*comments=*/false);
  Plc plc;
  VertexMerger merger(plc);
  int solid = 0;
  bool in_solid = false;
  std::vector<std::uint32_t> loop;
  auto expect = [&](std::string_view word, const char* what) {
    in.require_next(what);
    if (!iequals(in[0], word))
      in.fail(std::string("expected ") + what + ", got " + detail::quote(in[0]));
  };
  while (in.next()) {
    if (iequals(in[0], "solid")) {
      if (in_solid) in.fail("expected `facet` or `endsolid`, got a nested `solid`");
      in_solid = true;
      ++solid;
      continue;
    }
    if (iequals(in[0], "endsolid")) {
      if (!in_solid) in.fail("`endsolid` without a matching `solid`");
      in_solid = false;
      continue;
    }
    if (!iequals(in[0], "facet")) {
      if (!in_solid && solid > 0) break;  // trailing non-STL text after the last solid
      in.fail("expected `facet`, `endsolid` or `solid`, got " + detail::quote(in[0]));
    }
    if (!in_solid) {  // a facet after endsolid without a new solid line
      in_solid = true;
      ++solid;
    }
    expect("outer", "`outer loop`");
    loop.clear();
    for (;;) {
      in.require_next("`vertex x y z` or `endloop`");
      if (iequals(in[0], "endloop")) break;
      if (!iequals(in[0], "vertex"))
        in.fail("expected `vertex x y z` or `endloop`, got " + detail::quote(in[0]));
      in.require_tokens(4, "`vertex x y z`");
      loop.push_back(merger.add(in.coordinate(1), in.coordinate(2), in.coordinate(3)));
    }
    if (loop.size() < 3)
      in.fail("a facet loop has " + std::to_string(loop.size()) + " vertices, expected 3");
    expect("endfacet", "`endfacet`");
    plc.add_facet(loop, solid);
  }
  if (solid == 0) in.fail("no `solid` found");
  return plc;
}

}  // namespace

Plc read_stl(const std::string& path) {
  const std::string data = detail::load_file(path);
  if (data.size() >= 84) {
    const std::uint32_t count = plc_detail::load_u32(data.data() + 80, false);
    if (data.size() == 84 + 50 * std::uint64_t(count)) return read_binary(path, data, count);
  }
  std::size_t i = 0;
  while (i < data.size() &&
         (data[i] == ' ' || data[i] == '\t' || data[i] == '\r' || data[i] == '\n'))
    ++i;
  if (data.size() - i >= 5 && iequals(std::string_view(data).substr(i, 5), "solid"))
    return read_ascii(path, data);
  if (data.size() < 84)
    throw ReadError(path, 0,
                    "expected an STL file: too short for binary STL (" +
                        std::to_string(data.size()) + " bytes) and no ASCII `solid` line");
  const std::uint32_t count = plc_detail::load_u32(data.data() + 80, false);
  throw ReadError(path, 0,
                  "binary STL of the wrong size: the header announces " + std::to_string(count) +
                      " triangles, i.e. " + std::to_string(84 + 50 * std::uint64_t(count)) +
                      " bytes, but the file has " + std::to_string(data.size()));
}

}  // namespace delmesh::io
