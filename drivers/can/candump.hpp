#pragma once
// One frame as a line of candump's log format (`candump -l`), so can-utils
// (log2asc, canplayer, ...) can read what tandem-canbus dump writes:
//   (1436509052.249713) can0 123#DEADBEEF        classical, 11-bit id
//   (1436509052.249713) can0 0001ABCD#00         29-bit id (8 hex digits)
//   (1436509052.249713) can0 181##1A5A5...       FD; the digit after ## is the flags (1 = BRS)
//   (1436509052.249713) can0 20000008#00...      error frame (CAN_ERR_FLAG | class)
#include <cstddef>

#include "drivers/can/frame.hpp"

namespace tandem::drivers {

/// Longest line: "(" 20 "." 6 ") " iface " " 8 "##" 1 + 128 hex + NUL.
inline constexpr std::size_t kCandumpLineMax = 200;

/// Writes the line (no newline) into `out`; returns its length. The
/// timestamp is frame.stamp_ns. `iface` is truncated to 32 characters. RT-safe.
std::size_t format_candump(const CanFrame& frame, const char* iface, char (&out)[kCandumpLineMax]) noexcept;

}  // namespace tandem::drivers
