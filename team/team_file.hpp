#pragma once
// config/teams/<name>.toml: everything a team of vehicles needs to carry one
// object, given once before the motion (THEORY.md 7.6, "what each robot must
// know"): the object model, which vehicle holds which grasp (point and grasp
// frame in the object frame), the object's motion as timed segments, the
// desired internal forces by name, the gains, and the start delay. Every
// field is declared once in team_file.cpp (docs/teams.md is generated from
// it); problems are reported as `file:line: field: reason (allowed: ...)`,
// every field's at once, then (once the fields are right) a geometry the
// virtual linkage refuses (coincident or collinear grasps, cond(G) too
// high), an object model that is not a rigid body and an internal component
// the linkage does not have. A vehicle that is not one of the known ones,
// or holds two grasps, and a K_f above THEORY.md 7.6's bound are field
// problems.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cooperation/grasp_law.hpp"
#include "cooperation/object_model.hpp"
#include "cooperation/virtual_linkage.hpp"

namespace tandem::team {

/// One grasp: the vehicle that holds it and where, in the object frame O.
struct TeamGrasp {
  std::string vehicle;
  cooperation::GraspFrame frame;  ///< r_i⁰ (m) and O_R_Gi
};

/// One timed move of the object: from where the previous one ended, by
/// dp_m (world-aligned) and dyaw_rad about the world vertical through O, in
/// duration_s (minimum jerk, at rest at both ends), then hold_s at rest.
struct TeamSegment {
  Eigen::Vector3d dp_m = Eigen::Vector3d::Zero();
  double dyaw_rad = 0.0;
  double duration_s = 1.0;
  double hold_s = 0.0;
};

struct TeamFile {
  std::string file;
  std::string name;
  std::string description;
  /// Seconds from the team's acceptance by every vehicle to the common start.
  double start_delay_s = 3.0;
  /// Seconds at rest at the start pose before the first segment, and after the last.
  double hold_start_s = 1.0;
  double final_hold_s = 1.0;
  std::vector<TeamGrasp> grasps;  ///< grasp i is linkage grasp i
  std::vector<TeamSegment> segments;
  cooperation::TeamGains gains;
  /// w_int,d (object frame), in the order of VirtualLinkage::internal_name().
  cooperation::VecInternal w_int_d;
  /// Built and checked from the file (present whenever load_team returns).
  std::optional<cooperation::ObjectModel> object;
  std::optional<cooperation::VirtualLinkage> linkage;

  /// The grasp `vehicle` holds, or -1.
  [[nodiscard]] int grasp_of(const std::string& vehicle) const noexcept;
};

/// Loads and checks a team file. `known_vehicles`: the vehicle names the
/// team may use (empty: any name is accepted here; the vehicles' own
/// acceptance decides). @throws schema::ConfigError listing every problem.
[[nodiscard]] TeamFile load_team(const std::string& path, std::span<const std::string> known_vehicles = {});
/// The same for a team file's text received whole (tandem-team's message):
/// `name` stands for the file in every message.
[[nodiscard]] TeamFile load_team_text(const std::string& name, std::string_view text,
                                      std::span<const std::string> known_vehicles = {});

namespace team_schema {
/// The field tables as Markdown (docs/teams.md).
[[nodiscard]] std::string markdown();
}  // namespace team_schema

}  // namespace tandem::team
