#include "apps/cli/demo_points.hpp"

namespace delmesh::cli {

namespace {

/// SplitMix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number generators", 2014).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1) with 53 random bits: exact, k * 2^-53.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1p-53; }
  /// Approximately standard normal: the sum of 12 uniforms minus 6 (Irwin–Hall), mean 0 and
  /// variance 1, supported on [-6, 6].
  double normal() {
    double s = 0;
    for (int i = 0; i < 12; ++i) s += uniform();
    return s - 6.0;
  }

 private:
  std::uint64_t state_;
};

}  // namespace

std::vector<double> demo_points(std::size_t n, std::uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<double> xyz;
  xyz.reserve(3 * n);
  const std::size_t cluster = n / 4;
  for (std::size_t i = 0; i < n - cluster; ++i) {
    for (int k = 0; k < 3; ++k) xyz.push_back(rng.uniform());
  }
  const double centre[3] = {0.3, 0.6, 0.4};
  const double sigma = 0.05;
  while (xyz.size() < 3 * n) {
    double p[3];
    bool inside = true;
    for (int k = 0; k < 3; ++k) {
      p[k] = centre[k] + sigma * rng.normal();
      inside = inside && p[k] >= 0 && p[k] < 1;
    }
    if (inside) xyz.insert(xyz.end(), p, p + 3);
  }
  return xyz;
}

}  // namespace delmesh::cli
