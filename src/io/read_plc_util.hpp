#pragma once
/// \file
/// Helpers shared by the boundary-description readers (read_poly.cpp, read_off.cpp, ...): a
/// token cursor over the data lines of a text file and checked number parsing.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "delmesh/geom/predicates.hpp"
#include "delmesh/io/error.hpp"
#include "io/text.hpp"

namespace delmesh::io::plc_detail {

/// Throws unless `value` is finite and within the predicates' safe range.
inline void check_coordinate_value(double value, const std::string& file, std::size_t line) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  if (!std::isfinite(value))
    throw ReadError(file, line, std::string("coordinate ") + text + " is not a finite number");
  if (!geom::coordinate_in_range(value)) {
    char range[120];
    std::snprintf(range, sizeof range, "0 or %.3g <= |x| <= %.3g", geom::kMinNonzeroCoordinate,
                  geom::kMaxCoordinate);
    throw ReadError(
        file, line,
        std::string("coordinate ") + text + " is outside the supported range (" + range + ")");
  }
}

/// The data lines of a text file, split into tokens; `#` comments removed when asked.
class TokenLines {
 public:
  TokenLines(std::string file, std::string_view text, bool comments = true, std::size_t offset = 0,
             std::size_t first_line = 1)
      : file_(std::move(file)),
        cursor_(text, offset, first_line),
        comments_(comments),
        bytes_(text.size()) {}

  /// `n` capped by what the file can hold (an entry takes at least 2 bytes), for reserve():
  /// a corrupt count must not allocate before the data runs out.
  std::size_t reserve_hint(std::uint64_t n) const {
    return static_cast<std::size_t>(std::min<std::uint64_t>(n, bytes_ / 2 + 1));
  }

  /// Advances to the next line with a token; false at the end of the file.
  bool next() {
    std::string_view line;
    if (!cursor_.next_data(line, comments_)) {
      tokens_.clear();
      at_end_ = true;
      return false;
    }
    detail::split(line, tokens_);
    return true;
  }
  /// Advances, throwing "unexpected end of file, expected <what>" at the end.
  void require_next(const std::string& what) {
    if (!next()) throw ReadError(file_, cursor_.line(), "unexpected end of file, expected " + what);
  }
  const std::vector<std::string_view>& tokens() const { return tokens_; }
  std::size_t size() const { return tokens_.size(); }
  std::string_view operator[](std::size_t i) const { return tokens_[i]; }
  std::size_t line() const { return cursor_.line(); }
  const std::string& file() const { return file_; }
  bool at_end() const { return at_end_; }

  [[noreturn]] void fail(const std::string& what) const { throw ReadError(file_, line(), what); }

  /// Requires at least `n` tokens on the current line.
  void require_tokens(std::size_t n, const std::string& what) const {
    if (tokens_.size() < n)
      fail("expected " + what + ", got " + std::to_string(tokens_.size()) + " value" +
           (tokens_.size() == 1 ? "" : "s"));
  }
  double coordinate(std::size_t i) const {
    double v = 0;
    if (!detail::parse_double(tokens_[i], v))
      fail("expected a coordinate, got " + detail::quote(tokens_[i]));
    check_coordinate_value(v, file_, line());
    return v;
  }
  double real(std::size_t i, const std::string& what) const {
    double v = 0;
    if (!detail::parse_double(tokens_[i], v))
      fail("expected " + what + ", got " + detail::quote(tokens_[i]));
    return v;
  }
  std::uint64_t count(std::size_t i, const std::string& what) const {
    std::uint64_t v = 0;
    if (!detail::parse_uint(tokens_[i], v))
      fail("expected " + what + " (a non-negative integer), got " + detail::quote(tokens_[i]));
    return v;
  }
  long long integer(std::size_t i, const std::string& what) const {
    std::string_view t = tokens_[i];
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    long long v = 0;
    auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || ptr != t.data() + t.size())
      fail("expected " + what + " (an integer), got " + detail::quote(tokens_[i]));
    return v;
  }
  /// An int marker; also accepts integral decimals such as "3.0".
  int marker(std::size_t i, const std::string& what) const {
    double v = real(i, what);
    if (v != std::floor(v) || std::fabs(v) > 2147483647.0)
      fail("expected " + what + " (an integer), got " + detail::quote(tokens_[i]));
    return static_cast<int>(v);
  }

 private:
  std::string file_;
  detail::LineCursor cursor_;
  bool comments_;
  std::vector<std::string_view> tokens_;
  bool at_end_ = false;
  std::size_t bytes_ = 0;
};

/// Unsigned integers of 2, 4 and 8 bytes stored little endian (big when `big`).
inline std::uint64_t load_uint(const char* p, std::size_t size, bool big) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < size; ++i) {
    const auto byte =
        static_cast<std::uint64_t>(static_cast<unsigned char>(p[big ? i : size - 1 - i]));
    v = (v << 8) | byte;
  }
  return v;
}
inline std::uint32_t load_u32(const char* p, bool big) {
  return static_cast<std::uint32_t>(load_uint(p, 4, big));
}

/// Converts a file index to 0-based; throws when it is out of [base, base + n).
inline std::uint32_t vertex_index(const TokenLines& in, std::size_t i, std::uint64_t base,
                                  std::size_t n) {
  std::uint64_t v = in.count(i, "a vertex index");
  if (v < base || v - base >= n)
    in.fail("vertex index " + std::to_string(v) + " is out of range (" + std::to_string(n) +
            " vertices, first index " + std::to_string(base) + ")");
  return static_cast<std::uint32_t>(v - base);
}

}  // namespace delmesh::io::plc_detail
