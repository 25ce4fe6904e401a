#pragma once
/// \file
/// cdt2d() into a caller's result, reusing its arrays' memory (surface/cdt2d.hpp).

#include <cstdint>
#include <span>

#include "delmesh/surface/cdt2d.hpp"

namespace delmesh::surface {

/// cdt2d(points, segments, holes, options), written into `result` (every field overwritten).
/// The triangulator's own scratch memory is kept per thread between calls.
void cdt2d_into(std::span<const double> points, std::span<const std::uint32_t> segments,
                std::span<const double> holes, const Cdt2dOptions& options, Cdt2dResult& result);

}  // namespace delmesh::surface
