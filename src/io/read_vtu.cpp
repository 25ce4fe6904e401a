/// Reader for .vtu files holding tetrahedra: the subset of VTK's XML UnstructuredGrid that
/// write_vtu produces (raw appended data, boundary triangles skipped) plus ascii DataArrays.

#include <bit>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "delmesh/geom/predicates.hpp"
#include "delmesh/io/error.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "io/mesh_build.hpp"
#include "io/text.hpp"

namespace delmesh::io {

namespace {

/// One XML start tag: its name, attributes and position.
struct Tag {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::size_t begin = 0;  ///< offset of '<'
  std::size_t end = 0;    ///< offset after '>'
  bool self_closing = false;

  const std::string* attribute(const std::string& key) const {
    for (const auto& [k, v] : attributes) {
      if (k == key) return &v;
    }
    return nullptr;
  }
};

class VtuParser {
 public:
  VtuParser(const std::string& path, const std::string& text) : path_(path), text_(text) {
    // Raw appended data may contain any byte: only the part before it is markup.
    std::size_t appended = text_.find("<AppendedData");
    markup_end_ = appended == std::string::npos ? text_.size() : appended;
  }

  [[noreturn]] void fail(std::size_t offset, const std::string& what) const {
    std::size_t line = 1;
    for (std::size_t i = 0; i < offset && i < text_.size(); ++i) line += text_[i] == '\n';
    throw ReadError(path_, line, what);
  }

  /// The next start tag named `name` at or after `from` within the markup; false if none.
  bool find_tag(const std::string& name, std::size_t from, Tag& tag) const {
    std::size_t limit = name == "AppendedData" ? text_.size() : markup_end_;
    std::string open = "<" + name;
    for (std::size_t p = text_.find(open, from); p != std::string::npos && p < limit;
         p = text_.find(open, p + 1)) {
      char next = p + open.size() < text_.size() ? text_[p + open.size()] : '\0';
      if (next != ' ' && next != '>' && next != '/' && next != '\n' && next != '\t' &&
          next != '\r') {
        continue;
      }
      parse_tag(p, tag);
      return true;
    }
    return false;
  }

  const std::string& text() const { return text_; }

 private:
  void parse_tag(std::size_t p, Tag& tag) const {
    tag = Tag{};
    tag.begin = p;
    std::size_t i = p + 1;
    auto is_space = [](char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r'; };
    while (i < text_.size() && !is_space(text_[i]) && text_[i] != '>' && text_[i] != '/') {
      tag.name += text_[i++];
    }
    for (;;) {
      while (i < text_.size() && is_space(text_[i])) ++i;
      if (i >= text_.size()) fail(p, "unterminated tag <" + tag.name);
      if (text_[i] == '>') {
        tag.end = i + 1;
        return;
      }
      if (text_[i] == '/' && i + 1 < text_.size() && text_[i + 1] == '>') {
        tag.self_closing = true;
        tag.end = i + 2;
        return;
      }
      std::size_t eq = text_.find('=', i);
      if (eq == std::string::npos) fail(i, "malformed attribute in <" + tag.name + ">");
      std::string key = text_.substr(i, eq - i);
      while (!key.empty() && is_space(key.back())) key.pop_back();
      std::size_t q = eq + 1;
      while (q < text_.size() && is_space(text_[q])) ++q;
      if (q >= text_.size() || (text_[q] != '"' && text_[q] != '\'')) {
        fail(i, "expected a quoted value for attribute '" + key + "' of <" + tag.name + ">");
      }
      std::size_t close = text_.find(text_[q], q + 1);
      if (close == std::string::npos) fail(q, "unterminated attribute value in <" + tag.name + ">");
      tag.attributes.emplace_back(key, text_.substr(q + 1, close - q - 1));
      i = close + 1;
    }
  }

  const std::string& path_;
  const std::string& text_;
  std::size_t markup_end_;
};

std::size_t scalar_size(const std::string& type) {
  if (type == "Int8" || type == "UInt8") return 1;
  if (type == "Int16" || type == "UInt16") return 2;
  if (type == "Int32" || type == "UInt32" || type == "Float32") return 4;
  if (type == "Int64" || type == "UInt64" || type == "Float64") return 8;
  return 0;
}

/// Converts one stored scalar of `type` to double (exact for every integer a mesh can hold).
double load_scalar(const std::string& type, const unsigned char* b, bool swap) {
  unsigned char v[8];
  std::size_t n = scalar_size(type);
  std::memcpy(v, b, n);
  if (swap) {
    for (std::size_t i = 0; i < n / 2; ++i) std::swap(v[i], v[n - 1 - i]);
  }
  auto as = [&v]<class T>(T) {
    T x;
    std::memcpy(&x, v, sizeof x);
    return static_cast<double>(x);
  };
  if (type == "Int8") return as(std::int8_t{});
  if (type == "UInt8") return as(std::uint8_t{});
  if (type == "Int16") return as(std::int16_t{});
  if (type == "UInt16") return as(std::uint16_t{});
  if (type == "Int32") return as(std::int32_t{});
  if (type == "UInt32") return as(std::uint32_t{});
  if (type == "Int64") return as(std::int64_t{});
  if (type == "UInt64") return as(std::uint64_t{});
  if (type == "Float32") return as(float{});
  return as(double{});
}

struct Context {
  const VtuParser& parser;
  std::size_t appended_start = std::string::npos;  ///< offset after '_'
  std::string header_type = "UInt32";
  bool swap = false;
};

/// The values of DataArray `tag`, `expected` of them, as doubles.
std::vector<double> read_array(const Context& ctx, const Tag& tag, std::uint64_t expected) {
  const VtuParser& p = ctx.parser;
  const std::string* name = tag.attribute("Name");
  const std::string label = "DataArray '" + (name ? *name : std::string("?")) + "'";
  const std::string* type = tag.attribute("type");
  if (!type || scalar_size(*type) == 0) p.fail(tag.begin, label + ": missing or unknown type");
  const std::string* format = tag.attribute("format");
  std::vector<double> values;
  if (format && *format == "appended") {
    if (ctx.appended_start == std::string::npos) {
      p.fail(tag.begin, label + ": appended format but no raw <AppendedData> block");
    }
    const std::string* off = tag.attribute("offset");
    std::uint64_t offset = 0;
    if (!off || !detail::parse_uint(*off, offset)) p.fail(tag.begin, label + ": bad offset");
    const std::string& text = p.text();
    const std::size_t hsize = scalar_size(ctx.header_type);
    const std::size_t esize = scalar_size(*type);
    std::size_t pos = ctx.appended_start + offset;
    if (pos > text.size() || text.size() - pos < hsize) {
      p.fail(tag.begin, label + ": offset past the end of the appended data");
    }
    auto bytes = static_cast<std::uint64_t>(load_scalar(
        ctx.header_type, reinterpret_cast<const unsigned char*>(text.data() + pos), ctx.swap));
    pos += hsize;
    if (bytes != expected * esize) {
      p.fail(tag.begin, label + ": block holds " + std::to_string(bytes) + " bytes, expected " +
                            std::to_string(expected * esize));
    }
    if (text.size() - pos < bytes) p.fail(tag.begin, label + ": appended data is truncated");
    values.reserve(expected);
    const auto* b = reinterpret_cast<const unsigned char*>(text.data() + pos);
    for (std::uint64_t i = 0; i < expected; ++i) {
      values.push_back(load_scalar(*type, b + i * esize, ctx.swap));
    }
    return values;
  }
  if (!format || *format != "ascii") {
    p.fail(tag.begin, label + ": only format=\"ascii\" and raw appended data are supported");
  }
  if (tag.self_closing) p.fail(tag.begin, label + ": no data");
  std::size_t close = p.text().find("</DataArray>", tag.end);
  if (close == std::string::npos) p.fail(tag.begin, label + ": no </DataArray>");
  std::vector<std::string_view> tokens;
  detail::split(std::string_view(p.text()).substr(tag.end, close - tag.end), tokens);
  if (tokens.size() != expected) {
    p.fail(tag.begin, label + ": expected " + std::to_string(expected) + " values, got " +
                          std::to_string(tokens.size()));
  }
  values.reserve(expected);
  for (std::string_view t : tokens) {
    double v = 0;
    if (!detail::parse_double(t, v)) p.fail(tag.begin, label + ": bad value " + detail::quote(t));
    values.push_back(v);
  }
  return values;
}

}  // namespace

TetMesh read_vtu(const std::string& path, BoundaryFaces* faces) {
  const std::string text = detail::load_file(path);
  VtuParser parser(path, text);
  Context ctx{parser};
  Tag tag;
  if (!parser.find_tag("VTKFile", 0, tag)) parser.fail(0, "no <VTKFile> element");
  if (const std::string* type = tag.attribute("type"); !type || *type != "UnstructuredGrid") {
    parser.fail(tag.begin, "expected <VTKFile type=\"UnstructuredGrid\">");
  }
  if (const std::string* c = tag.attribute("compressor"); c && !c->empty()) {
    parser.fail(tag.begin, "compressed data (" + *c + ") is not supported");
  }
  if (const std::string* h = tag.attribute("header_type")) ctx.header_type = *h;
  if (ctx.header_type != "UInt32" && ctx.header_type != "UInt64") {
    parser.fail(tag.begin, "unsupported header_type " + detail::quote(ctx.header_type));
  }
  const std::string* order = tag.attribute("byte_order");
  const bool file_big = order && *order == "BigEndian";
  ctx.swap = file_big != (std::endian::native == std::endian::big);

  Tag appended;
  if (parser.find_tag("AppendedData", 0, appended)) {
    const std::string* enc = appended.attribute("encoding");
    if (!enc || *enc != "raw") {
      parser.fail(appended.begin, "only encoding=\"raw\" appended data is supported");
    }
    std::size_t underscore = text.find('_', appended.end);
    if (underscore == std::string::npos) parser.fail(appended.begin, "no '_' in <AppendedData>");
    ctx.appended_start = underscore + 1;
  }

  Tag piece;
  if (!parser.find_tag("Piece", 0, piece)) parser.fail(0, "no <Piece> element");
  std::uint64_t nv = 0, nc = 0;
  const std::string* np = piece.attribute("NumberOfPoints");
  const std::string* ncs = piece.attribute("NumberOfCells");
  if (!np || !ncs || !detail::parse_uint(*np, nv) || !detail::parse_uint(*ncs, nc)) {
    parser.fail(piece.begin, "expected NumberOfPoints and NumberOfCells on <Piece>");
  }
  if (nv > text.size() || nc > text.size()) parser.fail(piece.begin, "sizes exceed the file");
  Tag other;
  if (parser.find_tag("Piece", piece.end, other)) {
    parser.fail(other.begin, "files with more than one <Piece> are not supported");
  }

  // DataArrays by name (Points' array may have any name: it is the one inside <Points>).
  Tag points_tag, conn_tag, offsets_tag, types_tag, region_tag, marker_tag;
  bool have_points = false, have_conn = false, have_offsets = false, have_types = false,
       have_region = false, have_marker = false;
  Tag points_section;
  if (parser.find_tag("Points", piece.end, points_section)) {
    have_points = parser.find_tag("DataArray", points_section.end, points_tag);
  }
  for (std::size_t from = piece.end; parser.find_tag("DataArray", from, tag); from = tag.end) {
    const std::string* name = tag.attribute("Name");
    if (!name) continue;
    if (*name == "connectivity") conn_tag = tag, have_conn = true;
    if (*name == "offsets") offsets_tag = tag, have_offsets = true;
    if (*name == "types") types_tag = tag, have_types = true;
    if (*name == "region") region_tag = tag, have_region = true;
    if (*name == "marker") marker_tag = tag, have_marker = true;
  }
  if (!have_points || !have_conn || !have_offsets || !have_types) {
    parser.fail(piece.begin, "expected Points and Cells (connectivity, offsets, types) arrays");
  }

  TetMesh mesh;
  if (const std::string* comps = points_tag.attribute("NumberOfComponents");
      !comps || *comps != "3") {
    parser.fail(points_tag.begin, "expected Points with NumberOfComponents=\"3\"");
  }
  mesh.coords = read_array(ctx, points_tag, 3 * nv);
  for (std::size_t i = 0; i < mesh.coords.size(); ++i) {
    if (!geom::coordinate_in_range(mesh.coords[i])) {
      detail::check_coordinate(mesh.coords[i], path, 0, "point " + std::to_string(i / 3) + ": ");
    }
  }
  std::vector<double> types = read_array(ctx, types_tag, nc);
  std::vector<double> offsets = read_array(ctx, offsets_tag, nc);
  // Tetrahedra are kept; triangles (write_vtu's boundary block) are skipped.
  std::vector<std::uint64_t> tet_cells, tri_cells;
  tet_cells.reserve(nc);
  double previous = 0;
  for (std::uint64_t c = 0; c < nc; ++c) {
    const double size = offsets[c] - previous;
    if (types[c] == 10 && size == 4) {
      tet_cells.push_back(c);
    } else if (types[c] == 5 && size == 3) {
      tri_cells.push_back(c);
    } else {
      parser.fail(types_tag.begin, "cell " + std::to_string(c) +
                                       " is not a tetrahedron (only VTK_TETRA cells, type 10, "
                                       "and VTK_TRIANGLE cells, type 5, which are skipped, are "
                                       "supported)");
    }
    previous = offsets[c];
  }
  std::vector<double> conn = read_array(ctx, conn_tag, static_cast<std::size_t>(previous));
  mesh.tet_vertices.reserve(4 * tet_cells.size());
  for (std::uint64_t c : tet_cells) {
    const std::size_t first = static_cast<std::size_t>(offsets[c]) - 4;
    for (std::size_t i = first; i < first + 4; ++i) {
      if (!(conn[i] >= 0 && conn[i] < double(nv))) {
        parser.fail(conn_tag.begin, "cell " + std::to_string(c) + " has point index " +
                                        std::to_string(conn[i]) + " outside 0.." +
                                        std::to_string(nv) + "-1");
      }
      mesh.tet_vertices.push_back(static_cast<VertexId>(conn[i]));
    }
  }
  auto int_value = [&](double v, const Tag& t, const char* what, std::uint64_t c) {
    if (!(std::abs(v) < 2147483648.0) || v != std::floor(v)) {
      parser.fail(t.begin, std::string(what) + " of cell " + std::to_string(c) +
                               " is not an integer: " + std::to_string(v));
    }
    return static_cast<std::int32_t>(v);
  };
  if (have_region) {
    std::vector<double> region = read_array(ctx, region_tag, nc);
    mesh.tet_region.reserve(tet_cells.size());
    for (std::uint64_t c : tet_cells)
      mesh.tet_region.push_back(int_value(region[c], region_tag, "region", c));
  }
  detail::finish_read_mesh(mesh);
  if (faces) {
    *faces = BoundaryFaces{};
    std::vector<double> marker;
    if (have_marker) marker = read_array(ctx, marker_tag, nc);
    for (std::uint64_t c : tri_cells) {
      const std::size_t first = static_cast<std::size_t>(offsets[c]) - 3;
      for (std::size_t i = first; i < first + 3; ++i) {
        if (!(conn[i] >= 0 && conn[i] < double(nv))) {
          parser.fail(conn_tag.begin, "cell " + std::to_string(c) + " has point index " +
                                          std::to_string(conn[i]) + " outside 0.." +
                                          std::to_string(nv) + "-1");
        }
        faces->tri.push_back(static_cast<VertexId>(conn[i]));
      }
      faces->marker.push_back(have_marker ? int_value(marker[c], marker_tag, "marker", c)
                                          : kHullMarker);
    }
    detail::match_boundary_faces(mesh, *faces);
  }
  return mesh;
}

}  // namespace delmesh::io
