#include "sim/team/team_sim.hpp"

#include "sim/team/team_world.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "rt/periodic_clock.hpp"
#include "schema/config_error.hpp"

namespace tandem::sim {

TeamSim::TeamSim(const team::TeamFile& team, std::vector<TeamVehicle> vehicles, bool fast_wire,
                 double object_mass_scale)
    : team_(team), vehicles_(std::move(vehicles)) {
  if (vehicles_.empty() || vehicles_.size() != team.grasps.size())
    throw schema::ConfigError(team.file + ": grasps: " + std::to_string(team.grasps.size()) + " grasps, " +
                              std::to_string(vehicles_.size()) + " vehicles given");
  period_s_ = static_cast<double>(vehicles_.front().vehicle.rt.period_ns) * 1e-9;
  for (const TeamVehicle& v : vehicles_) {
    if (v.vehicle.rt.period_ns != vehicles_.front().vehicle.rt.period_ns)
      throw schema::ConfigError(v.vehicle.file + ": rt.period_ns: " + std::to_string(v.vehicle.rt.period_ns) +
                                " (allowed: the team's period, " +
                                std::to_string(vehicles_.front().vehicle.rt.period_ns) +
                                " ns: one world steps every vehicle)");
  }
  std::vector<const vehicle::VehicleConfig*> configs;
  for (const TeamVehicle& v : vehicles_) configs.push_back(&v.vehicle);
  Eigen::Isometry3d T_W_O;
  plant_ = make_team_world(team, configs, T_W_O, object_mass_scale);
  truth_.emplace(team_, *plant_, T_W_O.translation());

  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    member_plants_.push_back(std::make_unique<TeamMemberPlant>(*plant_, static_cast<int>(k)));
    SimOptions o = vehicles_[k].options;
    o.clock = SimClock::kLockStep;
    o.fast_wire = fast_wire;
    sims_.push_back(
        std::make_unique<SimVehicle>(vehicles_[k].vehicle, vehicles_[k].layout, *member_plants_[k], o));
  }
}

TeamSim::~TeamSim() = default;

bool TeamSim::drop_quiet_members(std::int64_t now_ns, bool any_ready) {
  bool dropped = false;
  for (std::size_t k = 0; k < sims_.size() && any_ready; ++k) {
    if (gone_[k] || ready_[k] || !seen_[k] || now_ns - last_round_ns_[k] < kGone_ns) continue;
    gone_[k] = true;
    sims_[k]->drop_out();
    dropped = true;
    std::fprintf(stderr,
                 "tandem-sim team: %s sent no SYNC for %.0f ms while the others did: its drives "
                 "drop out (brakes), the world goes on\n",
                 vehicles_[k].vehicle.name.c_str(), static_cast<double>(now_ns - last_round_ns_[k]) * 1e-6);
  }
  return dropped;
}

void TeamSim::measure() {
  std::size_t enabled = 0, drives = 0;
  bool all_up = true;
  for (const auto& s : sims_) {
    enabled += s->drives_enabled();
    drives += s->drives();
    all_up = all_up && s->first_enabled_s() >= 0.0;
  }
  truth_->measure(plant_->time_s(),
                  realtime_team_clock_ ? static_cast<double>(rt::realtime_ns()) * 1e-9 : plant_->time_s(),
                  all_up, enabled, drives);
}

bool TeamSim::serve_realtime(std::int64_t now_ns) {
  const std::size_t n = sims_.size();
  bool any = false;
  for (std::size_t k = 0; k < n; ++k) {
    ready_[k] = sims_[k]->take_syncs();
    if (ready_[k]) {
      seen_[k] = true;
      last_round_ns_[k] = now_ns;
      any = true;
    }
  }
  (void)drop_quiet_members(now_ns, any);
  const auto period_ns = static_cast<std::int64_t>(period_s_ * 1e9 + 0.5);
  if (next_step_ns_ == 0) next_step_ns_ = now_ns + period_ns;
  if (now_ns >= next_step_ns_) {
    for (auto& s : sims_) s->apply_targets();
    plant_->step(period_s_);
    for (auto& s : sims_) s->stepped_only();
    measure();
    next_step_ns_ += period_ns;
    if (next_step_ns_ < now_ns) next_step_ns_ = now_ns + period_ns;  // skip, never burst
  }
  for (std::size_t k = 0; k < n; ++k)
    if (ready_[k]) sims_[k]->answer();
  for (auto& s : sims_) s->flush();
  return any;
}

bool TeamSim::serve(std::int64_t now_ns) {
  const std::size_t n = sims_.size();
  if (gone_.size() != n) {
    gone_.assign(n, false);
    seen_.assign(n, false);
    last_round_ns_.assign(n, now_ns);
    ready_.assign(n, false);
  }
  for (auto& s : sims_) s->take_frames(now_ns);
  if (realtime_team_clock_) return serve_realtime(now_ns);
  bool answered = false;
  std::vector<bool>& ready = ready_;
  for (;;) {
    bool all = true, any = false, anyone_left = false;
    for (std::size_t k = 0; k < n; ++k) {
      ready[k] = sims_[k]->sync_ready();
      if (gone_[k]) continue;
      anyone_left = true;
      all = all && ready[k];
      any = any || ready[k];
    }
    if (!anyone_left) break;
    if (!all) {
      if (!drop_quiet_members(now_ns, any)) break;
      continue;
    }
    answered = true;
    for (auto& s : sims_) s->apply_targets();
    plant_->step(period_s_);
    for (auto& s : sims_) s->stepped_and_answer();
    for (std::size_t k = 0; k < n; ++k) {
      if (ready[k]) {
        seen_[k] = true;
        last_round_ns_[k] = now_ns;
      }
    }
    measure();
  }
  for (auto& s : sims_) s->flush();
  return answered;
}

TeamReport TeamSim::run(const volatile bool& stop, double idle_timeout_s) {
  serve_until(
      stop, idle_timeout_s, truth_->report().gaps,
      [this](std::int64_t now) {
        if (!start_file_.empty() && now >= next_start_check_ns_) {
          next_start_check_ns_ = now + 50'000'000;  // 20 Hz: the start is seconds ahead
          std::ifstream f(start_file_);
          double start = 0.0;
          if (f >> start && std::isfinite(start) && start >= 0.0) {
            truth_->set_start(start);
            std::fprintf(stderr, "tandem-sim team: the common start is %.3f s (from %s)\n", start,
                         start_file_.c_str());
            start_file_.clear();
          }
        }
        return serve(now);
      },
      [this] { return truth_->report().sim_time_s; });
  return report();
}

TeamReport TeamSim::report() const {
  TeamReport r = truth_->report();
  r.members.clear();
  for (const auto& s : sims_) r.members.push_back(s->report());
  return r;
}

}  // namespace tandem::sim
