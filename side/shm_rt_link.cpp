#include "side/shm_rt_link.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

#include "rt/histogram.hpp"
#include "rt/phase_stats.hpp"

namespace tandem::side {

namespace {
template <std::size_t N>
void copy(const std::array<double, N>& from, double (&to)[N]) {
  std::copy(from.begin(), from.end(), to);
}
}  // namespace

ShmRtLink::ShmRtLink(const std::string& vehicle, const gains::GainValues& file_gains)
    : tele_shm_(rt::ShmRegion::attach(shm::telemetry_shm_name(vehicle), shm::kTelemetryLayout)),
      gains_shm_(rt::ShmRegion::attach(shm::gains_shm_name(vehicle), shm::kGainsLayout)),
      tele_(tele_shm_.as<shm::TelemetryRegion>()),
      gains_(gains_shm_.as<shm::GainsRegion>()),
      file_gains_(file_gains) {
  // Everything of tandem-rt's telemetry but the ring index this side pops
  // with is read-only here (its timing, status and histogram bin widths
  // once were writable: a zero width raised SIGFPE in the control thread).
  tele_shm_.make_read_only_except(tele_->ring.consumer_index(), sizeof(std::uint64_t));
}

bool ShmRtLink::pop_state(tandem::lcmt_state& out) {
  shm::TelemetrySample x;
  if (!tele_->ring.pop(x)) {
    return false;
  }
  out.stamp_us = x.stamp_us;
  out.mono_ns = x.mono_ns;
  out.cycle = static_cast<std::int64_t>(x.cycle);
  const std::size_t n = std::min<std::size_t>(x.n_joints, shm::kMaxJoints);
  out.num_joints = static_cast<std::int8_t>(n);
  out.q_rad.assign(x.q_rad.begin(), x.q_rad.begin() + static_cast<std::ptrdiff_t>(n));
  out.dq_rad_s.assign(x.dq_rad_s.begin(), x.dq_rad_s.begin() + static_cast<std::ptrdiff_t>(n));
  out.tau_cmd_Nm.assign(x.tau_cmd_Nm.begin(), x.tau_cmd_Nm.begin() + static_cast<std::ptrdiff_t>(n));
  out.tau_meas_Nm.assign(x.tau_meas_Nm.begin(), x.tau_meas_Nm.begin() + static_cast<std::ptrdiff_t>(n));
  copy(x.p_world_ee_m, out.p_world_ee_m);
  copy(x.quat_world_ee, out.quat_world_ee);
  copy(x.p_world_ee_d_m, out.p_world_ee_d_m);
  copy(x.quat_world_ee_d, out.quat_world_ee_d);
  copy(x.wrench_sensor_N_Nm, out.wrench_sensor_N_Nm);
  out.sigma_w = x.sigma_w;
  out.sigma_w_arm = x.sigma_w_arm;
  copy(x.wrench_at_P_N_Nm, out.wrench_at_P_N_Nm);
  out.task_phase = static_cast<std::int8_t>(x.task_phase);
  out.posture_error_rad = x.posture_error_rad;
  out.m_min_1_kg = x.m_min_1_kg;
  out.friction_mu_hat = x.friction_mu_hat;
  out.warning_bits = static_cast<std::int32_t>(x.warning_bits);
  out.fault_bits = static_cast<std::int64_t>(x.fault_bits);
  out.gains_version = static_cast<std::int64_t>(x.gains_version);
  out.num_gains = static_cast<std::int16_t>(x.gains_applied.size());
  out.gains_applied.assign(x.gains_applied.begin(), x.gains_applied.end());
  out.ring_dropped = static_cast<std::int64_t>(x.ring_dropped);
  out.overruns = static_cast<std::int64_t>(x.overruns);
  return true;
}

void ShmRtLink::fill_timing(tandem::lcmt_timing& out) {
  out.num_phases = static_cast<std::int8_t>(rt::kPhaseCount);
  out.phase.clear();
  out.p50_us.clear();
  out.p99_us.clear();
  out.p999_us.clear();
  out.max_us.clear();
  for (std::size_t i = 0; i < rt::kPhaseCount; ++i) {
    const rt::Percentiles p = rt::percentiles(tele_->timing.hist[i]);
    out.phase.emplace_back(rt::phase_name(static_cast<rt::Phase>(i)));
    out.p50_us.push_back(static_cast<float>(p.p50_ns * 1e-3));
    out.p99_us.push_back(static_cast<float>(p.p99_ns * 1e-3));
    out.p999_us.push_back(static_cast<float>(p.p999_ns * 1e-3));
    out.max_us.push_back(static_cast<float>(p.max_ns * 1e-3));
  }
  const shm::RtStatus& st = tele_->status;
  out.overruns = static_cast<std::int64_t>(st.overruns.load(std::memory_order_relaxed));
  out.max_consecutive_overruns =
      static_cast<std::int64_t>(st.max_consecutive_overruns.load(std::memory_order_relaxed));
  out.ring_dropped = static_cast<std::int64_t>(tele_->ring.dropped());
  out.rt_allocations = static_cast<std::int64_t>(st.rt_allocations.load(std::memory_order_relaxed));
  out.rt_locks = static_cast<std::int64_t>(st.rt_locks.load(std::memory_order_relaxed));
}

gains::GainValues ShmRtLink::running_gains(std::int64_t& version) {
  if (gains_->mailbox.version() == 0) {
    version = 0;
    return file_gains_;
  }
  // A previous tandem-side wrote gains: they are what tandem-rt runs (or
  // adopts next cycle). This process is the only writer, so a read can only
  // fail while an old writer is still finishing; retry briefly.
  shm::GainsMessage msg;
  std::uint64_t v = 0;
  for (int i = 0; i < 1000; ++i) {
    if (gains_->mailbox.try_read(msg, v, 0) == rt::ReadResult::kOk) {
      request_seq_ = msg.request_seq;
      version = static_cast<std::int64_t>(v);
      return msg.values;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  throw rt::ShmError(rt::ShmErrorKind::kSystem, "shm gains mailbox: no consistent read in 100 ms");
}

std::int64_t ShmRtLink::write_gains(const gains::GainValues& gains) {
  shm::GainsMessage msg;
  msg.request_seq = ++request_seq_;
  msg.values = gains;
  gains_->mailbox.write(msg);
  return static_cast<std::int64_t>(gains_->mailbox.version());
}

std::int64_t ShmRtLink::current_cycle() {
  // status.cycles counts completed cycles: the one running now has this number.
  return static_cast<std::int64_t>(tele_->status.cycles.load(std::memory_order_relaxed));
}

bool ShmRtLink::rt_alive() {
  return tele_shm_.writer_alive() && tele_->status.running.load(std::memory_order_acquire) == 1;
}

std::unique_ptr<RtLink> attach_rt(const std::string& vehicle, const gains::GainValues& file_gains,
                                  double wait_s, const std::atomic<bool>* stop) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + std::chrono::duration<double>(wait_s);
  while (true) {
    try {
      return std::make_unique<ShmRtLink>(vehicle, file_gains);
    } catch (const rt::ShmError& e) {
      // A region tandem-rt is creating right now has no header yet and reads
      // as a layout mismatch for a moment; a real mismatch persists.
      const bool creating = e.shm_kind() == rt::ShmErrorKind::kLayoutMismatch &&
                            std::chrono::steady_clock::now() < t0 + std::chrono::seconds(1);
      const bool transient =
          e.shm_kind() == rt::ShmErrorKind::kNotFound || e.shm_kind() == rt::ShmErrorKind::kStale || creating;
      if (!transient || std::chrono::steady_clock::now() >= deadline || (stop != nullptr && stop->load())) {
        throw;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::uint32_t ShmRtLink::current_faults() {
  return tele_->status.fault_bits.load(std::memory_order_relaxed);
}

std::int64_t ShmRtLink::write_team(const shm::TeamMessage& message) {
  gains_->team.write(message);
  return static_cast<std::int64_t>(gains_->team.version());
}

bool ShmRtLink::team_result(std::uint64_t request_seq, bool& accepted, std::string& detail) {
  shm::TeamResult r;
  std::uint64_t version = 0;
  if (tele_->team_result.try_read(r, version, 0) != rt::ReadResult::kOk || r.request_seq != request_seq)
    return false;
  accepted = r.accepted != 0;
  r.detail.back() = '\0';
  detail = r.detail.data();
  return true;
}

void ShmRtLink::request_stop(std::uint32_t reason) {
  gains_->stop_request.store(reason, std::memory_order_release);
}

}  // namespace tandem::side
