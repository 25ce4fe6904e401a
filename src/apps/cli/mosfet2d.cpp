/// mosfet2d_pslg (mosfet2d.hpp).

#include "apps/cli/mosfet2d.hpp"

#include <map>
#include <utility>

namespace delmesh::cli {

mesh2d::Pslg mosfet2d_pslg() {
  mesh2d::Pslg p;
  std::map<std::pair<double, double>, mesh2d::Index> ids;
  auto v = [&](double x, double y) {
    const auto it = ids.find({x, y});
    if (it != ids.end()) return it->second;
    const mesh2d::Index i = p.add_point(x, y, 0);
    ids[{x, y}] = i;
    return i;
  };
  auto chain = [&](std::initializer_list<std::pair<double, double>> pts, int marker) {
    const std::pair<double, double>* prev = nullptr;
    for (const auto& q : pts) {
      if (prev) p.add_segment(v(prev->first, prev->second), v(q.first, q.second), marker);
      prev = &q;
    }
  };
  // Substrate: bulk contact at the bottom, free sides.
  chain({{0, 5}, {0, 0}}, kMos2dBoundary);
  chain({{0, 0}, {10, 0}}, kMos2dBulk);
  chain({{10, 0}, {10, 5}}, kMos2dBoundary);
  // The silicon surface y = 5, left to right.
  chain({{10, 5}, {9.5, 5}}, kMos2dBoundary);
  chain({{9.5, 5}, {9, 5}}, kMos2dBoundary);
  chain({{9, 5}, {7.5, 5}}, kMos2dDrain);
  chain({{7.5, 5}, {7, 5}}, kMos2dBoundary);
  chain({{7, 5}, {6.5, 5}, {3.5, 5}, {3, 5}}, kMos2dInterface);  // under the oxide
  chain({{3, 5}, {2.5, 5}}, kMos2dBoundary);
  chain({{2.5, 5}, {1, 5}}, kMos2dSource);
  chain({{1, 5}, {0.5, 5}, {0, 5}}, kMos2dBoundary);
  // Source and drain wells (pn junctions).
  chain({{0.5, 5}, {0.5, 4}, {3.5, 4}, {3.5, 5}}, kMos2dInterface);
  chain({{6.5, 5}, {6.5, 4}, {9.5, 4}, {9.5, 5}}, kMos2dInterface);
  // Gate oxide on the channel, gate on the oxide, gate contact on top.
  chain({{3, 5}, {3, 5.1}, {3.2, 5.1}}, kMos2dBoundary);
  chain({{3.2, 5.1}, {6.8, 5.1}}, kMos2dInterface);
  chain({{6.8, 5.1}, {7, 5.1}, {7, 5}}, kMos2dBoundary);
  chain({{3.2, 5.1}, {3.2, 6}}, kMos2dBoundary);
  chain({{3.2, 6}, {6.8, 6}}, kMos2dGate);
  chain({{6.8, 6}, {6.8, 5.1}}, kMos2dBoundary);
  const double seeds[5][2] = {{5, 2}, {2, 4.5}, {8, 4.5}, {5, 5.05}, {5, 5.5}};
  for (int r = 0; r < 5; ++r) {
    mesh2d::Region reg;
    reg.x = seeds[r][0];
    reg.y = seeds[r][1];
    reg.attribute = r + 1;
    p.regions.push_back(reg);
  }
  return p;
}

}  // namespace delmesh::cli
