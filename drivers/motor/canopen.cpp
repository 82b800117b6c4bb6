#include "drivers/motor/canopen.hpp"

namespace tandem::drivers {
namespace {

void put_u16(CanFrame& f, std::size_t at, std::uint16_t v) noexcept {
  f.data[at] = static_cast<std::uint8_t>(v & 0xFFU);
  f.data[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
void put_u32(CanFrame& f, std::size_t at, std::uint32_t v) noexcept {
  for (std::size_t i = 0; i < 4; ++i) f.data[at + i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFU);
}
std::uint16_t get_u16(const CanFrame& f, std::size_t at) noexcept {
  return static_cast<std::uint16_t>(f.data[at] | (f.data[at + 1] << 8));
}
std::uint32_t get_u32(const CanFrame& f, std::size_t at) noexcept {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(f.data[at + i]) << (8 * i);
  return v;
}
bool is_std(const CanFrame& f) noexcept {
  return !f.extended && !f.error && !f.fd;
}
std::uint32_t size_mask(std::uint8_t size) noexcept {
  return size >= 4 ? 0xFFFFFFFFU : ((1U << (8U * size)) - 1U);
}

}  // namespace

CanFrame encode_nmt(NmtCommand cmd, std::uint8_t node_id) noexcept {
  CanFrame f;
  f.id = kNmtCobId;
  f.len = 2;
  f.data[0] = static_cast<std::uint8_t>(cmd);
  f.data[1] = node_id;
  return f;
}

bool decode_nmt(const CanFrame& f, NmtCommand& cmd, std::uint8_t& node_id) noexcept {
  if (!is_std(f) || f.id != kNmtCobId || f.len != 2) return false;
  cmd = static_cast<NmtCommand>(f.data[0]);
  node_id = f.data[1];
  return true;
}

CanFrame encode_sync(std::uint32_t cob_id) noexcept {
  CanFrame f;
  f.id = cob_id;
  f.len = 0;
  return f;
}

CanFrame encode_heartbeat(std::uint8_t node_id, NmtState state) noexcept {
  CanFrame f;
  f.id = kHeartbeatBase + node_id;
  f.len = 1;
  f.data[0] = static_cast<std::uint8_t>(state);
  return f;
}

bool decode_heartbeat(const CanFrame& f, std::uint8_t& node_id, NmtState& state) noexcept {
  if (!is_std(f) || f.id <= kHeartbeatBase || f.id > kHeartbeatBase + 127 || f.len != 1) return false;
  node_id = static_cast<std::uint8_t>(f.id - kHeartbeatBase);
  state = static_cast<NmtState>(f.data[0] & 0x7FU);  // bit 7 is the toggle bit of node guarding
  return true;
}

CanFrame encode_emcy(std::uint8_t node_id, const Emcy& e) noexcept {
  CanFrame f;
  f.id = kEmcyBase + node_id;
  f.len = 8;
  put_u16(f, 0, e.error_code);
  f.data[2] = e.error_register;
  for (std::size_t i = 0; i < 5; ++i) f.data[3 + i] = e.vendor[i];
  return f;
}

bool decode_emcy(const CanFrame& f, std::uint8_t node_id, Emcy& out) noexcept {
  if (!is_std(f) || f.id != kEmcyBase + node_id || f.len != 8) return false;
  out.error_code = get_u16(f, 0);
  out.error_register = f.data[2];
  for (std::size_t i = 0; i < 5; ++i) out.vendor[i] = f.data[3 + i];
  return true;
}

// Expedited SDO (CiA 301 7.2.4.3): command specifier in bits 7..5, n (unused
// data bytes) in bits 3..2, e = bit 1, s = bit 0; index LE in bytes 1-2,
// subindex in byte 3, data in bytes 4-7.
namespace {

CanFrame sdo_frame(std::uint32_t cob_id, std::uint16_t index, std::uint8_t subindex,
                   std::uint8_t cs) noexcept {
  CanFrame f;
  f.id = cob_id;
  f.len = 8;
  f.data[0] = cs;
  put_u16(f, 1, index);
  f.data[3] = subindex;
  return f;
}

// Sets the e and s bits and n for `size` (clamped to 1..4) on top of `cs`.
void put_expedited(CanFrame& f, std::uint8_t cs, std::uint32_t value, std::uint8_t size) noexcept {
  const std::uint8_t n = size < 1 ? 1 : (size > 4 ? 4 : size);
  f.data[0] = static_cast<std::uint8_t>(cs | 0x03U | ((4U - n) << 2));
  put_u32(f, 4, value & size_mask(n));
}

// True if byte 0 is an expedited transfer with specifier `cs` (bits 7..5).
bool get_expedited(const CanFrame& f, std::uint8_t cs, std::uint32_t& value, std::uint8_t& size) noexcept {
  if ((f.data[0] & 0xE0U) != cs || (f.data[0] & 0x03U) != 0x03U) return false;
  size = static_cast<std::uint8_t>(4U - ((f.data[0] >> 2) & 0x03U));
  value = get_u32(f, 4) & size_mask(size);
  return true;
}

constexpr std::uint8_t kCsDownload = 0x20;  // request: write
constexpr std::uint8_t kCsUpload = 0x40;    // request: read; response: read data
constexpr std::uint8_t kCsDownloadAck = 0x60;
constexpr std::uint8_t kCsAbort = 0x80;

}  // namespace

CanFrame encode_sdo_request(std::uint8_t node_id, const SdoRequest& r) noexcept {
  CanFrame f = sdo_frame(kSdoRxBase + node_id, r.index, r.subindex, kCsUpload);
  if (r.write) put_expedited(f, kCsDownload, r.value, r.size);
  return f;
}

bool decode_sdo_request(const CanFrame& f, std::uint8_t node_id, SdoRequest& out) noexcept {
  if (!is_std(f) || f.id != kSdoRxBase + node_id || f.len != 8) return false;
  out.index = get_u16(f, 1);
  out.subindex = f.data[3];
  out.write = get_expedited(f, kCsDownload, out.value, out.size);
  return out.write || (f.data[0] & 0xE0U) == kCsUpload;
}

CanFrame encode_sdo_response(std::uint8_t node_id, const SdoResponse& r) noexcept {
  CanFrame f = sdo_frame(kSdoTxBase + node_id, r.index, r.subindex, kCsDownloadAck);
  if (r.abort) {
    f.data[0] = kCsAbort;
    put_u32(f, 4, r.value);
  } else if (!r.write_ack) {
    put_expedited(f, kCsUpload, r.value, r.size);
  }
  return f;
}

bool decode_sdo_response(const CanFrame& f, std::uint8_t node_id, SdoResponse& out) noexcept {
  if (!is_std(f) || f.id != kSdoTxBase + node_id || f.len != 8) return false;
  out = SdoResponse{};
  out.index = get_u16(f, 1);
  out.subindex = f.data[3];
  if (f.data[0] == kCsAbort) {
    out.abort = true;
    out.value = get_u32(f, 4);
    return true;
  }
  if (f.data[0] == kCsDownloadAck) {
    out.write_ack = true;
    return true;
  }
  return get_expedited(f, kCsUpload, out.value, out.size);
}

}  // namespace tandem::drivers
