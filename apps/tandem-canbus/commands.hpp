#pragma once
// The tandem-canbus subcommands; each returns the process exit status.
#include <cstdint>
#include <string>

#include "drivers/can/sim_fault.hpp"

namespace tandem::apps::canbus {

/// Exit status: 0 ok, 1 refused/overloaded or failed check, 2 usage/config error.
int cmd_load(const std::string& vehicle_file);
/// `vehicle_file` non-empty: each line is followed by the frame in words
/// (drivers::describe_frame) for the vehicle's bus on this simulated bus.
int cmd_dump(const std::string& bus, std::int64_t count, double seconds,
             const std::string& vehicle_file = {});
int cmd_stats(const std::string& bus, double interval_s);

struct InjectArgs {
  std::string bus;
  std::string kind;  ///< drop, corrupt, delay, silence, babble, error-passive, bus-off, clear, recover
  std::string node;  ///< node name (empty: any)
  std::string id;    ///< "0x181"
  std::string mask;  ///< default: exact id when id is given
  double delay_us = 0.0;
  std::int32_t count = drivers::kForever;
  std::int32_t every = 1;
  int len = 8;
};
int cmd_inject(const InjectArgs& a);

int cmd_create(const std::string& bus, std::int64_t bitrate, std::int64_t data_bitrate,
               const std::string& clock, double seconds);

}  // namespace tandem::apps::canbus
