#pragma once
// The object's motion of a team file as one trajectory, and the team target
// at a time since the common start: what every vehicle evaluates on its own
// clock (nothing of it is exchanged while the team moves).
#include "control/trajectory.hpp"
#include "cooperation/team_target.hpp"
#include "team/team_file.hpp"

namespace tandem::team {

/// hold_start_s at `start`, each segment (minimum jerk, then its hold),
/// final_hold_s. Configuration time. @throws std::length_error if it does not fit.
[[nodiscard]] control::Trajectory object_trajectory(const TeamFile& team, const control::Pose& start);

/// The same into `out`, anchored at `start` (the object's pose when a
/// vehicle's drives come up): false, `out` then unusable, if a segment does
/// not fit. RT-safe.
[[nodiscard]] bool rebuild_object_trajectory(const TeamFile& team, const control::Pose& start,
                                             control::Trajectory& out) noexcept;

/// x_O,d, ẋ_O,d, ẍ_O,d at t_s since the start, with the file's w_int,d (and
/// no resultant contact wrench: a carried object touches nothing). RT-safe.
void team_target(const control::Trajectory& trajectory, const TeamFile& team, double t_s,
                 cooperation::TeamTarget& out) noexcept;

}  // namespace tandem::team
