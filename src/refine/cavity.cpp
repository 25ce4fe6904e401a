// The cavity of a candidate point: the conflict region in the tetrahedralization (dig) and in
// the facets, and the checks that decide whether the point may go in.

#include "refine/refiner.hpp"

namespace delmesh::refine_detail {

bool Refiner::conflicts_across(std::uint32_t ti, const double* p) const {
  if (sf_.missing[ti]) return true;
  const std::array<FaceId, 2> sides = triangle_faces(ti);
  if (sides[0] == kNone) return true;
  const VertexId pid = static_cast<VertexId>(m_.num_vertices());
  return conflict(sides[0] >> 2, p, pid) || (sides[1] != kNone && conflict(sides[1] >> 2, p, pid));
}

void Refiner::facet_cavity(const double* p, const std::vector<std::uint32_t>& seeds,
                           std::vector<std::uint32_t>& out) const {
  const std::size_t first = out.size();
  for (std::uint32_t s : seeds)
    if (s != kNone && !sf_.dead[s] && std::find(out.begin(), out.end(), s) == out.end())
      out.push_back(s);
  for (std::size_t i = first; i < out.size(); ++i) {
    const std::uint32_t ti = out[i];
    const std::uint32_t* v = sf_.vertices(ti);
    for (int k = 0; k < 3; ++k) {
      const VertexId u = v[k], w = v[(k + 1) % 3];
      if (segs_.contains(edge_key(u, w))) continue;
      const std::uint32_t nb = sf_.neighbor(ti, u, w);
      if (nb == kNone ||
          std::find(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(), nb) != out.end())
        continue;
      if (sf_.in_circumcircle(nb, p) || (sf_.on_circumcircle(nb, p) && conflicts_across(nb, p)))
        out.push_back(nb);
    }
  }
}

void Refiner::set_removed_keys(const std::vector<std::uint32_t>& removed) {
  removed_keys_.clear();
  for (std::uint32_t ti : removed) {
    const std::uint32_t* v = sf_.vertices(ti);
    removed_keys_.push_back(sorted_triple(v[0], v[1], v[2]));
  }
  std::sort(removed_keys_.begin(), removed_keys_.end());
}

void Refiner::force_replaced(const std::vector<std::uint32_t>& removed,
                             std::vector<TetId>& forced) {
  if (crossing_) return;  // dig() takes no forced tets then
  for (std::uint32_t ti : removed) {
    if (sf_.missing[ti]) continue;
    for (FaceId side : triangle_faces(ti))
      if (side != kNone) forced.push_back(side >> 2);
  }
}

void Refiner::dig(const double* p, VertexId pid, TetId start, Kind kind, std::uint64_t split_seg,
                  Cavity& cav, const std::vector<TetId>& forced) {
  cav.reset();
  // Points on the surface may take faces of other facets with them (crossing mode); a tet
  // circumcentre never does. With crossing, the cavity is exactly the conflict region (no
  // tets forced in): whatever the rounded point leaves of the subfacets being replaced is
  // recovered like any lost subfacet, and the mesh stays Delaunay.
  const bool may_cross = crossing_ && kind != Kind::Volume;
  const std::vector<TetId> none;
  const std::vector<TetId>& joined = may_cross ? none : forced;
  const bool start_forced = std::find(joined.begin(), joined.end(), start) != joined.end();
  if (may_cross && !conflict(start, p, pid)) {
    // The tet at the subsegment or subfacet need not hold the rounded point: locate it.
    FaceId hit = kNone;
    const TetId at = walk(start, p, true, &hit);
    if (at != kNone) start = at;
  }
  if (!start_forced && !conflict(start, p, pid)) {
    cav.not_located = true;
    cav.failure = "the point is not in conflict with its own tet";
    return;
  }
  cav.tets.push_back(start);
  m_.tet_flags[start] |= kTetMarked;
  for (TetId t : joined) {
    if (m_.tet_flags[t] & kTetMarked) continue;
    m_.tet_flags[t] |= kTetMarked;
    cav.tets.push_back(t);
  }
  // A tet found not in conflict is flagged (kTetNoConflict) so that it is tested once, not
  // once per cavity face it shares; the flags are cleared when the search ends.
  // Memory latency dominates the search, so loads are started ahead of their use: a tet's
  // adjacency and face markers when it joins the cavity, its neighbours' vertices and flags
  // one tet before it is expanded.
  std::vector<TetId>& outside = scratch_outside_;
  outside.clear();
  auto prefetch_tet = [&](TetId t) {
    __builtin_prefetch(&m_.tet_adjacent[4 * std::size_t(t)]);
    __builtin_prefetch(&r_.face_marker[4 * std::size_t(t)]);
  };
  auto prefetch_neighbours = [&](TetId t) {
    const FaceId* adjs = &m_.tet_adjacent[4 * std::size_t(t)];
    for (int f = 0; f < 4; ++f)
      if (adjs[f] != kNone) {
        __builtin_prefetch(&m_.tet_vertices[4 * std::size_t(adjs[f] >> 2)]);
        __builtin_prefetch(&m_.tet_flags[adjs[f] >> 2]);
      }
  };
  for (std::size_t i = 1; i < cav.tets.size(); ++i) prefetch_tet(cav.tets[i]);
  prefetch_neighbours(cav.tets[0]);
  for (std::size_t i = 0; i < cav.tets.size(); ++i) {
    const TetId t = cav.tets[i];
    const FaceId* adjs = &m_.tet_adjacent[4 * std::size_t(t)];
    if (i + 1 < cav.tets.size()) prefetch_neighbours(cav.tets[i + 1]);
    for (int f = 0; f < 4; ++f) {
      const FaceId fid = 4 * t + static_cast<FaceId>(f);
      const FaceId adj = adjs[f];
      if (adj == kNone) continue;
      const TetId n = adj >> 2;
      if (m_.tet_flags[n] & (kTetMarked | kTetNoConflict)) continue;
      if (!conflict(n, p, pid)) {
        m_.tet_flags[n] |= kTetNoConflict;
        outside.push_back(n);
        continue;
      }
      if (!may_cross && is_surface(fid) && !in_removed(fid)) {
        cav.blocked = fid;  // no need to dig further: the point is not inserted
        break;
      }
      m_.tet_flags[n] |= kTetMarked;
      cav.tets.push_back(n);
      prefetch_tet(n);
    }
    if (cav.blocked != kNone) break;
  }
  for (TetId t : outside) m_.tet_flags[t] &= static_cast<std::uint8_t>(~kTetNoConflict);
  if (cav.blocked != kNone) {
    for (TetId t : cav.tets) m_.tet_flags[t] &= static_cast<std::uint8_t>(~kTetMarked);
    cav.failure = "the cavity would cross a surface face";
    return;
  }
  // Classify the faces of the cavity tets: boundary (a new tet on it), open (no neighbour and
  // no new tet: a subfacet being replaced on the outer boundary, or a hull face whose plane
  // holds p), interior (removed; a surface face there is replaced, lost, or blocks).
  for (TetId t : cav.tets) {
    for (int f = 0; f < 4; ++f) {
      const FaceId fid = 4 * t + static_cast<FaceId>(f);
      const FaceId adj = m_.adjacent(t, f);
      const bool surf = is_surface(fid);
      if (adj == kNone) {
        if (surf && in_removed(fid)) {
          cav.open.push_back(fid);
          ++cav.replaced_faces;
        } else if (may_cross) {
          // On the full tetrahedralization a surface point can lie on the hull, or beyond it
          // by rounding: the hull faces whose plane holds it get no tet (a subfacet among them
          // is lost).
          const auto& fv = kFaceVertex[f];
          if (geom::orient3d(pt(m_.vertex(t, fv[0])), pt(m_.vertex(t, fv[1])),
                             pt(m_.vertex(t, fv[2])), p) != Sign::Negative) {
            cav.open.push_back(fid);
            if (surf) cav.lost.push_back(fid);
          } else {
            cav.boundary.push_back(fid);
          }
        } else {
          cav.boundary.push_back(fid);
        }
        continue;
      }
      const TetId n = adj >> 2;
      if (!(m_.tet_flags[n] & kTetMarked)) {
        cav.boundary.push_back(fid);
        continue;
      }
      if (!surf || t > n) continue;
      if (in_removed(fid)) {
        ++cav.replaced_faces;
      } else if (may_cross) {
        cav.lost.push_back(fid);
      } else if (cav.blocked == kNone) {
        cav.blocked = fid;
      }
    }
  }
  for (TetId t : cav.tets) m_.tet_flags[t] &= static_cast<std::uint8_t>(~kTetMarked);
  if (cav.blocked != kNone) {
    cav.failure = "the cavity would cross a surface face";
    return;
  }
  {
    std::size_t present = 0;
    for (const TriKey& k : removed_keys_) {
      const std::uint32_t ti = sf_.find(k);
      if (ti != kNone && !sf_.missing[ti]) ++present;
    }
    if (cav.replaced_faces != present && !may_cross) {
      cav.failure = "a subfacet being replaced is not inside the cavity";
      return;
    }
  }

  // Vertices on the cavity boundary (stamped), and its edges (a sorted vector, built only
  // when a subsegment is met among the cavity's edges).
  if (vstamp_.size() < m_.num_vertices()) vstamp_.resize(m_.num_vertices(), 0);
  if (++stamp_ == 0) {
    std::fill(vstamp_.begin(), vstamp_.end(), 0);
    stamp_ = 1;
  }
  bool ghost_on_boundary = false;
  for (FaceId b : cav.boundary) {
    const TetId t = b >> 2;
    for (int j : kFaceVertex[b & 3]) {
      const VertexId v = m_.vertex(t, j);
      if (v == kGhost)
        ghost_on_boundary = true;
      else
        vstamp_[v] = stamp_;
    }
  }
  bool have_edges = false;
  double nearest2 = std::numeric_limits<double>::infinity();  // squared (sqrt is monotone)
  for (TetId t : cav.tets) {
    for (int i = 0; i < 4; ++i) {
      const VertexId v = m_.vertex(t, i);
      if (v != kGhost) nearest2 = std::min(nearest2, geom::norm2(geom::sub(pt(v), p)));
      if (v == kGhost ? !ghost_on_boundary : vstamp_[v] != stamp_) {
        // In the crossing mode the cavity is exact, so this is a point on a vertex (e.g. the
        // shared centre of two cocircular subfacets, one already split): try another point.
        cav.not_located = may_cross;
        cav.failure = "the cavity would swallow a vertex";
        return;
      }
    }
    for (const auto& e : geom::kTetEdges) {
      const std::uint64_t k = edge_key(m_.vertex(t, e[0]), m_.vertex(t, e[1]));
      if (k == split_seg || !segs_.contains(k)) continue;
      if (!have_edges) {
        count_boundary_edges(cav);
        have_edges = true;
      }
      const bool kept = pair_slot(k).count > 0;
      if (kind != Kind::Segment && (!kept || seg_encroached_by(k, p, true))) {
        cav.encroached_segment = k;
        cav.has_encroached_segment = true;
        cav.failure = "the point encroaches a subsegment";
        return;
      }
      if (!kept) {
        if (!may_cross) {
          cav.failure = "the cavity would swallow a subsegment";
          return;
        }
        if (std::find(cav.lost_segments.begin(), cav.lost_segments.end(), k) ==
            cav.lost_segments.end())
          cav.lost_segments.push_back(k);
      }
    }
  }
  cav.nearest = std::sqrt(nearest2);
  if (kind == Kind::Volume) {
    for (FaceId b : cav.boundary) {
      if (!is_surface(b)) continue;
      const std::uint32_t ti = face_triangle(b);
      if (ti != kNone && tri_encroached_by(ti, p)) {
        cav.encroached_face = b;
        cav.failure = "the point encroaches a subfacet";
        return;
      }
    }
  }
  // The star must be Delaunay across its own faces too. That holds by itself where both
  // boundary faces at an edge have a neighbour outside the cavity (not in conflict); at a face
  // with nothing behind it (a non-convex domain without its outside tets) it must be tested:
  // the new tets on two boundary faces that share an edge, apex of one against the sphere of
  // the other (exact, SoS). A failure there means p encroaches that surface face. (On the
  // full tetrahedralization, hull closed by ghosts, the cavity is exactly the conflict region
  // and its star is Delaunay by Bowyer–Watson's lemma: only the manifold test is needed.)
  {
    // Edges where the boundary may be open: the rim of the open faces (the fan of p closes
    // it there).
    std::vector<std::uint64_t>& fan_edges = scratch_fan_edges_;
    fan_edges.clear();
    for (FaceId x : cav.open) {
      const TetId t = x >> 2;
      const auto& fv = kFaceVertex[x & 3];
      const VertexId w[3] = {m_.vertex(t, fv[0]), m_.vertex(t, fv[1]), m_.vertex(t, fv[2])};
      for (int k = 0; k < 3; ++k) fan_edges.push_back(edge_key(w[k], w[(k + 1) % 3]));
    }
    std::sort(fan_edges.begin(), fan_edges.end());
    // On the full tetrahedralization only the manifold test is made: by hashing, and by the
    // sorted scan below (which names the failure) only when the count finds something wrong.
    std::vector<EdgeUse>& uses = scratch_uses_;
    if (!(full_ && star_is_closed_manifold(cav, fan_edges, have_edges))) {
      uses.clear();
      for (FaceId b : cav.boundary) {
        const TetId t = b >> 2;
        const auto& fv = kFaceVertex[b & 3];
        const VertexId w[3] = {m_.vertex(t, fv[0]), m_.vertex(t, fv[1]), m_.vertex(t, fv[2])};
        for (int k = 0; k < 3; ++k)
          uses.push_back({edge_key(w[k], w[(k + 1) % 3]), b, w[(k + 2) % 3]});
      }
      std::sort(uses.begin(), uses.end());
      for (std::size_t i = 0; i < uses.size();) {
        std::size_t j = i;
        while (j < uses.size() && uses[j].key == uses[i].key) ++j;
        const std::size_t c = j - i;
        if (c > 2) {
          cav.failure = "the cavity boundary is not a manifold";
          return;
        }
        if (c == 1 && !std::binary_search(fan_edges.begin(), fan_edges.end(), uses[i].key)) {
          cav.failure = "the cavity boundary is not closed";
          return;
        }
        if (c == 2 && !full_) {
          const FaceId b = uses[i].face;
          const VertexId x = uses[i + 1].apex;
          const TetId t = b >> 2;
          const double* q[4];
          std::uint64_t id[4];
          for (int k = 0; k < 4; ++k) {
            const bool is_p = k == int(b & 3);
            q[k] = is_p ? p : pt(m_.vertex(t, k));
            id[k] = is_p ? pid : m_.vertex(t, k);
          }
          if (geom::insphere_sos(q[0], q[1], q[2], q[3], pt(x), id[0], id[1], id[2], id[3], x) ==
              Sign::Positive) {
            const FaceId s0 = uses[i].face, s1 = uses[i + 1].face;
            const FaceId surf = is_surface(s0) ? s0 : is_surface(s1) ? s1 : kNone;
            if (surf != kNone) {
              cav.blocked = surf;
              cav.failure = "the point encroaches a surface face of its cavity";
            } else {
              cav.failure = "the star of the point would not be Delaunay";
            }
            return;
          }
        }
        i = j;
      }
    }
  }
  // Visibility: every new tet (a boundary face with p) positively oriented.
  for (FaceId b : cav.boundary) {
    const TetId t = b >> 2;
    if (m_.is_ghost(t) && (b & 3) != 3) continue;  // a new ghost tet
    const double* q[4];
    for (int i = 0; i < 4; ++i) q[i] = i == int(b & 3) ? p : pt(m_.vertex(t, i));
    if (geom::orient3d(q[0], q[1], q[2], q[3]) != Sign::Positive) {
      if (is_surface(b)) {
        // p lies behind a surface face of a tet it conflicts with (reached around a reflex
        // edge of the domain): that subfacet is not Delaunay with p, i.e. encroached.
        cav.blocked = b;
        cav.failure = "the point lies behind a surface face of its cavity";
      } else {
        cav.failure = "a cavity face is not visible from the point";
      }
      return;
    }
  }
}

void Refiner::count_boundary_edges(const Cavity& cav) {
  pair_reset(3 * cav.boundary.size());
  for (FaceId b : cav.boundary) {
    const TetId t = b >> 2;
    const auto& fv = kFaceVertex[b & 3];
    const VertexId w[3] = {m_.vertex(t, fv[0]), m_.vertex(t, fv[1]), m_.vertex(t, fv[2])};
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t key = edge_key(w[k], w[(k + 1) % 3]);
      PairSlot& sl = pair_slot(key);
      if (sl.count == 0) sl.key = key;
      ++sl.count;
    }
  }
}

bool Refiner::star_is_closed_manifold(const Cavity& cav,
                                      const std::vector<std::uint64_t>& fan_edges, bool counted) {
  if (!counted) count_boundary_edges(cav);
  for (const PairSlot& sl : pair_table_) {
    if (sl.count == 0 || sl.count == 2) continue;
    if (sl.count > 2 || !std::binary_search(fan_edges.begin(), fan_edges.end(), sl.key))
      return false;
  }
  return true;
}

}  // namespace delmesh::refine_detail
