#include "gains/table.hpp"

#include <cmath>

namespace tandem::gains {

namespace {
// The table must be self-consistent; a bad edit fails the build, not a vehicle.
constexpr bool table_is_consistent() {
  for (std::size_t i = 0; i < kNumGains; ++i) {
    const GainField& f = kGainFields[i];
    if (!(f.min <= f.default_value && f.default_value <= f.max) || f.max_step < 0.0 || f.name.empty()) {
      return false;
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (kGainFields[j].name == f.name) {
        return false;
      }
    }
  }
  return true;
}
static_assert(table_is_consistent(),
              "kGainFields: default outside [min, max], negative step or duplicate name");
}  // namespace

GainValues default_gains() noexcept {
  GainValues g{};
  for (std::size_t i = 0; i < kNumGains; ++i) {
    g[i] = kGainFields[i].default_value;
  }
  return g;
}

bool slew_towards(GainValues& running, const GainValues& target, double dt_s) noexcept {
  bool changed = false;
  for (std::size_t i = 0; i < kNumGains; ++i) {
    const double diff = target[i] - running[i];
    if (diff == 0.0) continue;
    const double limit = kGainFields[i].max_step * kSlewSteps_per_s * dt_s;
    if (kGainFields[i].max_step == 0.0 || std::abs(diff) <= limit) {
      running[i] = target[i];
    } else {
      running[i] += diff > 0.0 ? limit : -limit;
    }
    changed = true;
  }
  return changed;
}

std::optional<std::size_t> find_gain(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kNumGains; ++i) {
    if (kGainFields[i].name == name) {
      return i;
    }
  }
  return std::nullopt;
}

}  // namespace tandem::gains
