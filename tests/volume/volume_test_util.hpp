#pragma once
/// \file
/// Shared helpers of the volume tests: mesh a Plc with both fills, run the conformity checker on
/// both and compare them tet for tet and region for region.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <string>

#include "delmesh/mesh/check.hpp"
#include "delmesh/volume/check_mesh.hpp"
#include "delmesh/volume/mesh.hpp"

namespace delmesh::test {

/// Adds the box [lo, hi] to `plc`: 8 points and 6 quads oriented outwards, with facet markers
/// m0 .. m0+5 (and point markers 0 when the Plc uses them).
inline void add_box(Plc& plc, const double lo[3], const double hi[3], int m0) {
  const auto base = static_cast<std::uint32_t>(plc.num_points());
  for (int i = 0; i < 8; ++i)
    plc.points.insert(plc.points.end(),
                      {i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]});
  if (!plc.point_markers.empty()) plc.point_markers.resize(plc.num_points(), 0);
  const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int f = 0; f < 6; ++f)
    plc.add_facet({base + quads[f][0], base + quads[f][1], base + quads[f][2], base + quads[f][3]},
                  m0 + f);
}

/// Region per tet, keyed by the sorted vertex quadruple.
inline std::map<std::array<VertexId, 4>, int> region_by_tet(const MeshResult& r) {
  std::map<std::array<VertexId, 4>, int> out;
  const TetMesh& m = r.mesh;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    std::array<VertexId, 4> q{m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2), m.vertex(t, 3)};
    std::sort(q.begin(), q.end());
    out[q] = m.tet_region[t];
  }
  return out;
}

/// mesh() with the insert fill and with the front fill; both must pass the conformity checker
/// and agree. Returns the insert result. `what` names the input in failure messages.
inline MeshResult mesh_both(const Plc& plc, const std::string& what, MeshOptions options = {}) {
  options.fill = FillMethod::Insert;
  MeshResult ins = mesh(plc, options);
  options.fill = FillMethod::Front;
  MeshResult fr = mesh(plc, options);
  for (const MeshResult* r : {&ins, &fr}) {
    const CheckResult c = check_mesh_conformity(*r, plc);
    EXPECT_TRUE(c.ok()) << what << (r == &ins ? " (insert)" : " (front)") << ":\n" << c.message();
  }
  EXPECT_TRUE(canonical_tets(ins.mesh) == canonical_tets(fr.mesh)) << what << ": fills differ";
  EXPECT_TRUE(region_by_tet(ins) == region_by_tet(fr)) << what << ": regions differ";
  EXPECT_EQ(ins.surface_triangles, fr.surface_triangles) << what;
  EXPECT_EQ(ins.face_marker.size(), fr.face_marker.size()) << what;
  EXPECT_EQ(ins.regions.size(), fr.regions.size()) << what;
  return ins;
}

}  // namespace delmesh::test
