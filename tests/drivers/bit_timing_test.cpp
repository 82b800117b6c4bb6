#include "drivers/can/bit_timing.hpp"

#include <gtest/gtest.h>

#include <initializer_list>

namespace tandem::drivers {
namespace {

CanFrame classical(std::uint32_t id, std::initializer_list<std::uint8_t> data, bool extended = false) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  f.len = static_cast<std::uint8_t>(data.size());
  std::size_t i = 0;
  for (auto b : data) f.data[i++] = b;
  return f;
}

TEST(BitTiming, Crc15CheckValue) {
  // CRC-15/CAN of the ASCII string "123456789" is 0x059E (catalogue value).
  std::uint8_t bits[72];
  const char* s = "123456789";
  for (int c = 0; c < 9; ++c) {
    for (int b = 0; b < 8; ++b) bits[c * 8 + b] = static_cast<std::uint8_t>((s[c] >> (7 - b)) & 1);
  }
  EXPECT_EQ(crc15(bits, 72), 0x059E);
}

TEST(BitTiming, AllZeroClassicalFrameByHand) {
  // id 0, DLC 0: SOF..CRC are 34 dominant bits (CRC of zeros is 0). A stuff
  // bit follows data bits 5, 10, 15, 20, 25, 30: 6 stuff bits. Plus CRC
  // delimiter, ACK, ACK delimiter, EOF 7, IFS 3 = 13: 34 + 6 + 13 = 53.
  const FrameBits b = frame_bits(classical(0x000, {}));
  EXPECT_EQ(b.stuff_bits, 6U);
  EXPECT_EQ(b.total(), 53U);
  EXPECT_EQ(b.data_bits, 0U);
  EXPECT_EQ(frame_duration_ns(b, {1'000'000, 0}), 53'000);
  EXPECT_EQ(frame_duration_ns(b, {500'000, 0}), 106'000);
}

TEST(BitTiming, ClassicalFramesAgainstIndependentBitString) {
  // Expected values from a separate string-based stuffer (CRC appended, then
  // stuffing over SOF..CRC), see docs/can.md "SimBus model".
  EXPECT_EQ(frame_bits(classical(0x7FF, {})).total(), 50U);
  EXPECT_EQ(frame_bits(classical(0x7FF, {})).stuff_bits, 3U);
  EXPECT_EQ(frame_bits(classical(0x123, {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88})).total(), 112U);
  const FrameBits zeros = frame_bits(classical(0x181, {0, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(zeros.total(), 126U);
  EXPECT_EQ(zeros.stuff_bits, 15U);
  EXPECT_EQ(frame_bits(classical(0x12345678 & 0x1FFFFFFF, {0xAA, 0x55}, true)).total(), 84U);
}

TEST(BitTiming, FdFrameByHand) {
  // FD, id 0, DLC 0, no BRS: SOF, id, RRS, IDE = 14 zeros (stuff after 5 and
  // 10), FDF = 1, res, BRS, ESI, DLC = 7 zeros (stuff after the 5th): 22 + 3
  // dynamic stuff bits; stuff count + CRC-17 with 6 fixed stuff bits = 27;
  // trailer 13. Total 65.
  CanFrame f;
  f.fd = true;
  FrameBits b = frame_bits(f);
  EXPECT_EQ(b.total(), 65U);
  EXPECT_EQ(b.stuff_bits, 3U + 6U);
  EXPECT_EQ(b.data_bits, 0U);
  // With BRS the five zeros ESI + DLC end the dynamic field (no stuff bit
  // there: the fixed stuff bit takes its place): 2 dynamic stuff bits, both
  // before BRS. Nominal: 17 + 2 + 13 = 32; data: ESI + DLC + 27 = 32.
  f.brs = true;
  b = frame_bits(f);
  EXPECT_EQ(b.nominal_bits, 32U);
  EXPECT_EQ(b.data_bits, 32U);
  EXPECT_EQ(frame_duration_ns(b, {1'000'000, 5'000'000}), 32'000 + 6'400);
}

TEST(BitTiming, WorstCaseMatchesDesignFigures) {
  // DESIGN.md: an 8-byte classical frame with an 11-bit id is at most ~135 bits.
  EXPECT_EQ(worst_case_frame_bits(8, false, false, false).total(), 135U);
  EXPECT_EQ(worst_case_frame_bits(8, true, false, false).total(), 160U);
  EXPECT_EQ(worst_case_frame_bits(0, false, false, false).total(), 47U + 8U);
  // FD 64 bytes: 534 dynamic bits + 133 stuff + 32 CRC field + 13.
  EXPECT_EQ(worst_case_frame_bits(64, false, true, false).total(), 712U);
}

TEST(BitTiming, WorstCaseBoundsEveryExactFrame) {
  // A bad bound (too small) would make the bus-load proof unsafe.
  for (std::uint32_t seed = 1; seed < 400; ++seed) {
    CanFrame f;
    f.fd = (seed % 3) == 0;
    f.brs = f.fd && (seed % 2) == 0;
    f.extended = (seed % 5) == 0;
    f.id = (seed * 2654435761U) & (f.extended ? 0x1FFFFFFFU : 0x7FFU);
    f.len = static_cast<std::uint8_t>(seed % (f.fd ? 65 : 9));
    std::uint32_t x = seed;
    for (auto& d : f.data) {
      x = x * 1103515245U + 12345U;
      d = (seed % 7 == 0) ? 0 : static_cast<std::uint8_t>(x >> 16);
    }
    const FrameBits exact = frame_bits(f);
    const FrameBits worst = worst_case_frame_bits(f.len, f.extended, f.fd, f.brs);
    EXPECT_LE(exact.total(), worst.total()) << "seed " << seed;
    EXPECT_LE(exact.nominal_bits, worst.nominal_bits) << "seed " << seed;
    const BusBitrates rates{1'000'000, 4'000'000};
    EXPECT_LE(frame_duration_ns(exact, rates), frame_duration_ns(worst, rates)) << "seed " << seed;
  }
}

}  // namespace
}  // namespace tandem::drivers
