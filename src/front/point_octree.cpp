#include "front/point_octree.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "delmesh/error.hpp"

namespace delmesh {
namespace {

/// The largest float <= x (-inf below the float range).
float round_down(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
/// The smallest float >= x.
float round_up(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

}  // namespace

void PointOctree::build(std::span<const double> coords, std::span<const VertexId> ids,
                        std::size_t bucket_size) {
  if (bucket_size == 0)
    throw Error(ErrorKind::InvalidArgument, "PointOctree: bucket_size must be >= 1");
  if (ids.size() >= std::size_t(kNone))
    throw Error(ErrorKind::InvalidArgument, "PointOctree: too many points");
  nodes_.clear();
  boxes_.clear();
  ids_.assign(ids.begin(), ids.end());
  xyz_.resize(3 * ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::size_t v = ids[i];
    if (3 * v + 2 >= coords.size())
      throw Error(ErrorKind::InvalidArgument, "PointOctree: vertex id out of range");
    for (int k = 0; k < 3; ++k) xyz_[3 * i + k] = coords[3 * v + k];
  }
  scratch_xyz_.resize(xyz_.size());
  scratch_ids_.resize(ids_.size());
  nodes_.push_back(Node{});
  boxes_.push_back(Box{});
  nodes_[0].begin = 0;
  nodes_[0].end = static_cast<std::uint32_t>(ids_.size());
  split(0, 0, bucket_size);
  scratch_xyz_.clear();
  scratch_xyz_.shrink_to_fit();
  scratch_ids_.clear();
  scratch_ids_.shrink_to_fit();
}

void PointOctree::split(std::uint32_t node, int depth, std::size_t bucket_size) {
  const std::uint32_t begin = nodes_[node].begin, end = nodes_[node].end;
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::numeric_limits<double>::infinity();
    hi[k] = -std::numeric_limits<double>::infinity();
  }
  for (std::uint32_t i = begin; i < end; ++i)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], xyz_[3 * std::size_t(i) + k]);
      hi[k] = std::max(hi[k], xyz_[3 * std::size_t(i) + k]);
    }
  Node& nd = nodes_[node];
  Box& box = boxes_[node];
  double mid[3];
  for (int k = 0; k < 3; ++k) {
    box.lo[k] = round_down(lo[k]);
    box.hi[k] = round_up(hi[k]);
    // Split at the centre of the tight box: adapts to clusters without empty levels.
    nd.mid[k] = static_cast<float>(lo[k] + 0.5 * (hi[k] - lo[k]));
    mid[k] = nd.mid[k];
  }
  const bool coincident = lo[0] == hi[0] && lo[1] == hi[1] && lo[2] == hi[2];
  if (end - begin <= bucket_size || depth >= kMaxDepth || coincident) return;

  auto octant = [&](std::uint32_t i) {
    const double* p = &xyz_[3 * std::size_t(i)];
    return int(p[0] >= mid[0]) | int(p[1] >= mid[1]) << 1 | int(p[2] >= mid[2]) << 2;
  };
  std::array<std::uint32_t, 9> start{};
  for (std::uint32_t i = begin; i < end; ++i) ++start[octant(i) + 1];
  int nonempty = 0;
  std::uint8_t mask = 0;
  for (int o = 0; o < 8; ++o)
    if (start[o + 1] > 0) {
      ++nonempty;
      mask = static_cast<std::uint8_t>(mask | (1u << o));
    }
  // Rounding can leave every point in one octant (box of a few ulps): stop there.
  if (nonempty < 2) return;
  for (int o = 0; o < 8; ++o) start[o + 1] += start[o];
  std::array<std::uint32_t, 8> fill{};
  for (int o = 0; o < 8; ++o) fill[o] = begin + start[o];
  for (std::uint32_t i = begin; i < end; ++i) {
    const std::uint32_t j = fill[octant(i)]++;
    for (int k = 0; k < 3; ++k) scratch_xyz_[3 * std::size_t(j) + k] = xyz_[3 * std::size_t(i) + k];
    scratch_ids_[j] = ids_[i];
  }
  std::copy(scratch_xyz_.begin() + 3 * std::ptrdiff_t(begin),
            scratch_xyz_.begin() + 3 * std::ptrdiff_t(end),
            xyz_.begin() + 3 * std::ptrdiff_t(begin));
  std::copy(scratch_ids_.begin() + begin, scratch_ids_.begin() + end, ids_.begin() + begin);

  const auto first = static_cast<std::uint32_t>(nodes_.size());
  nodes_[node].first_child = first;
  nodes_[node].mask = mask;
  for (int o = 0; o < 8; ++o)
    if (mask & (1u << o)) {
      Node c;
      c.begin = begin + start[o];
      c.end = begin + start[o + 1];
      nodes_.push_back(c);
      boxes_.push_back(Box{});
    }
  for (int o = 0, c = 0; o < 8; ++o)
    if (mask & (1u << o)) split(first + static_cast<std::uint32_t>(c++), depth + 1, bucket_size);
}

std::size_t PointOctree::num_leaves() const {
  std::size_t n = 0;
  for (const Node& nd : nodes_) n += nd.is_leaf() ? 1 : 0;
  return n;
}

std::size_t PointOctree::memory_bytes() const {
  return nodes_.capacity() * sizeof(Node) + boxes_.capacity() * sizeof(Box) +
         xyz_.capacity() * sizeof(double) + ids_.capacity() * sizeof(VertexId);
}

}  // namespace delmesh
