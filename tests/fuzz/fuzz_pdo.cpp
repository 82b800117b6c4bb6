// PDO decoding (drivers/motor/pdo.hpp) with any mapping the vehicle file's
// parser can build, on any received frame.
// Checked mapping (what validate_layout lets through: every object inside
// the payload, disjoint, none twice): decode_pdo accepts exactly the frames
// with the mapping's id and at least its length, reads nothing past that
// length, decodes every object in its range, and encode_pdo of the decoded
// values gives back the mapped bytes. Unchecked mapping (the parser's
// output before validate_layout: offsets 0..63, overlaps): memory safety only.
// Input: [flags u8 (formats.hpp)] [cob id u16] [count u8] count x [object u8, offset u8]
//        then frame records (tests/fuzz/can_input.hpp).
#include <array>
#include <cstddef>
#include <cstdint>

#include "drivers/motor/pdo.hpp"
#include "tests/fuzz/can_input.hpp"
#include "tests/fuzz/formats.hpp"

namespace {

using namespace tandem::drivers;
using tandem::fuzz::FuzzInput;

namespace flag = tandem::fuzz::pdo_flag;

// validate_layout's rules for one mapping (drivers/can/bus_layout.cpp check_mapping).
bool admissible(const PdoMapping& m, const PdoEntry& e, bool rpdo) {
  const PdoObjectInfo& o = info(e.object);
  const unsigned max_len = m.fd ? 64U : 8U;
  if (o.to_node != rpdo || e.offset + unsigned{o.bytes} > max_len) return false;
  for (std::uint8_t j = 0; j < m.count; ++j) {
    const PdoEntry& b = m.entries[j];
    const unsigned b_bytes = info(b.object).bytes;
    if (b.object == e.object || (e.offset < b.offset + b_bytes && b.offset < e.offset + unsigned{o.bytes}))
      return false;
  }
  return true;
}

PdoMapping read_mapping(FuzzInput& in, bool& checked) {
  const std::uint8_t flags = in.u8();
  checked = (flags & flag::kUnchecked) == 0;
  const bool rpdo = (flags & flag::kRpdo) != 0;
  PdoMapping m;
  m.fd = (flags & flag::kFd) != 0;
  m.cob_id = in.u16() & 0x7FFU;
  if (checked && m.cob_id == 0) m.cob_id = 0x181;
  const unsigned n = 1U + in.u8() % kMaxPdoEntries;
  for (unsigned i = 0; i < n; ++i) {
    const auto object = static_cast<PdoObject>(in.u8() % kPdoObjectCount);
    const std::uint8_t at = in.u8();
    const PdoEntry e{object, at == flag::kPacked ? m.length() : static_cast<std::uint8_t>(at % 64U)};
    if (checked && !admissible(m, e, rpdo)) continue;  // the vehicle file would be refused
    m.entries[m.count++] = e;
  }
  return m;
}

bool in_range(const PdoObjectInfo& o, std::int64_t v) {
  const unsigned bits = 8U * o.bytes;
  const std::int64_t lo = o.is_signed ? -(std::int64_t{1} << (bits - 1)) : 0;
  const std::int64_t hi = o.is_signed ? (std::int64_t{1} << (bits - 1)) - 1 : (std::int64_t{1} << bits) - 1;
  return v >= lo && v <= hi;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  bool checked = true;
  const PdoMapping m = read_mapping(in, checked);
  const std::array<std::uint32_t, 1> ids{m.cob_id};
  while (!in.empty()) {
    const CanFrame f = tandem::fuzz::read_frame(in, ids, 0x00);
    PdoValues v, w;
    const bool ok = decode_pdo(m, f, v);
    FUZZ_CHECK(ok == decode_pdo(m, tandem::fuzz::repoisoned(f, 0xFF), w));
    FUZZ_CHECK(v.raw == w.raw && v.present == w.present);
    if (!checked) continue;
    FUZZ_CHECK(ok == (!f.error && f.id == m.cob_id && f.len >= m.length()));
    if (!ok) {
      for (bool p : v.present) FUZZ_CHECK(!p);
      continue;
    }
    const CanFrame back = encode_pdo(m, v);
    FUZZ_CHECK(back.id == m.cob_id && back.len == m.length() && back.fd == m.fd);
    for (std::uint8_t i = 0; i < m.count; ++i) {
      const PdoEntry& e = m.entries[i];
      const PdoObjectInfo& o = info(e.object);
      FUZZ_CHECK(v.has(e.object) && in_range(o, v[e.object]));
      for (std::uint8_t b = 0; b < o.bytes; ++b) FUZZ_CHECK(back.data[e.offset + b] == f.data[e.offset + b]);
    }
  }
  return 0;
}
