/// \file
/// The pass driver of the improve layer (improve.hpp, DESIGN.md §10).
///
/// A pass serves a priority queue of the tets whose smallest dihedral angle is below the
/// target, worst first. For each tet the operations are tried in a fixed order, and the first
/// one accepted ends the tet's turn:
///   1. edge removal of each of its six edges (rings of 3 and 4 are the 3-2 and 4-4 flips);
///   2. multi-face removal from each of its four faces (one face is the 2-3 flip);
///   3. smoothing of each of its vertices (the star's worst angle maximised);
///   4. random perturbation of each of its vertices;
///   5. insertion of a new vertex in a small cavity around it.
/// Every operation accepts only a change that raises the worst angle of the tets it replaces,
/// so the mesh's worst angle never drops. The new tets still below the target join the queue
/// of the same pass; a slot is served at most kVisitsPerPass times a pass so a vertex that
/// keeps gaining a little cannot hold the pass. Passes repeat until no tet is below the
/// target, a pass gains nothing (no fewer bad tets and no better worst angle), the time budget
/// is spent or max_passes is reached. The schedule is one function, run_pass. After the
/// passes, run_compound tries compound operations on the tets still below the target
/// (Klingner & Shewchuk 2007): a new vertex inserted (or, for the last few, an interior
/// vertex relocated or a subsegment vertex slid) without the gain test, local passes, and
/// the whole undone from a snapshot unless the mesh gains. Failed insertions, smoothings
/// and edge removals are remembered with the vertices they looked at and not repeated while
/// those are unchanged (a clock of accepted operations stamps the vertices they touch). The
/// smallest dihedral angle of each tet slot is computed once and kept while the tet is
/// unchanged (Context::tet_angle), so the summaries of the mesh after each pass and the
/// queue are a scan of stored values.
#include "delmesh/improve/improve.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <queue>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "delmesh/geom/measures.hpp"
#include "improve/improve_detail.hpp"
#include "improve/topology.hpp"
#include "improve/vertex_move.hpp"

namespace delmesh {

namespace {

using namespace improve_detail;
using Clock = std::chrono::steady_clock;

/// Times a tet slot is served per pass.
constexpr int kVisitsPerPass = 4;
/// Times a vertex is moved per pass: a vertex that keeps gaining a little (each move of it
/// only raises its star's worst angle) waits for the next pass.
constexpr int kMovesPerPass = 2;
/// Smallest rise of the worst angle, degrees, that counts as the gain of a pass.
constexpr double kMinAngleGain = 1e-3;
/// Compound operations (run_compound): at most this many tried, each followed by this many
/// passes.
constexpr std::size_t kMaxCompound = 64;
constexpr int kCompoundPasses = 2;
/// A compound operation goes on to its passes when the new star's worst angle is at least
/// kCompoundStart times the bad tet's (on the bunny and thingi10k 53429 most kept ones started
/// above 0.78, most of the others far below), and for at most kMaxLowStarts attempts of a
/// run when it is at least kCompoundLowStart times (one bunny corner needed 0.4; letting all
/// of them through doubles the improvement time of the thin thingi10k plates for one or two
/// tets).
constexpr double kCompoundStart = 0.75;
constexpr double kCompoundLowStart = 0.4;
constexpr std::size_t kMaxLowStarts = 2;
/// Compound operations that begin with a vertex relocation or a slide of a subsegment vertex:
/// only while at most kRelocationTets bad tets are left to try, at most kRelocationsPerTet
/// interior vertices per tet (nearest first), the subsegment vertices of the tet at the
/// fractions kSlideFractions of the interval between their neighbours, at most
/// kMaxRelocations attempts a run in all.
constexpr std::size_t kRelocationTets = 8;
constexpr std::size_t kRelocationsPerTet = 4;
constexpr std::array<double, 3> kSlideFractions = {0.25, 0.5, 0.75};
constexpr std::size_t kMaxRelocations = 24;
/// ... and none after kMaxFailedInARow attempts in a row that were undone (where the input
/// fixes the angle, e.g. at a tiny input angle, every attempt fails).
constexpr std::size_t kMaxFailedInARow = 8;

struct Summary {
  double worst = 180;
  std::array<std::size_t, 3> below{};
  std::size_t bad = 0;
};

/// An insertion that failed: the clock then, its budget then, and the vertices of the
/// cavities it searched (sorted).
struct Failure {
  std::uint32_t clock = 0;
  std::size_t extra = 0;
  std::vector<VertexId> region;
};

class Driver {
 public:
  Driver(MeshResult& result, const ImproveOptions& options, ImproveStats& stats)
      : options_(options),
        stats_(stats),
        ctx_(make_context(result, options.seed)),
        start_(Clock::now()) {
    grow_face_marker(ctx_);
    ctx_.cache_angles = true;
    ctx_.angle.assign(ctx_.mesh().num_tet_slots(), -1);
  }

  void run() {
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

 private:
  /// The smallest dihedral angle and the counts below 5, 10, 15 degrees and the target over
  /// the live tets (the angles kept per slot, Context::tet_angle).
  Summary summarize(double target) {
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

  bool out_of_time() const {
    return options_.time_budget_seconds >= 0 &&
           std::chrono::duration<double>(Clock::now() - start_).count() >=
               options_.time_budget_seconds;
  }

  void push_bad(TetId t) {
    const TetMesh& m = ctx_.mesh();
    if (m.is_deleted(t) || m.is_ghost(t)) return;
    const double a = ctx_.tet_angle(t);
    if (a < options_.min_dihedral_degrees) queue_.push({a, t});
  }

  /// One pass; returns the number of accepted operations. The queue starts with every bad tet,
  /// or with the bad ones of `seeds` only (a local pass).
  std::size_t run_pass(const std::vector<TetId>* seeds = nullptr) {
    const TetMesh& m = ctx_.mesh();
    queue_ = {};
    visits_.assign(m.num_tet_slots(), 0);
    moves_.assign(m.num_vertices(), 0);
    no_insertion_.clear();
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

  /// The vertices of the tets an accepted operation made or changed get the new clock. The
  /// removed tets' vertices are among them (every operation keeps the vertices of what it
  /// replaces), so a tet whose neighbourhood holds no stamped vertex is as it was.
  void stamp_changed() {
    const TetMesh& m = ctx_.mesh();
    ++clock_;
    stamp_.resize(m.num_vertices(), 0);
    for (const TetId c : changed_)
      for (int i = 0; i < 4; ++i) stamp_[m.vertex(c, i)] = clock_;
  }

  /// Bad tets budget of a vertex insertion: the star may hold more bad tets than the cavity
  /// as long as the mesh's count stays within the count before improvement (as for vertex
  /// moves).
  std::size_t insertion_extra() const {
    return bad_ceiling_ > bad_bound_ ? bad_ceiling_ - bad_bound_ : 0;
  }

  /// What a compound operation may have to undo.
  struct Snapshot {
    TetMesh mesh;
    std::vector<int> face_marker;
    /// The length of the per-vertex freedom, axis and segment_neighbors: they only grow by
    /// the vertices an insertion adds, so they are cut back rather than copied.
    std::size_t freedom_size = 0;
    std::vector<double> angle;
    ImproveStats stats;
  };

  /// Copy the state into `snap`, whose vectors keep their memory from one attempt to the next
  /// (restore swaps them back), so a snapshot costs a copy and no allocation or page faults.
  void save(Snapshot& snap) const {
    snap.mesh = ctx_.mesh();
    snap.face_marker = ctx_.face_marker();
    snap.freedom_size = ctx_.freedom.size();
    snap.angle = ctx_.angle;
    snap.stats = stats_;
  }

  /// Put the mesh back as it was at `snap`. The vertices changed since `clock` get a new
  /// clock, so no failure remembered in between is taken for the state restored.
  void restore(Snapshot& snap, std::uint32_t clock) {
    std::swap(ctx_.mesh(), snap.mesh);
    std::swap(ctx_.face_marker(), snap.face_marker);
    ctx_.freedom.resize(snap.freedom_size);
    ctx_.axis.resize(snap.freedom_size);
    ctx_.segment_neighbors.resize(snap.freedom_size);
    std::swap(ctx_.angle, snap.angle);
    stats_ = snap.stats;
    ++clock_;
    for (std::uint32_t& st : stamp_)
      if (st > clock) st = clock_;
    const std::size_t nv = ctx_.mesh().num_vertices();
    if (smooth_failed_.size() > nv) smooth_failed_.resize(nv);
  }

  /// Compound operations on the tets still below the target once the passes stop (Klingner &
  /// Shewchuk 2007 combine insertion with smoothing and topological operations and undo what
  /// does not pay). For each such tet, worst first, the best star of a new vertex is inserted
  /// even when its worst angle is below the cavity's (but not below kCompoundStart times
  /// the tet's), then kCompoundPasses local passes from the star's bad tets follow (the new
  /// vertex and its neighbours move, flips and insertions mend what the star left; what they
  /// change joins the queue). The whole is kept when the mesh ends with fewer bad tets and no
  /// worse worst angle, or a better worst angle and no more bad tets, and in both cases no
  /// more tets below 5 and 10 degrees; otherwise the mesh is restored from a snapshot. Each
  /// tet (by its vertices) is tried once, at most kMaxCompound in all. Where no new vertex
  /// helps, e.g. where the input itself bounds the angle, an attempt costs one snapshot and
  /// one search. When the insertion is undone and few bad tets are left to try
  /// (kRelocationTets), the same passes and the same rule follow other first steps: the
  /// relocation of a nearby interior vertex (relocate_vertex) and slides of the tet's
  /// subsegment vertices (slide_vertex), a bounded number of them a run.
  Summary run_compound(Summary s) {
    const double target = options_.min_dihedral_degrees;
    TetMesh& m = ctx_.mesh();
    std::set<std::array<VertexId, 4>> tried;
    // The bad tets, worst first, listed again after each kept operation (an undone one
    // leaves the mesh, slots included, as it was).
    struct Bad {
      double angle;
      TetId tet;
      std::array<VertexId, 4> key;
    };
    std::vector<Bad> bad;
    std::size_t next = 0;
    auto list_bad = [&] {
      bad.clear();
      next = 0;
      for (TetId t = 0; t < m.num_tet_slots(); ++t) {
        if (m.is_deleted(t) || m.is_ghost(t)) continue;
        const double a = ctx_.tet_angle(t);
        if (!(a < target)) continue;
        std::array<VertexId, 4> key;
        for (int i = 0; i < 4; ++i) key[i] = m.vertex(t, i);
        std::sort(key.begin(), key.end());
        if (!tried.count(key)) bad.push_back({a, t, key});
      }
      std::sort(bad.begin(), bad.end(), [](const Bad& x, const Bad& y) {
        return x.angle != y.angle ? x.angle < y.angle : x.key < y.key;
      });
    };
    list_bad();
    std::size_t low_starts = 0;
    // The local passes after a first step, then keep or undo; true when kept.
    auto follow = [&](Snapshot& snap, std::uint32_t clock, std::size_t star_bad,
                      std::size_t cavity_bad) {
      bad_bound_ = s.bad + star_bad - std::min(cavity_bad, s.bad + star_bad);
      // Local passes, from the new star's bad tets.
      const std::vector<TetId> seeds = changed_;
      bad_ceiling_ = s.bad;  // the passes may not end above the count the whole must beat
      for (int k = 0; k < kCompoundPasses && !out_of_time(); ++k) run_pass(&seeds);
      const Summary after = summarize(target);
      const bool kept = after.below[0] <= s.below[0] && after.below[1] <= s.below[1] &&
                        ((after.bad < s.bad && after.worst >= s.worst) ||
                         (after.bad <= s.bad && after.worst > s.worst + kMinAngleGain));
      if (kept) {
        s = after;
        ++stats_.compound;
        return true;
      }
      restore(snap, clock);
      return false;
    };
    auto star_summary = [&](std::size_t& star_bad, double& star_worst) {
      star_bad = 0;
      star_worst = 180;
      for (const TetId c : changed_) {
        const double a = ctx_.tet_angle(c);
        star_bad += a < target;
        star_worst = std::min(star_worst, a);
      }
    };
    // One compound attempt: `first_step(cavity_bad)` (true when it changed the mesh, its new
    // tets in changed_, cavity_bad the count of replaced tets below the target; the state is
    // saved just before it changes the mesh), then, when `go_on(star_worst)` lets the new
    // tets through, the local passes and keep or undo.
    enum class Attempt { NotApplied, Undone, Kept };
    auto attempt_with = [&](auto&& first_step, auto&& go_on) {
      const std::uint32_t clock = clock_;
      changed_.clear();
      std::size_t cavity_bad = 0;
      // The state is saved when the first step is about to change the mesh (the step's
      // search before that only keeps tet angles, which stay right in the saved state).
      bool saved = false;
      ctx_.before_change = [&] {
        save(snapshot_);
        saved = true;
      };
      struct Reset {  // the hook captures this frame: cleared however first_step returns
        std::function<void()>& hook;
        ~Reset() { hook = nullptr; }
      } reset{ctx_.before_change};
      const bool applied = first_step(cavity_bad);
      ctx_.before_change = nullptr;
      if (!applied) return Attempt::NotApplied;
      if (!saved) throw std::logic_error("improve: a compound first step changed no state");
      std::size_t star_bad = 0;
      double star_worst = 180;
      star_summary(star_bad, star_worst);
      stamp_changed();
      if (!go_on(star_worst)) {
        restore(snapshot_, clock);
        return Attempt::Undone;
      }
      return follow(snapshot_, clock, star_bad, cavity_bad) ? Attempt::Kept : Attempt::Undone;
    };
    auto always = [](double) { return true; };
    std::size_t relocations = 0, failed_in_a_row = 0;
    for (std::size_t attempt = 0; attempt < kMaxCompound && !out_of_time(); ++attempt) {
      if (next == bad.size()) break;
      const Bad b = bad[next++];
      if (tried.count(b.key)) continue;
      const TetId pick = b.tet;
      const double pick_angle = b.angle;
      tried.insert(b.key);
      const Attempt inserted = attempt_with(
          [&](std::size_t& cavity_bad) {
            return insert_vertex(ctx_, pick, 0, target, changed_, &cavity_bad, nullptr, false);
          },
          [&](double star_worst) {
            // A star far below the tet rarely pays: only a few such attempts are let through.
            if (!(star_worst < kCompoundStart * pick_angle)) return true;
            if (star_worst < kCompoundLowStart * pick_angle || low_starts >= kMaxLowStarts)
              return false;
            ++low_starts;
            return true;
          });
      if (inserted == Attempt::Kept) {
        ++stats_.inserted;
        list_bad();
        continue;
      }
      // Relocation of the interior vertices of the tet and of its face neighbours (only for
      // the last few tets below the target, a bounded number of times a run).
      if (bad.size() - next + 1 > kRelocationTets || relocations >= kMaxRelocations || failed_in_a_row >= kMaxFailedInARow) continue;
      // The interior vertices of the tet and of the tets sharing an edge with it, nearest to
      // its centroid first.
      std::vector<VertexId> movable;
      std::array<VertexId, 4> pv;
      for (int i = 0; i < 4; ++i) pv[i] = m.vertex(pick, i);
      for (int i = 0; i < 4; ++i) {
        vertex_star(m, pv[i], star_);
        for (const TetId u : star_) {
          int shared = 0;
          for (int k = 0; k < 4; ++k)
            shared += std::find(pv.begin(), pv.end(), m.vertex(u, k)) != pv.end();
          if (shared < 2) continue;
          for (int k = 0; k < 4; ++k) {
            const VertexId v = m.vertex(u, k);
            if (ctx_.freedom_of(v) == Freedom::Free &&
                std::find(movable.begin(), movable.end(), v) == movable.end())
              movable.push_back(v);
          }
        }
      }
      std::array<double, 3> mid{};
      for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k) mid[k] += m.point(pv[i])[k] / 4;
      auto dist2 = [&](VertexId v) {
        double d = 0;
        for (int k = 0; k < 3; ++k) d += (m.point(v)[k] - mid[k]) * (m.point(v)[k] - mid[k]);
        return d;
      };
      std::sort(movable.begin(), movable.end(),
                [&](VertexId x, VertexId y) { return dist2(x) < dist2(y); });
      if (movable.size() > kRelocationsPerTet) movable.resize(kRelocationsPerTet);
      bool kept = false;
      for (const VertexId v : movable) {
        if (relocations >= kMaxRelocations || failed_in_a_row >= kMaxFailedInARow || out_of_time()) break;
        ++relocations;
        const Attempt a = attempt_with(
            [&](std::size_t& cavity_bad) {
              return relocate_vertex(ctx_, v, pick, changed_, target, &cavity_bad, false);
            },
            always);
        if (a == Attempt::NotApplied) continue;
        if (a == Attempt::Kept) {
          ++stats_.relocated;
          kept = true;
          failed_in_a_row = 0;
          break;
        }
        ++failed_in_a_row;
      }
      // The subsegment vertices of the tet slide to a few places along their subsegment.
      for (int i = 0; i < 4 && !kept; ++i) {
        const VertexId v = pv[i];
        if (ctx_.freedom_of(v) != Freedom::Segment) continue;
        for (const double frac : kSlideFractions) {
          if (relocations >= kMaxRelocations || failed_in_a_row >= kMaxFailedInARow || out_of_time()) break;
          ++relocations;
          const Attempt a = attempt_with(
              [&](std::size_t& cavity_bad) {
                vertex_star(m, v, star_);
                for (const TetId u : star_) cavity_bad += ctx_.tet_angle(u) < target;
                return slide_vertex(ctx_, v, frac, changed_);
              },
              always);
          if (a == Attempt::NotApplied) continue;
          if (a == Attempt::Kept) {
            ++stats_.relocated;
            kept = true;
            failed_in_a_row = 0;
            break;
          }
          ++failed_in_a_row;
        }
      }
      if (kept) list_bad();
    }
    return s;
  }

  /// True when none of the vertices a failed operation looked at has moved or changed tets
  /// since: the operation, deterministic, would fail again.
  bool unchanged_since(const Failure& f) const {
    return std::all_of(f.region.begin(), f.region.end(),
                       [&](VertexId v) { return stamp_of(v) <= f.clock; });
  }
  std::uint32_t stamp_of(VertexId v) const { return v < stamp_.size() ? stamp_[v] : 0; }

  /// The operations on tet t, in order; true when one was accepted.
  bool improve_tet(TetId t) {
    const TetMesh& m = ctx_.mesh();
    const bool flips = options_.flips;
    if (flips || options_.edge_removal) {
      // Edges by their dihedral angle in t, smallest first.
      const auto angles =
          geom::tet_dihedral_angles(m.point(m.vertex(t, 0)), m.point(m.vertex(t, 1)),
                                    m.point(m.vertex(t, 2)), m.point(m.vertex(t, 3)));
      std::array<int, 6> order = {0, 1, 2, 3, 4, 5};
      std::sort(order.begin(), order.end(), [&](int x, int y) { return angles[x] < angles[y]; });
      const std::size_t min_n = flips ? 3 : 5;
      const std::size_t max_n = options_.edge_removal ? kMaxEdgeRing : 4;
      for (const int e : order) {
        const int ia = geom::kTetEdges[e][0], ib = geom::kTetEdges[e][1];
        // Skipped while it is known to fail: the tet and both ends of the edge as they were.
        const EdgeKey key = {m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2), m.vertex(t, 3),
                             static_cast<VertexId>(e)};
        const auto it = failed_edge_.find(key);
        if (it != failed_edge_.end() && stamp_of(m.vertex(t, ia)) <= it->second &&
            stamp_of(m.vertex(t, ib)) <= it->second)
          continue;
        const std::size_t before = changed_.size();
        if (remove_edge_of(ctx_, t, ia, ib, min_n, max_n, changed_,
                           options_.min_dihedral_degrees)) {
          const std::size_t made = changed_.size() - before;  // 2(n-2) tets for a ring of n
          (made == 2 ? stats_.flips32 : made == 4 ? stats_.flips44 : stats_.edge_removals)++;
          return true;
        }
        failed_edge_[key] = clock_;
      }
    }
    if (flips || options_.multi_face_removal) {
      const std::size_t min_ring = flips ? 3 : 4;
      const std::size_t max_faces = options_.multi_face_removal ? kMaxRemovedFaces : 1;
      for (int f = 0; f < 4; ++f) {
        const std::size_t before = changed_.size();
        if (multi_face_of(ctx_, t, f, min_ring, max_faces, changed_,
                          options_.min_dihedral_degrees)) {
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
      if (no_insertion_.count(key)) return false;
      const auto it = failed_insertion_.find(key);
      if (it != failed_insertion_.end()) {
        if (extra <= it->second.extra && unchanged_since(it->second)) {
          no_insertion_.insert(key);
          return false;
        }
        failed_insertion_.erase(it);
      }
      Failure failure{clock_, extra, {}};
      if (!insert_vertex(ctx_, t, extra, options_.min_dihedral_degrees, changed_, &cavity_bad,
                         &failure.region)) {
        no_insertion_.insert(key);
        std::sort(failure.region.begin(), failure.region.end());
        failure.region.erase(std::unique(failure.region.begin(), failure.region.end()),
                             failure.region.end());
        failed_insertion_.emplace(key, std::move(failure));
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

  /// smooth_vertex through move_vertex, skipped while v's star is as it was when smoothing
  /// last found no better position for v (smoothing is deterministic).
  bool smooth(VertexId v) {
    const TetMesh& m = ctx_.mesh();
    smooth_failed_.resize(m.num_vertices(), 0);
    if (smooth_failed_[v] != 0) {
      vertex_star(m, v, star_);
      bool same = true;
      for (const TetId u : star_)
        for (int k = 0; k < 4; ++k) same = same && stamp_of(m.vertex(u, k)) < smooth_failed_[v];
      if (same) return false;
      smooth_failed_[v] = 0;
    }
    const std::size_t first = changed_.size();
    if (move_vertex(v, smooth_vertex)) return true;
    // move_vertex undoes a move refused for the mesh's count (changed_ back to `first`);
    // only a move smoothing did not find is remembered.
    if (!last_move_refused_ && changed_.size() == first) smooth_failed_[v] = clock_ + 1;
    return false;
  }

  /// A vertex move (smooth_vertex or perturb_vertex). The move raises its star's worst angle
  /// but may push other tets of the star below the target; it is kept only while the mesh's
  /// count of tets below the target stays within the count before improvement (bad_bound_,
  /// an upper bound of the current count), otherwise the vertex goes back, which restores the
  /// mesh exactly (a move changes no connectivity). A local rule (no more bad tets in the
  /// star) would refuse many moves that pay off later.
  bool move_vertex(VertexId v, bool (*move)(Context&, VertexId, std::vector<TetId>&)) {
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

  const ImproveOptions& options_;
  ImproveStats& stats_;
  Context ctx_;
  Clock::time_point start_;
  using Entry = std::pair<double, TetId>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue_;
  std::vector<std::uint8_t> visits_;
  std::vector<std::uint8_t> moves_;  ///< per vertex, this pass
  std::vector<TetId> changed_;
  std::vector<TetId> star_;
  Snapshot snapshot_;  ///< the compound operations' saved state (its memory reused)
  /// Tets (sorted vertices) where vertex insertion found nothing, this pass.
  std::set<std::array<VertexId, 4>> no_insertion_;
  /// Failed insertions by the bad tet's sorted vertices, across passes.
  std::map<std::array<VertexId, 4>, Failure> failed_insertion_;
  /// Failed edge removals, by the tet's vertices (in its order) and the edge's index: the
  /// clock then. Edge removal looks only at the tets around the edge and their faces; every
  /// accepted change of one of them (a new tet there, a vertex of one moved) stamps both
  /// ends of the edge, so while neither end has a newer stamp the removal fails again.
  using EdgeKey = std::array<VertexId, 5>;
  struct EdgeKeyHash {
    std::size_t operator()(const EdgeKey& k) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (const VertexId v : k) h = (h ^ v) * 0x100000001b3ull;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };
  std::unordered_map<EdgeKey, std::uint32_t, EdgeKeyHash> failed_edge_;
  std::vector<std::uint32_t> stamp_;  ///< per vertex: clock_ when its tets last changed
  std::uint32_t clock_ = 0;           ///< accepted operations so far
  /// Per vertex: 1 + clock_ when smoothing last failed on it, 0 when it did not.
  std::vector<std::uint32_t> smooth_failed_;
  /// The count of bad tets vertex moves and insertions may not push the mesh above: the count
  /// before improvement in the passes, the count before the operation in a compound one.
  std::size_t bad_ceiling_ = 0;
  bool last_move_refused_ = false;  ///< the last move_vertex undid a move for the count
  /// Upper bound of the tets below the target (exact at the start of a pass; topological
  /// operations never raise the count, vertex moves add their star's change).
  std::size_t bad_bound_ = 0;
};

/// Drop deleted slots (face markers follow their tets) and recount the regions.
void finish(MeshResult& result) {
  TetMesh& m = result.mesh;
  std::vector<int> fm;
  fm.reserve(4 * m.num_live_tets());
  for (TetId t = 0; t < m.num_tet_slots(); ++t)
    if (!m.is_deleted(t))
      for (int f = 0; f < 4; ++f) fm.push_back(result.face_marker[4 * std::size_t(t) + f]);
  m.compact();
  result.face_marker.swap(fm);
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
  result.stats.tets = m.num_live_tets();
  result.stats.vertices = m.num_vertices();
}

}  // namespace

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
    Driver driver(result, options, stats);
    driver.run();
  }
  finish(result);
  stats.tets_after = result.mesh.num_live_tets();
  stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return stats;
}

}  // namespace delmesh
