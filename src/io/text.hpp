#pragma once
/// \file
/// Helpers shared by the text readers: whole-file loading, a line cursor that counts lines, a
/// tokenizer, exact number parsing (std::from_chars: correctly rounded, locale independent) and
/// the coordinate range check.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace delmesh::io::detail {

/// The bytes of `path`. Throws ReadError naming the file when it cannot be opened or read.
std::string load_file(const std::string& path);

/// Walks a buffer line by line (LF or CRLF), numbering lines from 1.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text, std::size_t offset = 0, std::size_t first_line = 1)
      : text_(text), pos_(offset), next_number_(first_line) {}

  /// The next line, without its terminator; false at the end of the buffer.
  bool next(std::string_view& line);
  /// The next line that still has a token once `#` comments are removed (when `comments`).
  bool next_data(std::string_view& line, bool comments = true);
  /// Number of the line last returned by next() (0 before the first).
  std::size_t line() const { return next_number_ - 1; }
  /// Size of the whole buffer.
  std::size_t text_size() const { return text_.size(); }
  /// Byte offset of the first unread byte.
  std::size_t offset() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_;
  std::size_t next_number_;
};

/// `line` up to its first `#`.
std::string_view strip_comment(std::string_view line);

/// Split on blanks (space, tab, CR, FF, VT) and, when `commas`, also on commas and semicolons.
void split(std::string_view line, std::vector<std::string_view>& tokens, bool commas = false);

/// Parse the whole token as a double (leading '+' allowed; "inf"/"nan" parse as such, and a
/// magnitude beyond double's range gives NaN, so the caller can report them as non-finite).
/// False when the token is not a number.
bool parse_double(std::string_view token, double& value);
/// Parse the whole token as a non-negative integer.
bool parse_uint(std::string_view token, std::uint64_t& value);

/// The token as a coordinate. Throws ReadError(file, line, ...) when it is not a number, not
/// finite, or outside the predicates' safe range (geom::coordinate_in_range); the message shows
/// the token as written and the allowed range.
double parse_coordinate(std::string_view token, const std::string& file, std::size_t line);

/// The same checks for a binary value; `where` prefixes the message (e.g. "vertex 12: ").
void check_coordinate(double value, const std::string& file, std::size_t line,
                      const std::string& where);

/// How many of `count` announced items to reserve room for: no more than a file of `file_bytes`
/// can hold at `min_bytes` per item, so a corrupt count cannot trigger a huge allocation.
inline std::size_t reserve_count(std::uint64_t count, std::size_t file_bytes,
                                 std::size_t min_bytes) {
  const std::uint64_t cap = file_bytes / min_bytes + 1;
  return static_cast<std::size_t>(count < cap ? count : cap);
}

/// `token` quoted for a message, shortened when long.
std::string quote(std::string_view token);

/// Lower-case extension of `path` including the dot ("" when there is none).
std::string extension_of(const std::string& path);

}  // namespace delmesh::io::detail
