#pragma once
/// \file
/// The one exception base of the library. Every error delmesh throws derives from
/// delmesh::Error, so a caller catches one type and branches on kind() where it needs to:
///
///     try {
///       delmesh::Mesh m = delmesh::generate(plc, options);
///     } catch (const delmesh::Error& e) {
///       std::cerr << e.what() << '\n';          // one line (or a few) for a person
///       if (const delmesh::PlcCheckReport* r = e.input_report()) ...  // facet indices
///     }
///
/// The message follows the compiler convention where a file is involved
/// (`file:line: what was expected, what was found`). The library never prints or exits.

#include <stdexcept>
#include <string>

namespace delmesh {

struct PlcCheckReport;  // delmesh/surface/plc_check.hpp

enum class ErrorKind {
  Read,             ///< a file could not be opened or does not follow its format
  Write,            ///< a file could not be written (the destination is left as it was)
  InvalidInput,     ///< the input is unusable: defective surface, non-finite coordinates, ...
  InvalidArgument,  ///< an option or argument out of its documented range
  Degenerate,       ///< the input is degenerate for the operation (all points coplanar, ...)
  Surface,          ///< the conforming surface could not be built (surfaces closer than rounding)
  Empty,            ///< nothing to mesh: every cell of space is outside or a hole
  Cancelled,        ///< the progress callback asked to stop
  Internal,         ///< a failure that valid input should not cause (a bug)
};

/// "read", "write", "invalid input", ...
inline const char* to_string(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::Read:
      return "read";
    case ErrorKind::Write:
      return "write";
    case ErrorKind::InvalidInput:
      return "invalid input";
    case ErrorKind::InvalidArgument:
      return "invalid argument";
    case ErrorKind::Degenerate:
      return "degenerate input";
    case ErrorKind::Surface:
      return "surface";
    case ErrorKind::Empty:
      return "empty";
    case ErrorKind::Cancelled:
      return "cancelled";
    case ErrorKind::Internal:
      return "internal";
  }
  return "internal";
}

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }
  /// The input check's report (problems with facet and vertex indices) when the error comes
  /// from a defective input; nullptr otherwise.
  virtual const PlcCheckReport* input_report() const noexcept { return nullptr; }

 private:
  ErrorKind kind_;
};

/// Thrown (by the library, out of the stage that was running) when a progress callback
/// returns false. Nothing is written and the partial result is discarded.
class CancelledError : public Error {
 public:
  CancelledError() : Error(ErrorKind::Cancelled, "cancelled") {}
};

}  // namespace delmesh
