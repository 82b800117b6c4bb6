// A team file's text (config/teams/*.toml) as a vehicle takes it from
// tandem-team over LCM (side/team_gate.cpp, robot/team_inbox.cpp):
// team::load_team_text, then the object's trajectory tandem-rt builds from
// it (robot/team_task.cpp), and the team target over the whole motion. A
// tandem::Error is the expected end for a bad file; any other exception
// escapes and is a finding (object_trajectory's std::length_error included:
// a file that loads must fit). Every target of an accepted file is finite
// and carries the file's internal forces.
// Input: the file's text (corpus: config/teams/).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "error/error.hpp"
#include "team/team_file.hpp"
#include "team/team_trajectory.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

using namespace tandem;

void check_target(const cooperation::TeamTarget& t, const team::TeamFile& f) {
  const control::TaskTarget& o = t.object;
  FUZZ_CHECK(o.R_world.allFinite() && o.p_world_m.allFinite() && o.xdot.allFinite() && o.xddot.allFinite());
  FUZZ_CHECK(t.w_c_d.allFinite() && t.w_int_d.size() == f.w_int_d.size() && t.w_int_d == f.w_int_d);
}

void run(const team::TeamFile& f) {
  FUZZ_CHECK(f.object.has_value() && f.linkage.has_value() && f.grasps.size() >= 2);
  const control::Trajectory traj = team::object_trajectory(f, control::Pose{});
  const double end_s = traj.duration_s();
  cooperation::TeamTarget t;
  for (const double t_s : {0.0, f.hold_start_s, 0.5 * end_s, end_s, end_s + 1.0}) {
    team::team_target(traj, f, t_s, t);
    check_target(t, f);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    run(team::load_team_text("fuzz", text));
  } catch (const Error&) {
    // refused with a report: what a bad file must get
  }
  return 0;
}
