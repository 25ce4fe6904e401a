// Insertion: the cavity replaced by the star of the point, the facets' fans and the split
// subsegment's halves, adjacency and face markers of the new tets.

#include "refine/refiner.hpp"

namespace delmesh::refine_detail {

VertexId Refiner::commit(const double* p, Kind kind, const Cavity& cav,
                         const std::vector<std::uint32_t>& removed, std::uint64_t split_seg,
                         double floor_h, std::int32_t apex) {
  const VertexId pid = m_.add_vertex(p);
  h_.push_back(floor_h);
  apex_.push_back(apex);
  size_.push_back(next_size_);
  input_angle_.push_back(180.0);
  segs_.ends.push_back({kNone, kNone});

  // Subfacets lost from the tetrahedralization (faces of other facets inside the cavity).
  std::vector<std::uint32_t>& lost = commit_lost_;
  lost.clear();
  for (FaceId x : cav.lost) {
    const std::uint32_t ti = face_triangle(x);
    if (ti != kNone) lost.push_back(ti);
  }
  // The fans of the replaced subfacets: their boundary edges (directed as in the triangle, so
  // the new triangles keep the facet's orientation and sides), less the split subsegment.
  std::vector<FanEdge>& dedges = commit_fan_;
  dedges.clear();
  for (std::uint32_t ti : removed) {
    const std::uint32_t* v = sf_.vertices(ti);
    for (int k = 0; k < 3; ++k) dedges.push_back({sf_.facet(ti), v[k], v[(k + 1) % 3], ti});
  }
  // Replaced subfacets the cavity did not take (crossing mode: a rounded point missed their
  // tets) stay faces of the tetrahedralization but no longer of the surface.
  if (cav.replaced_faces < removed.size()) {
    std::vector<TriKey> taken;
    for (FaceId b : cav.open) taken.push_back(face_key(b));
    for (TetId t : cav.tets)
      for (int f = 0; f < 4; ++f) {
        const FaceId fid = 4 * t + static_cast<FaceId>(f);
        if (is_surface(fid)) taken.push_back(face_key(fid));
      }
    std::sort(taken.begin(), taken.end());
    for (std::uint32_t ti : removed) {
      const std::uint32_t* v = sf_.vertices(ti);
      if (sf_.missing[ti] ||
          std::binary_search(taken.begin(), taken.end(), sorted_triple(v[0], v[1], v[2])))
        continue;
      for (FaceId side : triangle_faces(ti))
        if (side != kNone) r_.face_marker[side] = kNoFaceMarker;
    }
  }
  for (std::uint32_t ti : removed)
    if (sf_.kill(ti)) --pending_missing_;
  std::vector<std::uint32_t>& new_tris = commit_new_tris_;
  new_tris.clear();
  for (const FanEdge& e : dedges) {
    if (edge_key(e.u, e.v) == split_seg) continue;
    bool inner = false;
    for (const FanEdge& o : dedges)
      if (o.facet == e.facet && o.u == e.v && o.v == e.u) inner = true;
    if (inner) continue;
    new_tris.push_back(sf_.add(e.u, e.v, pid, e.facet, sf_.sides[e.source]));
  }
  // The new surface triangles by key: the only faces through p that can be surface faces.
  std::vector<std::pair<TriKey, std::uint32_t>>& new_keys = commit_new_keys_;
  new_keys.clear();
  for (std::uint32_t ti : new_tris) {
    const std::uint32_t* v = sf_.vertices(ti);
    new_keys.push_back({sorted_triple(v[0], v[1], v[2]), ti});
  }
  std::sort(new_keys.begin(), new_keys.end());
  std::vector<std::uint8_t>& new_key_found = commit_key_found_;  // a face of a new tet
  new_key_found.assign(new_keys.size(), 0);
  std::uint32_t new_segs[2] = {kNone, kNone};
  if (kind == Kind::Segment) {
    const std::uint32_t old = segs_.index.at(split_seg);
    segs_.dead[old] = 1;
    if (segs_.missing[old]) {
      segs_.missing[old] = 0;
      --pending_missing_;
    }
    segs_.index.erase(split_seg);
    segs_.unlink_ends(edge_key_lo(split_seg), edge_key_hi(split_seg));
    int k = 0;
    for (VertexId end : {edge_key_lo(split_seg), edge_key_hi(split_seg)}) {
      const auto si = static_cast<std::uint32_t>(r_.segments.size() / 2);
      r_.segments.push_back(std::min(end, pid));
      r_.segments.push_back(std::max(end, pid));
      segs_.dead.push_back(0);
      segs_.missing.push_back(0);
      segs_.facets.push_back(segs_.facets[old]);
      segs_.index.emplace(edge_key(end, pid), si);
      segs_.link_ends(end, pid);
      new_segs[k++] = si;
    }
  }

  // New tets: each boundary face with p in place of the cavity tet's vertex across it.
  std::vector<NewTet>& saved = commit_new_tets_;
  saved.clear();
  bool inherited_dirty = false;
  for (TetId t : cav.tets)
    if (t < tet_bits_.size() && (tet_bits_[t] & kDirty)) inherited_dirty = true;
  std::vector<TriKey>& replaced_keys = commit_replaced_;
  replaced_keys.clear();
  for (std::uint32_t ti : removed) {
    const std::uint32_t* v = sf_.vertices(ti);
    replaced_keys.push_back(sorted_triple(v[0], v[1], v[2]));
  }
  std::sort(replaced_keys.begin(), replaced_keys.end());
  for (FaceId b : cav.boundary) {
    const TetId t = b >> 2;
    NewTet s;
    for (int i = 0; i < 4; ++i) s.v[i] = m_.vertex(t, i);
    s.f = static_cast<int>(b & 3);
    s.v[s.f] = pid;
    s.outside = m_.adjacent(t, s.f);
    if (s.outside != kNone) {  // written when the new tets are linked to them
      __builtin_prefetch(&m_.tet_adjacent[s.outside], 1);
      __builtin_prefetch(&r_.face_marker[s.outside], 1);
    }
    s.region = m_.tet_region[t];
    s.marked = is_surface(b);
    // On a replaced subfacet that stays a face (the rounded point lies off its plane, on the
    // cavity's side), the new tet lies between that face and the fan of p, i.e. beyond the
    // new surface: it belongs to the region on the far side.
    if (!replaced_keys.empty() &&
        std::binary_search(replaced_keys.begin(), replaced_keys.end(), face_key(b)))
      s.region = s.outside == kNone ? kOutsideRegion : m_.tet_region[s.outside >> 2];
    saved.push_back(s);
  }
  for (TetId t : cav.tets) {
    m_.delete_tet(t);
    if (t < tet_bits_.size()) tet_bits_[t] = 0;
    ++tet_gen_[t];
  }
  for (std::uint32_t ti : lost) mark_missing(ti);
  for (std::uint64_t s : cav.lost_segments) mark_segment_missing(s);

  new_tets_.clear();
  // The faces of the new tets through p, paired by their edge off p in a scratch hash table
  // (each such edge has one or two of them: dig() checked that the boundary is a manifold).
  pair_reset(3 * saved.size());
  bool end_in_star[2] = {false, false};  // the split subsegment's ends are star vertices
  for (const NewTet& s : saved) {
    const TetId nt = m_.new_tet(s.v[0], s.v[1], s.v[2], s.v[3]);
    if (r_.face_marker.size() < 4 * m_.num_tet_slots())
      r_.face_marker.resize(4 * m_.num_tet_slots(), kNoFaceMarker);
    if (tet_bits_.size() < m_.num_tet_slots()) tet_bits_.resize(m_.num_tet_slots(), 0);
    if (tet_gen_.size() < m_.num_tet_slots()) tet_gen_.resize(m_.num_tet_slots(), 0);
    m_.tet_region[nt] = s.region;
    if (s.outside != kNone) m_.link(nt, s.f, s.outside >> 2, static_cast<int>(s.outside & 3));
    for (int g = 0; g < 4; ++g) {
      const FaceId fid = 4 * nt + static_cast<FaceId>(g);
      // Only a boundary face that was a surface face, or a face through p that is one of the
      // new surface triangles, can be a surface triangle.
      std::uint32_t ti = kNone;
      if (g == s.f) {
        if (s.marked) ti = face_triangle(fid);
      } else if (!new_keys.empty()) {
        const TriKey k = face_key(fid);
        const auto it =
            std::lower_bound(new_keys.begin(), new_keys.end(), std::make_pair(k, std::uint32_t{0}));
        if (it != new_keys.end() && it->first == k) {
          ti = it->second;
          new_key_found[static_cast<std::size_t>(it - new_keys.begin())] = 1;
        }
      }
      r_.face_marker[fid] = ti == kNone ? kNoFaceMarker : sf_.marker[sf_.facet(ti)];
      if (g == s.f) {
        if (s.outside != kNone) r_.face_marker[s.outside] = r_.face_marker[fid];
        continue;
      }
      VertexId uv[2];
      int k = 0;
      for (int j : kFaceVertex[g])
        if (s.v[j] != pid) uv[k++] = s.v[j];
      const std::uint64_t uv_key = edge_key(uv[0], uv[1]);
      PairSlot& sl = pair_slot(uv_key);
      if (sl.count == 0) {
        sl = {uv_key, fid, 1};
      } else if (sl.count == 1) {
        m_.link(sl.face >> 2, static_cast<int>(sl.face & 3), nt, g);
        sl.count = 2;
      }
      if (kind == Kind::Segment)  // only a new subsegment (end, p) is looked for among them
        for (int e = 0; e < 2; ++e)
          end_in_star[e] = end_in_star[e] ||
                           uv[0] == (e ? edge_key_hi(split_seg) : edge_key_lo(split_seg)) ||
                           uv[1] == (e ? edge_key_hi(split_seg) : edge_key_lo(split_seg));
    }
    if (s.v[3] != kGhost)
      for (int i = 0; i < 4; ++i) m_.vertex_tet[s.v[i]] = nt;
    new_tets_.push_back(nt);
  }
  // A face through p alone at its edge is a new boundary face (a fan triangle on the outer
  // surface): it has no neighbour.
  // The new subfacets and subsegments must be faces and edges of the star.
  for (std::size_t i = 0; i < new_keys.size(); ++i)
    if (!new_key_found[i]) mark_missing(new_keys[i].second);
  if (kind == Kind::Segment) {
    for (int e = 0; e < 2; ++e) {
      const std::uint32_t si = new_segs[e];
      if (si != kNone && !end_in_star[e])
        mark_segment_missing(edge_key(r_.segments[2 * si], r_.segments[2 * si + 1]));
    }
  }
  if (pending_missing_ > 0 || inherited_dirty) {
    for (TetId t : new_tets_) {
      if (m_.is_ghost(t)) continue;  // always outside
      tet_bits_[t] |= kDirty;
      dirty_list_.push_back(t);
    }
  }
  ++inserted_;
  switch (kind) {
    case Kind::Volume:
      ++st_.volume_points;
      break;
    case Kind::Facet:
      ++st_.facet_points;
      break;
    case Kind::Segment:
      ++st_.segment_points;
      break;
  }
  return pid;
}

}  // namespace delmesh::refine_detail
