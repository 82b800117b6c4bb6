#pragma once
// dynamics::Model: the constant description of a rigid-body tree (STYLE.md 1).
// Built once, before the RT thread starts, by ModelBuilder (or from a URDF by
// dynamics/urdf/); immutable afterwards. Bodies are the moving links, numbered
// 0..n-1 in an order where parent(i) < i; body i is moved by joint i (one DOF
// each). Links attached by fixed joints are merged into the inertia of the body
// that carries them and stay addressable as named frames.
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "dynamics/spatial/inertia.hpp"
#include "error/error.hpp"

namespace tandem::dynamics {

/// Error of a robot description: what() is `file: element: reason`.
/// Thrown only while a Model is built (configuration time).
class ModelError : public Error {
 public:
  explicit ModelError(const std::string& what) : Error(ErrorKind::kConfig, what) {}
};

enum class JointType : std::uint8_t { kRevolute, kPrismatic };

/// Options that do not come from the robot description.
struct ModelOptions {
  /// Reflected rotor inertia J_m G² per joint (kg m² or kg), in joint order;
  /// empty = 0 for every joint. Added to A_ii (THEORY.md 2.1, 8.3).
  std::vector<double> armature;
  /// Absolute effective-mass cap M_max of THEORY.md 3.3 (kg); <= 0: 10 × total mass.
  double effective_mass_cap_kg = 0.0;
  /// Characteristic length ℓ of THEORY.md 3.3 (m).
  double length_scale_m = 0.5;
};

/// A named frame rigidly attached to a body (or to the world: body = -1).
struct LinkFrame {
  std::string name;
  int body = -1;
  Transform T_body_link;  ///< the link frame in body coordinates
};

/// An operational frame E: a body plus a fixed offset; its origin is the
/// operational point P (THEORY.md 1.3).
struct OpFrame {
  int body = -1;
  Transform T_body_frame;
};

struct Model {
  int n = 0;                          ///< number of moving joints (= bodies)
  std::array<int, kMaxDof> parent{};  ///< parent body, -1 = world (root link)
  std::array<JointType, kMaxDof> type{};
  std::array<Vec3, kMaxDof> axis{};                 ///< unit joint axis in the joint (= child body) frame
  std::array<bool, kMaxDof> axis_is_z{};            ///< axis == (0, 0, 1): cheaper joint transform
  std::array<Transform, kMaxDof> T_parent_joint{};  ///< X_T: joint frame at q = 0 in the parent body frame
  std::array<Inertia, kMaxDof> inertia{};           ///< body inertia incl. merged fixed links, body frame
  std::array<double, kMaxDof> armature{};           ///< added to A_ii
  std::array<double, kMaxDof> q_min{};              ///< rad or m (-inf for continuous)
  std::array<double, kMaxDof> q_max{};
  std::array<std::uint32_t, kMaxDof> support{};  ///< bit j set: joint j is on the path root..i (incl. i)
  std::vector<std::string> joint_names;
  std::vector<std::string> body_names;  ///< link moved by joint i
  std::vector<LinkFrame> links;         ///< every link of the description, moving or fixed
  double total_mass_kg = 0.0;           ///< of the moving bodies
  double effective_mass_cap_kg = 0.0;   ///< M_max (resolved from ModelOptions)
  double length_scale_m = 0.5;
  std::string source;  ///< file the model came from (for messages)

  /// Index of a joint by name, -1 if none.
  [[nodiscard]] int joint_index(const std::string& name) const noexcept;
  /// Operational frame on the named link with an optional offset (in link coordinates).
  /// @throws ModelError if no link has that name.
  [[nodiscard]] OpFrame frame(const std::string& link, const Vec3& offset_link = Vec3::Zero()) const;
};

/// Builds a Model joint by joint. Each call checks its input; finish() checks the
/// whole tree. All errors are ModelError with `source: element: reason`.
class ModelBuilder {
 public:
  explicit ModelBuilder(std::string source, std::string root_link);

  /// A moving joint from `parent_link` (already added) to a new link `child_link`.
  /// `inertia_child` in the child link frame; has_mass = false for a massless link.
  void add_joint(const std::string& joint_name, JointType type, const std::string& parent_link,
                 const std::string& child_link, const Transform& T_parent_joint, const Vec3& axis,
                 double q_min, double q_max, const Inertia& inertia_child);
  /// A fixed joint: `child_link` rigidly attached to `parent_link`; its inertia is merged.
  void add_fixed(const std::string& joint_name, const std::string& parent_link, const std::string& child_link,
                 const Transform& T_parent_child, const Inertia& inertia_child);
  /// @throws ModelError (armature size, a joint that moves no mass, ...).
  [[nodiscard]] Model finish(const ModelOptions& options) &&;

 private:
  [[nodiscard]] const LinkFrame& link_(const std::string& name, const std::string& element) const;
  [[noreturn]] void fail_(const std::string& element, const std::string& reason) const;
  Model model_;
};

}  // namespace tandem::dynamics
