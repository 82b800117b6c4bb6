#pragma once
// Shared by the tandem-side tests: an LCM inbox and gains request builders.
#include <lcm/lcm-cpp.hpp>

#include <string>
#include <vector>

#include "gains/auth.hpp"
#include "gains/lcm_codec.hpp"
#include "side/clock.hpp"
#include "tandem/lcmt_fault.hpp"
#include "tandem/lcmt_gains_ack.hpp"
#include "tandem/lcmt_state.hpp"
#include "tandem/lcmt_timing.hpp"

namespace tandem::testing {

/// Everything received, per type, in arrival order.
struct Inbox {
  std::vector<tandem::lcmt_gains_ack> acks;
  std::vector<tandem::lcmt_state> states;
  std::vector<tandem::lcmt_fault> faults;
  std::vector<tandem::lcmt_timing> timings;
  void ack(const lcm::ReceiveBuffer*, const std::string&, const tandem::lcmt_gains_ack* m) {
    acks.push_back(*m);
  }
  void state(const lcm::ReceiveBuffer*, const std::string&, const tandem::lcmt_state* m) {
    states.push_back(*m);
  }
  void fault(const lcm::ReceiveBuffer*, const std::string&, const tandem::lcmt_fault* m) {
    faults.push_back(*m);
  }
  void timing(const lcm::ReceiveBuffer*, const std::string&, const tandem::lcmt_timing* m) {
    timings.push_back(*m);
  }
};

/// A set request for "romeo", stamped now, signed with `key` unless null.
inline gains::GainsRequest set_request(std::vector<std::string> names, std::vector<double> values,
                                       std::int64_t seq, const gains::GainsKey* key) {
  gains::GainsRequest r;
  r.stamp_us = side::realtime_us();
  r.seq = seq;
  r.vehicle = "romeo";
  r.names = std::move(names);
  r.values = std::move(values);
  if (key != nullptr) {
    gains::sign_request(r, *key);
  }
  return r;
}

inline std::vector<std::uint8_t> bytes_of(const gains::GainsRequest& r) {
  return gains::encode_lcm(gains::to_lcm(r));
}

}  // namespace tandem::testing
