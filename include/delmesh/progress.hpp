#pragma once
/// \file
/// The one progress/cancel callback type of the library: every long operation (generate()
/// and its stages) reports through a ProgressCallback, and stops when it returns false.

#include <cstddef>
#include <functional>

namespace delmesh {

/// What a stage reports. `stage` is one of "check", "surface", "classify", "fill", "refine",
/// "improve", "quality", "verify" for generate(); the numbers are stage-specific:
///
/// | stage   | done                 | total             | left                   | value       |
/// |---------|----------------------|-------------------|------------------------|-------------|
/// | surface | Steiner points       | 0                 | Delaunay round         | 0           |
/// | fill    | tets (at its end)    | 0                 | 0                      | 0           |
/// | refine  | points inserted      | 0                 | bad tets queued        | 0           |
/// | improve | passes done          | pass limit        | tets below the target  | worst angle |
/// | other   | 0                    | 0                 | 0                      | 0           |
///
/// A report with all numbers 0 marks the start of a stage. How often: surface on every local
/// pass, Delaunay round and 4096 facet triangulations; refine every 1000 insertions and at
/// its end; improve once per pass; fill only at its start and end.
struct Progress {
  const char* stage = "";
  std::size_t done = 0;
  std::size_t total = 0;  ///< 0 when unknown
  std::size_t left = 0;
  double value = 0;
  double seconds = 0;  ///< since the operation started
};

/// Called at the start of every stage and now and then inside long ones (at least every few
/// thousand elementary steps). Return false to cancel: the operation then throws
/// CancelledError (delmesh/error.hpp) and leaves its inputs unchanged.
using ProgressCallback = std::function<bool(const Progress&)>;

}  // namespace delmesh
