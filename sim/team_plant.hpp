#pragma once
// The MuJoCo plant of a team: N vehicles (each MuJoCo's own import of its
// URDF, names prefixed "<member>_") and one free rigid object in one world.
// grasp() welds every member's tool to the object where they are, so the
// grasps are rigid (THEORY.md 7: rigid grasps). Ground truth for the team
// tests: the object's pose and twist, and the wrench each grasp's weld
// transmits. Used directly by the in-process team tests; configuration-time
// construction, stepping allocates nothing after the first step.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "sim/mujoco_model.hpp"

namespace tandem::sim {

struct TeamMember {
  std::string name;                ///< prefix of its bodies and joints ("<name>_link1")
  std::string urdf;                ///< path of the vehicle's URDF (root link "world_frame")
  std::vector<double> armature;    ///< per joint (plant side: dof_armature); empty: none
  std::string tool_link = "tool";  ///< operational frame: the grasp
  std::string sensor_link = "ft_sensor";
};

struct TeamObject {
  double mass_kg = 4.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();  ///< in the object frame
  Eigen::Matrix3d inertia_com_kg_m2 = Eigen::Matrix3d::Identity() * 0.1;
};

struct TeamSceneSpec {
  std::string name = "team";
  std::vector<TeamMember> members;
  TeamObject object;
  double timestep_s = 0.0005;
  double gravity_m_s2 = 9.81;
  /// MuJoCo solref of the grasp welds (time constant, damping ratio): a
  /// stiff grasp, still a few timesteps wide so it is integrated stably.
  double weld_timeconst_s = 0.004;
  double weld_dampratio = 1.0;
  /// MuJoCo solimp d of the welds (dmin = dmax; MuJoCo allows up to 0.9999):
  /// 0 keeps MuJoCo's default (0.9 .. 0.95). The closer to 1, the nearer a
  /// weld is to a rigid constraint (its regularisation is (1 − d)/d).
  double weld_impedance = 0.0;
  /// The constraint solver's tolerance and iterations (MuJoCo's defaults).
  double solver_tolerance = 1e-8;
  int solver_iterations = 100;
};

class TeamPlant {
 public:
  using Vec6 = Eigen::Matrix<double, 6, 1>;

  /// @throws SceneError: a URDF that cannot be read or loaded, a missing link, an armature of another size
  explicit TeamPlant(const TeamSceneSpec& spec);

  [[nodiscard]] int members() const noexcept { return static_cast<int>(members_.size()); }
  [[nodiscard]] int dof(int k) const noexcept { return static_cast<int>(members_[idx(k)].qpos.size()); }

  /// Sets member k's joints (sizes dof(k)); positions are recomputed.
  void set_state(int k, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  /// Places the object (at rest).
  void set_object_pose(const Eigen::Isometry3d& T_world_object);
  /// Sets the object's twist [ω; v] at its frame origin, world-aligned.
  void set_object_twist(const Eigen::Matrix<double, 6, 1>& twist);
  /// Welds every member's tool to the object at their present relative pose.
  void grasp();
  [[nodiscard]] bool grasped() const noexcept { return grasped_; }

  /// Member k's joint torques (N m / N) for the following steps.
  void set_torque(int k, const Eigen::Ref<const Eigen::VectorXd>& tau);
  /// Steps dt_s in substeps of the timestep.
  void step(double dt_s);

  [[nodiscard]] Eigen::VectorXd q(int k) const;
  [[nodiscard]] Eigen::VectorXd qd(int k) const;
  [[nodiscard]] double time_s() const noexcept;
  /// Member k's joint-space inertia diagonal M_jj at joint j, at the last step.
  [[nodiscard]] double joint_inertia(int k, int j) const noexcept;
  [[nodiscard]] Eigen::Isometry3d T_world_tool(int k) const;
  [[nodiscard]] Eigen::Isometry3d T_world_sensor(int k) const;
  [[nodiscard]] Eigen::Isometry3d T_world_object() const;
  /// The object's twist [ω; v] at its frame origin, world-aligned.
  [[nodiscard]] Vec6 object_twist() const;
  /// The object's classical acceleration [ω̇; a] at its frame origin,
  /// world-aligned, from a forward pass at the present state and torques.
  [[nodiscard]] Vec6 object_acceleration();

  /// Ground truth: the wrench member k's weld applies to the object, world-
  /// aligned, moment about the member's tool point (zero before grasp()).
  [[nodiscard]] Vec6 grasp_wrench_world(int k);
  /// What member k's wrist F/T sensor measures: the wrench the flange side
  /// exerts on the sensor/tool side, in the sensor frame, angular first,
  /// moment about the sensor origin (the tool's own load included, as on
  /// the real sensor).
  [[nodiscard]] Vec6 sensor_wrench(int k);

  [[nodiscard]] const mjModel_* model() const noexcept { return model_.get(); }

 private:
  struct Member {
    std::vector<int> qpos, dof;  ///< addresses of its joints, in its URDF's joint order
    int tool_body = -1, sensor_body = -1, weld = -1;
  };
  [[nodiscard]] std::size_t idx(int k) const noexcept { return static_cast<std::size_t>(k); }
  /// The weld's generalized force on the object's free joint, as a world wrench at the object origin.
  [[nodiscard]] Vec6 weld_wrench_at_object(int k);
  TeamSceneSpec spec_;
  ModelPtr model_;
  DataPtr data_;
  std::vector<Member> members_;
  int object_body_ = -1, object_qpos_ = -1, object_dof_ = -1;
  bool grasped_ = false;
  std::vector<double> efc_masked_, qfrc_;
};

/// The combined URDF of the members of `spec` (names prefixed; the object is added to MuJoCo's MJCF of it).
[[nodiscard]] std::string team_urdf(const TeamSceneSpec& spec);

}  // namespace tandem::sim
