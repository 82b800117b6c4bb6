#pragma once
// A vehicle's worth of nodes on one lock-step simulated bus: six CST arm
// drives, the base drive and the F/T sensor, plus their simulated ends.
// Shared by the allocation test and the CAN cycle benchmark.
#include <array>
#include <memory>
#include <string>

#include "drivers/can/sim_bus.hpp"
#include "drivers/ft_sensor/ft_codec.hpp"
#include "drivers/motor/cst_drive.hpp"
#include "drivers/motor/sim_drive.hpp"

namespace tandem::drivers::testing {

class CanCycleRig {
 public:
  static constexpr std::size_t kArm = 6;
  static constexpr std::size_t kFrames = 64;

  explicit CanCycleRig(const std::string& bus_name) {
    SimBusConfig c;
    c.rates = {1'000'000, 5'000'000};
    c.clock = BusClock::kLockStep;
    bus_ = SimBus::create(bus_name, c);
    ctl_ = bus_->attach("controller");
    plant_ = bus_->attach("plant");
    for (std::size_t j = 0; j < kArm; ++j) {
      Cia402NodeConfig n = default_cst_drive_config(static_cast<std::uint8_t>(j + 1), true);
      drives_[j] = std::make_unique<CstDrive>(n, DriveScaling{});
      sim_drives_[j] = std::make_unique<SimulatedCia402Node>(n);
      drives_[j]->node().master().set_enabled(true);
    }
    const Cia402NodeConfig b = default_base_drive_config(10);
    base_ = std::make_unique<BaseDrive>(b);
    sim_base_ = std::make_unique<SimulatedCia402Node>(b);
    base_->node().master().set_enabled(true);
    ft_ = std::make_unique<FtSensor>(ft_config_);
    CanFrame start = encode_nmt(NmtCommand::kStart, 0);
    std::size_t sent = 0;
    (void)ctl_->send({&start, 1}, sent);
    step_time(100'000);
    plant_step();
  }

  /// Controller: SYNC out (cycle start). RT-safe.
  void controller_sync() noexcept {
    const CanFrame sync = encode_sync();
    std::size_t sent = 0;
    (void)ctl_->send({&sync, 1}, sent);
  }
  /// Controller: receive + decode everything that arrived. RT-safe.
  std::size_t controller_receive() noexcept {
    for (auto& d : drives_) d->node().begin_cycle();
    base_->node().begin_cycle();
    std::size_t total = 0;
    for (;;) {
      std::size_t n = 0;
      (void)ctl_->receive(rx_, n);
      for (std::size_t i = 0; i < n; ++i) {
        bool used = ft_->on_frame(rx_[i]);
        for (std::size_t j = 0; j < kArm && !used; ++j) used = drives_[j]->node().on_frame(rx_[i], now_ns_);
        if (!used) (void)base_->node().on_frame(rx_[i], now_ns_);
      }
      total += n;
      if (n < rx_.size()) break;
    }
    ft_->end_cycle();
    return total;
  }
  /// Controller: encode the commands and send them in one batch. RT-safe.
  std::size_t controller_send(double tau_Nm) noexcept {
    for (std::size_t j = 0; j < kArm; ++j) tx_[j] = drives_[j]->command(tau_Nm);
    tx_[kArm] = base_->command({1.0, 2.0, 0.5});
    std::size_t sent = 0;
    (void)ctl_->send({tx_.data(), kArm + 1}, sent);
    return sent;
  }
  /// The plant's side: answer every frame (not part of what is measured).
  void plant_step() {
    std::size_t n = 0;
    (void)plant_->receive(plant_rx_, n);
    for (std::size_t i = 0; i < n; ++i) {
      CanFrame out[32];  // one SYNC brings every TPDO: 6 x 2 + 3 + 2
      std::size_t k = 0;
      for (auto& d : sim_drives_) k += d->on_frame(plant_rx_[i], {out + k, 32 - k});
      k += sim_base_->on_frame(plant_rx_[i], {out + k, 32 - k});
      if (!plant_rx_[i].error && plant_rx_[i].id == kSyncCobId) {
        encode_ft_sample(ft_config_, {1, 2, 3, 4, 5, 6}, seq_++, 0, out[k], out[k + 1]);
        k += 2;
      }
      std::size_t sent = 0;
      (void)plant_->send({out, k}, sent);
    }
  }
  void step_time(std::int64_t dt_ns) noexcept {
    now_ns_ += dt_ns;
    bus_->set_time_ns(now_ns_);
  }
  /// One full cycle; returns the frames the controller received. All nodes
  /// share one classical-rate bus here (far above a real bus budget), so the
  /// cycle is stretched to 4 ms of bus time for every frame to arrive.
  std::size_t cycle(double tau_Nm) {
    controller_sync();
    step_time(50'000);
    plant_step();
    step_time(3'000'000);
    const std::size_t got = controller_receive();
    (void)controller_send(tau_Nm);
    step_time(1'000'000);
    plant_step();
    return got;
  }
  [[nodiscard]] CstDrive& drive(std::size_t j) { return *drives_[j]; }
  [[nodiscard]] SimulatedCia402Node& sim_drive(std::size_t j) { return *sim_drives_[j]; }
  [[nodiscard]] FtSensor& ft() { return *ft_; }

 private:
  std::unique_ptr<SimBus> bus_;
  std::unique_ptr<SimBusPort> ctl_, plant_;
  std::array<std::unique_ptr<CstDrive>, kArm> drives_;
  std::array<std::unique_ptr<SimulatedCia402Node>, kArm> sim_drives_;
  std::unique_ptr<BaseDrive> base_;
  std::unique_ptr<SimulatedCia402Node> sim_base_;
  FtSensorConfig ft_config_;
  std::unique_ptr<FtSensor> ft_;
  std::array<CanFrame, kFrames> rx_{};
  std::array<CanFrame, kFrames> plant_rx_{};
  std::array<CanFrame, kArm + 1> tx_{};
  std::int64_t now_ns_ = 0;
  std::uint8_t seq_ = 0;
};

}  // namespace tandem::drivers::testing
