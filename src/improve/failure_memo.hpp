#pragma once
/// \file
/// The improvement's memory of failed operations (failure_memo.cpp). Not installed.
///
/// Edge removal, vertex insertion and smoothing are deterministic functions of the tets they
/// look at. A clock counts the accepted operations and every accepted operation stamps the
/// vertices of the tets it made or changed (it keeps the vertices of what it replaces, so a
/// removed tet's vertices are stamped too); a failure remembered with the clock then is known
/// to repeat while none of the vertices it looked at has a newer stamp.
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <unordered_map>
#include <vector>

#include "delmesh/mesh/tet_mesh.hpp"

namespace delmesh::improve_detail {

/// An insertion that failed: the clock then, its budget then, and the vertices of the
/// cavities it searched (sorted).
struct Failure {
  std::uint32_t clock = 0;
  std::size_t extra = 0;
  std::vector<VertexId> region;
};

class FailureMemo {
 public:
  /// Tet vertices in the tet's order and an edge index 0..5: a failed edge removal.
  using EdgeKey = std::array<VertexId, 5>;
  /// Sorted tet vertices: a failed insertion.
  using TetKey = std::array<VertexId, 4>;

  /// Accepted operations so far.
  std::uint32_t clock() const { return clock_; }
  /// The clock when v's tets last changed (0: never).
  std::uint32_t stamp_of(VertexId v) const { return v < stamp_.size() ? stamp_[v] : 0; }
  /// An operation was accepted: the vertices of the tets it made or changed (`changed`) get
  /// the new clock.
  void stamp(const TetMesh& mesh, const std::vector<TetId>& changed);
  /// The mesh is back as it was at `clock` (an undone compound operation): the vertices
  /// changed since get a new clock, so no failure remembered in between is taken for the
  /// state restored; smoothing failures of the vertices beyond `num_vertices` are dropped.
  void rewind(std::uint32_t clock, std::size_t num_vertices);
  /// None of the vertices f looked at has moved or changed tets since.
  bool unchanged_since(const Failure& f) const;

  /// The removal of edge (a, b) of the tet of `key` failed and neither end changed since.
  bool edge_removal_fails(const EdgeKey& key, VertexId a, VertexId b) const {
    const auto it = failed_edge_.find(key);
    return it != failed_edge_.end() && stamp_of(a) <= it->second && stamp_of(b) <= it->second;
  }
  void edge_removal_failed(const EdgeKey& key) { failed_edge_[key] = clock_; }

  /// A new pass: insertions are tried again at the tets that failed in the last one.
  void new_pass() { no_insertion_.clear(); }
  /// An insertion at the tet with sorted vertices `key` and bad-tet budget `extra` fails: it
  /// failed in this pass, or before with no smaller budget and its cavities unchanged (then
  /// it is not looked at again this pass). A stale failure is forgotten.
  bool insertion_fails(const TetKey& key, std::size_t extra);
  /// The insertion at `key` failed (its region is sorted and made unique here).
  void insertion_failed(const TetKey& key, Failure failure);

  /// Smoothing v found no better position and v's star is as it was then (`star`: scratch
  /// for the star).
  bool smoothing_fails(const TetMesh& mesh, VertexId v, std::vector<TetId>& star);
  /// Smoothing found no better position for v (after smoothing_fails(v), which sizes the
  /// record).
  void smoothing_failed(VertexId v) { smooth_failed_[v] = clock_ + 1; }

 private:
  struct EdgeKeyHash {
    std::size_t operator()(const EdgeKey& k) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (const VertexId v : k) h = (h ^ v) * 0x100000001b3ull;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };
  /// Failed edge removals: the clock then. Edge removal looks only at the tets around the
  /// edge and their faces; every accepted change of one of them (a new tet there, a vertex of
  /// one moved) stamps both ends of the edge, so while neither end has a newer stamp the
  /// removal fails again.
  std::unordered_map<EdgeKey, std::uint32_t, EdgeKeyHash> failed_edge_;
  /// Tets where vertex insertion found nothing, this pass.
  std::set<TetKey> no_insertion_;
  /// Failed insertions, across passes.
  std::map<TetKey, Failure> failed_insertion_;
  std::vector<std::uint32_t> stamp_;  ///< per vertex: clock_ when its tets last changed
  std::uint32_t clock_ = 0;
  /// Per vertex: 1 + clock_ when smoothing last failed on it, 0 when it did not.
  std::vector<std::uint32_t> smooth_failed_;
};

}  // namespace delmesh::improve_detail
