#pragma once
// What fuzz_gains_request.cpp and fuzz_team_task.cpp run their gates with and
// make_seeds.cpp signs their seed requests for: one vehicle, a fixed clock
// and a fixed key, so that an input gives the same verdicts in every run
// (libFuzzer needs that).
#include <cstdint>

#include "gains/auth.hpp"

namespace tandem::fuzz {

inline constexpr const char* kLcmVehicle = "romeo";
inline constexpr std::int64_t kLcmNowUs = 1'800'000'000'000'000;  ///< CLOCK_REALTIME of every check

/// Bytes 0, 1, ..., 31: a test key, never a vehicle's.
inline gains::GainsKey lcm_test_key() noexcept {
  gains::GainsKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(i);
  return k;
}

}  // namespace tandem::fuzz
