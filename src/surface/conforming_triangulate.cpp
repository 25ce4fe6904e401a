/// \file
/// Conforming surface: a patch's 2D constrained Delaunay triangulation (cdt2d), its region by
/// parity or hole seeds, and what a re-triangulation keeps of the last one (Safe verdicts, the
/// facets of triangles). docs/surface.md, "Triangulation of a patch".

#include <algorithm>
#include <span>
#include <string>

#include "delmesh/geom/predicates.hpp"
#include "surface/cdt2d_impl.hpp"
#include "surface/conforming_surface_impl.hpp"

namespace delmesh::conforming {

void Conformer::carry_memos(Patch& p) {
  const std::size_t nt = p.tri.size() / 3, old = old_memo_.size();
  p.memo.assign(nt, SafeMemo{});
  if (old == 0) return;
  // Safe verdicts of triangles that are still there (same vertices in the same order, so the
  // same test): the verdict depends on the points, not on the rest of the triangulation.
  auto key = [](const u32* v) { return (std::uint64_t(v[0]) << 32) | v[1]; };
  if (old <= 8) {
    for (std::size_t t = 0; t < nt; ++t) {
      const u32* v = &p.tri[3 * t];
      for (std::size_t k = 0; k < old; ++k) {
        const u32* w = &old_tri_[3 * k];
        if (v[0] == w[0] && v[1] == w[1] && v[2] == w[2]) {
          p.memo[t] = old_memo_[k];
          break;
        }
      }
    }
    return;
  }
  old_keys_.clear();
  for (std::size_t k = 0; k < old; ++k) {
    if (old_memo_[k].since == kNo) continue;
    old_keys_.push_back({key(&old_tri_[3 * k]), old_tri_[3 * k + 2], u32(k)});
  }
  std::sort(old_keys_.begin(), old_keys_.end(),
            [](const OldKey& x, const OldKey& y) { return x.k != y.k ? x.k < y.k : x.c < y.c; });
  for (std::size_t t = 0; t < nt; ++t) {
    const u32* v = &p.tri[3 * t];
    const OldKey q{key(v), v[2], 0};
    auto it = std::lower_bound(
        old_keys_.begin(), old_keys_.end(), q,
        [](const OldKey& x, const OldKey& y) { return x.k != y.k ? x.k < y.k : x.c < y.c; });
    if (it != old_keys_.end() && it->k == q.k && it->c == q.c) p.memo[t] = old_memo_[it->index];
  }
}

/// The facet of each triangle of a patch of several facets: kept from the last triangulation
/// for a triangle that is still there (the same vertices in the same order, so the same
/// centroid and the same answer from locate_facet), looked up for the others.
void Conformer::carry_facets(Patch& p) {
  const std::size_t nt = p.tri.size() / 3, old = old_tri_.size() / 3;
  if (old == 0 || old_tri_facet_.size() != old) {
    assign_facets(p, 0);
    return;
  }
  auto key = [](const u32* v) { return (std::uint64_t(v[0]) << 32) | v[1]; };
  auto less = [](const OldKey& x, const OldKey& y) { return x.k != y.k ? x.k < y.k : x.c < y.c; };
  old_keys_.clear();
  for (std::size_t k = 0; k < old; ++k) {
    old_keys_.push_back({key(&old_tri_[3 * k]), old_tri_[3 * k + 2], u32(k)});
  }
  std::sort(old_keys_.begin(), old_keys_.end(), less);
  for (std::size_t t = 0; t < nt; ++t) {
    const u32* v = &p.tri[3 * t];
    const OldKey q{key(v), v[2], 0};
    auto it = std::lower_bound(old_keys_.begin(), old_keys_.end(), q, less);
    if (it != old_keys_.end() && it->k == q.k && it->c == q.c) {
      p.tri_facet[t] = old_tri_facet_[it->index];
      continue;
    }
    double a[2], b[2], c[2];
    xy_of(p, v[0], a);
    xy_of(p, v[1], b);
    xy_of(p, v[2], c);
    const double centroid[2] = {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3};
    p.tri_facet[t] = locate_facet(p, centroid);
  }
}

void Conformer::triangulate(u32 pid) {
  Patch& p = patches_[pid];
  // The old triangles and their last tests, for carry_memos().
  // Copies, so each patch keeps its own arrays' memory.
  old_tri_.assign(p.tri.begin(), p.tri.end());
  if (p.facets.size() > 1) old_tri_facet_.assign(p.tri_facet.begin(), p.tri_facet.end());
  if (p.memo.size() == p.tri.size() / 3) {
    old_memo_.assign(p.memo.begin(), p.memo.end());
  } else {
    old_memo_.clear();
  }
  p.memo.clear();
  ++stamp_now_;
  // Scratch buffers are members: most patches are tiny and re-triangulated often.
  std::vector<u32>& g = tri_g_;
  g.clear();
  auto add = [&](u32 v) {
    if (stamp_[v] != stamp_now_) {
      stamp_[v] = stamp_now_;
      local_[v] = u32(g.size());
      g.push_back(v);
    }
  };
  for (u32 v : p.points) add(v);
  for (u32 s : p.segs) {
    add(subs_[s & ~kToggleBit].u);
    add(subs_[s & ~kToggleBit].v);
  }
  // Local order = global order, so the 2D triangulator breaks cocircular ties in the same
  // index order as the kernel's SoS (most of the time with the same result: fewer flips).
  std::sort(g.begin(), g.end());
  for (std::size_t i = 0; i < g.size(); ++i) local_[g[i]] = u32(i);
  std::vector<double>& xy = tri_xy_;
  xy.resize(2 * g.size());
  for (std::size_t i = 0; i < g.size(); ++i) xy_of(p, g[i], &xy[2 * i]);
  if (g.size() == 3 && p.segs.size() == 3 && !p.holes_mode &&
      std::all_of(p.segs.begin(), p.segs.end(), [](u32 s) { return (s & kToggleBit) != 0; })) {
    // A lone triangle: no triangulator needed.
    const Sign o = geom::orient2d(&xy[0], &xy[2], &xy[4]);
    if (o != Sign::Zero) {
      p.tri = {g[0], o == Sign::Positive ? g[1] : g[2], o == Sign::Positive ? g[2] : g[1]};
      p.adj.assign(3, kNo);
      p.tseg.assign(3, kNo);
      for (u32 e = 0; e < 3; ++e) {
        const u32 x = p.tri[(e + 1) % 3], y = p.tri[(e + 2) % 3];
        for (u32 s : p.segs) {
          const Subseg& sub = subs_[s & ~kToggleBit];
          if ((sub.u == x && sub.v == y) || (sub.u == y && sub.v == x)) p.tseg[e] = s & ~kToggleBit;
        }
      }
      p.tri_facet.assign(1, p.facets[0]);
      carry_memos(p);
      p.dirty = false;
      p.checked = false;
      return;
    }
  }
  std::vector<u32>& segs = tri_segs_;
  segs.resize(2 * p.segs.size());
  for (std::size_t i = 0; i < p.segs.size(); ++i) {
    const Subseg& s = subs_[p.segs[i] & ~kToggleBit];
    segs[2 * i] = local_[s.u];
    segs[2 * i + 1] = local_[s.v];
  }
  auto where = [&] {  // built only for a message
    return "conforming_surface: facet " + std::to_string(p.facets[0]) +
           (p.facets.size() > 1
                ? " (patch of " + std::to_string(p.facets.size()) + " coplanar facets)"
                : std::string());
  };
  surface::Cdt2dResult& cdt = tri_cdt_;
  try {
    surface::cdt2d_into(
        xy, segs,
        p.holes_mode && p.holes != kNo
            ? std::span<const double>(hole_xy_.data() + hole_start_[p.holes],
                                      hole_start_[p.holes + 1] - hole_start_[p.holes])
            : std::span<const double>(),
        surface::Cdt2dOptions{}, cdt);
  } catch (const surface::Cdt2dError& e) {
    throw ConformingError(where() + ": triangulation failed: " + e.what());
  }
  for (std::size_t i = 0; i < g.size(); ++i) {
    const u32 r = cdt.representative[i];
    if (r != i) {
      throw ConformingError(where() + ": points " + std::to_string(g[r]) + " " +
                            point_text(&xyz_[3 * std::size_t(g[r])]) + " and " +
                            std::to_string(g[i]) + " " + point_text(&xyz_[3 * std::size_t(g[i])]) +
                            " coincide in the facet's plane");
    }
  }
  const std::size_t nt = cdt.triangles.size() / 3;
  if (cdt.collinear || nt == 0) throw ConformingError(where() + ": nothing to triangulate");
  auto seg_id = [&](u32 s) { return s == kNo ? kNo : (p.segs[s] & ~kToggleBit); };
  auto toggles = [&](u32 s) { return s != kNo && (p.segs[s] & kToggleBit) != 0; };
  std::vector<char>& keep = tri_keep_;
  keep.assign(nt, 1);
  if (!p.holes_mode) {
    std::vector<signed char>& state = tri_state_;
    state.assign(nt, -1);
    std::vector<u32>& stack = tri_stack_;
    stack.clear();
    for (std::size_t t = 0; t < nt; ++t) {
      for (int e = 0; e < 3 && state[t] < 0; ++e) {
        if (cdt.adjacency[3 * t + e] != kNo) continue;
        state[t] = toggles(cdt.edge_segment[3 * t + e]) ? 1 : 0;
        stack.push_back(u32(t));
        while (!stack.empty()) {
          const u32 x = stack.back();
          stack.pop_back();
          for (int k = 0; k < 3; ++k) {
            const u32 a = cdt.adjacency[3 * x + k];
            if (a == kNo || state[a / 3] >= 0) continue;
            state[a / 3] =
                static_cast<signed char>(state[x] ^ (toggles(cdt.edge_segment[3 * x + k]) ? 1 : 0));
            stack.push_back(a / 3);
          }
        }
      }
    }
    for (std::size_t t = 0; t < nt; ++t) keep[t] = state[t] == 1;
  }
  std::vector<u32>& renum = tri_renum_;
  renum.assign(nt, kNo);
  u32 kept = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    if (keep[t]) renum[t] = kept++;
  }
  if (kept == 0) throw ConformingError(where() + ": no part of the facet is left");
  p.tri.resize(3 * std::size_t(kept));
  p.adj.resize(3 * std::size_t(kept));
  p.tseg.resize(3 * std::size_t(kept));
  for (std::size_t t = 0; t < nt; ++t) {
    if (!keep[t]) continue;
    const std::size_t o = 3 * std::size_t(renum[t]);
    for (int e = 0; e < 3; ++e) {
      p.tri[o + e] = g[cdt.triangles[3 * t + e]];
      const u32 a = cdt.adjacency[3 * t + e];
      p.adj[o + e] = a == kNo || renum[a / 3] == kNo ? kNo : 3 * renum[a / 3] + a % 3;
      p.tseg[o + e] = seg_id(cdt.edge_segment[3 * t + e]);
    }
  }
  p.tri_facet.assign(kept, p.facets[0]);
  if (p.facets.size() > 1) carry_facets(p);
  carry_memos(p);
  p.dirty = false;
  p.checked = false;
}

void Conformer::triangulate_dirty() {
  const auto t0 = Clock::now();
  std::size_t done = 0;
  for (u32 pid = 0; pid < patches_.size(); ++pid) {
    if (!patches_[pid].dirty) continue;
    triangulate(pid);
    if (opt_.progress && (++done % 4096) == 0) opt_.progress("triangulate", done, 0);
  }
  out_.stats.triangulate_seconds += seconds_since(t0);
}

}  // namespace delmesh::conforming
