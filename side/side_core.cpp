#include "side/side_core.hpp"

#include "gains/lcm_wire.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <utility>

#include "gains/lcm_codec.hpp"
#include "ipc/shm_layout.hpp"
#include "side/channels.hpp"
#include "tandem/lcmt_fault.hpp"
#include "tandem/lcmt_team_ack.hpp"

namespace tandem::side {

SideCore::SideCore(SideConfig config, RtLink& rt, lcm::LCM& lcm, gains::GainsGate gate,
                   std::optional<TeamGate> team)
    : config_(std::move(config)),
      rt_(rt),
      lcm_(lcm),
      gate_(std::move(gate)),
      ch_state_(channel(config_.vehicle, "STATE")),
      ch_timing_(channel(config_.vehicle, "TIMING")),
      ch_fault_(channel(config_.vehicle, "FAULT")),
      ch_ack_(channel(config_.vehicle, "GAINS_ACK")),
      team_gate_(std::move(team)),
      ch_team_ack_(channel(config_.vehicle, "TEAM_ACK")) {
  running_ = rt_.running_gains(running_version_);
  seen_version_ = running_version_;
}

int SideCore::step(std::int64_t now_us, std::int64_t mono_us) {
  // A fault is published from tandem-rt's latched bits first, not when the
  // sample that carries it is drained: a team peer must not wait for this
  // side's telemetry backlog to stop.
  publish_faults(rt_.current_faults(), rt_.current_cycle(), now_us);
  tandem::lcmt_state& s = sample_;
  const std::int64_t rt_cycle = rt_.current_cycle();
  int taken = 0;
  for (; taken < config_.max_per_step && rt_.pop_state(s); ++taken) {
    last_cycle_ = s.cycle;
    seen_version_ = s.gains_version;
    double dq_max = 0.0;
    for (const double dq : s.dq_rad_s) {
      dq_max = std::fmax(dq_max, std::fabs(dq));
    }
    if (rt_cycle - s.cycle <= config_.fresh_cycles) moving_ = dq_max > config_.moving_threshold;
    while (!pending_.empty() && s.gains_version >= pending_.front().version) {
      PendingAck& p = pending_.front();
      p.ack.cycle_applied = s.cycle;
      send_ack(p.ack, now_us);
      pending_.pop_front();
    }
    publish_faults(s.fault_bits, s.cycle, now_us);
    const bool changed = s.fault_bits != prev_sample_faults_;
    prev_sample_faults_ = s.fault_bits;
    last_published_ = config_.decimation <= 1 || s.cycle % config_.decimation == 0 || changed;
    if (last_published_) publish_state(s);
  }
  while (!pending_.empty() && mono_us > pending_.front().deadline_mono_us) {
    PendingAck& p = pending_.front();
    p.ack.accepted = false;
    p.ack.reason_code = static_cast<std::int16_t>(gains::GainsReason::kNotApplied);
    p.ack.reason = std::string(gains::reason_name(gains::GainsReason::kNotApplied));
    p.ack.detail = "validated and handed to tandem-rt, but not seen running within " +
                   std::to_string(config_.ack_timeout_us / 1000) +
                   " ms; it is still in the mailbox and may be adopted later";
    ++counters_.gains_rejected;
    send_ack(p.ack, now_us);
    pending_.pop_front();
  }
  resolve_team(now_us, mono_us);
  if (mono_us >= next_timing_mono_us_) {
    next_timing_mono_us_ = mono_us + config_.timing_period_us;
    publish_timing(now_us);
  }
  return taken;
}

void SideCore::publish_last() {
  if (last_published_) return;
  publish_state(sample_);
  last_published_ = true;
}

void SideCore::on_gains(const void* data, std::size_t size, std::int64_t now_us, std::int64_t mono_us) {
  const gains::DecodedRequest d = gains::decode_gains_request(data, size, gate_.config().limits);
  gains::GainsVerdict v;
  std::int64_t seq = 0;
  if (d.reason != gains::GainsReason::kOk) {
    v = gains::GainsVerdict{d.reason, "", d.detail, running_};
  } else {
    seq = d.request.seq;
    if (d.request.op == static_cast<std::int8_t>(gains::GainsOp::kSet) && !rt_.rt_alive()) {
      v = gains::GainsVerdict{gains::GainsReason::kNoRt, "", "tandem-rt is not running; nothing changed",
                              running_};
    } else {
      v = gate_.check(d.request, now_us, running_, moving_);
    }
  }
  tandem::lcmt_gains_ack ack = gains::make_ack(gate_, seq, v, v.ok() ? v.next : running_);
  const std::int64_t rt_cycle = rt_.current_cycle();
  ack.cycle_received = rt_cycle >= 0 ? rt_cycle : last_cycle_;
  count_verdict(v.reason);
  const bool is_set =
      d.reason == gains::GainsReason::kOk && d.request.op == static_cast<std::int8_t>(gains::GainsOp::kSet);
  if (!v.ok() || !is_set) {
    ack.gains_version = seen_version_;
    if (v.ok()) {
      ack.cycle_applied = -1;  // a query changes nothing
    }
    send_ack(ack, now_us);
    return;
  }
  running_ = v.next;
  running_version_ = rt_.write_gains(running_);
  ack.gains_version = running_version_;
  pending_.push_back(PendingAck{std::move(ack), running_version_, mono_us + config_.ack_timeout_us});
}

void SideCore::on_team(const void* data, std::size_t size, std::int64_t now_us, std::int64_t mono_us) {
  tandem::lcmt_team_ack ack{};
  ack.vehicle = config_.vehicle;
  ack.cycle_received = rt_.current_cycle();
  ack.grasp = -1;
  if (!team_gate_) {
    ack.reason = "no_team";
    ack.detail = "this tandem-side takes no team tasks (no key)";
  } else {
    const TeamVerdict v = team_gate_->check(data, size, now_us);
    ack.seq = v.seq;
    ack.reason = v.reason;
    ack.detail = v.detail;
    ack.grasp = v.grasp;
    if (v.ok() && v.op == TeamOp::kStop) {
      rt_.request_stop(shm::kStopTeamCommand);
      ack.accepted = true;
      ack.detail = "stop requested";
    } else if (v.ok() && !rt_.rt_alive()) {
      ack.reason = "no_rt";
      ack.detail = "tandem-rt is not running; nothing handed over";
    } else if (v.ok()) {
      shm::TeamMessage m;
      m.request_seq = static_cast<std::uint64_t>(v.seq);
      m.op = static_cast<std::int32_t>(TeamOp::kRun);
      m.grasp = v.grasp;
      m.start_clock_s = v.start_clock_s;
      m.toml_len = static_cast<std::uint32_t>(v.toml.size());
      std::copy(v.toml.begin(), v.toml.end(), m.toml.begin());
      (void)rt_.write_team(m);
      // Answered when tandem-rt has parsed it again and taken (or refused) it.
      pending_team_.push_back(PendingTeam{ack, m.request_seq, mono_us + 5 * config_.ack_timeout_us});
      return;
    }
  }
  send_team_ack(ack, now_us);
}

void SideCore::send_team_ack(tandem::lcmt_team_ack& ack, std::int64_t now_us) {
  if (ack.accepted) {
    ++counters_.team_accepted;
  } else {
    ++counters_.team_rejected;
  }
  ack.stamp_us = now_us;
  ack.mac_len = 0;
  ack.mac.clear();
  if (team_gate_ && team_gate_->config().key) sign_team_ack(ack, *team_gate_->config().key);
  if (lcm_.publish(ch_team_ack_, &ack) != 0) ++counters_.lcm_errors;
}

void SideCore::resolve_team(std::int64_t now_us, std::int64_t mono_us) {
  while (!pending_team_.empty()) {
    PendingTeam& p = pending_team_.front();
    bool accepted = false;
    std::string detail;
    if (rt_.team_result(p.seq, accepted, detail)) {
      p.ack.accepted = accepted;
      p.ack.reason = accepted ? "ok" : "refused_by_rt";
      p.ack.detail = detail;
    } else if (mono_us > p.deadline_mono_us) {
      p.ack.accepted = false;
      p.ack.reason = "not_adopted";
      p.ack.detail = "validated and handed over, but tandem-rt did not take it within " +
                     std::to_string(5 * config_.ack_timeout_us / 1000) +
                     " ms (it runs a scene or its own team file, or not on the plant clock)";
    } else {
      return;
    }
    send_team_ack(p.ack, now_us);
    pending_team_.pop_front();
  }
}

void SideCore::count_verdict(gains::GainsReason r) {
  if (r == gains::GainsReason::kOk) {
    ++counters_.gains_accepted;
    return;
  }
  ++counters_.gains_rejected;
  if (gains::is_auth_failure(r)) {
    ++counters_.gains_auth_failed;
  }
}

void SideCore::send_ack(tandem::lcmt_gains_ack& ack, std::int64_t now_us) {
  ack.stamp_us = now_us;
  // Signed whenever this vehicle has its key (an unsigned lab vehicle
  // without one says so in the ack's warning): tandem-gains believes only
  // an ack that verifies.
  if (gate_.config().key) gains::sign_ack(ack, *gate_.config().key);
  if (lcm_.publish(ch_ack_, &ack) != 0) {
    ++counters_.lcm_errors;
  }
}

void SideCore::publish_state(tandem::lcmt_state& s) {
  s.vehicle = config_.vehicle;
  s.gains_rejected = counters_.gains_rejected;
  s.gains_auth_failed = counters_.gains_auth_failed;
  if (lcm_.publish(ch_state_, &s) != 0) {
    ++counters_.lcm_errors;
  } else {
    ++counters_.published;
  }
}

void SideCore::publish_faults(std::int64_t bits, std::int64_t cycle, std::int64_t now_us) {
  // Faults latch in tandem-rt: the union of what was seen is what was published.
  const auto raised = static_cast<std::uint64_t>(bits & ~last_fault_bits_);
  last_fault_bits_ |= bits;
  for (int bit = 0; bit < 64; ++bit) {
    if ((raised >> bit & 1U) == 0) {
      continue;
    }
    tandem::lcmt_fault f;
    f.stamp_us = now_us;
    f.cycle = cycle;
    f.code = bit;
    f.fault_bits = last_fault_bits_;
    f.vehicle = config_.vehicle;
    const std::string_view name = bit < 32 ? shm::fault_name(1U << bit) : std::string_view();
    f.detail = (name.empty() ? "fault bit " + std::to_string(bit)
                             : std::string(name) + " (bit " + std::to_string(bit) + ")") +
               " raised by cycle " + std::to_string(cycle);
    if (lcm_.publish(ch_fault_, &f) != 0) {
      ++counters_.lcm_errors;
    } else {
      ++counters_.faults_published;
    }
  }
}

void SideCore::on_peer_fault(const void* data, std::size_t size) {
  // The wire first (gains/lcm_wire.hpp: lcm-gen trusts string lengths):
  // hash, stamp, cycle, code, fault_bits, vehicle, detail.
  gains::LcmWire w(data, size);
  if (!(w.skip(8 + 8 + 8 + 4 + 8) && w.string() && w.string() && w.at_end())) return;
  tandem::lcmt_fault f;
  try {  // a bad length field throws in LCM's decoder: ignored like any garbage
    if (size > static_cast<std::size_t>(INT32_MAX) || f.decode(data, 0, static_cast<int>(size)) < 0) return;
  } catch (const std::exception&) {
    return;
  }
  if (std::find(config_.team_peers.begin(), config_.team_peers.end(), f.vehicle) == config_.team_peers.end())
    return;
  if (!team_stop_cause_.empty()) return;  // asked once; the loop never resumes
  team_stop_cause_ = f.vehicle + ": " + f.detail;
  rt_.request_stop(shm::kStopTeamFault);
  ++counters_.team_stops;
}

void SideCore::publish_timing(std::int64_t now_us) {
  tandem::lcmt_timing t;
  rt_.fill_timing(t);
  t.stamp_us = now_us;
  t.cycle = last_cycle_;
  t.vehicle = config_.vehicle;
  t.side_published = counters_.published;
  t.side_lcm_errors = counters_.lcm_errors;
  t.side_cpu_percent = cpu_percent_;
  t.gains_accepted = counters_.gains_accepted;
  t.gains_rejected = counters_.gains_rejected;
  t.gains_auth_failed = counters_.gains_auth_failed;
  if (lcm_.publish(ch_timing_, &t) != 0) {
    ++counters_.lcm_errors;
  }
}

}  // namespace tandem::side
