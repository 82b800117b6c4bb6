#include "drivers/motor/pdo.hpp"

#include <algorithm>
#include <limits>

namespace tandem::drivers {
namespace {

constexpr std::array<PdoObjectInfo, kPdoObjectCount> kObjects{{
    {"controlword", 0x6040, 0, 2, false, true},
    {"target_torque", 0x6071, 0, 2, true, true},
    {"statusword", 0x6041, 0, 2, false, false},
    {"position_actual", 0x6064, 0, 4, true, false},
    {"velocity_actual", 0x606C, 0, 4, true, false},
    {"torque_actual", 0x6077, 0, 2, true, false},
    {"target_force_x", 0x2100, 1, 2, true, true},
    {"target_force_y", 0x2100, 2, 2, true, true},
    {"target_moment_z", 0x2100, 3, 2, true, true},
    {"odom_x", 0x2110, 1, 4, true, false},
    {"odom_y", 0x2110, 2, 4, true, false},
    {"odom_theta", 0x2110, 3, 4, true, false},
    {"odom_vx", 0x2111, 1, 2, true, false},
    {"odom_vy", 0x2111, 2, 2, true, false},
    {"odom_wz", 0x2111, 3, 2, true, false},
}};

std::int64_t clamp_raw(const PdoObjectInfo& o, std::int64_t v) noexcept {
  const unsigned bits = 8U * o.bytes;
  const std::int64_t lo = o.is_signed ? -(std::int64_t{1} << (bits - 1)) : 0;
  const std::int64_t hi = o.is_signed ? (std::int64_t{1} << (bits - 1)) - 1 : (std::int64_t{1} << bits) - 1;
  return std::clamp(v, lo, hi);
}

}  // namespace

const PdoObjectInfo& info(PdoObject o) noexcept {
  return kObjects[static_cast<std::size_t>(o)];
}

std::optional<PdoObject> pdo_object_by_name(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kPdoObjectCount; ++i) {
    if (name == kObjects[i].name) return static_cast<PdoObject>(i);
  }
  return std::nullopt;
}

std::uint8_t PdoMapping::length() const noexcept {
  std::uint32_t end = 0;
  for (std::uint8_t i = 0; i < count; ++i) {
    end = std::max<std::uint32_t>(end, entries[i].offset + std::uint32_t{info(entries[i].object).bytes});
  }
  return static_cast<std::uint8_t>(std::min<std::uint32_t>(end, 255));
}

bool PdoMapping::append(PdoObject o) noexcept {
  if (count >= kMaxPdoEntries) return false;
  const std::uint8_t offset = length();
  entries[count] = PdoEntry{o, offset};
  ++count;
  return true;
}

CanFrame encode_pdo(const PdoMapping& m, const PdoValues& v) noexcept {
  CanFrame f;
  f.id = m.cob_id;
  f.extended = m.cob_id > 0x7FF;
  f.fd = m.fd;
  f.brs = m.fd;
  f.len = m.length();
  for (std::uint8_t i = 0; i < m.count; ++i) {
    const PdoEntry& e = m.entries[i];
    const PdoObjectInfo& o = info(e.object);
    const auto u = static_cast<std::uint64_t>(clamp_raw(o, v[e.object]));
    for (std::uint8_t b = 0; b < o.bytes && e.offset + b < 64; ++b) {
      f.data[e.offset + b] = static_cast<std::uint8_t>((u >> (8U * b)) & 0xFFU);
    }
  }
  return f;
}

bool decode_pdo(const PdoMapping& m, const CanFrame& f, PdoValues& v) noexcept {
  if (f.error || f.id != m.cob_id || f.len < m.length()) return false;
  for (std::uint8_t i = 0; i < m.count; ++i) {
    const PdoEntry& e = m.entries[i];
    const PdoObjectInfo& o = info(e.object);
    std::uint64_t u = 0;
    for (std::uint8_t b = 0; b < o.bytes; ++b) u |= std::uint64_t{f.data[e.offset + b]} << (8U * b);
    std::int64_t value = static_cast<std::int64_t>(u);
    if (o.is_signed && (u >> (8U * o.bytes - 1)) != 0) value -= std::int64_t{1} << (8U * o.bytes);
    v[e.object] = value;
    v.present[static_cast<std::size_t>(e.object)] = true;
  }
  return true;
}

}  // namespace tandem::drivers
