/// \file
/// replace_tets: the one place where a topological operation changes the mesh (topology.hpp).
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "delmesh/geom/predicates.hpp"
#include "improve/topology.hpp"
#include "mesh/keys.hpp"

namespace delmesh::improve_detail {

namespace {

using Key = TriKey;

/// A face of the old set's boundary or of a fresh tet. `owner` is 4i+f for face f of fresh tet
/// i, or kNone for a boundary face (then `across` and `marker` describe its outer side).
struct FaceEntry {
  Key key;
  std::uint32_t owner;
  FaceId across;
  int marker;
};

}  // namespace

bool replace_tets(Context& ctx, std::span<const TetId> old_tets,
                  std::span<const std::array<VertexId, 4>> fresh, std::vector<TetId>& changed,
                  double target, bool require_gain) {
  TetMesh& m = ctx.mesh();
  std::vector<int>& fm = ctx.face_marker();
  if (old_tets.empty() || fresh.empty()) return false;
  const std::int32_t region = m.tet_region.empty() ? 0 : m.tet_region[old_tets[0]];

  // Quality first: the cheapest way to refuse.
  double old_min = 180;
  std::size_t old_bad = 0, new_bad = 0;
  for (const TetId t : old_tets) {
    if (!m.tet_region.empty() && m.tet_region[t] != region) return false;
    const double a = ctx.tet_angle(t);
    old_min = std::min(old_min, a);
    old_bad += a < target;
  }
  static thread_local std::vector<double> fresh_angle;
  fresh_angle.clear();
  for (const auto& q : fresh) {
    if (geom::orient3d(m.point(q[0]), m.point(q[1]), m.point(q[2]), m.point(q[3])) !=
        Sign::Positive)
      return false;
    const double a = min_dihedral(m.point(q[0]), m.point(q[1]), m.point(q[2]), m.point(q[3]));
    if (require_gain && !(a > old_min)) return false;
    new_bad += a < target;
    fresh_angle.push_back(a);
  }
  if (require_gain && new_bad > old_bad) return false;

  // Faces: the old set's boundary (interior faces must not be surface faces), then the fresh.
  static thread_local std::vector<FaceEntry> faces;
  faces.clear();
  auto is_old = [&](TetId t) {
    return std::find(old_tets.begin(), old_tets.end(), t) != old_tets.end();
  };
  std::size_t boundary = 0;
  for (const TetId t : old_tets) {
    for (int f = 0; f < 4; ++f) {
      const FaceId adj = m.adjacent(t, f);
      const auto& fv = kFaceVertex[f];
      const int marker = fm[4 * std::size_t(t) + f];
      if (adj != kNone && is_old(adj >> 2)) {
        if (marker != kNoFaceMarker) return false;
        continue;
      }
      faces.push_back({sorted_triple(m.vertex(t, fv[0]), m.vertex(t, fv[1]), m.vertex(t, fv[2])),
                       kNone, adj, marker});
      ++boundary;
    }
  }
  for (std::size_t i = 0; i < fresh.size(); ++i)
    for (int f = 0; f < 4; ++f) {
      const auto& fv = kFaceVertex[f];
      faces.push_back({sorted_triple(fresh[i][fv[0]], fresh[i][fv[1]], fresh[i][fv[2]]),
                       static_cast<std::uint32_t>(4 * i + f), kNone, kNoFaceMarker});
    }
  std::sort(faces.begin(), faces.end(), [](const FaceEntry& x, const FaceEntry& y) {
    return x.key != y.key ? x.key < y.key : x.owner < y.owner;  // boundary entry last
  });
  // Every key exactly twice: two fresh faces, or a fresh face then its boundary face.
  if (faces.size() % 2 != 0) return false;
  std::size_t matched_boundary = 0;
  for (std::size_t i = 0; i < faces.size(); i += 2) {
    if (faces[i].key != faces[i + 1].key || faces[i].owner == kNone) return false;
    if (i + 2 < faces.size() && faces[i + 2].key == faces[i].key) return false;
    if (faces[i + 1].owner == kNone) ++matched_boundary;
  }
  if (matched_boundary != boundary) return false;

  // Apply: delete, create, link.
  for (const TetId t : old_tets) kill_tet(ctx, t);
  const std::size_t first_changed = changed.size();
  for (const auto& q : fresh) changed.push_back(m.new_tet(q[0], q[1], q[2], q[3]));
  const TetId* ids = changed.data() + first_changed;
  grow_face_marker(ctx);
  for (std::size_t i = 0; i < fresh.size(); ++i) {
    const TetId t = ids[i];
    if (!m.tet_region.empty()) m.tet_region[t] = region;
    ctx.keep_angle(t, fresh_angle[i]);
    for (int f = 0; f < 4; ++f) fm[4 * std::size_t(t) + f] = kNoFaceMarker;
    for (int k = 0; k < 4; ++k) m.vertex_tet[fresh[i][k]] = t;
  }
  for (std::size_t i = 0; i < faces.size(); i += 2) {
    const FaceEntry& x = faces[i];
    const FaceEntry& y = faces[i + 1];
    const TetId tx = ids[x.owner >> 2];
    const int fx = static_cast<int>(x.owner & 3);
    if (y.owner != kNone) {
      m.link(tx, fx, ids[y.owner >> 2], static_cast<int>(y.owner & 3));
    } else {
      fm[4 * std::size_t(tx) + fx] = y.marker;
      if (y.across == kNone)
        m.tet_adjacent[4 * std::size_t(tx) + fx] = kNone;
      else
        m.link(tx, fx, y.across >> 2, static_cast<int>(y.across & 3));
    }
  }
  return true;
}

}  // namespace delmesh::improve_detail
