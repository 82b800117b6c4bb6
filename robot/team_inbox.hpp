#pragma once
// tandem-rt's main thread (never the RT thread): the team tasks tandem-side
// validated and put in the gains region's team mailbox. Each new one is
// parsed again with the team file's parser (so tandem-rt does not trust
// tandem-side's verdict), built into a TeamTask for this vehicle, and
// offered to the controller, which the RT thread adopts between cycles.
// One team task per tandem-rt run; the built tasks live as long as this.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ipc/shm_layout.hpp"
#include "robot/team_task.hpp"
#include "robot/wbc_controller.hpp"

namespace tandem::robot {

class TeamInbox {
 public:
  /// `member`: the vehicle's name in team files. Answers go to `telemetry`'s
  /// team_result (tandem-side acks from it).
  /// `team_clock_s`: where the team clock is now (on the plant clock
  /// cycles × period, on the real-time clock CLOCK_REALTIME: tandem-rt).
  TeamInbox(const shm::GainsRegion& region, shm::TelemetryRegion& telemetry, std::string member,
            std::function<double()> team_clock_s);

  /// Takes a new message if there is one and offers it to `controller`;
  /// returns one line saying what happened ("" if nothing new).
  [[nodiscard]] std::string poll(WbcController& controller);
  /// The farthest ahead a start may be, s.
  static constexpr double kMaxLead_s = 600.0;

 private:
  std::string answer(std::uint64_t seq, bool accepted, const std::string& line);

  const shm::GainsRegion& region_;
  shm::TelemetryRegion& telemetry_;
  std::string member_;
  std::function<double()> team_clock_s_;
  std::uint64_t version_ = 0;
  std::vector<std::unique_ptr<TeamTask>> tasks_;
};

}  // namespace tandem::robot
