#include <gtest/gtest.h>

#include <vector>

#include "gains/table.hpp"
#include "tandem/lcmt_fault.hpp"
#include "tandem/lcmt_gains.hpp"
#include "tandem/lcmt_gains_ack.hpp"
#include "tandem/lcmt_state.hpp"
#include "tandem/lcmt_team_task.hpp"
#include "tandem/lcmt_timing.hpp"

namespace {

template <class Msg>
std::vector<char> encode(const Msg& m) {
  std::vector<char> buf(static_cast<size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  return buf;
}

TEST(LcmMessages, FaultRoundTrip) {
  tandem::lcmt_fault out;
  out.stamp_us = 1'700'000'000'000'000;
  out.cycle = 123456;
  out.code = 3;
  out.fault_bits = (1LL << 3) | (1LL << 40);
  out.vehicle = "romeo";
  out.detail = "joint 4 watchdog: no TPDO for 5 cycles";
  std::vector<char> buf(static_cast<size_t>(out.getEncodedSize()));
  ASSERT_EQ(out.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));

  tandem::lcmt_fault in;
  ASSERT_EQ(in.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  EXPECT_EQ(in.cycle, out.cycle);
  EXPECT_EQ(in.fault_bits, out.fault_bits);
  EXPECT_EQ(in.vehicle, out.vehicle);
  EXPECT_EQ(in.detail, out.detail);

  // A truncated buffer must be refused, not read past its end.
  EXPECT_LT(in.decode(buf.data(), 0, static_cast<int>(buf.size()) - 1), 0);
}

TEST(LcmMessages, StateSizeFollowsTheJointCountAndRoundTrips) {
  for (const int n : {4, 9, 10, 16}) {
    SCOPED_TRACE("num_joints " + std::to_string(n));
    tandem::lcmt_state out{};
    out.cycle = 42;
    out.vehicle = "juliet";
    out.num_joints = static_cast<std::int8_t>(n);
    for (auto* v : {&out.q_rad, &out.dq_rad_s, &out.tau_cmd_Nm, &out.tau_meas_Nm})
      v->assign(static_cast<std::size_t>(n), 0.0);
    out.q_rad.back() = -1.25;
    out.tau_meas_Nm.front() = 3.5;
    out.wrench_sensor_N_Nm[5] = 9.81;
    out.gains_version = 7;
    out.num_gains = static_cast<std::int16_t>(tandem::gains::kNumGains);
    out.gains_applied.assign(tandem::gains::kNumGains, 0.5);
    out.gains_applied.back() = 30.0;
    const auto buf = encode(out);
    // The encoded size depends on the joint count only (tandem-side always
    // sends the whole gains table), so 1 kHz publishing of one vehicle never
    // reallocates: 8 hash + 4+7 name + the int8 joint count and 4 n doubles
    // + 40 doubles + 10 int64 + the int8 task phase + the int32 warning bits
    // + the int16 gains count and its doubles.
    EXPECT_EQ(buf.size(),
              8u + 4u + 7u + 1u + 1u +
                  8u * (3 + 4 * static_cast<std::size_t>(n) + 3 + 4 + 3 + 4 + 6 + 1 + 1 + 6 + 3 + 6) + 4u +
                  2u + 8u * tandem::gains::kNumGains);
    tandem::lcmt_state in{};
    ASSERT_EQ(in.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
    EXPECT_EQ(in.cycle, 42);
    EXPECT_EQ(in.num_joints, n);
    EXPECT_EQ(in.q_rad, out.q_rad);
    EXPECT_EQ(in.tau_meas_Nm, out.tau_meas_Nm);
    EXPECT_EQ(in.wrench_sensor_N_Nm[5], 9.81);
    EXPECT_EQ(in.gains_version, 7);
    EXPECT_EQ(in.gains_applied, out.gains_applied);
  }
}

TEST(LcmMessages, GainsRequestAndAckRoundTrip) {
  tandem::lcmt_gains out{};
  out.seq = 99;
  out.vehicle = "romeo";
  out.op = 1;
  out.num_gains = 2;
  out.name = {"task_kp_lin_1_s2", "task_kv_lin_1_s"};
  out.value = {300.0, 35.0};
  out.mac_len = 32;
  out.mac.assign(32, 0x5a);
  const auto buf = encode(out);
  tandem::lcmt_gains in{};
  ASSERT_EQ(in.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  EXPECT_EQ(in.name, out.name);
  EXPECT_EQ(in.value, out.value);
  EXPECT_EQ(in.mac, out.mac);
  // A state message is not a gains request: the type hash differs.
  const auto state = encode(tandem::lcmt_state{});
  EXPECT_LT(in.decode(state.data(), 0, static_cast<int>(state.size())), 0);

  tandem::lcmt_gains_ack ack{};
  ack.seq = 99;
  ack.reason = "ok";
  ack.cycle_applied = 1234;
  ack.num_gains = 1;
  ack.name = {"task_kp_lin_1_s2"};
  ack.value = {300.0};
  const auto abuf = encode(ack);
  tandem::lcmt_gains_ack ain{};
  ASSERT_EQ(ain.decode(abuf.data(), 0, static_cast<int>(abuf.size())), static_cast<int>(abuf.size()));
  EXPECT_EQ(ain.cycle_applied, 1234);
  EXPECT_EQ(ain.value, ack.value);
}

TEST(LcmMessages, TimingAndTeamTaskRoundTrip) {
  tandem::lcmt_timing t{};
  t.num_phases = 2;
  t.phase = {"wakeup", "dynamics"};
  t.p50_us = {3.5F, 20.0F};
  t.p99_us = {30.0F, 25.0F};
  t.p999_us = {60.0F, 40.0F};
  t.max_us = {200.0F, 80.0F};
  const auto buf = encode(t);
  tandem::lcmt_timing tin{};
  ASSERT_EQ(tin.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  EXPECT_EQ(tin.phase, t.phase);
  EXPECT_EQ(tin.max_us, t.max_us);

  tandem::lcmt_team_task task{};
  task.vehicle = "romeo";
  task.op = 1;
  task.toml = "name = \"basket\"\n";
  task.start_clock_s = 3.25;
  task.mac_len = 2;
  task.mac = {1, 2};
  const auto tbuf = encode(task);
  tandem::lcmt_team_task tt{};
  ASSERT_EQ(tt.decode(tbuf.data(), 0, static_cast<int>(tbuf.size())), static_cast<int>(tbuf.size()));
  EXPECT_EQ(tt.toml, task.toml);
  EXPECT_EQ(tt.start_clock_s, 3.25);
  EXPECT_EQ(tt.mac, task.mac);
}

}  // namespace
