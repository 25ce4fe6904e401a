// The improvement's memory of failed operations (failure_memo.hpp).

#include "improve/failure_memo.hpp"

#include <algorithm>
#include <utility>

#include "delmesh/mesh/traversal.hpp"

namespace delmesh::improve_detail {

void FailureMemo::stamp(const TetMesh& mesh, const std::vector<TetId>& changed) {
  ++clock_;
  stamp_.resize(mesh.num_vertices(), 0);
  for (const TetId c : changed)
    for (int i = 0; i < 4; ++i) stamp_[mesh.vertex(c, i)] = clock_;
}

void FailureMemo::rewind(std::uint32_t clock, std::size_t num_vertices) {
  ++clock_;
  for (std::uint32_t& st : stamp_)
    if (st > clock) st = clock_;
  if (smooth_failed_.size() > num_vertices) smooth_failed_.resize(num_vertices);
}

bool FailureMemo::unchanged_since(const Failure& f) const {
  return std::all_of(f.region.begin(), f.region.end(),
                     [&](VertexId v) { return stamp_of(v) <= f.clock; });
}

bool FailureMemo::insertion_fails(const TetKey& key, std::size_t extra) {
  if (no_insertion_.count(key)) return true;
  const auto it = failed_insertion_.find(key);
  if (it != failed_insertion_.end()) {
    if (extra <= it->second.extra && unchanged_since(it->second)) {
      no_insertion_.insert(key);
      return true;
    }
    failed_insertion_.erase(it);
  }
  return false;
}

void FailureMemo::insertion_failed(const TetKey& key, Failure failure) {
  no_insertion_.insert(key);
  std::sort(failure.region.begin(), failure.region.end());
  failure.region.erase(std::unique(failure.region.begin(), failure.region.end()),
                       failure.region.end());
  failed_insertion_.emplace(key, std::move(failure));
}

bool FailureMemo::smoothing_fails(const TetMesh& mesh, VertexId v, std::vector<TetId>& star) {
  smooth_failed_.resize(mesh.num_vertices(), 0);
  if (smooth_failed_[v] == 0) return false;
  vertex_star(mesh, v, star);
  bool same = true;
  for (const TetId u : star)
    for (int k = 0; k < 4; ++k) same = same && stamp_of(mesh.vertex(u, k)) < smooth_failed_[v];
  if (same) return true;
  smooth_failed_[v] = 0;
  return false;
}

}  // namespace delmesh::improve_detail
