#pragma once
// The one error hierarchy of tandem: every error a library throws derives
// from tandem::Error and says which kind of failure it is, so that each
// executable maps kinds to its exit codes in one place (apps/*/exit_codes)
// instead of guessing from the catch clause that happened to see it.
// Thrown only before the RT thread starts or after it ended: the cycle path
// returns status codes (STYLE.md 13).
#include <stdexcept>
#include <string>

namespace tandem {

enum class ErrorKind {
  kUsage,   ///< the command line
  kConfig,  ///< a vehicle, scene, robot (URDF) or gains file, or what they describe together
  kRights,  ///< real-time rights missing where they are enforced
  kShm,     ///< shared memory that cannot be created or attached
  kIo,      ///< a bus or device that cannot be opened or does not answer
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  [[nodiscard]] ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

/// A bus, node or device: cannot be opened, refuses, or does not answer.
class IoError : public Error {
 public:
  explicit IoError(const std::string& what) : Error(ErrorKind::kIo, what) {}
};

/// The kind of any exception: tandem::Error says; anything else is not ours
/// to classify (an internal error).
[[nodiscard]] inline const Error* as_tandem_error(const std::exception& e) noexcept {
  return dynamic_cast<const Error*>(&e);
}

}  // namespace tandem
