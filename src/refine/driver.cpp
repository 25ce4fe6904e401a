// The driver: the queues served in order, relabelling, the end checks and the result, and
// refine() with its restart in the conservative mode.

#include <chrono>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "mesh/stopwatch.hpp"
#include "refine/refiner.hpp"
#include "volume/compact.hpp"

namespace delmesh::refine_detail {

void Refiner::push_tet(TetId t) {
  tet_bits_[t] &= static_cast<std::uint8_t>(~kGood);
  if (is_outside(t)) return;
  const double b = badness(t);
  if (b <= 1 && !badness_needs_region_) tet_bits_[t] |= kGood;
  if (b > 1) {
    tets_.push(queue_item(b, t));
  } else if (opt_.sliver_dihedral_degrees > 0) {
    const double angle = min_dihedral_of(t);
    if (angle < opt_.sliver_dihedral_degrees)
      slivers_.push(queue_item(opt_.sliver_dihedral_degrees - angle, t));
  }
}

void Refiner::mark_missing(std::uint32_t ti) {
  if (sf_.dead[ti] || sf_.missing[ti]) return;
  sf_.missing[ti] = 1;
  ++pending_missing_;
  ++st_.lost_subfacets;
  miss_queue_.push_back(ti);
}

void Refiner::mark_segment_missing(std::uint64_t s) {
  const std::uint32_t* it = segs_.index.find(s);
  if (!it || segs_.missing[*it]) return;
  segs_.missing[*it] = 1;
  ++pending_missing_;
  ++st_.lost_subsegments;
  seg_queue_.push_back({s, edge_key_lo(s), 0});
}

/// Queue the new tets that are bad (or slivers). Subsegments and subfacets are not split
/// because some vertex lies in their diametral sphere: only a candidate point that would
/// encroach one (or a cavity that lost one) leads to its split, as in TetGen. The surface
/// stays a subset of the tetrahedralization by recovery, not by keeping every subfacet's
/// sphere empty, which on curved surfaces of feature edges multiplies the points many times.
void Refiner::push_new_tets() {
  for (TetId t : new_tets_) push_tet(t);
}

void Refiner::relabel() {
  std::vector<TetId> comp, seeds;
  std::vector<TetId> visited;
  std::map<std::int32_t, std::size_t> votes;
  for (TetId s : dirty_list_) {
    if (s >= m_.num_tet_slots() || m_.is_deleted(s) || !(tet_bits_[s] & kDirty)) continue;
    if (m_.tet_flags[s] & kTetMarked) continue;
    comp.assign(1, s);
    m_.tet_flags[s] |= kTetMarked;
    votes.clear();
    for (std::size_t i = 0; i < comp.size(); ++i) {
      const TetId t = comp[i];
      for (int f = 0; f < 4; ++f) {
        const FaceId fid = 4 * t + static_cast<FaceId>(f);
        const FaceId adj = m_.adjacent(t, f);
        if (is_surface(fid)) {
          const std::uint32_t ti = face_triangle(fid);
          if (ti != kNone) ++votes[sf_.sides[ti][face_side(fid, ti)]];
          continue;
        }
        if (adj == kNone) {
          ++votes[kOutsideRegion];
          continue;
        }
        const TetId n = adj >> 2;
        if (!(tet_bits_[n] & kDirty)) {
          ++votes[m_.tet_region[n]];
          continue;
        }
        if (m_.tet_flags[n] & kTetMarked) continue;
        m_.tet_flags[n] |= kTetMarked;
        comp.push_back(n);
      }
    }
    if (votes.size() > 1) ++st_.label_conflicts;
    if (!votes.empty()) {
      std::int32_t best = votes.begin()->first;
      std::size_t most = 0;
      for (const auto& [region, count] : votes)
        if (count > most) {
          most = count;
          best = region;
        }
      for (TetId t : comp) m_.tet_region[t] = best;
    }
    visited.insert(visited.end(), comp.begin(), comp.end());
  }
  for (TetId t : visited) {
    m_.tet_flags[t] &= static_cast<std::uint8_t>(~kTetMarked);
    tet_bits_[t] &= static_cast<std::uint8_t>(~kDirty);
    push_tet(t);
  }
  dirty_list_.clear();
}

bool Refiner::run() {
  const auto t0 = std::chrono::steady_clock::now();
  set_up();

  // Initial queues: encroached subsegments and subfacets, then bad tets.
  new_tets_.clear();
  for (TetId t = 0; t < m_.num_tet_slots(); ++t)
    if (!m_.is_deleted(t)) new_tets_.push_back(t);
  push_new_tets();
  new_tets_.clear();

  std::unordered_map<std::uint32_t, int> attempts;  // splits tried per lost subfacet
  std::size_t last_report = 0;
  while (!failed_) {
    const bool limit = inserted_ >= opt_.max_steiner_points;
    if (limit && pending_missing_ == 0) {
      if (!dirty_list_.empty()) relabel();
      st_.steiner_limit_reached = true;
      break;
    }
    if (opt_.progress && inserted_ >= last_report + 1000) {
      last_report = inserted_;
      opt_.progress(inserted_, tets_.size());
    }
    if (!seg_queue_.empty()) {
      const SegItem it = seg_queue_.back();
      seg_queue_.pop_back();
      const std::uint32_t* si = segs_.index.find(it.key);
      if (!si) continue;
      if (limit && !segs_.missing[*si]) continue;
      level_ = it.level;
      split_segment(it.key, point_floor({edge_key_lo(it.key), edge_key_hi(it.key), it.v}, 0), 0,
                    nullptr);
      level_ = 0;
      continue;
    }
    if (!miss_queue_.empty()) {
      const std::uint32_t ti = miss_queue_.back();
      miss_queue_.pop_back();
      if (sf_.dead[ti] || !sf_.missing[ti]) continue;
      const std::uint32_t* v = sf_.vertices(ti);
      std::string why_lost;
      split_facet(ti, point_floor({v[0], v[1], v[2]}, 0), 0, &why_lost);
      if (!failed_ && !sf_.dead[ti] && sf_.missing[ti]) {
        if (++attempts[ti] > 8)
          fail("lost subfacet " + std::to_string(ti) + " still lost after 8 attempts: " + why_lost);
        else
          miss_queue_.insert(miss_queue_.begin(), ti);  // after the splits it queued
      }
      continue;
    }
    if (pending_missing_ > 0) {
      fail("a lost subfacet is queued nowhere");  // cannot happen, but never go on unsure
      break;
    }
    if (!dirty_list_.empty()) {
      relabel();
      continue;
    }
    if (limit) continue;
    if (!tri_queue_.empty()) {
      const TriItem it = tri_queue_.back();
      tri_queue_.pop_back();
      if (sf_.dead[it.ti]) continue;
      const std::uint32_t* v = sf_.vertices(it.ti);
      level_ = it.level;
      split_facet(it.ti, point_floor({v[0], v[1], v[2]}, 0), 0, nullptr);
      level_ = 0;
      continue;
    }
    if (tets_.empty()) {
      // Sliver-aware: good tets below the sliver angle, when their circumcentre can go in as
      // it is, at most as many points as the mesh had when this phase began.
      if (slivers_.empty()) break;
      if (sliver_budget_ == kNoBudget) sliver_budget_ = m_.num_vertices();
      if (st_.sliver_points >= sliver_budget_) break;
      const QueueItem item = slivers_.top();
      slivers_.pop();
      const TetId t = item.tet;
      if (!still_queued_tet(item)) continue;
      std::string why;
      split_tet(t, &why, /*sliver=*/true);
      continue;
    }
    const QueueItem item = tets_.top();
    tets_.pop();
    const TetId t = item.tet;
    // The badness of an unchanged tet changes only with its region's volume bound (relabel()
    // may move it); without volume bounds or sizes it is the priority it was queued with.
    if (!still_queued_tet(item) || (badness_needs_region_ && badness(t) <= 1)) continue;
    std::string why;
    const std::size_t queued = seg_queue_.size() + tri_queue_.size() + miss_queue_.size();
    if (split_tet(t, &why)) {
      if (!m_.is_deleted(t)) {
        if ((tet_gen_[t] & kGenMask) == item.gen) push_tet(t);
      }
    } else if (seg_queue_.size() + tri_queue_.size() + miss_queue_.size() > queued &&
               item.retries < kMaxDeferrals) {
      QueueItem again = item;  // its split waits for the subfacets queued in front of it
      ++again.retries;
      tets_.push(again);
    } else {
      // The split failed, so nothing was inserted: t is still the queued tet.
      std::array<VertexId, 4> q{m_.vertex(t, 0), m_.vertex(t, 1), m_.vertex(t, 2), m_.vertex(t, 3)};
      std::sort(q.begin(), q.end());
      const auto [at, added] =
          reasons_.try_emplace(q, static_cast<std::uint32_t>(reason_texts_.size()));
      if (added)
        reason_texts_.push_back(std::move(why));
      else
        reason_texts_[*at] = std::move(why);
    }
  }
  if (failed_) return false;
  if (crossing_ && !regions_bounded_by_surface()) return false;
  if (opt_.progress) opt_.progress(inserted_, tets_.size());
  finish();
  st_.seconds = seconds_since(t0);
  return true;
}

bool Refiner::regions_bounded_by_surface() {
  if (pending_missing_ != 0) {
    fail("a subfacet is still lost at the end");
    return false;
  }
  for (TetId t = 0; t < m_.num_tet_slots(); ++t) {
    if (m_.is_deleted(t) || is_outside(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const FaceId fid = 4 * t + static_cast<FaceId>(f);
      const FaceId adj = m_.adjacent(t, f);
      const std::int32_t other = adj == kNone ? kOutsideRegion : m_.tet_region[adj >> 2];
      if (other != m_.tet_region[t] && !is_surface(fid)) {
        const TriKey k = face_key(fid);
        fail("regions " + std::to_string(m_.tet_region[t]) + " and " + std::to_string(other) +
             " meet across face (" + std::to_string(k[0]) + "," + std::to_string(k[1]) + "," +
             std::to_string(k[2]) + "), which is no surface triangle");
        return false;
      }
    }
  }
  return true;
}

void Refiner::finish() {
  // Remaining bad tets, with reasons.
  for (TetId t = 0; t < m_.num_tet_slots(); ++t) {
    if (m_.is_deleted(t) || is_outside(t) || (tet_bits_[t] & kGood)) continue;
    double ratio = 0;
    if (badness(t, &ratio) <= 1) continue;
    ++st_.remaining_bad;
    if (st_.remaining.size() >= kMaxListed) continue;
    RemainingBadTet rb;
    for (int i = 0; i < 4; ++i) rb.vertices[i] = m_.vertex(t, i);
    rb.radius_edge = ratio;
    std::array<VertexId, 4> q = rb.vertices;
    std::sort(q.begin(), q.end());
    const std::uint32_t* it = reasons_.find(q);
    std::string why = it != nullptr               ? reason_texts_[*it]
                      : st_.steiner_limit_reached ? std::string("Steiner point limit reached")
                                                  : std::string("left after its split");
    const Vec3 cen = geom::scale(geom::add(geom::add(Vec3{pt(q[0])[0], pt(q[0])[1], pt(q[0])[2]},
                                                     Vec3{pt(q[1])[0], pt(q[1])[1], pt(q[1])[2]}),
                                           geom::add(Vec3{pt(q[2])[0], pt(q[2])[1], pt(q[2])[2]},
                                                     Vec3{pt(q[3])[0], pt(q[3])[1], pt(q[3])[2]})),
                                 0.25);
    rb.reason = why + angle_note(cen.data());
    st_.remaining.push_back(std::move(rb));
  }

  // The outside tets go; their domain neighbours see kNone.
  for (TetId t = 0; t < m_.num_tet_slots(); ++t) {
    if (m_.is_deleted(t) || !is_outside(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const FaceId adj = m_.adjacent(t, f);
      if (adj != kNone && !is_outside(adj >> 2)) m_.tet_adjacent[adj] = kNone;
    }
    m_.delete_tet(t);
  }
  // Compact: tets (face markers follow), surface triangles, subsegments.
  volume_detail::compact_tets(r_);
  for (VertexId v = 0; v < m_.num_vertices(); ++v)
    if (m_.vertex_tet[v] != kNone && m_.vertex_tet[v] >= m_.num_tet_slots())
      m_.vertex_tet[v] = kNone;
  {
    // Only the surface triangles that bound a region stay (those between two outside tets, in
    // a volume hole or outside the domain, are dropped as mesh() drops them).
    std::vector<std::uint8_t> bounds(r_.surface_facet.size(), 0);
    for (TetId t = 0; t < m_.num_tet_slots(); ++t)
      for (int f = 0; f < 4; ++f) {
        const FaceId fid = 4 * t + static_cast<FaceId>(f);
        if (!is_surface(fid)) continue;
        const std::uint32_t ti = face_triangle(fid);
        if (ti != kNone) bounds[ti] = 1;
      }
    std::vector<std::uint32_t> tris, facets;
    for (std::size_t i = 0; i < r_.surface_facet.size(); ++i) {
      if (sf_.dead[i] || !bounds[i]) continue;
      tris.insert(tris.end(), r_.surface_triangles.begin() + 3 * i,
                  r_.surface_triangles.begin() + 3 * i + 3);
      facets.push_back(sf_.facet(i));
    }
    r_.surface_triangles.swap(tris);
    r_.surface_facet.swap(facets);
  }
  {
    std::vector<std::uint32_t> segs;
    for (std::size_t i = 0; i < segs_.dead.size(); ++i)
      if (!segs_.dead[i]) segs.insert(segs.end(), {r_.segments[2 * i], r_.segments[2 * i + 1]});
    r_.segments.swap(segs);
  }
  // Regions' counts and volumes; the result's stats.
  volume_detail::recount_regions(r_);
  st_.tets_after = m_.num_live_tets();
  r_.stats.vertices = m_.num_vertices();
  r_.stats.tets = m_.num_live_tets();
  r_.stats.surface_triangles = r_.surface_facet.size();
}

}  // namespace delmesh::refine_detail

namespace delmesh {

using refine_detail::Refiner;

RefineStats refine(MeshResult& result, const RefineOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  // The full tetrahedralization from mesh(), out of the copy kept for a restart (the
  // conservative mode does without it).
  TetMesh handed = std::move(result.full_triangulation);
  result.full_triangulation = TetMesh{};
  const MeshResult original = result;
  RefineStats stats;
  {
    Refiner refiner(result, options, stats, /*crossing=*/true, &handed);
    if (refiner.run()) return stats;
  }
  // A lost subfacet could not be recovered: start over, no cavity crossing another facet.
  const std::size_t lost = stats.lost_subfacets + stats.lost_subsegments;
  const std::string reason = stats.restart_reason;
  result = original;
  stats = RefineStats{};
  stats.restart_reason = reason;
  Refiner conservative(result, options, stats, /*crossing=*/false);
  if (!conservative.run()) {
    // Not even so (a numerical accident kept a subfacet out of the mesh): leave the mesh as
    // it was, every bad tet reported.
    result = original;
    RefineStats none;
    none.remaining_bad = 0;
    RefineOptions count_only = options;
    count_only.max_steiner_points = 0;
    count_only.progress = nullptr;
    Refiner report(result, count_only, none, false);
    report.run();
    none.restarted = true;
    none.restart_reason = reason;
    none.seconds = seconds_since(t0);
    return none;
  }
  stats.restarted = true;
  stats.lost_before_restart = lost;
  stats.seconds = seconds_since(t0);
  return stats;
}

}  // namespace delmesh
