// tandem-team: send a team task to every vehicle of a team file, show each
// vehicle's acceptance, or stop the team (issue 15, docs/cooperation.md).
//   tandem-team send --team config/teams/basket.toml [--keys-dir DIR] [--suffix S]
//   tandem-team stop --team config/teams/basket.toml [--keys-dir DIR] [--suffix S]
// send: checks the file here first (file:line: field: reason), reads each
// vehicle's team clock from its telemetry (--clock plant: cycle x period;
// --clock realtime, the default: CLOCK_REALTIME, which must agree with this
// machine's within kMaxSkew_s), picks the common start start_delay_s after
// the latest of them, sends each
// vehicle its request signed with its own key, and waits for every ack. If
// any vehicle refuses, the others are sent a stop: a team moves whole or
// not at all. Exit: 0 every vehicle accepted; 2 a vehicle refused (printed);
// 3 no ack or no telemetry before the timeout; 1 usage or setup error.
#include <lcm/lcm-cpp.hpp>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "gains/auth.hpp"
#include "schema/config_error.hpp"
#include "side/channels.hpp"
#include "side/clock.hpp"
#include "side/team_gate.hpp"
#include "tandem/lcmt_state.hpp"
#include "tandem/lcmt_team_ack.hpp"
#include "tandem/lcmt_team_task.hpp"
#include "team/team_file.hpp"
#include "vehicle/vehicle_config.hpp"

namespace {
using namespace tandem;
constexpr int kExitRefused = 2;
constexpr int kExitTimeout = 3;
/// Real-time clock: a vehicle whose telemetry stamps differ from this
/// machine's clock by more than this is not synchronized (or its telemetry
/// is that late): the team would not start together.
constexpr double kMaxSkew_s = 0.25;

struct Member {
  std::string name;      ///< in the team file
  std::string instance;  ///< as it runs (name + suffix)
  double period_s = 1e-3;
  gains::GainsKey key{};
  std::optional<std::int64_t> cycle;  ///< latest telemetry cycle
  double skew_s = 0.0;                ///< its stamp_us − this machine's CLOCK_REALTIME on arrival
  std::optional<tandem::lcmt_team_ack> ack;
  std::int64_t seq = 0;
  int forged = 0;  ///< acks for this request that did not verify with its key
};

struct Inbox {
  std::vector<Member>* members = nullptr;
  void state(const lcm::ReceiveBuffer*, const std::string& ch, const tandem::lcmt_state* s) {
    for (Member& m : *members)
      if (ch == side::channel(m.instance, "STATE")) {
        m.cycle = std::max(m.cycle.value_or(0), s->cycle);
        m.skew_s = static_cast<double>(s->stamp_us - side::realtime_us()) * 1e-6;
      }
  }
  void ack(const lcm::ReceiveBuffer*, const std::string& ch, const tandem::lcmt_team_ack* a) {
    for (Member& m : *members)
      if (ch == side::channel(m.instance, "TEAM_ACK") && a->seq == m.seq) {
        // Signed by the vehicle's tandem-side: anyone on the group could
        // answer "accepted" for it.
        if (side::verify_team_ack(*a, m.key)) {
          m.ack = *a;
        } else {
          ++m.forged;
        }
      }
  }
};

bool wait_for(lcm::LCM& lcm, int timeout_ms, const std::function<bool()>& done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!done()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    lcm.handleTimeout(10);
  }
  return true;
}

void send(lcm::LCM& lcm, std::vector<Member>& members, const team::TeamFile& team, const std::string& text,
          side::TeamOp op, double start_clock_s) {
  for (Member& m : members) {
    tandem::lcmt_team_task r{};
    r.stamp_us = side::realtime_us();
    r.seq = r.stamp_us;  // increasing across runs of this command, per vehicle
    r.vehicle = m.instance;
    r.member = m.name;
    r.op = static_cast<std::int8_t>(op);
    r.team = team.name;
    r.toml = op == side::TeamOp::kRun ? text : "";
    r.start_clock_s = start_clock_s;
    side::sign_team_request(r, m.key);
    m.seq = r.seq;
    m.ack.reset();
    m.forged = 0;
    lcm.publish(side::channel(m.instance, "TEAM"), &r);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tandem-team: send a team task to its vehicles, or stop the team"};
  app.require_subcommand(1);
  std::string team_path, keys_dir, suffix, vehicles_dir = "config/vehicles",
                                           url = std::string(side::kDefaultLcmUrl);
  int timeout_ms = 3000;
  std::string clock = "realtime";
  for (CLI::App* sub : {app.add_subcommand("send", "send the team task; print each vehicle's acceptance"),
                        app.add_subcommand("stop", "stop every vehicle of the team")}) {
    sub->add_option("--team", team_path, "team file (config/teams/*.toml)")->required();
    sub->add_option("--keys-dir", keys_dir, "where <vehicle>.key are (default ~/.config/tandem/keys)");
    sub->add_option("--suffix", suffix, "the vehicles run as <vehicle><suffix> (tandem-rt --name)");
    sub->add_option("--vehicles-dir", vehicles_dir, "where <vehicle>.toml are (their periods)")
        ->capture_default_str();
    sub->add_option("--lcm-url", url, "LCM URL")->capture_default_str();
    sub->add_option("--timeout-ms", timeout_ms, "wait this long for telemetry and acks")
        ->capture_default_str();
    sub->add_option("--clock", clock,
                    "the vehicles' team clock: realtime (CLOCK_REALTIME, synchronized vehicles) or plant "
                    "(tandem-rt --clock plant in simulation)")
        ->check(CLI::IsMember({"realtime", "plant"}))
        ->capture_default_str();
  }
  CLI11_PARSE(app, argc, argv);
  const bool stop = app.got_subcommand("stop");
  try {
    const team::TeamFile team = team::load_team(team_path);
    std::stringstream text;
    text << std::ifstream(team_path).rdbuf();
    std::vector<Member> members;
    for (const team::TeamGrasp& g : team.grasps) {
      Member m;
      m.name = g.vehicle;
      m.instance = g.vehicle + suffix;
      const vehicle::VehicleConfig v = vehicle::load_vehicle(vehicles_dir + "/" + g.vehicle + ".toml");
      m.period_s = static_cast<double>(v.rt.period_ns) * 1e-9;
      m.key = gains::read_gains_key(keys_dir.empty() ? side::default_gains_key_path(m.instance)
                                                     : keys_dir + "/" + m.instance + ".key");
      members.push_back(std::move(m));
    }
    lcm::LCM lcm(url);
    if (!lcm.good())
      throw schema::ConfigError("LCM: cannot open " + url + " (no multicast route? run scripts/lcm-route)");
    Inbox inbox{&members};
    for (const Member& m : members) {
      lcm.subscribe(side::channel(m.instance, "STATE"), &Inbox::state, &inbox);
      lcm.subscribe(side::channel(m.instance, "TEAM_ACK"), &Inbox::ack, &inbox);
    }
    double start = 0.0;
    if (!stop) {
      // The common start: start_delay_s after the latest team clock reported.
      if (!wait_for(lcm, timeout_ms, [&] {
            return std::all_of(members.begin(), members.end(),
                               [](const Member& m) { return m.cycle.has_value(); });
          })) {
        for (const Member& m : members)
          if (!m.cycle)
            std::fprintf(stderr, "tandem-team: %s: no telemetry (is its tandem-side running?)\n",
                         m.instance.c_str());
        return kExitTimeout;
      }
      if (clock == "plant") {
        for (const Member& m : members) start = std::max(start, static_cast<double>(*m.cycle) * m.period_s);
      } else {
        bool skewed = false;
        for (const Member& m : members) {
          if (std::abs(m.skew_s) <= kMaxSkew_s) continue;
          std::fprintf(stderr,
                       "tandem-team: %s: its clock is %+.3f s from this machine's (allowed: %.2f s): "
                       "synchronize the vehicles' clocks (chrony, PTP) before a team task\n",
                       m.instance.c_str(), m.skew_s, kMaxSkew_s);
          skewed = true;
        }
        if (skewed) return kExitRefused;
        start = static_cast<double>(side::realtime_us()) * 1e-6;
      }
      start += team.start_delay_s;
    }
    send(lcm, members, team, text.str(), stop ? side::TeamOp::kStop : side::TeamOp::kRun, start);
    const bool all = wait_for(lcm, timeout_ms, [&] {
      return std::all_of(members.begin(), members.end(), [](const Member& m) { return m.ack.has_value(); });
    });
    std::printf("team %s: %s to %zu vehicles%s\n", team.name.c_str(), stop ? "stop" : "task", members.size(),
                stop ? "" : (", common start at " + std::to_string(start) + " s on the team clock").c_str());
    bool refused = false;
    for (const Member& m : members) {
      if (m.forged > 0)
        std::printf("  %-16s ignored %d ack(s) that did not verify with its key (forged, or another key)\n",
                    m.instance.c_str(), m.forged);
      if (!m.ack) {
        std::printf("  %-16s no answer within %d ms\n", m.instance.c_str(), timeout_ms);
        continue;
      }
      refused = refused || !m.ack->accepted;
      std::printf("  %-16s %-9s grasp %d  %s%s%s\n", m.instance.c_str(),
                  m.ack->accepted ? "accepted" : "REFUSED", m.ack->grasp, m.ack->reason.c_str(),
                  m.ack->detail.empty() ? "" : ": ", m.ack->detail.c_str());
    }
    if (!stop && (refused || !all)) {
      // A team moves whole or not at all.
      send(lcm, members, team, "", side::TeamOp::kStop, 0.0);
      (void)wait_for(lcm, timeout_ms, [&] {
        return std::all_of(members.begin(), members.end(), [](const Member& m) { return m.ack.has_value(); });
      });
      std::printf("team %s: not every vehicle accepted: stop sent to every vehicle\n", team.name.c_str());
    }
    if (!all) return kExitTimeout;
    return refused ? kExitRefused : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
