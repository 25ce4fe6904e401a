#include "delmesh/front/delaunay_front.hpp"

namespace delmesh {

DelaunayResult delaunay_front(std::span<const double> xyz, const DelaunayOptions& delaunay_options,
                              const FrontOptions& front_options, FrontStats* stats) {
  DelaunayResult result = delaunay(xyz, delaunay_options);
  FrontStats s = refill_interior(result.mesh, result.duplicate_of, front_options);
  if (stats) *stats = s;
  return result;
}

}  // namespace delmesh
