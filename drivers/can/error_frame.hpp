#pragma once
// Error-frame encoding shared by SocketCanBus (decoding the kernel's error
// frames) and SimBus (producing the same ones). Values are those of
// <linux/can/error.h>, repeated here so the simulated bus does not need
// SocketCAN headers.
#include <cstdint>

namespace tandem::drivers::can_err {

inline constexpr std::uint32_t kTxTimeout = 0x001;
inline constexpr std::uint32_t kLostArb = 0x002;
inline constexpr std::uint32_t kCrtl = 0x004;  ///< controller problems, data[1]
inline constexpr std::uint32_t kProt = 0x008;  ///< protocol violations, data[2], data[3]
inline constexpr std::uint32_t kTrx = 0x010;
inline constexpr std::uint32_t kAck = 0x020;
inline constexpr std::uint32_t kBusOff = 0x040;
inline constexpr std::uint32_t kBusError = 0x080;
inline constexpr std::uint32_t kRestarted = 0x100;
inline constexpr std::uint32_t kCnt = 0x200;  ///< TEC in data[6], REC in data[7]

// data[1] for kCrtl
inline constexpr std::uint8_t kCrtlRxOverflow = 0x01;
inline constexpr std::uint8_t kCrtlTxOverflow = 0x02;
inline constexpr std::uint8_t kCrtlRxWarning = 0x04;
inline constexpr std::uint8_t kCrtlTxWarning = 0x08;
inline constexpr std::uint8_t kCrtlRxPassive = 0x10;
inline constexpr std::uint8_t kCrtlTxPassive = 0x20;
inline constexpr std::uint8_t kCrtlActive = 0x40;

// data[3] for kProt: location
inline constexpr std::uint8_t kProtLocCrcSeq = 0x08;

}  // namespace tandem::drivers::can_err
