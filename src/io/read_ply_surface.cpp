/// PLY surface reader (format: Greg Turk, "The PLY Polygon File Format", 1994). The header
/// declares elements with typed properties; this reader takes x, y, z of `vertex` (any numeric
/// type), the `vertex_indices` (or `vertex_index`) list of `face` (any integer count and item
/// types) and the same list of `tristrips` (the Stanford scanner files: triangle strips, -1
/// restarting a strip), and skips every other element and property, lists included. Bodies:
/// ascii, binary_little_endian, binary_big_endian.

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>
#include <vector>

#include "delmesh/io/read_plc.hpp"
#include "io/read_plc_util.hpp"

namespace delmesh::io {

namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parse_type(std::string_view name, Type& type) {
  static const struct {
    const char* name;
    Type type;
  } kTypes[] = {{"char", Type::Int8},      {"int8", Type::Int8},       {"uchar", Type::UInt8},
                {"uint8", Type::UInt8},    {"short", Type::Int16},     {"int16", Type::Int16},
                {"ushort", Type::UInt16},  {"uint16", Type::UInt16},   {"int", Type::Int32},
                {"int32", Type::Int32},    {"uint", Type::UInt32},     {"uint32", Type::UInt32},
                {"float", Type::Float32},  {"float32", Type::Float32}, {"double", Type::Float64},
                {"float64", Type::Float64}};
  for (const auto& e : kTypes)
    if (name == e.name) {
      type = e.type;
      return true;
    }
  return false;
}

std::size_t size_of(Type t) {
  switch (t) {
    case Type::Int8:
    case Type::UInt8:
      return 1;
    case Type::Int16:
    case Type::UInt16:
      return 2;
    case Type::Int32:
    case Type::UInt32:
    case Type::Float32:
      return 4;
    case Type::Float64:
      return 8;
  }
  return 1;
}

bool is_integer(Type t) {
  return t != Type::Float32 && t != Type::Float64;
}

/// A binary value as a double (exact for every PLY type).
double load(const char* p, Type t, bool big) {
  std::uint64_t u = plc_detail::load_uint(p, size_of(t), big);
  switch (t) {
    case Type::Int8:
      return static_cast<std::int8_t>(u);
    case Type::UInt8:
      return static_cast<double>(u);
    case Type::Int16:
      return static_cast<std::int16_t>(u);
    case Type::UInt16:
      return static_cast<double>(u);
    case Type::Int32:
      return static_cast<std::int32_t>(u);
    case Type::UInt32:
      return static_cast<double>(u);
    case Type::Float32:
      return std::bit_cast<float>(static_cast<std::uint32_t>(u));
    case Type::Float64:
      return std::bit_cast<double>(u);
  }
  return 0;
}

struct Property {
  std::string name;
  Type type = Type::Float32;
  bool list = false;
  Type count_type = Type::UInt8;
};
struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
  std::size_t header_line = 0;
};

enum class Body { Ascii, Little, Big };

/// Which property of an element plays which role: index into props, or -1.
struct Roles {
  int x = -1, y = -1, z = -1, indices = -1;
};

Roles roles_of(const Element& e, const std::string& path) {
  Roles r;
  for (std::size_t i = 0; i < e.props.size(); ++i) {
    const Property& p = e.props[i];
    if (e.name == "vertex" && !p.list) {
      if (p.name == "x") r.x = static_cast<int>(i);
      if (p.name == "y") r.y = static_cast<int>(i);
      if (p.name == "z") r.z = static_cast<int>(i);
    }
    if ((e.name == "face" || e.name == "tristrips") && p.list &&
        (p.name == "vertex_indices" || p.name == "vertex_index"))
      r.indices = static_cast<int>(i);
  }
  if (e.name == "tristrips" && r.indices < 0)
    throw ReadError(path, e.header_line,
                    "element `tristrips` lacks the list property vertex_indices");
  if (e.name == "tristrips" && !is_integer(e.props[r.indices].type))
    throw ReadError(path, e.header_line, "tristrips vertex_indices must have an integer item type");
  if (e.name == "vertex" && (r.x < 0 || r.y < 0 || r.z < 0))
    throw ReadError(path, e.header_line, "element `vertex` lacks one of the properties x, y, z");
  if (e.name == "face" && r.indices < 0)
    throw ReadError(path, e.header_line, "element `face` lacks the list property vertex_indices");
  if (e.name == "face" && !is_integer(e.props[r.indices].type))
    throw ReadError(path, e.header_line, "face vertex_indices must have an integer item type");
  return r;
}

}  // namespace

Plc read_ply_surface(const std::string& path) {
  const std::string data = detail::load_file(path);
  detail::LineCursor cursor(data);
  std::string_view line;
  std::vector<std::string_view> tok;
  if (!cursor.next(line) || line != "ply")
    throw ReadError(path, 1, "expected the magic line `ply`");
  Body body = Body::Ascii;
  bool have_format = false;
  std::vector<Element> elements;
  for (;;) {
    if (!cursor.next(line))
      throw ReadError(path, cursor.line(), "unexpected end of file, expected `end_header`");
    detail::split(line, tok);
    if (tok.empty()) continue;
    const std::size_t ln = cursor.line();
    if (tok[0] == "end_header") break;
    if (tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "format") {
      if (tok.size() < 2) throw ReadError(path, ln, "expected `format <type> 1.0`");
      if (tok[1] == "ascii")
        body = Body::Ascii;
      else if (tok[1] == "binary_little_endian")
        body = Body::Little;
      else if (tok[1] == "binary_big_endian")
        body = Body::Big;
      else
        throw ReadError(path, ln,
                        "expected ascii, binary_little_endian or binary_big_endian, got " +
                            detail::quote(tok[1]));
      have_format = true;
    } else if (tok[0] == "element") {
      std::uint64_t n = 0;
      if (tok.size() < 3 || !detail::parse_uint(tok[2], n))
        throw ReadError(path, ln, "expected `element <name> <count>`");
      elements.push_back({std::string(tok[1]), n, {}, ln});
    } else if (tok[0] == "property") {
      if (elements.empty()) throw ReadError(path, ln, "`property` before any `element`");
      Property p;
      if (tok.size() >= 2 && tok[1] == "list") {
        if (tok.size() < 5 || !parse_type(tok[2], p.count_type) || !parse_type(tok[3], p.type) ||
            !is_integer(p.count_type))
          throw ReadError(path, ln, "expected `property list <integer type> <type> <name>`");
        p.list = true;
        p.name = std::string(tok[4]);
      } else {
        if (tok.size() < 3 || !parse_type(tok[1], p.type))
          throw ReadError(path, ln,
                          "expected `property <type> <name>` (char uchar short ushort "
                          "int uint float double, or int8 ... float64)");
        p.name = std::string(tok[2]);
      }
      elements.back().props.push_back(p);
    } else {
      throw ReadError(path, ln, "unexpected header line " + detail::quote(line));
    }
  }
  if (!have_format) throw ReadError(path, cursor.line(), "the header has no `format` line");

  Plc plc;
  std::size_t nv = 0;
  bool seen_vertex = false;
  for (const Element& e : elements)
    if (e.name == "vertex") nv = e.count, seen_vertex = true;
  if (!seen_vertex) throw ReadError(path, cursor.line(), "the header declares no `vertex` element");
  plc.points.reserve(std::min<std::size_t>(3 * nv, data.size()));

  std::vector<std::uint32_t> loop;
  auto add_face = [&](const std::vector<double>& idx, std::uint64_t f, std::size_t ln) {
    if (idx.size() < 3)
      throw ReadError(path, ln,
                      "face " + std::to_string(f + 1) + " has " + std::to_string(idx.size()) +
                          " vertices, expected at least 3");
    loop.clear();
    for (double v : idx) {
      if (!(v >= 0) || v >= static_cast<double>(nv))
        throw ReadError(path, ln,
                        "face " + std::to_string(f + 1) + ": vertex index " +
                            std::to_string(static_cast<long long>(v)) + " is out of range (" +
                            std::to_string(nv) + " vertices)");
      loop.push_back(static_cast<std::uint32_t>(v));
    }
    plc.add_facet(loop, 0);
  };
  // A strip s0 s1 s2 s3 ... gives the triangles (s0 s1 s2), (s2 s1 s3), (s2 s3 s4), ...: every
  // second one swaps its first two vertices, so all have the orientation of the first. -1 ends a
  // strip and starts the next. Triangles with a repeated vertex (strips join their pieces that
  // way) are dropped.
  std::vector<std::uint32_t> strip;
  auto add_strip = [&](const std::vector<double>& idx, std::uint64_t s, std::size_t ln) {
    strip.clear();
    auto flush = [&] {
      for (std::size_t k = 2; k < strip.size(); ++k) {
        std::uint32_t a = strip[k - 2], b = strip[k - 1];
        const std::uint32_t c = strip[k];
        if (k % 2 == 1) std::swap(a, b);
        if (a == b || b == c || a == c) continue;
        plc.add_triangle(a, b, c, 0);
      }
      strip.clear();
    };
    for (double v : idx) {
      if (v == -1) {
        flush();
        continue;
      }
      if (!(v >= 0) || v >= static_cast<double>(nv))
        throw ReadError(path, ln,
                        "tristrips " + std::to_string(s + 1) + ": vertex index " +
                            std::to_string(static_cast<long long>(v)) + " is out of range (" +
                            std::to_string(nv) + " vertices; -1 restarts a strip)");
      strip.push_back(static_cast<std::uint32_t>(v));
    }
    flush();
  };
  // The surface elements found, for the message when there are none.
  auto require_faces = [&] {
    if (plc.num_facets() > 0) return;
    bool has_face = false, has_strips = false;
    for (const Element& e : elements) {
      has_face = has_face || e.name == "face";
      has_strips = has_strips || e.name == "tristrips";
    }
    std::string what = has_face || has_strips
                           ? std::string("its `") + (has_face ? "face" : "tristrips") +
                                 "` element holds no triangle"
                           : "the header declares neither a `face` nor a `tristrips` element";
    throw ReadError(path, 0,
                    "no surface to mesh: " + what + " (" + std::to_string(nv) +
                        " vertices only; a point set is meshed with `delmesh delaunay`)");
  };
  std::vector<double> idx;

  if (body == Body::Ascii) {
    plc_detail::TokenLines in(path, data, false, cursor.offset(), cursor.line() + 1);
    for (const Element& e : elements) {
      const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
      const bool is_strips = e.name == "tristrips";
      Roles r = roles_of(e, path);
      for (std::uint64_t i = 0; i < e.count; ++i) {
        in.require_next(e.name + " " + std::to_string(i + 1) + " of " + std::to_string(e.count));
        std::size_t t = 0;
        double xyz[3] = {0, 0, 0};
        for (std::size_t k = 0; k < e.props.size(); ++k) {
          const Property& p = e.props[k];
          if (t >= in.size()) in.fail("expected a value for property " + p.name + " of " + e.name);
          if (p.list) {
            std::uint64_t n = in.count(t++, "a list count");
            // n - as written - may be anything up to 2^64 - 1: compare without overflow.
            if (n > in.size() - t)
              in.fail("expected " + std::to_string(n) + " list items for " + p.name);
            if (is_face && static_cast<int>(k) == r.indices) {
              idx.clear();
              for (std::uint64_t j = 0; j < n; ++j)
                idx.push_back(static_cast<double>(in.count(t + j, "a vertex index")));
              add_face(idx, i, in.line());
            }
            if (is_strips && static_cast<int>(k) == r.indices) {
              idx.clear();
              for (std::uint64_t j = 0; j < n; ++j) {
                const long long v = in.integer(t + j, "a vertex index or -1");
                idx.push_back(static_cast<double>(v));
              }
              add_strip(idx, i, in.line());
            }
            t += n;
            continue;
          }
          if (is_vertex && (static_cast<int>(k) == r.x || static_cast<int>(k) == r.y ||
                            static_cast<int>(k) == r.z)) {
            xyz[static_cast<int>(k) == r.x   ? 0
                : static_cast<int>(k) == r.y ? 1
                                             : 2] = in.coordinate(t);
          }
          ++t;
        }
        if (is_vertex) plc.add_point(xyz[0], xyz[1], xyz[2]);
      }
    }
    require_faces();
    return plc;
  }

  const bool big = body == Body::Big;
  std::size_t pos = cursor.offset();
  auto need = [&](std::size_t bytes, const Element& e, std::uint64_t i) {
    if (pos + bytes > data.size())
      throw ReadError(path, 0,
                      "unexpected end of binary data in " + e.name + " " + std::to_string(i + 1) +
                          " of " + std::to_string(e.count));
  };
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    const bool is_strips = e.name == "tristrips";
    Roles r = roles_of(e, path);
    for (std::uint64_t i = 0; i < e.count; ++i) {
      double xyz[3] = {0, 0, 0};
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        if (p.list) {
          need(size_of(p.count_type), e, i);
          double n = load(data.data() + pos, p.count_type, big);
          pos += size_of(p.count_type);
          if (n < 0)
            throw ReadError(path, 0,
                            "negative list count in " + e.name + " " + std::to_string(i + 1));
          const auto count = static_cast<std::size_t>(n);
          need(count * size_of(p.type), e, i);
          if (is_face && static_cast<int>(k) == r.indices) {
            idx.clear();
            for (std::size_t j = 0; j < count; ++j)
              idx.push_back(load(data.data() + pos + j * size_of(p.type), p.type, big));
            add_face(idx, i, 0);
          }
          if (is_strips && static_cast<int>(k) == r.indices) {
            idx.clear();
            for (std::size_t j = 0; j < count; ++j)
              idx.push_back(load(data.data() + pos + j * size_of(p.type), p.type, big));
            add_strip(idx, i, 0);
          }
          pos += count * size_of(p.type);
          continue;
        }
        need(size_of(p.type), e, i);
        const int ki = static_cast<int>(k);
        if (is_vertex && (ki == r.x || ki == r.y || ki == r.z)) {
          double v = load(data.data() + pos, p.type, big);
          try {
            plc_detail::check_coordinate_value(v, path, 0);
          } catch (const ReadError& err) {
            throw ReadError(path, 0, "vertex " + std::to_string(i + 1) + ": " + err.detail());
          }
          xyz[ki == r.x ? 0 : ki == r.y ? 1 : 2] = v;
        }
        pos += size_of(p.type);
      }
      if (is_vertex) plc.add_point(xyz[0], xyz[1], xyz[2]);
    }
  }
  require_faces();
  return plc;
}

}  // namespace delmesh::io
