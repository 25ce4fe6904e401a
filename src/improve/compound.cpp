// Compound operations of the improvement (Klingner & Shewchuk 2007; pass_driver.hpp): a first
// step without the gain test, local passes, and the whole kept or undone from a snapshot.

#include <algorithm>
#include <array>
#include <functional>
#include <set>
#include <stdexcept>
#include <vector>

#include "improve/pass_driver.hpp"
#include "improve/vertex_move.hpp"

namespace delmesh::improve_detail {
namespace {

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

}  // namespace

void Driver::save(Snapshot& snap) const {
  snap.mesh = ctx_.mesh();
  snap.face_marker = ctx_.face_marker();
  snap.freedom_size = ctx_.freedom.size();
  snap.angle = ctx_.angle;
  snap.stats = stats_;
}

void Driver::restore(Snapshot& snap, std::uint32_t clock) {
  std::swap(ctx_.mesh(), snap.mesh);
  std::swap(ctx_.face_marker(), snap.face_marker);
  ctx_.freedom.resize(snap.freedom_size);
  ctx_.axis.resize(snap.freedom_size);
  ctx_.segment_neighbors.resize(snap.freedom_size);
  std::swap(ctx_.angle, snap.angle);
  stats_ = snap.stats;
  memo_.rewind(clock, ctx_.mesh().num_vertices());
}

Summary Driver::run_compound(Summary s) {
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
    const std::uint32_t clock = memo_.clock();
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
  auto relocations_left = [&] {
    return relocations < kMaxRelocations && failed_in_a_row < kMaxFailedInARow && !out_of_time();
  };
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
    if (bad.size() - next + 1 > kRelocationTets || relocations >= kMaxRelocations ||
        failed_in_a_row >= kMaxFailedInARow)
      continue;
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
    // The outcome of one relocation or slide counted; true when it was kept (the tet's turn
    // ends).
    auto tally = [&](Attempt a) {
      if (a == Attempt::Kept) {
        ++stats_.relocated;
        kept = true;
        failed_in_a_row = 0;
      } else if (a == Attempt::Undone) {
        ++failed_in_a_row;
      }
      return kept;
    };
    for (const VertexId v : movable) {
      if (!relocations_left()) break;
      ++relocations;
      const Attempt a = attempt_with(
          [&](std::size_t& cavity_bad) {
            return relocate_vertex(ctx_, v, pick, changed_, target, &cavity_bad, false);
          },
          always);
      if (tally(a)) break;
    }
    // The subsegment vertices of the tet slide to a few places along their subsegment.
    for (int i = 0; i < 4 && !kept; ++i) {
      const VertexId v = pv[i];
      if (ctx_.freedom_of(v) != Freedom::Segment) continue;
      for (const double frac : kSlideFractions) {
        if (!relocations_left()) break;
        ++relocations;
        const Attempt a = attempt_with(
            [&](std::size_t& cavity_bad) {
              vertex_star(m, v, star_);
              for (const TetId u : star_) cavity_bad += ctx_.tet_angle(u) < target;
              return slide_vertex(ctx_, v, frac, changed_);
            },
            always);
        if (tally(a)) break;
      }
    }
    if (kept) list_bad();
  }
  return s;
}

}  // namespace delmesh::improve_detail
