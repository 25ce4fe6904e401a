// Upkeep of a MeshResult after a stage that deleted and made tets (compact.hpp).

#include "volume/compact.hpp"

#include <algorithm>
#include <vector>

#include "delmesh/geom/measures.hpp"

namespace delmesh::volume_detail {

void compact_tets(MeshResult& result) {
  TetMesh& m = result.mesh;
  std::vector<int> fm;
  fm.reserve(4 * m.num_live_tets());
  for (TetId t = 0; t < m.num_tet_slots(); ++t)
    if (!m.is_deleted(t))
      for (int f = 0; f < 4; ++f) fm.push_back(result.face_marker[4 * std::size_t(t) + f]);
  m.compact();
  result.face_marker.swap(fm);
}

void recount_regions(MeshResult& result) {
  const TetMesh& m = result.mesh;
  for (RegionSummary& g : result.regions) {
    g.tets = 0;
    g.volume = 0;
  }
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    const auto it =
        std::lower_bound(result.regions.begin(), result.regions.end(), m.tet_region[t],
                         [](const RegionSummary& g, std::int32_t id) { return g.id < id; });
    if (it == result.regions.end() || it->id != m.tet_region[t]) continue;
    ++it->tets;
    it->volume += geom::tet_signed_volume(m.point(m.vertex(t, 0)), m.point(m.vertex(t, 1)),
                                          m.point(m.vertex(t, 2)), m.point(m.vertex(t, 3)));
  }
}

}  // namespace delmesh::volume_detail
