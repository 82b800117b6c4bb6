#pragma once
// CANopen (CiA 301) frames the controller exchanges with its nodes: NMT,
// SYNC, heartbeat, EMCY and expedited SDO. Pure codecs: no bus access.
#include <array>
#include <cstdint>

#include "drivers/can/frame.hpp"

namespace tandem::drivers {

inline constexpr std::uint32_t kNmtCobId = 0x000;
inline constexpr std::uint32_t kSyncCobId = 0x080;
inline constexpr std::uint32_t kEmcyBase = 0x080;
inline constexpr std::uint32_t kTpdo1Base = 0x180;
inline constexpr std::uint32_t kRpdo1Base = 0x200;
inline constexpr std::uint32_t kSdoTxBase = 0x580;  ///< node -> controller (response)
inline constexpr std::uint32_t kSdoRxBase = 0x600;  ///< controller -> node (request)
inline constexpr std::uint32_t kHeartbeatBase = 0x700;

enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

/// NMT command to one node (node_id 1..127) or all (0). RT-safe.
[[nodiscard]] CanFrame encode_nmt(NmtCommand cmd, std::uint8_t node_id) noexcept;
/// False if not an NMT frame. RT-safe.
[[nodiscard]] bool decode_nmt(const CanFrame& f, NmtCommand& cmd, std::uint8_t& node_id) noexcept;

/// SYNC without counter (0 bytes). RT-safe.
[[nodiscard]] CanFrame encode_sync(std::uint32_t cob_id = kSyncCobId) noexcept;

[[nodiscard]] CanFrame encode_heartbeat(std::uint8_t node_id, NmtState state) noexcept;
/// False if `f` is not a heartbeat (0x701..0x77F, 1 byte). RT-safe.
[[nodiscard]] bool decode_heartbeat(const CanFrame& f, std::uint8_t& node_id, NmtState& state) noexcept;

struct Emcy {
  std::uint16_t error_code = 0;  ///< CiA 301/402 error code (0 = error reset / no error)
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, 5> vendor{};
};
[[nodiscard]] CanFrame encode_emcy(std::uint8_t node_id, const Emcy& e) noexcept;
/// False if `f` is not the 8-byte EMCY of `node_id`. RT-safe.
[[nodiscard]] bool decode_emcy(const CanFrame& f, std::uint8_t node_id, Emcy& out) noexcept;

// --- expedited SDO (up to 4 bytes), used at start-up outside the RT thread ---

struct SdoRequest {
  bool write = false;  ///< download (write) or upload (read)
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint32_t value = 0;  ///< write: value (little-endian on the wire)
  std::uint8_t size = 4;    ///< write: 1..4 bytes
};

struct SdoResponse {
  bool abort = false;
  bool write_ack = false;  ///< response to a download
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint32_t value = 0;  ///< read data, or abort code when abort
  std::uint8_t size = 0;    ///< read: bytes of data
};

[[nodiscard]] CanFrame encode_sdo_request(std::uint8_t node_id, const SdoRequest& r) noexcept;
[[nodiscard]] bool decode_sdo_request(const CanFrame& f, std::uint8_t node_id, SdoRequest& out) noexcept;
[[nodiscard]] CanFrame encode_sdo_response(std::uint8_t node_id, const SdoResponse& r) noexcept;
[[nodiscard]] bool decode_sdo_response(const CanFrame& f, std::uint8_t node_id, SdoResponse& out) noexcept;

inline constexpr std::uint32_t kSdoAbortNoObject = 0x06020000;    ///< object does not exist
inline constexpr std::uint32_t kSdoAbortReadOnly = 0x06010002;    ///< attempt to write a read-only object
inline constexpr std::uint32_t kSdoAbortBadCommand = 0x05040001;  ///< command specifier not valid
inline constexpr std::uint32_t kSdoAbortValueRange = 0x06090030;  ///< value range exceeded

}  // namespace tandem::drivers
