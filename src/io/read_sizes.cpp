// TetGen .mtr size files (read_sizes.hpp).

#include "delmesh/io/read_sizes.hpp"

#include <cmath>
#include <string_view>

#include "delmesh/io/error.hpp"
#include "io/text.hpp"

namespace delmesh::io {

std::vector<double> read_sizes(const std::string& path) {
  const std::string text = detail::load_file(path);
  detail::LineCursor cursor(text);
  std::string_view line;
  std::vector<std::string_view> tokens;
  if (!cursor.next_data(line))
    throw ReadError(path, 0, "expected '<count> [1]', found an empty file");
  detail::split(detail::strip_comment(line), tokens);
  std::uint64_t count = 0, columns = 1;
  if (tokens.empty() || tokens.size() > 2 || !detail::parse_uint(tokens[0], count) ||
      (tokens.size() == 2 && !detail::parse_uint(tokens[1], columns)))
    throw ReadError(path, cursor.line(), "expected '<count> [1]'");
  if (columns != 1)
    throw ReadError(path, cursor.line(),
                    "expected one size per point, found " + std::to_string(columns) + " columns");
  std::vector<double> sizes;
  sizes.reserve(detail::reserve_count(count, text.size(), 2));
  while (sizes.size() < count) {
    if (!cursor.next_data(line))
      throw ReadError(
          path, cursor.line(),
          "expected " + std::to_string(count) + " sizes, found " + std::to_string(sizes.size()));
    detail::split(detail::strip_comment(line), tokens);
    double v = 0;
    if (tokens.size() != 1 || !detail::parse_double(tokens[0], v) || !std::isfinite(v))
      throw ReadError(path, cursor.line(),
                      "expected one finite size, found " +
                          (tokens.empty() ? std::string("nothing") : detail::quote(tokens[0])));
    sizes.push_back(v);
  }
  if (cursor.next_data(line))
    throw ReadError(path, cursor.line(),
                    "expected " + std::to_string(count) + " sizes, found more lines");
  return sizes;
}

}  // namespace delmesh::io
