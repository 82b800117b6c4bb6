#pragma once
// Input formats of the stateful harnesses, shared with make_seeds.cpp so
// that the seed corpus is written in the format the harness reads. A record
// starts with an op byte, taken modulo the op count: every byte is some op.
#include <cstdint>

namespace tandem::fuzz {

/// fuzz_cia402_node.cpp, fuzz_base_drive.cpp: a frame record follows the
/// frame ops (three of eight: frames are what the bus mostly brings), an f64
/// per command component follows kCommand, a u16 (ms) follows kTime.
enum NodeOp : std::uint8_t {
  kNodeFrame = 0,
  kNodeFrameToo = 1,
  kNodeFrameAgain = 2,
  kNodeBeginCycle = 3,
  kNodeToggleEnable = 4,
  kNodeFaultReset = 5,
  kNodeCommand = 6,
  kNodeTime = 7,
  kNodeOps = 8,
};

/// fuzz_ft_sensor.cpp: a frame record follows the frame ops.
enum FtOp : std::uint8_t { kFtFrame = 0, kFtFrameToo = 1, kFtCycle = 2, kFtTare = 3, kFtOps = 4 };

/// fuzz_pdo.cpp: the flags byte of the mapping, and the offset byte that
/// means "packed after the last entry" (a map entry without "@byte").
namespace pdo_flag {
inline constexpr std::uint8_t kFd = 0x01;
inline constexpr std::uint8_t kRpdo = 0x02;       ///< controller -> node objects (else node -> controller)
inline constexpr std::uint8_t kUnchecked = 0x04;  ///< skip the validate_layout rules
inline constexpr std::uint8_t kPacked = 0xFF;
}  // namespace pdo_flag

}  // namespace tandem::fuzz
