#pragma once
// Wrist force/torque sensor streaming six channels in two frames per sample:
//   frame A (cob_id_a): Fx Fy Fz, then sequence (u8) and status (u8)
//   frame B (cob_id_b): Tx Ty Tz, then sequence (u8) and status (u8)
// Channels are little-endian int16 (classical 8-byte frames) or int32
// (14 bytes: CAN FD 16-byte frames). A sample counts when A and B with the
// same sequence number have arrived. Status bit 0 = saturated, bit 1 = fault.
#include <array>
#include <cstdint>

#include "drivers/can/frame.hpp"

namespace tandem::drivers {

struct FtSensorConfig {
  std::uint32_t cob_id_a = 0x1A0;
  std::uint32_t cob_id_b = 0x1A1;
  std::uint32_t cob_id_command = 0x1A2;
  std::uint8_t channel_bytes = 2;          ///< 2 (int16) or 4 (int32, needs FD)
  double counts_per_N = 50.0;              ///< force channels
  double counts_per_Nm = 1000.0;           ///< torque channels
  std::int32_t saturation_counts = 32000;  ///< |raw| at or above: saturated
  std::uint32_t stale_cycles = 3;          ///< cycles without a complete sample -> stale
};

/// Payload length of one frame for the configuration.
[[nodiscard]] constexpr std::uint8_t ft_frame_len(const FtSensorConfig& c) noexcept {
  return static_cast<std::uint8_t>(3 * c.channel_bytes + 2);
}

namespace ft_status {
inline constexpr std::uint8_t kSaturated = 0x01;
inline constexpr std::uint8_t kFault = 0x02;
}  // namespace ft_status

struct FtSample {
  std::array<double, 3> force_sensor_N{};    ///< force on the sensor, sensor frame, tare removed
  std::array<double, 3> torque_sensor_Nm{};  ///< torque on the sensor, sensor frame, tare removed
  bool stale = true;                         ///< no complete sample for stale_cycles cycles (or none yet)
  bool saturated = false;                    ///< a channel at the saturation limit, or the sensor says so
  bool fault = false;                        ///< the sensor reports a fault
  std::uint8_t sequence = 0;
};

/// The two frames of one sample (for the simulated sensor and tests). RT-safe.
void encode_ft_sample(const FtSensorConfig& c, const std::array<std::int32_t, 6>& raw, std::uint8_t sequence,
                      std::uint8_t status, CanFrame& a, CanFrame& b) noexcept;

class FtSensor {
 public:
  explicit FtSensor(const FtSensorConfig& c) noexcept : config_(c) {}
  /// Feeds a frame; false if it is not this sensor's. RT-safe.
  bool on_frame(const CanFrame& f) noexcept;
  /// Ends a cycle: counts cycles without a new complete sample. RT-safe.
  void end_cycle() noexcept;
  /// Starts a cycle's wait for a sample (the plant clock): fresh() from here. RT-safe.
  void begin_cycle() noexcept { fresh_ = false; }
  /// A complete sample arrived since begin_cycle(). RT-safe.
  [[nodiscard]] bool fresh() const noexcept { return fresh_; }
  /// Latest sample in SI units with the tare offset removed. RT-safe.
  [[nodiscard]] FtSample sample() const noexcept;
  /// Host-side tare: the current raw reading becomes zero. RT-safe.
  void tare() noexcept { bias_ = raw_; }
  /// Sensor-side tare command frame (byte 0 = 0x01), for sensors that zero themselves.
  [[nodiscard]] CanFrame encode_tare_command() const noexcept;

 private:
  FtSensorConfig config_;
  std::array<std::int32_t, 6> raw_{};
  std::array<std::int32_t, 6> bias_{};
  std::array<std::int32_t, 3> pending_a_{};
  std::uint8_t seq_a_ = 0, status_a_ = 0;
  bool have_a_ = false;
  bool have_sample_ = false;
  bool new_sample_ = false;
  bool fresh_ = false;
  std::uint8_t status_ = 0;
  std::uint8_t sequence_ = 0;
  std::uint32_t cycles_without_ = 0;
};

}  // namespace tandem::drivers
