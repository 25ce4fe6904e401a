#pragma once
/// \file
/// Stage timing shared by the layers that report seconds per stage. Not installed.

#include <chrono>

namespace delmesh {

/// Seconds of the steady clock since t0.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace delmesh
