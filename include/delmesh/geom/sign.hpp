#pragma once
/// \file
/// The result type of every geometric predicate in delmesh.

#include <cstdint>

namespace delmesh {

/// Sign of a determinant. Predicates return this, never a raw double.
enum class Sign : std::int8_t { Negative = -1, Zero = 0, Positive = 1 };

constexpr Sign operator-(Sign s) {
  return static_cast<Sign>(-static_cast<int>(s));
}
constexpr Sign operator*(Sign a, Sign b) {
  return static_cast<Sign>(static_cast<int>(a) * static_cast<int>(b));
}
constexpr int to_int(Sign s) {
  return static_cast<int>(s);
}
/// Sign of a double: Positive for > 0, Negative for < 0, Zero for ±0 (NaN gives Zero).
constexpr Sign sign_of(double v) {
  return v > 0 ? Sign::Positive : (v < 0 ? Sign::Negative : Sign::Zero);
}

}  // namespace delmesh
