#pragma once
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
///
/// Files: pass_driver.cpp (the passes, the operations on a tet, improve()), compound.cpp
/// (the compound operations, snapshot and restore), failure_memo.cpp (the failed operations
/// remembered). Not installed.
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <queue>
#include <utility>
#include <vector>

#include "delmesh/improve/improve.hpp"
#include "improve/failure_memo.hpp"
#include "improve/improve_detail.hpp"

namespace delmesh::improve_detail {

using Clock = std::chrono::steady_clock;

/// Smallest rise of the worst angle, degrees, that counts as a gain (of a pass, of a compound
/// operation).
constexpr double kMinAngleGain = 1e-3;

struct Summary {
  double worst = 180;
  std::array<std::size_t, 3> below{};
  std::size_t bad = 0;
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

  /// The passes, then the compound operations; the statistics into the stats given.
  void run();

 private:
  // --- the passes (pass_driver.cpp) ----------------------------------------------------------
  /// The smallest dihedral angle and the counts below 5, 10, 15 degrees and the target over
  /// the live tets (the angles kept per slot, Context::tet_angle).
  Summary summarize(double target);
  bool out_of_time() const {
    return options_.time_budget_seconds >= 0 &&
           std::chrono::duration<double>(Clock::now() - start_).count() >=
               options_.time_budget_seconds;
  }
  void push_bad(TetId t);
  /// One pass; returns the number of accepted operations. The queue starts with every bad tet,
  /// or with the bad ones of `seeds` only (a local pass).
  std::size_t run_pass(const std::vector<TetId>* seeds = nullptr);
  /// The vertices of the tets an accepted operation made or changed get the new clock
  /// (FailureMemo::stamp).
  void stamp_changed() { memo_.stamp(ctx_.mesh(), changed_); }
  /// Bad tets budget of a vertex insertion: the star may hold more bad tets than the cavity
  /// as long as the mesh's count stays within the count before improvement (as for vertex
  /// moves).
  std::size_t insertion_extra() const {
    return bad_ceiling_ > bad_bound_ ? bad_ceiling_ - bad_bound_ : 0;
  }
  /// The operations on tet t, in order; true when one was accepted.
  bool improve_tet(TetId t);
  /// smooth_vertex through move_vertex, skipped while v's star is as it was when smoothing
  /// last found no better position for v (smoothing is deterministic).
  bool smooth(VertexId v);
  /// A vertex move (smooth_vertex or perturb_vertex). The move raises its star's worst angle
  /// but may push other tets of the star below the target; it is kept only while the mesh's
  /// count of tets below the target stays within the count before improvement (bad_bound_,
  /// an upper bound of the current count), otherwise the vertex goes back, which restores the
  /// mesh exactly (a move changes no connectivity). A local rule (no more bad tets in the
  /// star) would refuse many moves that pay off later.
  bool move_vertex(VertexId v, bool (*move)(Context&, VertexId, std::vector<TetId>&));

  // --- compound operations (compound.cpp) ----------------------------------------------------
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
  void save(Snapshot& snap) const;
  /// Put the mesh back as it was at `snap`. The vertices changed since `clock` get a new
  /// clock, so no failure remembered in between is taken for the state restored.
  void restore(Snapshot& snap, std::uint32_t clock);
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
  Summary run_compound(Summary s);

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
  FailureMemo memo_;   ///< failed insertions, smoothings and edge removals
  /// The count of bad tets vertex moves and insertions may not push the mesh above: the count
  /// before improvement in the passes, the count before the operation in a compound one.
  std::size_t bad_ceiling_ = 0;
  bool last_move_refused_ = false;  ///< the last move_vertex undid a move for the count
  /// Upper bound of the tets below the target (exact at the start of a pass; topological
  /// operations never raise the count, vertex moves add their star's change).
  std::size_t bad_bound_ = 0;
};

}  // namespace delmesh::improve_detail
