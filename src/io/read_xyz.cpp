/// Plain point lists (.xyz, .txt, .csv, .pts) and qhull's input format (qhull.org, "Qhull
/// input format": dimension, point count, then coordinates).

#include <string>
#include <vector>

#include "delmesh/io/error.hpp"
#include "delmesh/io/points.hpp"
#include "io/text.hpp"

namespace delmesh::io {

namespace {

bool all_non_numeric(const std::vector<std::string_view>& tokens) {
  for (std::string_view t : tokens) {
    double v = 0;
    if (detail::parse_double(t, v)) return false;
  }
  return true;
}

/// qhull's first line is the dimension alone, or followed by a comment (rbox writes
/// "3 rbox 1000 D3"), or followed by the count ("3 1000"). A plain point line has three numbers.
bool looks_like_qhull(const std::vector<std::string_view>& tokens) {
  std::uint64_t dim = 0, count = 0;
  if (tokens.empty() || !detail::parse_uint(tokens[0], dim)) return false;
  if (tokens.size() == 1) return true;
  double v = 0;
  if (!detail::parse_double(tokens[1], v)) return true;  // dimension and a comment
  return tokens.size() == 2 && detail::parse_uint(tokens[1], count);
}

std::vector<double> read_qhull(const std::string& path, detail::LineCursor& cursor,
                               std::vector<std::string_view>& tokens) {
  std::uint64_t dim = 0, count = 0;
  detail::parse_uint(tokens[0], dim);
  if (dim != 3) {
    throw ReadError(path, cursor.line(),
                    "qhull format: expected dimension 3, got " + std::to_string(dim));
  }
  bool have_count = tokens.size() == 2 && detail::parse_uint(tokens[1], count);
  std::string_view line;
  if (!have_count) {
    if (!cursor.next_data(line)) {
      throw ReadError(path, cursor.line(),
                      "qhull format: expected the point count, got end of file");
    }
    detail::split(line, tokens, true);
    if (tokens.size() != 1 || !detail::parse_uint(tokens[0], count)) {
      throw ReadError(path, cursor.line(),
                      "qhull format: expected the point count (one integer) after the dimension, "
                      "got " +
                          detail::quote(line));
    }
  }
  // A point takes at least 6 bytes ("0 0 0\n"); a larger count cannot be right, and 3 * count
  // must not wrap.
  if (count > cursor.text_size()) {
    throw ReadError(path, cursor.line(),
                    "qhull format: " + std::to_string(count) +
                        " points announced, more than the file can hold");
  }
  std::vector<double> xyz;
  xyz.reserve(3 * detail::reserve_count(count, cursor.text_size(), 6));
  // qhull reads coordinates as a stream of numbers, with any line breaks.
  std::uint64_t expected = 3 * count;
  while (xyz.size() < expected && cursor.next_data(line)) {
    detail::split(line, tokens, true);
    for (std::string_view t : tokens) {
      if (xyz.size() == expected) {
        throw ReadError(path, cursor.line(),
                        "qhull format: more coordinates than the " + std::to_string(count) +
                            " points announced");
      }
      xyz.push_back(detail::parse_coordinate(t, path, cursor.line()));
    }
  }
  if (xyz.size() < expected) {
    throw ReadError(path, cursor.line(),
                    "qhull format: expected " + std::to_string(count) +
                        " points, file ends after " + std::to_string(xyz.size() / 3) +
                        (xyz.size() % 3 ? " and a partial point" : ""));
  }
  if (cursor.next_data(line)) {
    throw ReadError(
        path, cursor.line(),
        "qhull format: more coordinates than the " + std::to_string(count) + " points announced");
  }
  return xyz;
}

}  // namespace

std::vector<double> read_xyz_points(const std::string& path) {
  const std::string text = detail::load_file(path);
  detail::LineCursor cursor(text);
  std::vector<std::string_view> tokens;
  std::string_view line;
  std::vector<double> xyz;
  bool first = true;
  while (cursor.next_data(line)) {
    detail::split(line, tokens, true);
    if (first) {
      first = false;
      if (all_non_numeric(tokens)) continue;  // a CSV header such as "x,y,z"
      if (looks_like_qhull(tokens)) return read_qhull(path, cursor, tokens);
      xyz.reserve(text.size() / 16);
    }
    if (tokens.size() != 3) {
      throw ReadError(path, cursor.line(),
                      "expected 3 numbers (x y z), got " + std::to_string(tokens.size()));
    }
    for (std::string_view t : tokens)
      xyz.push_back(detail::parse_coordinate(t, path, cursor.line()));
  }
  return xyz;
}

}  // namespace delmesh::io
