#pragma once
// SocketCanBus: a real CAN interface through CAN_RAW with CAN FD frames
// enabled. Lifecycle (STYLE.md 9): construct with the configuration,
// configure() opens and sets up the socket (may throw), then the cycle calls
// send()/receive()/health(), which only touch preallocated memory and make
// one non-blocking sendmmsg/recvmmsg call per batch.
//
// Bus-off recovery is the kernel's: configure restart-ms on the interface
// (`ip link set can0 type can restart-ms 100`); the socket reports bus-off
// and the restart as error frames, which set health().state. While bus-off,
// send() returns kBusOff without touching the socket.
#include <sys/socket.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/can/can_bus.hpp"

namespace tandem::drivers {

struct SocketCanConfig {
  std::string interface = "can0";
  std::vector<CanFilter> filters;  ///< empty: receive everything
  bool receive_errors = true;      ///< error frames update health() and are delivered with error = true
  int receive_buffer_bytes = 0;    ///< SO_RCVBUF (0: kernel default)
};

/// What a send errno means for the cycle (pure, testable without a bus). RT-safe.
[[nodiscard]] CanStatus classify_send_errno(int err) noexcept;

/// Folds one error frame (linux/can/error.h encoding) into `h`. RT-safe.
void apply_error_frame(const CanFrame& f, BusHealth& h) noexcept;

class SocketCanBus final : public CanBus {
 public:
  static constexpr std::size_t kBatch = 32;

  explicit SocketCanBus(SocketCanConfig config);
  ~SocketCanBus() override;

  /// Opens the socket: CAN_RAW, FD frames, filters, error mask, receive
  /// timestamps and drop counter, non-blocking. @throws std::runtime_error
  /// naming the interface and the failing step.
  void configure();
  void cleanup() noexcept;
  [[nodiscard]] bool configured() const noexcept { return fd_ >= 0; }

  [[nodiscard]] CanStatus send(std::span<const CanFrame> frames, std::size_t& sent) noexcept override;
  [[nodiscard]] CanStatus receive(std::span<CanFrame> out, std::size_t& received) noexcept override;
  [[nodiscard]] BusHealth health() const noexcept override { return health_; }
  /// errno of the last kIoError. RT-safe.
  [[nodiscard]] int last_errno() const noexcept { return last_errno_; }

 private:
  SocketCanConfig config_;
  int fd_ = -1;
  BusHealth health_;
  int last_errno_ = 0;
  std::uint32_t last_drop_count_ = 0;
  // Preallocated batch buffers: 72-byte canfd_frame images, iovecs, headers
  // and control buffers (timestamp + drop counter).
  struct Slot;
  std::vector<Slot> slots_;
  std::vector<mmsghdr> msgs_;
};

}  // namespace tandem::drivers
