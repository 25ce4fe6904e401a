/// TetGen .node reader (format: TetGen 1.5 user manual, §5.2.1).

#include <string>
#include <vector>

#include "delmesh/io/error.hpp"
#include "delmesh/io/points.hpp"
#include "io/node_file.hpp"
#include "io/text.hpp"

namespace delmesh::io {

namespace {

std::string plural(std::uint64_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

/// "index x y z", "index x y z, 1 attribute", ... for the expected-fields messages.
std::string node_fields(std::uint64_t attributes, std::uint64_t markers) {
  std::string s = "index x y z";
  if (attributes > 0) s += ", " + plural(attributes, "attribute");
  if (markers > 0) s += ", boundary marker";
  return s;
}

}  // namespace

namespace detail {

std::vector<double> read_node_file(const std::string& path, std::uint64_t& first_index) {
  const std::string text = detail::load_file(path);
  detail::LineCursor cursor(text);
  std::vector<std::string_view> tokens;
  std::string_view line;

  if (!cursor.next_data(line)) {
    throw ReadError(path, cursor.line(),
                    "expected a header 'count 3 #attributes #markers', got an empty file");
  }
  detail::split(line, tokens);
  std::uint64_t header[4] = {0, 3, 0, 0};
  static const char* const kHeaderName[4] = {"point count", "dimension", "attribute count",
                                             "boundary marker flag"};
  if (tokens.size() > 4) {
    throw ReadError(
        path, cursor.line(),
        "expected a header of at most 4 numbers (count dim #attributes #markers), got " +
            std::to_string(tokens.size()));
  }
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    if (!detail::parse_uint(tokens[i], header[i])) {
      throw ReadError(path, cursor.line(),
                      std::string("expected the ") + kHeaderName[i] +
                          " as a non-negative integer, got " + detail::quote(tokens[i]));
    }
  }
  const std::uint64_t count = header[0], attributes = header[2];
  if (header[1] != 3) {
    throw ReadError(path, cursor.line(), "expected dimension 3, got " + std::to_string(header[1]));
  }
  if (header[3] > 1) {
    throw ReadError(path, cursor.line(),
                    "expected boundary marker flag 0 or 1, got " + std::to_string(header[3]));
  }
  if (count == 0) {
    throw ReadError(path, cursor.line(),
                    "point count is 0 (points listed in a .poly file are not supported here)");
  }
  const std::uint64_t markers = header[3];
  const std::size_t fields = 4 + attributes + markers;
  // A count cannot exceed the file size: guards the reservation against a corrupt header.
  if (count > text.size()) {
    throw ReadError(path, cursor.line(),
                    "point count " + std::to_string(count) + " exceeds what the file can hold");
  }

  std::vector<double> xyz;
  xyz.reserve(3 * detail::reserve_count(count, text.size(), 8));
  std::uint64_t& first = first_index;
  first = 0;
  for (std::uint64_t i = 0; i < count; ++i) {
    if (!cursor.next_data(line)) {
      throw ReadError(
          path, cursor.line(),
          "expected " + plural(count, "point") + ", file ends after " + std::to_string(i));
    }
    detail::split(line, tokens);
    if (tokens.size() != fields) {
      throw ReadError(path, cursor.line(),
                      "expected " + std::to_string(fields) + " numbers (" +
                          node_fields(attributes, markers) + "), got " +
                          std::to_string(tokens.size()));
    }
    std::uint64_t index = 0;
    if (!detail::parse_uint(tokens[0], index)) {
      throw ReadError(path, cursor.line(),
                      "expected a point index, got " + detail::quote(tokens[0]));
    }
    if (i == 0) {
      if (index > 1) {
        throw ReadError(
            path, cursor.line(),
            "expected the first point index to be 0 or 1, got " + std::to_string(index));
      }
      first = index;
    } else if (index != first + i) {
      throw ReadError(
          path, cursor.line(),
          "expected point index " + std::to_string(first + i) + ", got " + std::to_string(index));
    }
    for (int k = 1; k <= 3; ++k) {
      xyz.push_back(detail::parse_coordinate(tokens[k], path, cursor.line()));
    }
    for (std::size_t k = 4; k < fields; ++k) {
      double ignored = 0;
      if (!detail::parse_double(tokens[k], ignored)) {
        throw ReadError(path, cursor.line(),
                        std::string(k < 4 + attributes ? "expected an attribute"
                                                       : "expected a boundary marker") +
                            ", got " + detail::quote(tokens[k]));
      }
    }
  }
  return xyz;
}

}  // namespace detail

std::vector<double> read_node_points(const std::string& path) {
  std::uint64_t first_index = 0;
  return detail::read_node_file(path, first_index);
}

}  // namespace delmesh::io
