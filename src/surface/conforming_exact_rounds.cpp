/// \file
/// Conforming surface: the exact rounds. The Delaunay tetrahedralization of all points decides
/// (exact, SoS) which subsegments and triangles are missing; flips resolve cospherical ties, the
/// rest is split. docs/surface.md, "Refinement" 3.

#include <algorithm>
#include <exception>
#include <string>

#include "delmesh/geom/predicates.hpp"
#include "surface/conforming_surface_impl.hpp"

namespace delmesh::conforming {

void Conformer::build_vertex_tets(const TetMesh& m) {
  dt_ = &m;
  const std::size_t nv = xyz_.size() / 3;
  vt_start_.assign(nv + 1, 0);
  const std::size_t slots = m.num_tet_slots();
  for (std::size_t t = 0; t < slots; ++t) {
    if (m.is_deleted(TetId(t)) || m.is_ghost(TetId(t))) continue;
    for (int i = 0; i < 4; ++i) ++vt_start_[m.tet_vertices[4 * t + i] + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) vt_start_[v + 1] += vt_start_[v];
  vt_tets_.resize(vt_start_[nv]);
  std::vector<u32> fill(vt_start_.begin(), vt_start_.end() - 1);
  for (std::size_t t = 0; t < slots; ++t) {
    if (m.is_deleted(TetId(t)) || m.is_ghost(TetId(t))) continue;
    for (int i = 0; i < 4; ++i) vt_tets_[fill[m.tet_vertices[4 * t + i]]++] = u32(t);
  }
}

bool Conformer::is_edge(u32 a, u32 b) const {
  if (vt_start_[a + 1] - vt_start_[a] > vt_start_[b + 1] - vt_start_[b]) std::swap(a, b);
  for (u32 k = vt_start_[a]; k < vt_start_[a + 1]; ++k) {
    const VertexId* v = &dt_->tet_vertices[4 * std::size_t(vt_tets_[k])];
    if (v[0] == b || v[1] == b || v[2] == b || v[3] == b) return true;
  }
  return false;
}

bool Conformer::is_face(u32 a, u32 b, u32 c) const {
  for (u32 k = vt_start_[a]; k < vt_start_[a + 1]; ++k) {
    const VertexId* v = &dt_->tet_vertices[4 * std::size_t(vt_tets_[k])];
    const bool hb = v[0] == b || v[1] == b || v[2] == b || v[3] == b;
    const bool hc = v[0] == c || v[1] == c || v[2] == c || v[3] == c;
    if (hb && hc) return true;
  }
  return false;
}

/// The face 4t+f holding {a, b, c} in the first tet of a's list that has b and c (the lists
/// are in tet order: the real tet of smaller id), or kNo.
u32 Conformer::face_of(u32 a, u32 b, u32 c) const {
  for (u32 k = vt_start_[a]; k < vt_start_[a + 1]; ++k) {
    const u32 t = vt_tets_[k];
    const VertexId* v = &dt_->tet_vertices[4 * std::size_t(t)];
    const bool hb = v[0] == b || v[1] == b || v[2] == b || v[3] == b;
    const bool hc = v[0] == c || v[1] == c || v[2] == c || v[3] == c;
    if (!(hb && hc)) continue;
    for (u32 f = 0; f < 4; ++f) {
      if (v[f] != a && v[f] != b && v[f] != c) return 4 * t + f;
    }
  }
  return kNo;
}

bool Conformer::try_flip(u32 pid, u32 t, u32 e) {
  Patch& p = patches_[pid];
  const u32 ad = p.adj[3 * t + e];
  if (ad == kNo || p.tseg[3 * t + e] != kNo) return false;
  const u32 t2 = ad / 3, e2 = ad % 3;
  const u32 c = p.tri[3 * t + e], a = p.tri[3 * t + (e + 1) % 3], b = p.tri[3 * t + (e + 2) % 3];
  const u32 d = p.tri[3 * t2 + e2];
  double xa[2], xb[2], xc[2], xd[2];
  xy_of(p, a, xa);
  xy_of(p, b, xb);
  xy_of(p, c, xc);
  xy_of(p, d, xd);
  if (geom::orient2d(xa, xd, xc) != Sign::Positive ||
      geom::orient2d(xd, xb, xc) != Sign::Positive) {
    return false;
  }
  if (!is_face(a, d, c) || !is_face(d, b, c)) return false;
  const u32 n1 = p.adj[3 * t + (e + 1) % 3], s1 = p.tseg[3 * t + (e + 1) % 3];      // (b,c)
  const u32 n2 = p.adj[3 * t + (e + 2) % 3], s2 = p.tseg[3 * t + (e + 2) % 3];      // (c,a)
  const u32 n3 = p.adj[3 * t2 + (e2 + 1) % 3], s3 = p.tseg[3 * t2 + (e2 + 1) % 3];  // (a,d)
  const u32 n4 = p.adj[3 * t2 + (e2 + 2) % 3], s4 = p.tseg[3 * t2 + (e2 + 2) % 3];  // (d,b)
  auto set = [&](u32 x, int k, u32 v, u32 nb, u32 sg) {
    p.tri[3 * x + k] = v;
    p.adj[3 * x + k] = nb;
    p.tseg[3 * x + k] = sg;
    if (nb != kNo && nb != 3 * t && nb != 3 * t2 + 1) p.adj[nb] = 3 * x + u32(k);
  };
  // t = (a, d, c), t2 = (d, b, c)
  set(t, 0, a, 3 * t2 + 1, kNo);
  set(t, 1, d, n2, s2);
  set(t, 2, c, n3, s3);
  set(t2, 0, d, n1, s1);
  set(t2, 1, b, 3 * t + 0, kNo);
  set(t2, 2, c, n4, s4);
  if (p.facets.size() > 1) {
    for (u32 x : {t, t2}) {
      double q0[2], q1[2], q2[2];
      xy_of(p, p.tri[3 * x], q0);
      xy_of(p, p.tri[3 * x + 1], q1);
      xy_of(p, p.tri[3 * x + 2], q2);
      const double q[2] = {(q0[0] + q1[0] + q2[0]) / 3, (q0[1] + q1[1] + q2[1]) / 3};
      p.tri_facet[x] = locate_facet(p, q);
    }
  }
  if (!p.memo.empty()) p.memo[t].since = p.memo[t2].since = kNo;
  ++out_.stats.flips;
  return true;
}

void Conformer::exact_rounds() {
  std::vector<u32> splits;
  std::vector<std::pair<u32, u32>> candidates;
  const std::size_t max_rounds = 64;
  for (std::size_t round = 0;; ++round) {
    if (round >= max_rounds) {
      throw ConformingError("conforming_surface: no conforming surface after " +
                            std::to_string(max_rounds) + " Delaunay rounds; " + concentration());
    }
    triangulate_dirty();
    const auto t0 = Clock::now();
    try {
      out_.delaunay = delaunay(xyz_);
    } catch (const std::exception& e) {
      throw ConformingError(
          std::string("conforming_surface: Delaunay tetrahedralization failed: ") + e.what());
    }
    out_.stats.delaunay_seconds += seconds_since(t0);
    ++out_.stats.rounds;
    if (opt_.progress) opt_.progress("conform", out_.stats.rounds, 0);
    build_vertex_tets(out_.delaunay.mesh);
    for (u32 s = 0; s < subs_.size(); ++s) {
      if (!is_edge(subs_[s].u, subs_[s].v)) splits.push_back(s);
    }
    candidates.clear();
    for (u32 pid = 0; pid < patches_.size(); ++pid) {
      Patch& p = patches_[pid];
      for (u32 t = 0; 3 * t < p.tri.size(); ++t) {
        const u32* v = &p.tri[3 * t];
        if (is_face(v[0], v[1], v[2])) continue;
        bool flipped = false;
        for (u32 e = 0; e < 3 && !flipped; ++e) flipped = try_flip(pid, t, e);
        if (!flipped) candidates.push_back({pid, t});
      }
    }
    // Flips may have fixed triangles listed earlier; keep only those still missing.
    std::erase_if(candidates, [&](const std::pair<u32, u32>& c) {
      const u32* v = &patches_[c.first].tri[3 * c.second];
      return is_face(v[0], v[1], v[2]);
    });
    if (splits.empty() && candidates.empty()) return;
    rebuild_grids();
    const std::size_t before = steiner_;
    if (splits.empty()) {
      insert_facet_points(candidates, splits);
    } else {
      // Subsegments first; triangles whose subsegments are all present get their point.
      std::erase_if(candidates, [&](const std::pair<u32, u32>& c) {
        const Patch& p = patches_[c.first];
        for (int e = 0; e < 3; ++e) {
          const u32 s = p.tseg[3 * c.second + e];
          if (s != kNo && std::binary_search(splits.begin(), splits.end(), s)) return true;
        }
        return false;
      });
      insert_facet_points(candidates, splits);
    }
    apply_splits(splits);
    if (steiner_ == before) {
      // Every candidate was rejected (a duplicate circumcentre, a walk that gave up): insert
      // the centroid of the first missing triangle of each patch instead.
      std::vector<char> done(patches_.size(), 0);
      for (auto [pid, t] : candidates) {
        if (done[pid]) continue;
        done[pid] = 1;
        Patch& p = patches_[pid];
        const double* a = &xyz_[3 * std::size_t(p.tri[3 * t])];
        const double* b = &xyz_[3 * std::size_t(p.tri[3 * t + 1])];
        const double* c = &xyz_[3 * std::size_t(p.tri[3 * t + 2])];
        const double g[3] = {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3,
                             (a[2] + b[2] + c[2]) / 3};
        p.points.push_back(add_point(g, SurfacePointKind::Facet));
        p.dirty = true;
        ++p.steiner;
        ++out_.stats.facet_splits;
      }
      if (steiner_ == before) {
        throw ConformingError("conforming_surface: stuck: missing subsegments cannot be split; " +
                              concentration());
      }
      check_limit();
    }
    local_pass();
  }
}

}  // namespace delmesh::conforming
