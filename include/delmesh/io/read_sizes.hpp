#pragma once
/// \file
/// Target edge lengths per input point, for refinement's sizing (`delmesh mesh --size FILE`).
///
/// The format is TetGen's `.mtr`: a first line `<count> [<columns>]` (columns, when given, must
/// be 1), then one size per line, in the order of the input points; `#` starts a comment. A size
/// must be a finite number; zero or negative means "no target at this point". The count must
/// match the number of input points (checked by the caller, which knows it).

#include <string>
#include <vector>

namespace delmesh::io {

/// The sizes in `path`. Throws ReadError (file, line, what was expected) on a malformed file.
std::vector<double> read_sizes(const std::string& path);

}  // namespace delmesh::io
