#include "robot/team_inbox.hpp"

#include <algorithm>
#include <string_view>
#include <utility>

#include "error/error.hpp"
#include "team/team_file.hpp"

namespace tandem::robot {

TeamInbox::TeamInbox(const shm::GainsRegion& region, shm::TelemetryRegion& telemetry, std::string member,
                     std::function<double()> team_clock_s)
    : region_(region),
      telemetry_(telemetry),
      member_(std::move(member)),
      team_clock_s_(std::move(team_clock_s)) {}

std::string TeamInbox::answer(std::uint64_t seq, bool accepted, const std::string& line) {
  shm::TeamResult r;
  r.request_seq = seq;
  r.accepted = accepted ? 1 : 0;
  const std::size_t n = std::min(line.size(), r.detail.size() - 1);
  std::copy(line.begin(), line.begin() + static_cast<std::ptrdiff_t>(n), r.detail.begin());
  telemetry_.team_result.write(r);
  return line;
}

std::string TeamInbox::poll(WbcController& controller) {
  // 16 KiB: on the heap, not on the main thread's stack.
  auto message = std::make_unique<shm::TeamMessage>();
  std::uint64_t version = 0;
  if (region_.team.try_read(*message, version, version_) != rt::ReadResult::kOk) return "";
  version_ = version;
  const std::uint64_t id = message->request_seq;
  const std::string seq = "team task (request " + std::to_string(id) + ")";
  if (message->op != 1) return answer(id, false, seq + ": op " + std::to_string(message->op) + " refused");
  if (message->toml_len > message->toml.size())
    return answer(id, false, seq + ": refused: a text longer than the mailbox");
  const std::string_view text(message->toml.data(), message->toml_len);
  try {
    const team::TeamFile file = team::load_team_text("team task from tandem-side", text);
    auto task = std::make_unique<TeamTask>(file, member_);
    task->set_start_s(message->start_clock_s);
    // Every vehicle must switch in the same cycle: a task that arrives after
    // its switch time would start late here (the sender chose the start from
    // telemetry that was behind this vehicle's clock).
    const double now_s = team_clock_s_();
    // A start far ahead is a sender on another clock (tandem-team --clock
    // realtime to a plant-clock tandem-rt): the vehicle would hold for ever.
    if (task->start_s() > now_s + kMaxLead_s)
      return answer(id, false,
                    seq + ": refused: the start " + std::to_string(task->start_s()) + " s is " +
                        std::to_string(task->start_s() - now_s) + " s ahead of this vehicle's team clock (" +
                        std::to_string(now_s) + " s; allowed: at most " + std::to_string(kMaxLead_s) +
                        " s ahead: is the sender on the same clock? tandem-team --clock)");
    if (now_s + 0.1 > task->switch_s())
      return answer(id, false,
                    seq + ": refused: too late: the team clock is at " + std::to_string(now_s) +
                        " s, the switch at " + std::to_string(task->switch_s()) +
                        " s (send it with a later start)");
    if (!controller.offer_team(task.get()))
      return answer(id, false, seq + ": refused: this tandem-rt already has its team task (one per run)");
    tasks_.push_back(std::move(task));
    return answer(id, true,
                  seq + ": team " + file.name + " handed to the RT thread (grasp " +
                      std::to_string(file.grasp_of(member_)) + ", start at " +
                      std::to_string(message->start_clock_s) + " s on the team clock)");
  } catch (const Error& e) {
    return answer(id, false, seq + ": refused: " + e.what());
  }
}

}  // namespace tandem::robot
