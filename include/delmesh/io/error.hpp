#pragma once
/// \file
/// Exceptions raised by the readers and writers of delmesh::io.
///
/// Messages follow the compiler convention `file:line: what was expected, what was found`, so a
/// command-line front end can print them as they are (`delmesh: error: <message>`).

#include <cstddef>
#include <stdexcept>
#include <string>

#include "delmesh/error.hpp"

namespace delmesh::io {

/// A file could not be opened, or its content does not follow the format.
class ReadError : public Error {
 public:
  /// `line` is 1-based; 0 when the problem has no line (binary data, missing file).
  ReadError(std::string file, std::size_t line, const std::string& what);

  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  /// The message without the `file:line: ` prefix.
  const std::string& detail() const { return detail_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string detail_;
};

/// A file could not be written (directory missing, disk full, ...). The destination is left as
/// it was: writers write to a temporary name and rename it only once everything is on disk.
class WriteError : public Error {
 public:
  WriteError(std::string file, const std::string& what);
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace delmesh::io
