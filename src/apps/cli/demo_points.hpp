#pragma once
/// \file
/// The built-in point set of `delmesh demo`.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace delmesh::cli {

/// `n` points (3 doubles each): three quarters uniform in the unit cube, one quarter in a
/// Gaussian cluster (centre (0.3, 0.6, 0.4), sigma 0.05, truncated to the cube), so the mesh
/// is graded: the cluster is ~20x denser than the rest. Fully determined by `n` and `seed`, on
/// every IEEE-754 platform: the generator is integer arithmetic (SplitMix64) and the normal
/// deviates are Irwin–Hall sums of uniforms (correctly rounded +, -, *; no libm calls).
std::vector<double> demo_points(std::size_t n, std::uint64_t seed = 20240601);

}  // namespace delmesh::cli
