// Publishes lcmt_state on TANDEM_ROMEO_STATE at 1 kHz for the lcm-spy test.
//   lcm_spy_pub SECONDS
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "side/channels.hpp"
#include "tandem/lcmt_state.hpp"

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 10.0;
  lcm::LCM lc{std::string(tandem::side::kDefaultLcmUrl)};
  if (!lc.good()) {
    std::fprintf(stderr, "lcm_spy_pub: LCM init failed\n");
    return 1;
  }
  tandem::lcmt_state s{};
  s.vehicle = "romeo";
  s.num_joints = 9;
  for (auto* v : {&s.q_rad, &s.dq_rad_s, &s.tau_cmd_Nm, &s.tau_meas_Nm}) v->assign(9, 0.0);
  const std::string ch = tandem::side::channel("romeo", "STATE");
  auto next = std::chrono::steady_clock::now();
  const auto end = next + std::chrono::duration<double>(seconds);
  while (next < end) {
    ++s.cycle;
    s.q_rad[3] = 1e-3 * static_cast<double>(s.cycle);
    lc.publish(ch, &s);
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
  }
  return 0;
}
