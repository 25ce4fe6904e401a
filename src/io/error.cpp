#include "delmesh/io/error.hpp"

#include <utility>

namespace delmesh::io {

namespace {
std::string located(const std::string& file, std::size_t line, const std::string& what) {
  std::string s = file;
  if (line > 0) {
    s.push_back(':');
    s.append(std::to_string(line));
  }
  s.append(": ");
  s.append(what);
  return s;
}
}  // namespace

ReadError::ReadError(std::string file, std::size_t line, const std::string& what)
    : Error(ErrorKind::Read, located(file, line, what)),
      file_(std::move(file)),
      line_(line),
      detail_(what) {}

WriteError::WriteError(std::string file, const std::string& what)
    : Error(ErrorKind::Write, located(file, 0, what)), file_(std::move(file)) {}

}  // namespace delmesh::io
