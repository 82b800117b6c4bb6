#pragma once
// Cycle-path result codes of the dynamics algorithms (STYLE.md 13).
#include <cstdint>

namespace tandem::dynamics {

enum class Status : std::uint8_t {
  kOk,
  kBadSize,              ///< an input vector's length is not the model's n
  kNotFinite,            ///< an input holds NaN or inf
  kNotPositiveDefinite,  ///< Cholesky of A failed: a model error, report as a fault
  kNoBody,               ///< the operational frame is fixed to the world (J = 0)
};

[[nodiscard]] constexpr const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kBadSize:
      return "bad size";
    case Status::kNotFinite:
      return "not finite";
    case Status::kNotPositiveDefinite:
      return "inertia matrix not positive definite";
    case Status::kNoBody:
      return "frame is fixed to the world";
  }
  return "?";
}

}  // namespace tandem::dynamics
