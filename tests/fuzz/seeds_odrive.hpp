#pragma once
// Seeds of fuzz_odrive_feedback (its input format: [node u8] then frame
// records), built with the real encoders of drivers/motor/odrive_codec.hpp:
// what a 0.6 ODrive and tandem put on the bus, and the near misses the
// decoders must refuse. make_seeds.cpp calls odrive_seeds().
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "drivers/motor/odrive_codec.hpp"
#include "tests/fuzz/can_input.hpp"

namespace tandem::fuzz {

inline void odrive_seeds(const std::function<void(const std::string& target, const std::string& seed,
                                                  const std::vector<std::uint8_t>& bytes)>& save) {
  using namespace tandem::drivers;
  const std::string target = "odrive_feedback";
  std::vector<std::uint8_t> b;
  const auto start = [&b](std::uint8_t node) {
    b.clear();
    b.push_back(node);
  };
  const auto frame = [&b](const CanFrame& f) { write_frame(b, f); };

  // Enable, stream torque, disable: the host's side (issue 19 notes §3.5).
  start(3);
  frame(encode_odrive_clear_errors(3));
  frame(encode_odrive_set_controller_mode(3, kOdriveControlTorque, kOdriveInputPassthrough));
  frame(encode_odrive_set_input_torque(3, 0.0));
  frame(encode_odrive_set_axis_state(3, odrive_axis_state::kClosedLoop));
  frame(encode_odrive_set_input_torque(3, 1.5));
  frame(encode_odrive_set_input_torque(3, -0.25));
  frame(encode_odrive_set_axis_state(3, odrive_axis_state::kIdle));
  save(target, "enable_stream_disable", b);

  // The drive's cyclic messages in closed loop.
  start(3);
  frame(encode_odrive_heartbeat(3, {0, odrive_axis_state::kClosedLoop, 0, true}));
  frame(encode_odrive_encoder_estimates(3, {2.5, -1.25}));
  frame(encode_odrive_torques(3, {1.5, 1.4}));
  frame(encode_odrive_encoder_estimates(3, {2.5001, -1.2}));
  frame(encode_odrive_torques(3, {1.5, 1.45}));
  save(target, "cyclic_feedback", b);

  // Watchdog expiry and e-stop on the highest node id.
  start(0x3F);
  frame(encode_odrive_heartbeat(0x3F,
                                {odrive_error::kWatchdogTimerExpired, odrive_axis_state::kIdle, 0, false}));
  frame(encode_odrive_heartbeat(0x3F, {odrive_error::kEstopRequested | odrive_error::kWatchdogTimerExpired,
                                       odrive_axis_state::kIdle, 3, false}));
  frame(encode_odrive_clear_errors(0x3F));
  frame(encode_odrive_heartbeat(0x3F, {0, odrive_axis_state::kIdle, 0, false}));
  save(target, "faults", b);

  // Frames each decoder must refuse: short, FD, extended, error, non-finite floats, another node.
  start(0);
  CanFrame f = encode_odrive_heartbeat(0, {0, odrive_axis_state::kClosedLoop, 0, true});
  f.len = 7;
  frame(f);
  f = encode_odrive_encoder_estimates(0, {1.0, 2.0});
  f.fd = true;
  f.brs = true;
  frame(f);
  f = encode_odrive_torques(0, {1.0, 2.0});
  f.extended = true;
  frame(f);
  f = encode_odrive_encoder_estimates(0, {1.0, 2.0});
  f.error = true;
  frame(f);
  f = encode_odrive_encoder_estimates(0, {std::numeric_limits<double>::max(), 0.0});  // clamped: finite
  frame(f);
  f = encode_odrive_torques(0, {0.0, 0.0});
  f.data[6] = 0xC0;  // 0x7FC00000: a NaN estimate
  f.data[7] = 0x7F;
  frame(f);
  f = encode_odrive_set_input_torque(0, 1.0);
  f.len = 4;  // what hosts that skip the padding send: accepted
  frame(f);
  f.len = 3;
  frame(f);
  frame(encode_odrive_encoder_estimates(1, {1.0, 2.0}));
  save(target, "near_misses", b);
}

}  // namespace tandem::fuzz
