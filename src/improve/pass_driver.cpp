// The pass driver of the improve layer (pass_driver.hpp): the passes over the bad tets, the
// operations tried on each, and improve().

#include "improve/pass_driver.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <utility>

#include "delmesh/geom/measures.hpp"
#include "improve/topology.hpp"
#include "volume/compact.hpp"

namespace delmesh {
namespace improve_detail {
namespace {

/// Times a tet slot is served per pass.
constexpr int kVisitsPerPass = 4;
/// Times a vertex is moved per pass: a vertex that keeps gaining a little (each move of it
/// only raises its star's worst angle) waits for the next pass.
constexpr int kMovesPerPass = 2;

}  // namespace

void Driver::run() {
  const double target = options_.min_dihedral_degrees;
  Summary s = summarize(target);
  stats_.min_dihedral_before = s.worst;
  stats_.below_before = s.below;
  stats_.bad_before = s.bad;
  bad_ceiling_ = s.bad;
  stats_.tets_before = ctx_.mesh().num_live_tets();
  while (s.bad > 0 && stats_.passes < options_.max_passes && !out_of_time()) {
    bad_bound_ = s.bad;
    const std::size_t accepted = run_pass();
    ++stats_.passes;
    const Summary after = summarize(target);
    if (options_.progress) options_.progress(stats_.passes, after.bad, after.worst);
    // A gain: fewer bad tets, or a worst angle up by more than a rounding-level wiggle.
    const bool gained = after.bad < s.bad || after.worst > s.worst + kMinAngleGain;
    s = after;
    if (accepted == 0 || !gained) break;
  }
  if (s.bad > 0 && options_.vertex_insertion && options_.compound && !out_of_time())
    s = run_compound(s);
  if (out_of_time()) stats_.time_budget_reached = stats_.bad_before > 0 && s.bad > 0;
  stats_.min_dihedral_after = s.worst;
  stats_.below_after = s.below;
  stats_.bad_after = s.bad;
}

Summary Driver::summarize(double target) {
  const TetMesh& m = ctx_.mesh();
  Summary s;
  bool any = false;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t) || m.is_ghost(t)) continue;
    const double a = ctx_.tet_angle(t);
    any = true;
    s.worst = std::min(s.worst, a);
    for (std::size_t i = 0; i < s.below.size(); ++i)
      s.below[i] += a < std::array<double, 3>{5, 10, 15}[i];
    s.bad += a < target;
  }
  if (!any) s.worst = 0;
  return s;
}

void Driver::push_bad(TetId t) {
  const TetMesh& m = ctx_.mesh();
  if (m.is_deleted(t) || m.is_ghost(t)) return;
  const double a = ctx_.tet_angle(t);
  if (a < options_.min_dihedral_degrees) queue_.push({a, t});
}

std::size_t Driver::run_pass(const std::vector<TetId>* seeds) {
  const TetMesh& m = ctx_.mesh();
  queue_ = {};
  visits_.assign(m.num_tet_slots(), 0);
  moves_.assign(m.num_vertices(), 0);
  memo_.new_pass();
  if (seeds) {
    for (const TetId t : *seeds) push_bad(t);
  } else {
    for (TetId t = 0; t < m.num_tet_slots(); ++t) push_bad(t);
  }
  std::size_t accepted = 0;
  while (!queue_.empty()) {
    if (out_of_time()) break;
    const auto [a, t] = queue_.top();
    queue_.pop();
    if (m.is_deleted(t)) continue;
    const double now = ctx_.tet_angle(t);
    if (now >= options_.min_dihedral_degrees) continue;
    if (now != a) {  // the slot was reused or its tet changed: queue it at its angle
      queue_.push({now, t});
      continue;
    }
    if (visits_.size() < m.num_tet_slots()) visits_.resize(m.num_tet_slots(), 0);
    if (visits_[t] >= kVisitsPerPass) continue;
    ++visits_[t];
    changed_.clear();
    if (!improve_tet(t)) continue;
    ++accepted;
    if (visits_.size() < m.num_tet_slots()) visits_.resize(m.num_tet_slots(), 0);
    stamp_changed();
    for (const TetId c : changed_) push_bad(c);
  }
  return accepted;
}

bool Driver::improve_tet(TetId t) {
  const TetMesh& m = ctx_.mesh();
  const bool flips = options_.flips;
  if (flips || options_.edge_removal) {
    // Edges by their dihedral angle in t, smallest first.
    const auto angles = geom::tet_dihedral_angles(m.point(m.vertex(t, 0)), m.point(m.vertex(t, 1)),
                                                  m.point(m.vertex(t, 2)), m.point(m.vertex(t, 3)));
    std::array<int, 6> order = {0, 1, 2, 3, 4, 5};
    std::sort(order.begin(), order.end(), [&](int x, int y) { return angles[x] < angles[y]; });
    const std::size_t min_n = flips ? 3 : 5;
    const std::size_t max_n = options_.edge_removal ? kMaxEdgeRing : 4;
    for (const int e : order) {
      const int ia = geom::kTetEdges[e][0], ib = geom::kTetEdges[e][1];
      // Skipped while it is known to fail: the tet and both ends of the edge as they were.
      const FailureMemo::EdgeKey key = {m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2),
                                        m.vertex(t, 3), static_cast<VertexId>(e)};
      if (memo_.edge_removal_fails(key, m.vertex(t, ia), m.vertex(t, ib))) continue;
      const std::size_t before = changed_.size();
      if (remove_edge_of(ctx_, t, ia, ib, min_n, max_n, changed_, options_.min_dihedral_degrees)) {
        const std::size_t made = changed_.size() - before;  // 2(n-2) tets for a ring of n
        (made == 2 ? stats_.flips32 : made == 4 ? stats_.flips44 : stats_.edge_removals)++;
        return true;
      }
      memo_.edge_removal_failed(key);
    }
  }
  if (flips || options_.multi_face_removal) {
    const std::size_t min_ring = flips ? 3 : 4;
    const std::size_t max_faces = options_.multi_face_removal ? kMaxRemovedFaces : 1;
    for (int f = 0; f < 4; ++f) {
      const std::size_t before = changed_.size();
      if (multi_face_of(ctx_, t, f, min_ring, max_faces, changed_, options_.min_dihedral_degrees)) {
        const std::size_t made = changed_.size() - before;  // one tet per ring edge
        (made == 3 ? stats_.flips23 : stats_.multi_face_removals)++;
        return true;
      }
    }
  }
  std::array<VertexId, 4> vs;
  for (int i = 0; i < 4; ++i) vs[i] = m.vertex(t, i);
  auto movable = [&](VertexId v) {
    return ctx_.freedom_of(v) != Freedom::Fixed && moves_[v] < kMovesPerPass;
  };
  if (options_.smoothing)
    for (const VertexId v : vs)
      if (movable(v) && smooth(v)) {
        ++stats_.smoothed;
        return true;
      }
  if (options_.perturbation)
    for (const VertexId v : vs)
      if (movable(v) && move_vertex(v, perturb_vertex)) {
        ++stats_.perturbed;
        return true;
      }
  if (options_.vertex_insertion) {
    const std::size_t extra = insertion_extra();
    const std::size_t first = changed_.size();
    std::size_t cavity_bad = 0;
    // A tet no insertion could mend is not tried again in the same pass (the search is the
    // costliest operation; the next pass, with its neighbours changed, tries again), nor in
    // a later pass while its cavities are as they were and the budget is no larger.
    std::array<VertexId, 4> key = vs;
    std::sort(key.begin(), key.end());
    if (memo_.insertion_fails(key, extra)) return false;
    Failure failure{memo_.clock(), extra, {}};
    if (!insert_vertex(ctx_, t, extra, options_.min_dihedral_degrees, changed_, &cavity_bad,
                       &failure.region)) {
      memo_.insertion_failed(key, std::move(failure));
      return false;
    }
    moves_.resize(m.num_vertices(), 0);
    std::size_t star_bad = 0;
    for (std::size_t i = first; i < changed_.size(); ++i)
      star_bad += ctx_.tet_angle(changed_[i]) < options_.min_dihedral_degrees;
    bad_bound_ = bad_bound_ + star_bad - std::min(cavity_bad, bad_bound_ + star_bad);
    ++stats_.inserted;
    return true;
  }
  return false;
}

bool Driver::smooth(VertexId v) {
  if (memo_.smoothing_fails(ctx_.mesh(), v, star_)) return false;
  const std::size_t first = changed_.size();
  if (move_vertex(v, smooth_vertex)) return true;
  // move_vertex undoes a move refused for the mesh's count (changed_ back to `first`);
  // only a move smoothing did not find is remembered.
  if (!last_move_refused_ && changed_.size() == first) memo_.smoothing_failed(v);
  return false;
}

bool Driver::move_vertex(VertexId v, bool (*move)(Context&, VertexId, std::vector<TetId>&)) {
  TetMesh& m = ctx_.mesh();
  const double target = options_.min_dihedral_degrees;
  vertex_star(m, v, star_);
  std::ptrdiff_t delta = 0;
  for (const TetId t : star_) delta -= ctx_.tet_angle(t) < target;
  const std::array<double, 3> where = {m.coords[3 * std::size_t(v)],
                                       m.coords[3 * std::size_t(v) + 1],
                                       m.coords[3 * std::size_t(v) + 2]};
  const std::size_t first = changed_.size();
  last_move_refused_ = false;
  if (!move(ctx_, v, changed_)) return false;
  ++moves_[v];
  for (std::size_t i = first; i < changed_.size(); ++i)
    delta += ctx_.tet_angle(changed_[i]) < target;
  const auto bound = static_cast<std::ptrdiff_t>(bad_bound_) + delta;
  if (bound <= static_cast<std::ptrdiff_t>(bad_ceiling_)) {
    bad_bound_ = static_cast<std::size_t>(std::max<std::ptrdiff_t>(bound, 0));
    return true;
  }
  for (int k = 0; k < 3; ++k) m.coords[3 * std::size_t(v) + k] = where[k];
  for (std::size_t i = first; i < changed_.size(); ++i) ctx_.forget_angle(changed_[i]);
  changed_.resize(first);
  last_move_refused_ = true;
  return false;
}

}  // namespace improve_detail

using improve_detail::Clock;

ImproveStats improve(MeshResult& result, const ImproveOptions& options) {
  const double target = options.min_dihedral_degrees;
  if (!(target > 0 && target <= 70.5))
    throw std::invalid_argument(
        "improve: the target smallest dihedral angle must be in (0, 70.5] "
        "degrees, got " +
        std::to_string(target));
  const auto start = Clock::now();
  ImproveStats stats;
  if (result.face_marker.size() < 4 * result.mesh.num_tet_slots())
    throw std::invalid_argument("improve: face_marker has fewer than 4 entries per tet slot");
  if (result.mesh.tet_region.size() != result.mesh.num_tet_slots())
    throw std::invalid_argument("improve: tet_region must hold one region tag per tet slot");
  {
    improve_detail::Driver driver(result, options, stats);
    driver.run();
  }
  // Deleted slots dropped (face markers follow their tets), the regions counted again.
  volume_detail::compact_tets(result);
  volume_detail::recount_regions(result);
  result.stats.tets = result.mesh.num_live_tets();
  result.stats.vertices = result.mesh.num_vertices();
  stats.tets_after = result.mesh.num_live_tets();
  stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return stats;
}

}  // namespace delmesh
