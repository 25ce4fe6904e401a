/// Boundary-face extraction shared by the Gmsh, Medit and TetGen .face writers: hull faces and
/// faces between regions, found from the adjacency or, for meshes read from files (no
/// adjacency), by matching the sorted vertex triples of all faces.

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "delmesh/error.hpp"
#include "delmesh/io/mesh_writers.hpp"

namespace delmesh::io {

namespace {

bool is_real(const TetMesh& mesh, TetId t) {
  return !mesh.is_deleted(t) && !mesh.is_ghost(t);
}

/// True when some real tet has a neighbour recorded: the adjacency is then trusted.
bool has_adjacency(const TetMesh& mesh) {
  const std::size_t slots = mesh.num_tet_slots();
  if (mesh.tet_adjacent.size() != 4 * slots) return false;
  for (TetId t = 0; t < slots; ++t) {
    if (!is_real(mesh, t)) continue;
    for (int f = 0; f < 4; ++f) {
      if (mesh.adjacent(t, f) != kNone) return true;
    }
  }
  return false;
}

/// partner[4t+f] = the face handle of the real tet across face f of real tet t, or kNone.
std::vector<FaceId> partners_from_adjacency(const TetMesh& mesh) {
  const std::size_t slots = mesh.num_tet_slots();
  std::vector<FaceId> partner(4 * slots, kNone);
  for (TetId t = 0; t < slots; ++t) {
    if (!is_real(mesh, t)) continue;
    for (int f = 0; f < 4; ++f) {
      const FaceId adj = mesh.adjacent(t, f);
      if (adj == kNone) continue;
      const TetId n = adj >> 2;
      if (n < slots && is_real(mesh, n)) partner[4 * std::size_t(t) + f] = adj;
    }
  }
  return partner;
}

/// The same, by sorting the faces of all real tets on their sorted vertex triples.
std::vector<FaceId> partners_by_matching(const TetMesh& mesh) {
  struct Key {
    std::array<VertexId, 3> v;
    FaceId face;
  };
  const std::size_t slots = mesh.num_tet_slots();
  std::vector<Key> keys;
  keys.reserve(4 * mesh.num_live_tets());
  for (TetId t = 0; t < slots; ++t) {
    if (!is_real(mesh, t)) continue;
    for (int f = 0; f < 4; ++f) {
      Key k;
      for (int i = 0; i < 3; ++i) k.v[i] = mesh.vertex(t, kFaceVertex[f][i]);
      std::sort(k.v.begin(), k.v.end());
      k.face = 4 * t + static_cast<FaceId>(f);
      keys.push_back(k);
    }
  }
  std::sort(keys.begin(), keys.end(),
            [](const Key& a, const Key& b) { return a.v != b.v ? a.v < b.v : a.face < b.face; });
  std::vector<FaceId> partner(4 * slots, kNone);
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i + 1;
    while (j < keys.size() && keys[j].v == keys[i].v) ++j;
    if (j - i > 2) {
      throw Error(ErrorKind::InvalidArgument,
                  "boundary faces: face (" + std::to_string(keys[i].v[0]) + ", " +
                      std::to_string(keys[i].v[1]) + ", " + std::to_string(keys[i].v[2]) +
                      ") is shared by " + std::to_string(j - i) + " tets");
    }
    if (j - i == 2) {
      partner[keys[i].face] = keys[i + 1].face;
      partner[keys[i + 1].face] = keys[i].face;
    }
    i = j;
  }
  return partner;
}

}  // namespace

BoundaryFaces boundary_faces(const TetMesh& mesh, std::span<const int> face_marker) {
  const std::size_t slots = mesh.num_tet_slots();
  const bool regions = !mesh.tet_region.empty();
  if (regions && mesh.tet_region.size() != slots) {
    throw Error(ErrorKind::InvalidArgument,
                "tet_region has " + std::to_string(mesh.tet_region.size()) + " entries for " +
                    std::to_string(slots) + " tet slots");
  }
  if (!face_marker.empty() && face_marker.size() != 4 * slots) {
    throw Error(ErrorKind::InvalidArgument,
                "face_marker has " + std::to_string(face_marker.size()) + " entries for " +
                    std::to_string(4 * slots) + " faces");
  }
  const std::vector<FaceId> partner =
      has_adjacency(mesh) ? partners_from_adjacency(mesh) : partners_by_matching(mesh);

  BoundaryFaces out;
  for (TetId t = 0; t < slots; ++t) {
    if (!is_real(mesh, t)) continue;
    for (int f = 0; f < 4; ++f) {
      const FaceId h = 4 * t + static_cast<FaceId>(f);
      const FaceId p = partner[h];
      int marker = kHullMarker;
      if (p != kNone) {
        // An interior face: a boundary only between regions, taken from the lower region's tet.
        if (!regions) continue;
        const std::int32_t mine = mesh.tet_region[t];
        const std::int32_t theirs = mesh.tet_region[p >> 2];
        if (mine >= theirs) continue;
        marker = kInterfaceMarker;
      }
      if (!face_marker.empty()) marker = face_marker[h];
      for (int i = 0; i < 3; ++i) out.tri.push_back(mesh.vertex(t, kFaceVertex[f][i]));
      out.marker.push_back(marker);
      out.face.push_back(h);
    }
  }
  return out;
}

}  // namespace delmesh::io
