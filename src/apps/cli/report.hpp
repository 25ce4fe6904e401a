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

#include "delmesh/pipeline/generate.hpp"
#include "pipeline/json.hpp"

namespace delmesh::cli {

/// A command failure: the message (without the `delmesh: error: ` prefix) and the exit code.
struct Failure {
  int exit_code;
  std::string message;
};

/// Exit codes of the delmesh program (docs/cli.md). Usage errors keep CLI11's codes (>= 100).
enum ExitCode : int {
  kExitOk = 0,
  kExitReadError = 1,      ///< input missing, unreadable or malformed
  kExitBadInput = 2,       ///< input read but unusable: < 4 points, all coplanar, non-finite
  kExitWriteError = 3,     ///< an output file could not be written
  kExitCheckFailed = 4,    ///< --check found an invalid mesh
  kExitInternal = 5,       ///< anything else (out of memory, a bug)
  kExitInterrupted = 130,  ///< SIGINT (Ctrl-C): stopped, nothing written (128 + SIGINT)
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

/// Peak resident set size of this process so far, bytes.
inline std::uint64_t peak_rss_bytes() {
  return peak_memory_bytes();
}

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
