#pragma once
/// \file
/// Shared helpers of the volume tests: mesh a Plc with both fills, run the conformity checker on
/// both and compare them tet for tet and region for region.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <string>

#include "delmesh/mesh/check.hpp"
#include "delmesh/volume/check_mesh.hpp"
#include "delmesh/volume/mesh.hpp"

namespace delmesh::test {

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
