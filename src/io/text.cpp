#include "io/text.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include "delmesh/geom/predicates.hpp"
#include "delmesh/io/error.hpp"

namespace delmesh::io::detail {

std::string load_file(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw ReadError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  std::string data;
  struct stat st {};
  if (::fstat(::fileno(f.get()), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw ReadError(path, 0, "cannot read: Is a directory");
    // Regular files: one allocation of the right size.
    if (S_ISREG(st.st_mode) && st.st_size > 0) data.reserve(static_cast<std::size_t>(st.st_size));
  }
  char chunk[1 << 16];
  for (;;) {
    std::size_t n = std::fread(chunk, 1, sizeof chunk, f.get());
    data.append(chunk, n);
    if (n < sizeof chunk) break;
  }
  if (std::ferror(f.get())) {
    throw ReadError(path, 0, std::string("cannot read: ") + std::strerror(errno));
  }
  return data;
}

bool LineCursor::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  std::size_t end = text_.find('\n', pos_);
  std::size_t stop = end == std::string_view::npos ? text_.size() : end;
  line = text_.substr(pos_, stop - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = end == std::string_view::npos ? text_.size() : end + 1;
  ++next_number_;
  return true;
}

namespace {
bool is_blank(char c) {
  return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}
}  // namespace

bool LineCursor::next_data(std::string_view& line, bool comments) {
  while (next(line)) {
    if (comments) line = strip_comment(line);
    for (char c : line) {
      if (!is_blank(c)) return true;
    }
  }
  return false;
}

std::string_view strip_comment(std::string_view line) {
  std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

void split(std::string_view line, std::vector<std::string_view>& tokens, bool commas) {
  tokens.clear();
  auto is_sep = [commas](char c) { return is_blank(c) || (commas && (c == ',' || c == ';')); };
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    while (i < n && is_sep(line[i])) ++i;
    if (i == n) break;
    std::size_t start = i;
    while (i < n && !is_sep(line[i])) ++i;
    tokens.push_back(line.substr(start, i - start));
  }
}

bool parse_double(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ptr != end) return false;
  // A number too large or too small for a double is still a number: the range check reports it.
  if (ec == std::errc::result_out_of_range) {
    value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  return ec == std::errc();
}

bool parse_uint(std::string_view token, std::uint64_t& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc() && ptr == end;
}

double parse_coordinate(std::string_view token, const std::string& file, std::size_t line) {
  double value = 0;
  if (!parse_double(token, value)) {
    throw ReadError(file, line, "expected a coordinate, got " + quote(token));
  }
  bool spelled_non_finite = token.find_first_of("nNiI") != std::string_view::npos;
  if (!std::isfinite(value) && spelled_non_finite) {
    throw ReadError(file, line, "coordinate " + std::string(token) + " is not a finite number");
  }
  if (!std::isfinite(value) || !geom::coordinate_in_range(value)) {
    char range[120];
    std::snprintf(range, sizeof range, "0 or %.3g <= |x| <= %.3g", geom::kMinNonzeroCoordinate,
                  geom::kMaxCoordinate);
    throw ReadError(
        file, line,
        "coordinate " + std::string(token) + " is outside the supported range (" + range + ")");
  }
  return value;
}

void check_coordinate(double value, const std::string& file, std::size_t line,
                      const std::string& where) {
  if (std::isfinite(value) && geom::coordinate_in_range(value)) return;
  char text[40];  // the message's spelling of the value
  std::snprintf(text, sizeof text, "%.17g", value);
  if (!std::isfinite(value)) {
    throw ReadError(file, line, where + "coordinate " + text + " is not a finite number");
  }
  {
    char range[120];
    std::snprintf(range, sizeof range, "0 or %.3g <= |x| <= %.3g", geom::kMinNonzeroCoordinate,
                  geom::kMaxCoordinate);
    throw ReadError(
        file, line,
        where + "coordinate " + text + " is outside the supported range (" + range + ")");
  }
}

std::string quote(std::string_view token) {
  std::string s(1, '\'');
  if (token.size() > 40) {
    s.append(token.substr(0, 37));
    s.append("...");
  } else {
    s.append(token);
  }
  s.push_back('\'');
  return s;
}

std::string extension_of(const std::string& path) {
  std::size_t slash = path.find_last_of('/');
  std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  for (char& c : ext) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return ext;
}

}  // namespace delmesh::io::detail
