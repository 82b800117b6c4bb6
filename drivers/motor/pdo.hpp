#pragma once
// Process data objects: which object dictionary entries a PDO carries at
// which byte offset. Mappings come from the vehicle file; encoding and
// decoding are allocation-free and used on the cycle.
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "drivers/can/frame.hpp"

namespace tandem::drivers {

/// The objects tandem maps. Arm drives: CiA 402 objects. Base drive:
/// manufacturer-specific objects 0x2100..0x2111 (docs/can.md).
enum class PdoObject : std::uint8_t {
  kControlword,     ///< 0x6040:00 u16
  kTargetTorque,    ///< 0x6071:00 i16, per mille of rated torque
  kStatusword,      ///< 0x6041:00 u16
  kPositionActual,  ///< 0x6064:00 i32, encoder counts
  kVelocityActual,  ///< 0x606C:00 i32, counts/s
  kTorqueActual,    ///< 0x6077:00 i16, per mille of rated torque
  kBaseForceX,      ///< 0x2100:01 i16, 0.1 N
  kBaseForceY,      ///< 0x2100:02 i16, 0.1 N
  kBaseMomentZ,     ///< 0x2100:03 i16, 0.01 N m
  kBaseX,           ///< 0x2110:01 i32, 0.1 mm
  kBaseY,           ///< 0x2110:02 i32, 0.1 mm
  kBaseTheta,       ///< 0x2110:03 i32, 1 µrad
  kBaseVx,          ///< 0x2111:01 i16, 0.1 mm/s
  kBaseVy,          ///< 0x2111:02 i16, 0.1 mm/s
  kBaseWz,          ///< 0x2111:03 i16, 0.1 mrad/s
  kCount,
};
inline constexpr std::size_t kPdoObjectCount = static_cast<std::size_t>(PdoObject::kCount);

struct PdoObjectInfo {
  const char* name;  ///< as written in the vehicle file
  std::uint16_t index;
  std::uint8_t subindex;
  std::uint8_t bytes;  ///< 2 or 4
  bool is_signed;
  bool to_node;  ///< true: RPDO object (controller -> node); false: TPDO object
};

[[nodiscard]] const PdoObjectInfo& info(PdoObject o) noexcept;
[[nodiscard]] std::optional<PdoObject> pdo_object_by_name(std::string_view name) noexcept;

struct PdoEntry {
  PdoObject object = PdoObject::kControlword;
  std::uint8_t offset = 0;  ///< byte offset in the payload
};

inline constexpr std::size_t kMaxPdoEntries = 16;

struct PdoMapping {
  std::uint32_t cob_id = 0;
  bool fd = false;  ///< carried in a CAN FD frame (payload up to 64 bytes)
  std::uint8_t count = 0;
  std::array<PdoEntry, kMaxPdoEntries> entries{};
  /// Payload length: end of the last mapped byte.
  [[nodiscard]] std::uint8_t length() const noexcept;
  /// Appends `o` right after the current last byte. False if full.
  bool append(PdoObject o) noexcept;
};

/// Raw values of every object, indexed by PdoObject; `present` marks the
/// ones the last decode filled.
struct PdoValues {
  std::array<std::int64_t, kPdoObjectCount> raw{};
  std::array<bool, kPdoObjectCount> present{};
  [[nodiscard]] std::int64_t& operator[](PdoObject o) noexcept { return raw[static_cast<std::size_t>(o)]; }
  [[nodiscard]] std::int64_t operator[](PdoObject o) const noexcept {
    return raw[static_cast<std::size_t>(o)];
  }
  [[nodiscard]] bool has(PdoObject o) const noexcept { return present[static_cast<std::size_t>(o)]; }
};

/// Little-endian pack of the mapped values (saturated to each object's range). RT-safe.
[[nodiscard]] CanFrame encode_pdo(const PdoMapping& m, const PdoValues& v) noexcept;
/// False if the frame's id or length does not match the mapping. RT-safe.
[[nodiscard]] bool decode_pdo(const PdoMapping& m, const CanFrame& f, PdoValues& v) noexcept;

}  // namespace tandem::drivers
