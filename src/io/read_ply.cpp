/// PLY vertex reader (format: Greg Turk, "The PLY Polygon File Format", 1994): ascii,
/// binary_little_endian and binary_big_endian bodies; elements before `vertex` are skipped,
/// lists included; elements after it are not read.

#include <bit>
#include <cstring>
#include <string>
#include <vector>

#include "delmesh/geom/predicates.hpp"
#include "delmesh/io/error.hpp"
#include "delmesh/io/points.hpp"
#include "io/text.hpp"

namespace delmesh::io {

namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool type_from_name(std::string_view name, Type& type) {
  struct Entry {
    const char* name;
    Type type;
  };
  static const Entry kTypes[] = {
      {"char", Type::Int8},      {"int8", Type::Int8},       {"uchar", Type::UInt8},
      {"uint8", Type::UInt8},    {"short", Type::Int16},     {"int16", Type::Int16},
      {"ushort", Type::UInt16},  {"uint16", Type::UInt16},   {"int", Type::Int32},
      {"int32", Type::Int32},    {"uint", Type::UInt32},     {"uint32", Type::UInt32},
      {"float", Type::Float32},  {"float32", Type::Float32}, {"double", Type::Float64},
      {"float64", Type::Float64}};
  for (const Entry& e : kTypes) {
    if (name == e.name) {
      type = e.type;
      return true;
    }
  }
  return false;
}

std::size_t type_size(Type t) {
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
  return 0;
}

struct Property {
  std::string name;
  Type type = Type::Float32;  ///< the item type for lists
  bool is_list = false;
  Type count_type = Type::UInt8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::size_t line = 0;  ///< header line declaring it
  std::vector<Property> properties;
};

enum class Encoding { Ascii, LittleEndian, BigEndian };

/// Which element instance is being read; turned into text only for an error message.
struct Where {
  const std::string& element;
  std::uint64_t index;
  std::string str() const { return element + " " + std::to_string(index); }
};

/// Reads binary scalars with bounds checks and byte-order conversion.
class BinaryReader {
 public:
  BinaryReader(const std::string& path, std::string_view data, std::size_t offset, bool swap)
      : path_(path), data_(data), pos_(offset), swap_(swap) {}

  double scalar(Type t, const Where& where) {
    std::size_t n = type_size(t);
    if (data_.size() - pos_ < n) {
      throw ReadError(path_, 0,
                      "unexpected end of file in " + where.str() + " (byte offset " +
                          std::to_string(pos_) + ")");
    }
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    if (swap_) {
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    }
    switch (t) {
      case Type::Int8:
        return static_cast<double>(static_cast<std::int8_t>(b[0]));
      case Type::UInt8:
        return static_cast<double>(b[0]);
      case Type::Int16:
        return load<std::int16_t>(b);
      case Type::UInt16:
        return load<std::uint16_t>(b);
      case Type::Int32:
        return load<std::int32_t>(b);
      case Type::UInt32:
        return load<std::uint32_t>(b);
      case Type::Float32:
        return load<float>(b);
      case Type::Float64:
        return load<double>(b);
    }
    return 0;
  }

  void skip(std::uint64_t bytes, const std::string& what) {
    if (data_.size() - pos_ < bytes) {
      throw ReadError(
          path_, 0,
          "unexpected end of file in " + what + " (byte offset " + std::to_string(pos_) + ")");
    }
    pos_ += bytes;
  }

 private:
  template <class T>
  static double load(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  }

  const std::string& path_;
  std::string_view data_;
  std::size_t pos_;
  bool swap_;
};

/// A list count must be a non-negative integer.
std::uint64_t list_count(double v, const std::string& path, std::size_t line,
                         const std::string& what) {
  // The range test comes first: converting a double at or above 2^64 is undefined.
  if (!(v >= 0 && v < 18446744073709551616.0) ||
      v != static_cast<double>(static_cast<std::uint64_t>(v))) {
    throw ReadError(path, line, "invalid list length in " + what);
  }
  return static_cast<std::uint64_t>(v);
}

}  // namespace

std::vector<double> read_ply_points(const std::string& path) {
  const std::string text = detail::load_file(path);
  detail::LineCursor cursor(text);
  std::vector<std::string_view> tokens;
  std::string_view line;

  if (!cursor.next(line) || line != "ply") {
    throw ReadError(path, 1, "expected the magic line 'ply'");
  }
  Encoding encoding = Encoding::Ascii;
  bool have_format = false;
  std::vector<Element> elements;
  bool ended = false;
  while (cursor.next(line)) {
    detail::split(line, tokens);
    if (tokens.empty()) continue;
    std::string_view key = tokens[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      ended = true;
      break;
    }
    if (key == "format") {
      if (tokens.size() != 3) {
        throw ReadError(path, cursor.line(), "expected 'format <encoding> 1.0'");
      }
      if (tokens[1] == "ascii") {
        encoding = Encoding::Ascii;
      } else if (tokens[1] == "binary_little_endian") {
        encoding = Encoding::LittleEndian;
      } else if (tokens[1] == "binary_big_endian") {
        encoding = Encoding::BigEndian;
      } else {
        throw ReadError(path, cursor.line(),
                        "expected format ascii, binary_little_endian or binary_big_endian, got " +
                            detail::quote(tokens[1]));
      }
      have_format = true;
    } else if (key == "element") {
      std::uint64_t count = 0;
      if (tokens.size() != 3 || !detail::parse_uint(tokens[2], count)) {
        throw ReadError(path, cursor.line(), "expected 'element <name> <count>'");
      }
      // Every instance takes at least a byte: guards the arithmetic against a corrupt count.
      if (count > text.size()) {
        throw ReadError(
            path, cursor.line(),
            "element count " + std::to_string(count) + " exceeds what the file can hold");
      }
      elements.push_back({std::string(tokens[1]), count, cursor.line(), {}});
    } else if (key == "property") {
      if (elements.empty()) {
        throw ReadError(path, cursor.line(), "property declared before any element");
      }
      Property p;
      bool ok = false;
      if (tokens.size() == 5 && tokens[1] == "list") {
        p.is_list = true;
        ok = type_from_name(tokens[2], p.count_type) && type_from_name(tokens[3], p.type);
        p.name = std::string(tokens[4]);
      } else if (tokens.size() == 3) {
        ok = type_from_name(tokens[1], p.type);
        p.name = std::string(tokens[2]);
      }
      if (!ok) {
        throw ReadError(path, cursor.line(),
                        "expected 'property <type> <name>' or 'property list <count type> <item "
                        "type> <name>' with a PLY type (char uchar short ushort int uint float "
                        "double, or int8 ... float64)");
      }
      elements.back().properties.push_back(std::move(p));
    } else {
      throw ReadError(path, cursor.line(), "unknown header keyword " + detail::quote(key));
    }
  }
  if (!ended) throw ReadError(path, cursor.line(), "expected 'end_header', got end of file");
  if (!have_format) throw ReadError(path, cursor.line(), "no 'format' line in the header");
  const std::size_t header_end_line = cursor.line();

  std::size_t vertex_element = elements.size();
  for (std::size_t i = 0; i < elements.size(); ++i) {
    if (elements[i].name == "vertex") {
      vertex_element = i;
      break;
    }
  }
  if (vertex_element == elements.size()) {
    throw ReadError(path, header_end_line, "no 'vertex' element in the header");
  }
  const Element& vertex = elements[vertex_element];
  int axis_property[3] = {-1, -1, -1};
  static const char* const kAxis[3] = {"x", "y", "z"};
  for (std::size_t p = 0; p < vertex.properties.size(); ++p) {
    for (int k = 0; k < 3; ++k) {
      if (vertex.properties[p].name == kAxis[k]) {
        if (vertex.properties[p].is_list) {
          throw ReadError(path, vertex.line,
                          std::string("vertex property '") + kAxis[k] + "' is a list");
        }
        axis_property[k] = static_cast<int>(p);
      }
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (axis_property[k] < 0) {
      throw ReadError(path, vertex.line,
                      std::string("vertex element has no property '") + kAxis[k] + "'");
    }
  }
  std::vector<double> xyz;
  xyz.reserve(3 * detail::reserve_count(vertex.count, text.size(), 3));
  if (encoding == Encoding::Ascii) {
    // One element instance per line, as every PLY writer does.
    for (std::size_t e = 0; e <= vertex_element; ++e) {
      const Element& el = elements[e];
      const bool is_vertex = e == vertex_element;
      for (std::uint64_t i = 0; i < el.count; ++i) {
        if (!cursor.next_data(line, false)) {
          throw ReadError(path, cursor.line(),
                          "expected " + std::to_string(el.count) + " " + el.name +
                              " lines, file ends after " + std::to_string(i));
        }
        detail::split(line, tokens);
        std::size_t t = 0;
        double value[3] = {0, 0, 0};
        for (std::size_t p = 0; p < el.properties.size(); ++p) {
          const Property& prop = el.properties[p];
          std::size_t items = 1;
          if (prop.is_list) {
            double n = 0;
            if (t >= tokens.size() || !detail::parse_double(tokens[t], n)) {
              throw ReadError(path, cursor.line(),
                              "expected the length of list '" + prop.name + "' of " + el.name +
                                  " " + std::to_string(i));
            }
            ++t;
            items = list_count(n, path, cursor.line(), el.name + " " + std::to_string(i));
          }
          if (tokens.size() - t < items) {
            throw ReadError(path, cursor.line(),
                            "expected more values for " + el.name + " " + std::to_string(i) +
                                " (property '" + prop.name + "'), got " +
                                std::to_string(tokens.size()) + " in all");
          }
          for (int k = 0; k < 3; ++k) {
            if (is_vertex && axis_property[k] == static_cast<int>(p)) {
              value[k] = detail::parse_coordinate(tokens[t], path, cursor.line());
            }
          }
          if (!is_vertex || prop.is_list) {
            for (std::size_t j = 0; j < items; ++j) {
              double v = 0;
              if (!detail::parse_double(tokens[t + j], v)) {
                throw ReadError(path, cursor.line(),
                                "expected a number for property '" + prop.name + "', got " +
                                    detail::quote(tokens[t + j]));
              }
            }
          }
          t += items;
        }
        if (t != tokens.size()) {
          throw ReadError(path, cursor.line(),
                          "expected " + std::to_string(t) + " values for " + el.name + " " +
                              std::to_string(i) + ", got " + std::to_string(tokens.size()));
        }
        if (is_vertex) xyz.insert(xyz.end(), value, value + 3);
      }
    }
    return xyz;
  }

  const bool file_little = encoding == Encoding::LittleEndian;
  const bool host_little = std::endian::native == std::endian::little;
  BinaryReader in(path, text, cursor.offset(), file_little != host_little);
  for (std::size_t e = 0; e <= vertex_element; ++e) {
    const Element& el = elements[e];
    const bool is_vertex = e == vertex_element;
    bool fixed = true;
    std::size_t fixed_size = 0;
    for (const Property& p : el.properties) {
      fixed = fixed && !p.is_list;
      fixed_size += type_size(p.type);
    }
    if (!is_vertex && fixed) {
      in.skip(fixed_size * el.count, "element '" + el.name + "'");
      continue;
    }
    for (std::uint64_t i = 0; i < el.count; ++i) {
      double value[3] = {0, 0, 0};
      for (std::size_t p = 0; p < el.properties.size(); ++p) {
        const Property& prop = el.properties[p];
        const Where where{el.name, i};
        if (prop.is_list) {
          double length = in.scalar(prop.count_type, where);
          std::uint64_t n = list_count(length, path, 0, where.str());
          if (n > text.size()) throw ReadError(path, 0, "invalid list length in " + where.str());
          in.skip(n * type_size(prop.type), where.str());
          continue;
        }
        double v = in.scalar(prop.type, where);
        for (int k = 0; k < 3; ++k) {
          if (is_vertex && axis_property[k] == static_cast<int>(p)) value[k] = v;
        }
      }
      if (is_vertex) {
        for (double v : value) {
          if (!geom::coordinate_in_range(v)) {
            detail::check_coordinate(v, path, 0, "vertex " + std::to_string(i) + ": ");
          }
        }
        xyz.insert(xyz.end(), value, value + 3);
      }
    }
  }
  return xyz;
}

}  // namespace delmesh::io
