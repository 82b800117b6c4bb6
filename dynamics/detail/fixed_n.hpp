#pragma once
// Compile-time joint counts for the hot paths: fixed-size Eigen code is
// several times faster than the fixed-maximum-size code for the same n, so
// every n in [Lo, Hi] gets its own instantiation instead of only the robots
// we happen to ship (issue 14: the 7-DOF arm on the base paid 2.1x the
// 9-DOF vehicle per cycle).
#include <type_traits>

namespace tandem::dynamics::detail {

/// Calls f(std::integral_constant<int, N>{}) for the N in [Lo, Hi] equal to
/// n and returns true; false (f not called) when n is outside. RT-safe if f is.
template <int Lo, int Hi, typename F>
[[nodiscard]] bool with_fixed_n(int n, F&& f) noexcept {
  if constexpr (Lo > Hi) {
    return false;
  } else {
    if (n == Lo) {
      f(std::integral_constant<int, Lo>{});
      return true;
    }
    return with_fixed_n<Lo + 1, Hi>(n, static_cast<F&&>(f));
  }
}

}  // namespace tandem::dynamics::detail
