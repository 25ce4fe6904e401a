#pragma once
/// \file
/// What the commands print: wall-clock phases, peak memory, aligned text lines and JSON.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace delmesh::cli {

/// A command failure: the message (without the `delmesh: error: ` prefix) and the exit code.
struct Failure {
  int exit_code;
  std::string message;
};

/// Exit codes of the delmesh program (docs/cli.md). Usage errors keep CLI11's codes (>= 100).
enum ExitCode : int {
  kExitOk = 0,
  kExitReadError = 1,    ///< input missing, unreadable or malformed
  kExitBadInput = 2,     ///< input read but unusable: < 4 points, all coplanar, non-finite
  kExitWriteError = 3,   ///< an output file could not be written
  kExitCheckFailed = 4,  ///< --check found an invalid mesh
  kExitInternal = 5,     ///< anything else (out of memory, a bug)
};

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

/// Peak resident set size of this process so far (getrusage ru_maxrss), in bytes.
std::uint64_t peak_rss_bytes();

/// A flat JSON object built key by key; values are numbers, strings, booleans or raw JSON.
class JsonObject {
 public:
  JsonObject& add(std::string_view key, std::uint64_t value);
  JsonObject& add(std::string_view key, double value);
  JsonObject& add(std::string_view key, std::string_view value);
  JsonObject& add(std::string_view key, const char* value) {
    return add(key, std::string_view(value));
  }
  JsonObject& add_bool(std::string_view key, bool value);
  JsonObject& add_raw(std::string_view key, std::string_view json);
  std::string str() const { return "{" + body_ + "}"; }

 private:
  void key(std::string_view k);
  std::string body_;
};

/// `s` as a JSON string literal.
std::string json_string(std::string_view s);
/// A JSON array of strings.
std::string json_array(const std::vector<std::string>& items);

/// Two-column text lines, the labels padded to a common width.
class TextTable {
 public:
  void row(std::string label, std::string value) {
    rows_.emplace_back(std::move(label), std::move(value));
  }
  std::string str() const;

 private:
  std::vector<std::pair<std::string, std::string>> rows_;
};

std::string format_seconds(double s);
std::string format_bytes(std::uint64_t bytes);

}  // namespace delmesh::cli
