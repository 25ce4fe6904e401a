/// Medit .mesh reader, ASCII (format: Frey, "MEDIT: an interactive mesh visualization
/// software", INRIA RT-0253, 2001; the libMeshb keyword list). The file is a free-format stream
/// of keywords, each followed by a count and that many records. This reader takes `Dimension`
/// (must be 3), `Vertices` (x y z ref; ref → point marker), `Triangles` (a b c ref) and
/// `Quadrilaterals` (a b c d ref; ref → facet marker), skips the other known sections (Edges,
/// Tetrahedra, Hexahedra, Corners, Ridges, Normals, ...) and stops at `End`. Keywords are
/// case-insensitive; indices are 1-based; `#` starts a comment.

#include <string>
#include <vector>

#include "delmesh/io/read_plc.hpp"
#include "io/read_plc_util.hpp"

namespace delmesh::io {

namespace {

/// Tokens of a free-format file, across lines.
class TokenStream {
 public:
  TokenStream(const std::string& path, std::string_view text) : lines_(path, text) {}
  bool next(std::string_view& token) {
    while (i_ >= lines_.size()) {
      if (!lines_.next()) return false;
      i_ = 0;
    }
    index_ = i_++;
    token = lines_[index_];
    return true;
  }
  std::string_view require(const std::string& what) {
    std::string_view t;
    if (!next(t)) lines_.fail("unexpected end of file, expected " + what);
    return t;
  }
  std::uint64_t count(const std::string& what) {
    require(what);
    return lines_.count(index_, what);
  }
  double coordinate() {
    require("a coordinate");
    return lines_.coordinate(index_);
  }
  int marker(const std::string& what) {
    require(what);
    return lines_.marker(index_, what);
  }
  std::uint32_t vertex(std::size_t nv) {
    require("a vertex index");
    return plc_detail::vertex_index(lines_, index_, 1, nv);
  }
  void skip_reals(std::uint64_t n) {
    for (std::uint64_t k = 0; k < n; ++k) {
      require("a value");
      lines_.real(index_, "a number");
    }
  }
  [[noreturn]] void fail(const std::string& what) const { lines_.fail(what); }
  std::size_t reserve_hint(std::uint64_t n) const { return lines_.reserve_hint(n); }

 private:
  plc_detail::TokenLines lines_;
  std::size_t i_ = 0, index_ = 0;
};

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return r;
}

/// Values per record of the sections this reader skips (0: unknown keyword).
int skipped_record_size(const std::string& key, int dim) {
  static const struct {
    const char* key;
    int size;
  } kSections[] = {{"edges", 3},           {"tetrahedra", 5},        {"hexahedra", 9},
                   {"prisms", 7},          {"pyramids", 6},          {"corners", 1},
                   {"ridges", 1},          {"requiredvertices", 1},  {"requirededges", 1},
                   {"requiredtriangles", 1}, {"requiredquadrilaterals", 1},
                   {"normalatvertices", 2}, {"normalattrianglevertices", 3},
                   {"normalatquadrilateralvertices", 3}, {"tangentatedges", 3},
                   {"tangentatvertices", 2}, {"identifier", 0}, {"geometry", 0}};
  if (key == "normals" || key == "tangents") return dim;
  for (const auto& s : kSections)
    if (key == s.key) return s.size;
  return 0;
}

}  // namespace

Plc read_medit(const std::string& path) {
  const std::string text = detail::load_file(path);
  TokenStream in(path, text);
  Plc plc;
  int dim = 0;
  std::string_view token;
  std::vector<std::uint32_t> loop;
  while (in.next(token)) {
    const std::string key = lower(token);
    if (key == "end") break;
    if (key == "meshversionformatted") {
      in.count("the mesh version");
    } else if (key == "dimension") {
      std::uint64_t d = in.count("the dimension");
      if (d != 3) in.fail("expected Dimension 3, got " + std::to_string(d));
      dim = 3;
    } else if (key == "vertices") {
      if (dim != 3) in.fail("`Vertices` before `Dimension 3`");
      if (!plc.points.empty()) in.fail("a second `Vertices` section");
      const std::uint64_t n = in.count("the vertex count");
      plc.points.reserve(3 * in.reserve_hint(n));
      plc.point_markers.reserve(in.reserve_hint(n));
      for (std::uint64_t i = 0; i < n; ++i) {
        double x = in.coordinate(), y = in.coordinate(), z = in.coordinate();
        plc.add_point(x, y, z);
        plc.point_markers.push_back(in.marker("a vertex reference"));
      }
    } else if (key == "triangles" || key == "quadrilaterals") {
      const int corners = key == "triangles" ? 3 : 4;
      const std::uint64_t n = in.count("the " + key + " count");
      for (std::uint64_t i = 0; i < n; ++i) {
        loop.clear();
        for (int k = 0; k < corners; ++k) loop.push_back(in.vertex(plc.num_points()));
        plc.add_facet(loop, in.marker("a " + key.substr(0, key.size() - 1) + " reference"));
      }
    } else {
      const int size = skipped_record_size(key, dim == 0 ? 3 : dim);
      if (size == 0) in.fail("unknown or unsupported Medit keyword " + detail::quote(token));
      const std::uint64_t n = in.count("the " + key + " count");
      in.skip_reals(n * static_cast<std::uint64_t>(size));
    }
  }
  if (dim != 3) in.fail("no `Dimension 3` found");
  return plc;
}

}  // namespace delmesh::io
