#pragma once
// A lock-step simulated bus with a unique name per test, plus small helpers.
#include <gtest/gtest.h>
#include <unistd.h>

#include <memory>
#include <string>
#include <vector>

#include "drivers/can/sim_bus.hpp"

namespace tandem::drivers::testing {

inline CanFrame make_frame(std::uint32_t id, std::uint8_t len, std::uint8_t fill = 0x55) {
  CanFrame f;
  f.id = id;
  f.extended = id > 0x7FF;
  f.len = len;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = fill;
  return f;
}

inline std::vector<CanFrame> drain(CanBus& port) {
  std::vector<CanFrame> all;
  CanFrame buf[32];
  for (;;) {
    std::size_t n = 0;
    EXPECT_EQ(port.receive(buf, n), CanStatus::kOk);
    all.insert(all.end(), buf, buf + n);
    if (n < 32) return all;
  }
}

inline void send_one(CanBus& port, const CanFrame& f) {
  std::size_t sent = 0;
  ASSERT_EQ(port.send({&f, 1}, sent), CanStatus::kOk);
  ASSERT_EQ(sent, 1U);
}

class SimBusTest : public ::testing::Test {
 protected:
  void SetUp() override { bus_ = SimBus::create(unique_name(), config()); }
  virtual SimBusConfig config() const {
    SimBusConfig c;
    c.rates = {1'000'000, 0};
    c.clock = BusClock::kLockStep;
    return c;
  }
  static std::string unique_name() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "t";  // appended piecewise: GCC 12 -O3 warns (-Wrestrict) on a + chain
    name += std::to_string(getpid());
    name += '-';
    name += info->name();
    return name;
  }
  std::unique_ptr<SimBus> bus_;
};

}  // namespace tandem::drivers::testing
