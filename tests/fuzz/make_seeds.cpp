// Writes the binary seed corpus of the frame and LCM harnesses: real frames
// and requests built by the encoders of drivers/, gains/ and side/, in each
// harness's input format (can_input.hpp, formats.hpp), into
// <dir>/<name>/<seed>.bin. The loaders' seeds are the shipped config files.
// Run it again when an encoder, a default mapping or an input format changes:
//   build/release/tests/fuzz/fuzz_make_seeds tests/fuzz/corpus
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/ft_sensor/ft_codec.hpp"
#include "drivers/motor/canopen.hpp"
#include "drivers/motor/cst_drive.hpp"
#include "drivers/motor/pdo.hpp"
#include "drivers/motor/qdd_drive.hpp"
#include "drivers/motor/sim_qdd_drive.hpp"
#include "gains/auth.hpp"
#include "gains/lcm_codec.hpp"
#include "side/team_gate.hpp"
#include "tests/fuzz/can_input.hpp"
#include "tests/fuzz/formats.hpp"
#include "tests/fuzz/lcm_fixture.hpp"
#include "tests/fuzz/seeds_mit.hpp"
#include "tests/fuzz/seeds_moteus.hpp"
#include "tests/fuzz/seeds_odrive.hpp"

namespace {

using namespace tandem;
using namespace tandem::drivers;
using Bytes = std::vector<std::uint8_t>;

void u8(Bytes& b, unsigned v) {
  b.push_back(static_cast<std::uint8_t>(v & 0xFFU));
}
void u16(Bytes& b, unsigned v) {
  u8(b, v);
  u8(b, v >> 8);
}
void u32(Bytes& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) u8(b, v >> (8 * i));
}
void f64(Bytes& b, double d) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &d, sizeof bits);
  for (int i = 0; i < 8; ++i) u8(b, static_cast<unsigned>((bits >> (8 * i)) & 0xFFU));
}

void frame(Bytes& b, const CanFrame& f) {
  fuzz::write_frame(b, f);
}
void node_frame(Bytes& b, const CanFrame& f) {
  u8(b, fuzz::kNodeFrame);
  frame(b, f);
}

std::filesystem::path g_root;
void save(const std::string& target, const std::string& seed, const Bytes& b) {
  const std::filesystem::path dir = g_root / target;
  std::filesystem::create_directories(dir);
  std::ofstream out(dir / (seed + ".bin"), std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  std::printf("%s/%s.bin: %zu bytes\n", target.c_str(), seed.c_str(), b.size());
}

void canopen_seeds() {
  Bytes b;
  u8(b, 5);
  frame(b, encode_nmt(NmtCommand::kStart, 5));
  frame(b, encode_nmt(NmtCommand::kResetNode, 0));
  frame(b, encode_heartbeat(5, NmtState::kOperational));
  frame(b, encode_heartbeat(5, NmtState::kPreOperational));
  save("canopen", "nmt_heartbeat", b);
  b.clear();
  u8(b, 5);
  frame(b, encode_emcy(5, Emcy{0x2310, 0x01, {1, 2, 3, 4, 5}}));
  frame(b, encode_emcy(5, Emcy{}));
  save("canopen", "emcy", b);
  b.clear();
  u8(b, 5);
  frame(b, encode_sdo_request(5, SdoRequest{false, 0x6041, 0, 0, 4}));
  frame(b, encode_sdo_request(5, SdoRequest{true, 0x6060, 0, 10, 1}));
  frame(b, encode_sdo_response(5, SdoResponse{false, false, 0x6041, 0, 0x0237, 2}));
  frame(b, encode_sdo_response(5, SdoResponse{false, true, 0x6060, 0, 0, 0}));
  frame(b, encode_sdo_response(5, SdoResponse{true, false, 0x2000, 1, kSdoAbortNoObject, 0}));
  save("canopen", "sdo", b);
}

// The mapping in fuzz_pdo's format, every entry at its explicit offset.
void mapping(Bytes& b, const PdoMapping& m, std::uint8_t flags) {
  u8(b, flags);
  u16(b, m.cob_id);
  u8(b, m.count - 1U);
  for (std::uint8_t i = 0; i < m.count; ++i) {
    u8(b, static_cast<unsigned>(m.entries[i].object));
    u8(b, m.entries[i].offset);
  }
}

void pdo_seeds() {
  namespace flag = fuzz::pdo_flag;
  const Cia402NodeConfig arm = default_cst_drive_config(3, true);
  PdoValues v;
  v[PdoObject::kStatusword] = 0x0237;
  v[PdoObject::kPositionActual] = -123456;
  v[PdoObject::kVelocityActual] = 4096;
  v[PdoObject::kTorqueActual] = -250;
  Bytes b;
  mapping(b, arm.tpdo[0], 0);
  frame(b, encode_pdo(arm.tpdo[0], v));
  v[PdoObject::kPositionActual] = 2147483647;
  frame(b, encode_pdo(arm.tpdo[0], v));
  save("pdo", "cst_tpdo1", b);

  const Cia402NodeConfig base = default_base_drive_config(10);
  PdoValues t;
  t[PdoObject::kControlword] = controlword::kEnableOperation;
  t[PdoObject::kBaseForceX] = 1200;
  t[PdoObject::kBaseForceY] = -32768;
  t[PdoObject::kBaseMomentZ] = 77;
  b.clear();
  mapping(b, base.rpdo, flag::kRpdo);
  frame(b, encode_pdo(base.rpdo, t));
  save("pdo", "base_rpdo", b);

  PdoMapping fd;  // an FD TPDO with gaps between the objects
  fd.cob_id = 0x283;
  fd.fd = true;
  fd.count = 4;
  fd.entries[0] = {PdoObject::kStatusword, 0};
  fd.entries[1] = {PdoObject::kPositionActual, 8};
  fd.entries[2] = {PdoObject::kVelocityActual, 16};
  fd.entries[3] = {PdoObject::kTorqueActual, 60};
  b.clear();
  mapping(b, fd, flag::kFd);
  frame(b, encode_pdo(fd, v));
  save("pdo", "fd_tpdo_gaps", b);
}

// Walks an arm drive from switch-on-disabled to operation-enabled, a fault
// and its reset, with torque commands and heartbeats between.
void cia402_node_seeds() {
  const std::uint8_t node = 3;
  const Cia402NodeConfig c = default_cst_drive_config(node, true);
  Bytes b;
  u8(b, node - 1U);  // the harness maps byte n to node id 1 + n % 127
  u8(b, 0x01);       // torque actual mapped
  node_frame(b, encode_heartbeat(node, NmtState::kOperational));
  u8(b, fuzz::kNodeToggleEnable);
  PdoValues v;
  v[PdoObject::kVelocityActual] = 1000;
  v[PdoObject::kTorqueActual] = 100;
  constexpr std::array<std::uint16_t, 8> kStatuswords{0x0250, 0x0231, 0x0233, 0x0237,
                                                      0x0237, 0x0218, 0x0218, 0x0250};
  for (const std::uint16_t sw : kStatuswords) {
    u8(b, fuzz::kNodeBeginCycle);
    v[PdoObject::kStatusword] = sw;
    v[PdoObject::kPositionActual] += 4096;
    node_frame(b, encode_pdo(c.tpdo[0], v));
    node_frame(b, encode_pdo(c.tpdo[1], v));
    if (sw == 0x0218) {
      node_frame(b, encode_emcy(node, Emcy{0x2310, 0x01, {}}));
      u8(b, fuzz::kNodeFaultReset);
    }
    u8(b, fuzz::kNodeCommand);
    f64(b, 12.5);
    u8(b, fuzz::kNodeTime);
    u16(b, 1);
  }
  save("cia402_node", "power_up_fault_reset", b);
}

void base_drive_seeds() {
  const std::uint8_t node = 10;
  const Cia402NodeConfig c = default_base_drive_config(node);
  Bytes b;
  u8(b, node - 1U);
  node_frame(b, encode_heartbeat(node, NmtState::kOperational));
  u8(b, fuzz::kNodeToggleEnable);
  PdoValues v;
  v[PdoObject::kBaseX] = 12345;
  v[PdoObject::kBaseY] = -6789;
  v[PdoObject::kBaseVx] = 250;
  v[PdoObject::kBaseVy] = -250;
  v[PdoObject::kBaseWz] = 30;
  constexpr std::array<std::uint16_t, 5> kStatuswords{0x0250, 0x0231, 0x0233, 0x0237, 0x0237};
  for (const std::uint16_t sw : kStatuswords) {
    u8(b, fuzz::kNodeBeginCycle);
    v[PdoObject::kStatusword] = sw;
    v[PdoObject::kBaseTheta] += 1000;
    for (std::uint8_t i = 0; i < c.tpdo_count; ++i) node_frame(b, encode_pdo(c.tpdo[i], v));
    u8(b, fuzz::kNodeCommand);
    f64(b, 150.0);
    f64(b, -3276.8);
    f64(b, 2.5);
  }
  save("base_drive", "power_up_odometry", b);
}

void ft_sensor_seeds() {
  for (const std::uint8_t bytes : {std::uint8_t{2}, std::uint8_t{4}}) {
    FtSensorConfig c;
    c.channel_bytes = bytes;
    Bytes b;
    u8(b, bytes == 4 ? 1U : 0U);
    u16(b, c.cob_id_a - 1U);  // the harness maps u16 n to 1 + n % 0x7FF
    u16(b, c.cob_id_b - 1U);
    f64(b, c.counts_per_N);
    f64(b, c.counts_per_Nm);
    u32(b, static_cast<std::uint32_t>(c.saturation_counts - 1));
    u16(b, c.stale_cycles - 1U);
    for (std::uint8_t seq = 0; seq < 6; ++seq) {
      const std::int32_t k = seq * 100;
      CanFrame a, bf;
      encode_ft_sample(c, {k, -k, 500, 3, -3, k}, seq, seq == 4 ? ft_status::kSaturated : 0, a, bf);
      u8(b, fuzz::kFtFrame);
      frame(b, a);
      if (seq != 2) {  // a lost B frame
        u8(b, fuzz::kFtFrame);
        frame(b, bf);
      }
      u8(b, fuzz::kFtCycle);
      if (seq == 3) u8(b, fuzz::kFtTare);
    }
    save("ft_sensor", bytes == 4 ? "int32_fd" : "int16", b);
  }
}

// fuzz_qdd_drive: each protocol's drive enabled, commanded and answered by
// its simulated drive end, then a fault, a disable and a silence.
void qdd_drive_seeds() {
  for (const QddProtocol p : {QddProtocol::kMit, QddProtocol::kMoteus, QddProtocol::kOdrive}) {
    QddConfig c;
    c.protocol = p;
    c.id = 3;
    c.host_id = 0;
    c.gear_ratio = 2.0;
    c.torque_limit_Nm = 16.0;
    Bytes b;
    u8(b, static_cast<unsigned>(p));
    u8(b, p == QddProtocol::kOdrive ? 3U : 2U);  // the harness maps it to the id 3
    u8(b, 0);
    f64(b, c.gear_ratio);
    f64(b, c.torque_limit_Nm);
    u8(b, 4);  // reply_bytes 8
    SimulatedQddDrive drive(c);
    QddDrive ctl(c);
    std::int64_t t = 1'000'000'000;
    u8(b, fuzz::kNodeToggleEnable);
    ctl.set_enabled(true);
    for (int cycle = 0; cycle < 30; ++cycle) {
      if (cycle == 20) drive.raise_fault(p == QddProtocol::kMoteus ? 35U : 2U);
      if (cycle == 25) {
        u8(b, fuzz::kNodeToggleEnable);
        ctl.set_enabled(false);
      }
      u8(b, fuzz::kNodeBeginCycle);
      u8(b, fuzz::kNodeCommand);
      const double tau = 3.0 * cycle - 20.0;
      f64(b, tau);
      std::array<CanFrame, kQddMaxFramesPerCycle> cmd{};
      const std::size_t n = ctl.command(tau, cmd);
      t += 1'000'000;
      for (std::size_t i = 0; i < n; ++i) (void)drive.on_frame(cmd[i], t);
      drive.set_state(0.1 * cycle, -0.5);
      std::array<CanFrame, 8> back{};
      const std::size_t k = drive.answer(t, back);
      for (std::size_t i = 0; i < k; ++i) {
        (void)ctl.on_frame(back[i], t);
        u8(b, fuzz::kNodeFrame);
        frame(b, back[i]);
      }
      u8(b, fuzz::kNodeTime);
      u16(b, 1);
    }
    u8(b, fuzz::kNodeTime);
    u16(b, 200);  // silent: the ODrive heartbeat consumer fires
    save("qdd_drive", to_string(p), b);
  }
}

gains::GainsRequest request(std::int64_t seq, std::vector<std::string> names, std::vector<double> values) {
  gains::GainsRequest r;
  r.stamp_us = fuzz::kLcmNowUs - 1000;
  r.seq = seq;
  r.vehicle = fuzz::kLcmVehicle;
  r.op = static_cast<std::int8_t>(gains::GainsOp::kSet);
  r.names = std::move(names);
  r.values = std::move(values);
  return r;
}

void gains_seeds() {
  const gains::GainsKey key = fuzz::lcm_test_key();
  gains::GainsRequest r = request(1, {"task_kp_lin_1_s2"}, {300.0});
  gains::sign_request(r, key);
  save("gains_request", "set_signed", gains::encode_lcm(gains::to_lcm(r)));
  r = request(2, {"task_kp_ang_1_s2", "force_kf", "force_filter_Hz"}, {450.0, 0.25, 25.0});
  gains::sign_request(r, key);
  save("gains_request", "set_three_signed", gains::encode_lcm(gains::to_lcm(r)));
  r = request(3, {"base_kv_1_s"}, {5.0});
  save("gains_request", "set_unsigned", gains::encode_lcm(gains::to_lcm(r)));
  r = request(4, {}, {});
  r.op = static_cast<std::int8_t>(gains::GainsOp::kGet);
  save("gains_request", "get", gains::encode_lcm(gains::to_lcm(r)));
}

std::string file_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// What tandem-team sends each vehicle of config/teams/basket.toml (romeo holds grasp 0).
void team_task_seeds(const std::filesystem::path& config) {
  tandem::lcmt_team_task r{};
  r.stamp_us = fuzz::kLcmNowUs - 1000;
  r.seq = 1;
  r.vehicle = fuzz::kLcmVehicle;
  r.member = fuzz::kLcmVehicle;
  r.op = static_cast<std::int8_t>(side::TeamOp::kRun);
  r.team = "basket";
  r.toml = file_text(config / "teams" / "basket.toml");
  r.start_clock_s = 10.0;
  side::sign_team_request(r, fuzz::lcm_test_key());
  save("team_task", "run_basket_signed", gains::encode_lcm(r));
  r.seq = 2;
  r.team = "basket3";
  r.toml = file_text(config / "teams" / "basket3.toml");
  r.mac.clear();
  r.mac_len = 0;
  save("team_task", "run_basket3_unsigned", gains::encode_lcm(r));
  r.seq = 3;
  r.op = static_cast<std::int8_t>(side::TeamOp::kStop);
  r.team.clear();
  r.toml.clear();
  side::sign_team_request(r, fuzz::lcm_test_key());
  save("team_task", "stop_signed", gains::encode_lcm(r));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds CORPUS_DIR (tests/fuzz/corpus)\n");
    return 2;
  }
  g_root = argv[1];
  canopen_seeds();
  pdo_seeds();
  cia402_node_seeds();
  base_drive_seeds();
  ft_sensor_seeds();
  fuzz::mit_seeds(save);
  fuzz::moteus_seeds(save);
  fuzz::odrive_seeds(save);
  qdd_drive_seeds();
  gains_seeds();
  team_task_seeds(TANDEM_FUZZ_CONFIG_DIR);
  return 0;
}
