#pragma once
// Test double of tandem-rt for SideCore tests: produces telemetry samples on
// demand and adopts a written gain set at the next cycle boundary, like the
// RT thread polling its mailbox once per cycle.
#include <cstdint>
#include <deque>
#include <string>

#include "side/rt_link.hpp"

namespace tandem::testing {

class FakeRt final : public side::RtLink {
 public:
  /// Runs `n` control cycles: each adopts pending gains first, then pushes
  /// one sample (or drops it when `drop` is set, counting the drop).
  void run_cycles(int n, bool drop = false) {
    for (int i = 0; i < n; ++i) {
      ++cycle_;
      if (adopt && mailbox_version_ > version_) {
        gains_ = mailbox_;
        version_ = mailbox_version_;
      }
      tandem::lcmt_state s{};
      s.cycle = cycle_;
      s.mono_ns = cycle_ * 1'000'000;
      s.gains_version = version_;
      s.fault_bits = fault_bits;
      s.num_joints = 9;
      s.q_rad.assign(9, 0.0);
      s.dq_rad_s.assign(9, 0.0);
      s.tau_cmd_Nm.assign(9, 0.0);
      s.tau_meas_Nm.assign(9, 0.0);
      s.dq_rad_s[4] = dq;
      s.tau_cmd_Nm[0] = gains_[0];  // lets a test see the running gains in telemetry
      if (drop) {
        ++dropped_;
      } else {
        s.ring_dropped = dropped_;
        ring_.push_back(s);
      }
    }
  }

  bool pop_state(tandem::lcmt_state& out) override {
    if (ring_.empty()) {
      return false;
    }
    out = ring_.front();
    ring_.pop_front();
    return true;
  }
  void fill_timing(tandem::lcmt_timing& out) override {
    out.num_phases = 1;
    out.phase = {"cycle"};
    out.p50_us = {10.0F};
    out.p99_us = {20.0F};
    out.p999_us = {30.0F};
    out.max_us = {40.0F};
    out.ring_dropped = dropped_;
  }
  gains::GainValues running_gains(std::int64_t& version) override {
    version = version_;
    return gains_;
  }
  std::int64_t write_gains(const gains::GainValues& g) override {
    mailbox_ = g;
    return ++mailbox_version_;
  }
  std::int64_t current_cycle() override { return cycle_; }
  bool rt_alive() override { return alive; }
  std::uint32_t current_faults() override { return static_cast<std::uint32_t>(fault_bits); }
  void request_stop(std::uint32_t reason) override { stop_request = reason; }
  std::int64_t write_team(const shm::TeamMessage& m) override {
    team = m;
    return ++team_version;
  }
  /// Like tandem-rt's main thread: answers the last team task with `team_accepts`.
  bool team_result(std::uint64_t seq, bool& accepted, std::string& detail) override {
    if (team_version == 0 || team.request_seq != seq || !team_answers) return false;
    accepted = team_accepts;
    detail = team_accepts ? "handed to the RT thread" : "refused: a team task is already running";
    return true;
  }
  bool team_answers = true;
  bool team_accepts = true;
  shm::TeamMessage team{};
  std::int64_t team_version = 0;

  [[nodiscard]] const gains::GainValues& gains() const { return gains_; }
  [[nodiscard]] std::int64_t version() const { return version_; }
  [[nodiscard]] std::int64_t cycle() const { return cycle_; }

  bool alive = true;
  std::uint32_t stop_request = 0;
  std::int64_t fault_bits = 0;
  double dq = 0.0;
  /// false: written gains are never adopted (a stuck RT thread).
  bool adopt = true;

 private:
  std::deque<tandem::lcmt_state> ring_;
  std::int64_t cycle_ = 0;
  std::int64_t dropped_ = 0;
  gains::GainValues gains_ = gains::default_gains();
  std::int64_t version_ = 1;
  gains::GainValues mailbox_ = gains::default_gains();
  std::int64_t mailbox_version_ = 1;
};

}  // namespace tandem::testing
