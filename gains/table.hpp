#pragma once
// The gains a vehicle can be tuned with, declared once (STYLE.md 19): name
// (the unit is part of it, STYLE.md 17), unit, allowed range, default, whether
// it may change while the robot moves, and the largest change one request may
// make. The vehicle file's [gains] section and the LCM gains requests are
// both checked against this table. Defaults: THEORY.md sections 4-7.
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace tandem::gains {

struct GainField {
  std::string_view name;         ///< e.g. "task_kp_lin_1_s2"
  std::string_view unit;         ///< e.g. "1/s^2"
  double min;                    ///< inclusive
  double max;                    ///< inclusive
  double default_value;          ///< THEORY.md default
  bool may_change_while_moving;  ///< false: refused unless the robot is at rest
  double max_step;               ///< largest |new - old| per request; 0 = no limit
  std::string_view description;
};

// The one declaration: X(name, unit, min, max, default, may change while
// moving, max step per request, description). It gives the table below, the
// Gain index enum and the typed Gains struct; the vehicle-file keys and the
// LCM names are the names. Every gain here takes effect in the controller
// (tests/control and robot tests change each one and see it).
#define TANDEM_GAINS(X)                                                                                     \
  X(task_kp_ang_1_s2, "1/s^2", 0.0, 2500.0, 400.0, true, 200.0, "task stiffness, angular axes")             \
  X(task_kv_ang_1_s, "1/s", 0.0, 200.0, 40.0, true, 20.0, "task damping, angular axes")                     \
  X(task_kp_lin_1_s2, "1/s^2", 0.0, 2500.0, 400.0, true, 200.0, "task stiffness, linear axes")              \
  X(task_kv_lin_1_s, "1/s", 0.0, 200.0, 40.0, true, 20.0, "task damping, linear axes")                      \
  X(posture_kp_arm_1_s2, "1/s^2", 0.0, 400.0, 25.0, true, 25.0, "null-space posture stiffness, arm joints") \
  X(posture_kv_arm_1_s, "1/s", 0.0, 80.0, 10.0, true, 10.0, "null-space posture damping, arm joints")       \
  X(base_kv_1_s, "1/s", 0.0, 40.0, 4.0, true, 4.0, "base velocity gain (x, y)")                             \
  X(base_kp_yaw_1_s2, "1/s^2", 0.0, 100.0, 1.0, true, 5.0, "base yaw posture stiffness")                    \
  X(base_kv_yaw_1_s, "1/s", 0.0, 40.0, 2.0, true, 4.0, "base yaw damping")                                  \
  X(force_kf, "1", 0.0, 2.0, 0.2, true, 0.1, "force error gain K_f (THEORY.md 4.3 bound)")                  \
  X(force_kvf_1_s, "1/s", 0.0, 400.0, 100.0, true, 50.0, "force-space damping K_vf")                        \
  X(force_ki_1_s, "1/s", 0.0, 100.0, 10.0, true, 10.0, "force error integral K_fi, in contact only")        \
  X(force_friction_ff, "1", 0.0, 1.0, 1.0, true, 0.5, "share of the sensed tool friction fed forward")      \
  X(force_filter_Hz, "Hz", 1.0, 200.0, 30.0, false, 0.0, "force sensor low-pass cut-off")

/// Index of each gain in kGainFields and GainValues.
enum class Gain : std::size_t {
#define TANDEM_GAIN_ENUM(name, ...) name,
  TANDEM_GAINS(TANDEM_GAIN_ENUM)
#undef TANDEM_GAIN_ENUM
};

inline constexpr std::array kGainFields{
#define TANDEM_GAIN_FIELD(name, unit, lo, hi, def, moving, step, desc) \
  GainField{#name, unit, lo, hi, def, moving, step, desc},
    TANDEM_GAINS(TANDEM_GAIN_FIELD)
#undef TANDEM_GAIN_FIELD
};

inline constexpr std::size_t kNumGains = kGainFields.size();

/// One complete gain set, indexed like kGainFields. Trivially copyable, so it
/// fits a shared-memory mailbox unchanged (STYLE.md 18).
using GainValues = std::array<double, kNumGains>;

/// The same set with a typed member per gain, for the controller.
struct Gains {
#define TANDEM_GAIN_MEMBER(name, unit, lo, hi, def, ...) double name = def;
  TANDEM_GAINS(TANDEM_GAIN_MEMBER)
#undef TANDEM_GAIN_MEMBER
};

[[nodiscard]] constexpr double& at(GainValues& g, Gain k) noexcept {
  return g[static_cast<std::size_t>(k)];
}
[[nodiscard]] constexpr double at(const GainValues& g, Gain k) noexcept {
  return g[static_cast<std::size_t>(k)];
}

/// The typed view of a gain set (kGainFields order).
[[nodiscard]] constexpr Gains to_gains(const GainValues& v) noexcept {
  Gains g;
#define TANDEM_GAIN_COPY(name, ...) g.name = at(v, Gain::name);
  TANDEM_GAINS(TANDEM_GAIN_COPY)
#undef TANDEM_GAIN_COPY
  return g;
}

/// Every field at its default.
[[nodiscard]] GainValues default_gains() noexcept;

/// The table's ranges on a whole set (tandem-rt checks them again on what
/// the shared mailbox holds: any process of its uid can write there): every
/// value in [min, max], NaN and ±inf never. Returns the index of the first
/// gain outside, or kNumGains. max_step is a rule on requests, relative to
/// what tandem-side last accepted, which may not have reached the RT thread
/// yet (the mailbox holds one set), so it stays tandem-side's. RT-safe.
[[nodiscard]] constexpr std::size_t first_out_of_range(const GainValues& next) noexcept {
  for (std::size_t i = 0; i < kNumGains; ++i) {
    const GainField& f = kGainFields[i];
    if (!(next[i] >= f.min && next[i] <= f.max)) return i;
  }
  return kNumGains;
}

/// The RT thread's own rate limit (issue 16: ten requests of +max_step each
/// took a gain from 400 to 2400 in 0.6 s). The running set moves towards
/// the adopted one by at most max_step per second per gain (kSlewSteps_per_s
/// steps a second), however many requests or mailbox writes came; a gain
/// without a step limit (max_step 0: changed at rest only) moves at once.
/// `dt_s` is the time since the last call. Returns true if `running`
/// changed; it ends exactly on `target`. RT-safe.
inline constexpr double kSlewSteps_per_s = 1.0;
[[nodiscard]] bool slew_towards(GainValues& running, const GainValues& target, double dt_s) noexcept;

/// Index of `name` in kGainFields, or nullopt for an unknown name.
[[nodiscard]] std::optional<std::size_t> find_gain(std::string_view name) noexcept;

}  // namespace tandem::gains
