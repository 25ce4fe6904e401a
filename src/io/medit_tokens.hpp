#pragma once
/// \file
/// The free-format token stream of Medit .mesh files and the record sizes of the sections the
/// readers skip, shared by the boundary reader (read_medit.cpp) and the tetrahedral mesh reader
/// (read_medit_mesh.cpp).

#include <cstdint>
#include <string>
#include <string_view>

#include "io/read_plc_util.hpp"

namespace delmesh::io::detail {

/// Tokens of a free-format file, across lines.
class TokenStream {
 public:
  /// `comments`: whether `#` starts a comment (Medit) or is an ordinary character (Gmsh).
  TokenStream(const std::string& path, std::string_view text, bool comments = true)
      : lines_(path, text, comments) {}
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
  /// A 1-based vertex index, returned 0-based; an error when outside 1..nv.
  std::uint32_t vertex(std::size_t nv) {
    require("a vertex index");
    return plc_detail::vertex_index(lines_, index_, 1, nv);
  }
  long long integer(const std::string& what) {
    require(what);
    return lines_.integer(index_, what);
  }
  double real(const std::string& what) {
    require(what);
    return lines_.real(index_, what);
  }
  std::size_t line() const { return lines_.line(); }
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

inline std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return r;
}

/// Values per record of the sections this reader skips (0: unknown keyword).
/// With `tets`, Tetrahedra are read rather than skipped (0) and Quadrilaterals are skipped (5).
inline int skipped_record_size(const std::string& key, int dim, bool tets) {
  static const struct {
    const char* key;
    int size;
  } kSections[] = {{"edges", 3},
                   {"tetrahedra", 5},
                   {"hexahedra", 9},
                   {"prisms", 7},
                   {"pyramids", 6},
                   {"corners", 1},
                   {"ridges", 1},
                   {"requiredvertices", 1},
                   {"requirededges", 1},
                   {"requiredtriangles", 1},
                   {"requiredquadrilaterals", 1},
                   {"normalatvertices", 2},
                   {"normalattrianglevertices", 3},
                   {"normalatquadrilateralvertices", 3},
                   {"tangentatedges", 3},
                   {"tangentatvertices", 2},
                   {"identifier", 0},
                   {"geometry", 0}};
  if (key == "normals" || key == "tangents") return dim;
  if (tets && key == "tetrahedra") return 0;
  if (tets && key == "quadrilaterals") return 5;
  for (const auto& s : kSections)
    if (key == s.key) return s.size;
  return 0;
}

}  // namespace delmesh::io::detail
