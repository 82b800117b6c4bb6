#include "robot/team_inbox.hpp"

#include <string_view>
#include <utility>

#include "error/error.hpp"
#include "team/team_file.hpp"

namespace tandem::robot {

TeamInbox::TeamInbox(const shm::GainsRegion& region, std::string member)
    : region_(region), member_(std::move(member)) {}

std::string TeamInbox::poll(WbcController& controller) {
  // 16 KiB: on the heap, not on the main thread's stack.
  auto message = std::make_unique<shm::TeamMessage>();
  std::uint64_t version = 0;
  if (region_.team.try_read(*message, version, version_) != rt::ReadResult::kOk) return "";
  version_ = version;
  const std::string seq = "team task (request " + std::to_string(message->request_seq) + ")";
  if (message->op != 1) return seq + ": op " + std::to_string(message->op) + " ignored";
  if (message->toml_len > message->toml.size()) return seq + ": refused: a text longer than the mailbox";
  const std::string_view text(message->toml.data(), message->toml_len);
  try {
    const team::TeamFile file = team::load_team_text("team task from tandem-side", text);
    auto task = std::make_unique<TeamTask>(file, member_);
    task->set_start_s(message->start_clock_s);
    if (!controller.offer_team(task.get()))
      return seq + ": refused: a team task is already running (one per tandem-rt run)";
    tasks_.push_back(std::move(task));
    return seq + ": team " + file.name + " handed to the RT thread (grasp " +
           std::to_string(file.grasp_of(member_)) + ", start at " + std::to_string(message->start_clock_s) +
           " s on the team clock)";
  } catch (const Error& e) {
    return seq + ": refused: " + e.what();
  }
}

}  // namespace tandem::robot
