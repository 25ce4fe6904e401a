/// Triangle's .node and .poly readers (io.hpp).

#include <string>
#include <vector>

#include "delmesh/io/error.hpp"
#include "delmesh/mesh2d/io.hpp"
#include "io/text.hpp"

namespace delmesh::mesh2d {

namespace {

using io::ReadError;
namespace text = io::detail;

struct Reader {
  std::string path;
  std::string data;
  text::LineCursor cursor{std::string_view()};
  std::vector<std::string_view> tokens;

  explicit Reader(const std::string& p) : path(p), data(text::load_file(p)), cursor(data) {}

  /// The next data line split into tokens; `what` names it for the message at end of file.
  void next(const char* what) {
    std::string_view line;
    if (!cursor.next_data(line)) {
      throw ReadError(path, cursor.line(), std::string("expected ") + what + ", got end of file");
    }
    text::split(line, tokens);
  }
  std::uint64_t uint_at(std::size_t i, const char* what) {
    std::uint64_t v = 0;
    if (i >= tokens.size() || !text::parse_uint(tokens[i], v)) {
      throw ReadError(path, cursor.line(),
                      std::string("expected ") + what + " as a non-negative integer" +
                          (i < tokens.size() ? ", got " + text::quote(tokens[i]) : ""));
    }
    return v;
  }
  double double_at(std::size_t i, const char* what) {
    double v = 0;
    if (i >= tokens.size() || !text::parse_double(tokens[i], v)) {
      throw ReadError(path, cursor.line(),
                      std::string("expected ") + what + " as a number" +
                          (i < tokens.size() ? ", got " + text::quote(tokens[i]) : ""));
    }
    return v;
  }
  int int_at(std::size_t i, const char* what) {
    const double v = double_at(i, what);
    if (v != static_cast<double>(static_cast<int>(v))) {
      throw ReadError(path, cursor.line(), std::string("expected ") + what + " as an integer");
    }
    return static_cast<int>(v);
  }
};

/// The vertex section (header line then vertices) into pslg; returns the first vertex number.
std::uint64_t read_vertices(Reader& r, std::uint64_t count, std::uint64_t attributes,
                            std::uint64_t markers, Pslg& pslg) {
  std::uint64_t first = 0;
  pslg.points.reserve(2 * text::reserve_count(count, r.data.size(), 6));
  for (std::uint64_t i = 0; i < count; ++i) {
    r.next("a vertex line 'index x y [attributes] [marker]'");
    const std::uint64_t index = r.uint_at(0, "the vertex index");
    if (i == 0) {
      if (index > 1) {
        throw ReadError(r.path, r.cursor.line(),
                        "expected the first vertex index 0 or 1, got " + std::to_string(index));
      }
      first = index;
    } else if (index != first + i) {
      throw ReadError(
          r.path, r.cursor.line(),
          "expected vertex index " + std::to_string(first + i) + ", got " + std::to_string(index));
    }
    if (r.tokens.size() < 3 + attributes + markers) {
      throw ReadError(r.path, r.cursor.line(),
                      "expected index, x, y" + std::string(attributes ? ", attributes" : "") +
                          std::string(markers ? ", marker" : "") + "; got " +
                          std::to_string(r.tokens.size()) + " fields");
    }
    const double x = text::parse_coordinate(r.tokens[1], r.path, r.cursor.line());
    const double y = text::parse_coordinate(r.tokens[2], r.path, r.cursor.line());
    const int marker = markers ? r.int_at(3 + attributes, "the boundary marker") : 0;
    pslg.add_point(x, y, marker);
  }
  return first;
}

void read_node_header(Reader& r, std::uint64_t& count, std::uint64_t& attributes,
                      std::uint64_t& markers) {
  count = r.uint_at(0, "the vertex count");
  const std::uint64_t dim = r.tokens.size() > 1 ? r.uint_at(1, "the dimension") : 2;
  if (dim != 2) {
    throw ReadError(r.path, r.cursor.line(), "expected dimension 2, got " + std::to_string(dim));
  }
  attributes = r.tokens.size() > 2 ? r.uint_at(2, "the attribute count") : 0;
  markers = r.tokens.size() > 3 ? r.uint_at(3, "the boundary marker flag") : 0;
  if (markers > 1) {
    throw ReadError(r.path, r.cursor.line(), "expected a boundary marker flag 0 or 1");
  }
}

Pslg read_node(const std::string& path, std::uint64_t& first) {
  Reader r(path);
  Pslg pslg;
  r.next("a header 'count 2 #attributes #markers'");
  std::uint64_t count, attributes, markers;
  read_node_header(r, count, attributes, markers);
  first = read_vertices(r, count, attributes, markers, pslg);
  return pslg;
}

}  // namespace

Pslg read_pslg(const std::string& path) {
  const std::string ext = text::extension_of(path);
  std::uint64_t first = 0;
  if (ext == ".node") return read_node(path, first);
  if (ext != ".poly") {
    throw ReadError(path, 0, "expected a .poly or .node file, got extension '" + ext + "'");
  }
  Reader r(path);
  Pslg pslg;
  r.next("a header 'count 2 #attributes #markers'");
  std::uint64_t count, attributes, markers;
  read_node_header(r, count, attributes, markers);
  if (count == 0) {
    const std::string node = path.substr(0, path.size() - 5) + ".node";
    pslg = read_node(node, first);
  } else {
    first = read_vertices(r, count, attributes, markers, pslg);
  }
  const std::uint64_t n = pslg.num_points();
  r.next("a segment header '#segments #markers'");
  const std::uint64_t segments = r.uint_at(0, "the segment count");
  const std::uint64_t seg_markers = r.tokens.size() > 1 ? r.uint_at(1, "the marker flag") : 0;
  for (std::uint64_t i = 0; i < segments; ++i) {
    r.next("a segment line 'index a b [marker]'");
    const std::uint64_t a = r.uint_at(1, "the first endpoint");
    const std::uint64_t b = r.uint_at(2, "the second endpoint");
    if (a < first || b < first || a - first >= n || b - first >= n) {
      throw ReadError(r.path, r.cursor.line(),
                      "expected endpoints between " + std::to_string(first) + " and " +
                          std::to_string(first + n - 1) + ", got " + std::to_string(a) + " " +
                          std::to_string(b));
    }
    const int marker = seg_markers ? r.int_at(3, "the segment marker") : 1;
    pslg.add_segment(static_cast<Index>(a - first), static_cast<Index>(b - first), marker);
  }
  std::string_view line;
  // Holes (the section may be missing at the end of the file).
  if (!r.cursor.next_data(line)) return pslg;
  text::split(line, r.tokens);
  const std::uint64_t holes = r.uint_at(0, "the hole count");
  for (std::uint64_t i = 0; i < holes; ++i) {
    r.next("a hole line 'index x y'");
    pslg.holes.push_back(
        text::parse_coordinate(r.tokens.size() > 1 ? r.tokens[1] : "", r.path, r.cursor.line()));
    pslg.holes.push_back(
        text::parse_coordinate(r.tokens.size() > 2 ? r.tokens[2] : "", r.path, r.cursor.line()));
  }
  if (!r.cursor.next_data(line)) return pslg;
  text::split(line, r.tokens);
  const std::uint64_t regions = r.uint_at(0, "the region count");
  for (std::uint64_t i = 0; i < regions; ++i) {
    r.next("a region line 'index x y attribute [max area]'");
    Region reg;
    reg.x = text::parse_coordinate(r.tokens.size() > 1 ? r.tokens[1] : "", r.path, r.cursor.line());
    reg.y = text::parse_coordinate(r.tokens.size() > 2 ? r.tokens[2] : "", r.path, r.cursor.line());
    reg.attribute = r.tokens.size() > 3 ? r.double_at(3, "the regional attribute") : 0;
    reg.max_area = r.tokens.size() > 4 ? r.double_at(4, "the area bound") : -1;
    pslg.regions.push_back(reg);
  }
  return pslg;
}

}  // namespace delmesh::mesh2d
