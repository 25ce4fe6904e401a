#include "delmesh/mesh/tet_mesh.hpp"

namespace delmesh {

std::size_t TetMesh::num_real_tets() const {
  std::size_t n = 0;
  for (TetId t = 0; t < num_tet_slots(); ++t)
    if (!is_deleted(t) && !is_ghost(t)) ++n;
  return n;
}

VertexId TetMesh::add_vertex(const double* p) {
  const auto v = static_cast<VertexId>(num_vertices());
  coords.insert(coords.end(), p, p + 3);
  vertex_tet.push_back(kNone);
  return v;
}

TetId TetMesh::new_tet(VertexId a, VertexId b, VertexId c, VertexId d) {
  TetId t;
  if (!free_tets.empty()) {
    t = free_tets.back();
    free_tets.pop_back();
    tet_flags[t] = 0;
  } else {
    t = static_cast<TetId>(tet_flags.size());
    tet_vertices.resize(tet_vertices.size() + 4);
    tet_adjacent.resize(tet_adjacent.size() + 4);
    tet_flags.push_back(0);
    if (!tet_region.empty()) tet_region.push_back(0);
  }
  VertexId* v = &tet_vertices[4 * std::size_t(t)];
  v[0] = a;
  v[1] = b;
  v[2] = c;
  v[3] = d;
  FaceId* n = &tet_adjacent[4 * std::size_t(t)];
  n[0] = n[1] = n[2] = n[3] = kNone;
  return t;
}

void TetMesh::delete_tet(TetId t) {
  tet_flags[t] = kTetDeleted;
  free_tets.push_back(t);
}

void TetMesh::compact() {
  const std::size_t slots = num_tet_slots();
  std::vector<TetId> new_id(slots, kNone);
  TetId next = 0;
  for (TetId t = 0; t < slots; ++t)
    if (!is_deleted(t)) new_id[t] = next++;
  for (TetId t = 0; t < slots; ++t) {
    const TetId nt = new_id[t];
    if (nt == kNone) continue;
    for (int i = 0; i < 4; ++i) {
      tet_vertices[4 * std::size_t(nt) + i] = tet_vertices[4 * std::size_t(t) + i];
      const FaceId a = tet_adjacent[4 * std::size_t(t) + i];
      tet_adjacent[4 * std::size_t(nt) + i] = a == kNone ? kNone : 4 * new_id[a >> 2] + (a & 3);
    }
    tet_flags[nt] = tet_flags[t];
    if (!tet_region.empty()) tet_region[nt] = tet_region[t];
  }
  tet_vertices.resize(4 * std::size_t(next));
  tet_adjacent.resize(4 * std::size_t(next));
  tet_flags.resize(next);
  if (!tet_region.empty()) tet_region.resize(next);
  free_tets.clear();
  for (auto& h : vertex_tet)
    if (h != kNone) h = new_id[h];
}

void TetMesh::clear() {
  *this = TetMesh{};
}

}  // namespace delmesh
