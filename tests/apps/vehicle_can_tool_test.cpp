// tandem-canbus as a user runs it: load, dump, stats, inject (the binary,
// against a simulated bus this test creates).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "drivers/can/sim_bus.hpp"
#include "drivers/motor/mit_codec.hpp"
#include "rt/periodic_clock.hpp"
#include "tests/apps/vehicle_test_util.hpp"

namespace tandem {
namespace {

struct ToolRun {
  int status = -1;
  std::string out;
};

FILE* start(const std::string& args) {
  const std::string cmd = std::string(TANDEM_CANBUS_BIN) + " " + args + " 2>&1";
  return popen(cmd.c_str(), "r");
}

ToolRun finish(FILE* p) {
  ToolRun r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

ToolRun run(const std::string& args) {
  return finish(start(args));
}

std::string bus_name(const char* what) {
  return std::string("tool-") + what + "-" + std::to_string(getpid());
}

drivers::CanFrame frame(std::uint32_t id, std::uint8_t len) {
  drivers::CanFrame f;
  f.id = id;
  f.len = len;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(i + 1);
  return f;
}

/// Waits (up to 10 s) for a `tandem-canbus dump` node to attach to `bus`:
/// it only sees the frames sent after.
bool dump_attached(drivers::SimBus& bus) {
  for (const std::int64_t end = rt::monotonic_ns() + 10'000'000'000; rt::monotonic_ns() < end;) {
    for (const auto& n : bus.stats().nodes)
      if (n.attached && std::string(n.name).rfind("dump-", 0) == 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

TEST(TandemCanbus, LoadPrintsPassingTable) {
  const ToolRun r = run("load config/vehicles/romeo.toml");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("bus arm_a:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bus base:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PASS: every bus within its load limit"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("OVERLOADED"), std::string::npos) << r.out;
}

TEST(TandemCanbus, LoadRefusesOverloadedVehicle) {
  const ToolRun r = run("load tests/apps/vehicle_can_overloaded.toml");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("limit 60%: OVERLOADED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("REFUSED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  j6 "), std::string::npos) << "per-node rows\n" << r.out;
}

TEST(TandemCanbus, LoadOfMissingFileIsAConfigError) {
  const ToolRun r = run("load /nonexistent/vehicle.toml");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/vehicle.toml"), std::string::npos) << r.out;
}

TEST(TandemCanbus, DumpWritesCandumpLogLines) {
  const std::string name = bus_name("dump");
  auto bus = drivers::SimBus::create(name, {});
  auto sender = bus->attach("sender");
  FILE* p = start("dump " + name + " --count 2 --seconds 30");
  ASSERT_NE(p, nullptr);
  // Wait for the dump node to attach before sending (it only sees later frames).
  ASSERT_TRUE(dump_attached(*bus));
  const drivers::CanFrame frames[] = {frame(0x123, 2), frame(0x080, 0)};
  std::size_t sent = 0;
  ASSERT_EQ(sender->send(frames, sent), drivers::CanStatus::kOk);
  const ToolRun r = finish(p);
  EXPECT_EQ(r.status, 0) << r.out;
  std::istringstream lines(r.out);
  std::string l1, l2;
  std::getline(lines, l1);
  std::getline(lines, l2);
  EXPECT_EQ(l1.front(), '(') << r.out;
  EXPECT_NE(l1.find(") " + name + " 123#0102"), std::string::npos) << r.out;
  EXPECT_NE(l2.find(") " + name + " 080#"), std::string::npos) << r.out;
  // can-utils (scripts/setup-deps) reads the log: log2asc turns it into Vector ASC.
  const std::string log = ::testing::TempDir() + name + "_" + std::to_string(::getpid()) + ".log";
  FILE* out = std::fopen(log.c_str(), "w");
  ASSERT_NE(out, nullptr);
  std::fputs(r.out.c_str(), out);
  std::fclose(out);
  FILE* conv = popen(("log2asc -I " + log + " " + name + " 2>&1").c_str(), "r");
  ASSERT_NE(conv, nullptr);
  const ToolRun asc = finish(conv);
  EXPECT_EQ(asc.status, 0) << asc.out;
  EXPECT_NE(asc.out.find("123             Rx   d 2 01 02"), std::string::npos) << asc.out;
  EXPECT_NE(asc.out.find("80              Rx   d 0"), std::string::npos) << asc.out;
  std::remove(log.c_str());
}

TEST(TandemCanbus, DumpWithTheVehicleFileDecodesFramesByNodeAndProtocol) {
  const std::string name = bus_name("dumpv");
  // tybalt with its arm_a on this test's bus.
  std::string text = testing::read_text("config/vehicles/tybalt.toml");
  const std::string from = "interface = \"sim:tybalt_arm_a\"";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "interface = \"sim:" + name + "\"");
  const testing::VehicleDir dir;
  dir.write_robot_type("xr4000_puma560.toml", testing::read_text("config/robot_types/xr4000_puma560.toml"));
  const std::string vehicle = dir.write("tybalt.toml", text);
  auto bus = drivers::SimBus::create(name, {});
  auto sender = bus->attach("sender");
  FILE* p = start("dump " + name + " --vehicle " + vehicle + " --count 3 --seconds 30");
  ASSERT_NE(p, nullptr);
  ASSERT_TRUE(dump_attached(*bus));
  drivers::MitCommand c;
  c.t_Nm = 1.5;
  drivers::MitReply reply;
  reply.drive_id = 2;
  reply.len = 8;
  const drivers::CanFrame frames[] = {drivers::encode_mit_command(1, drivers::MitRanges{}, c),
                                      drivers::encode_mit_reply(0, drivers::MitRanges{}, reply),
                                      frame(0x080, 0)};
  std::size_t sent = 0;
  ASSERT_EQ(sender->send(frames, sent), drivers::CanStatus::kOk);
  const ToolRun r = finish(p);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(" 001#"), std::string::npos) << "the candump part stays\n" << r.out;
  EXPECT_NE(r.out.find("  j1 mit command p="), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  j2 mit reply p="), std::string::npos) << "by its byte 0, on the host id\n" << r.out;
  EXPECT_NE(r.out.find("080#  SYNC"), std::string::npos) << r.out;
  // A bus the vehicle does not have: a usage error naming its buses.
  const ToolRun wrong = run("dump no-such-bus --vehicle " + vehicle + " --count 1");
  EXPECT_EQ(wrong.status, 2) << wrong.out;
  EXPECT_NE(wrong.out.find("has no bus on sim:no-such-bus"), std::string::npos) << wrong.out;
}

TEST(TandemCanbus, InjectDropIsSeenAndCountedInStats) {
  const std::string name = bus_name("inject");
  auto bus = drivers::SimBus::create(name, {});
  auto ctl = bus->attach("controller");
  auto drive = bus->attach("drive");
  ToolRun r = run("inject " + name + " drop --node drive --id 0x181 --count 1");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("injected drop"), std::string::npos) << r.out;
  const drivers::CanFrame f[] = {frame(0x181, 8), frame(0x181, 8)};
  std::size_t sent = 0;
  ASSERT_EQ(drive->send(f, sent), drivers::CanStatus::kOk);
  std::vector<drivers::CanFrame> got;
  for (const std::int64_t end = rt::monotonic_ns() + 2'000'000'000;
       rt::monotonic_ns() < end && got.size() < 2;) {
    drivers::CanFrame buf[4];
    std::size_t n = 0;
    ASSERT_EQ(ctl->receive(buf, n), drivers::CanStatus::kOk);
    got.insert(got.end(), buf, buf + n);
    if (got.empty() && n == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
    if (!got.empty() && rt::monotonic_ns() > end - 1'500'000'000)
      break;  // the 2nd cannot come: 0.5 s is plenty
  }
  EXPECT_EQ(got.size(), 1U) << "one of the two frames dropped";
  r = run("stats " + name + " --interval 0");
  ASSERT_EQ(r.status, 0) << r.out;
  std::istringstream lines(r.out);
  std::string line;
  bool found = false;
  while (std::getline(lines, line)) {
    std::istringstream w(line);
    std::vector<std::string> t;
    for (std::string s; w >> s;) t.push_back(s);
    if (!t.empty() && t[0] == "drive") {
      found = true;
      ASSERT_EQ(t.size(), 11U) << line;
      EXPECT_EQ(t[2], "error-active");
      EXPECT_EQ(t[5], "1") << "tx";
      EXPECT_EQ(t[7], "1") << "dropped";
    }
  }
  EXPECT_TRUE(found) << r.out;
}

TEST(TandemCanbus, InjectBusOffAndRecover) {
  const std::string name = bus_name("busoff");
  auto bus = drivers::SimBus::create(name, {});
  auto ctl = bus->attach("controller");
  ASSERT_EQ(run("inject " + name + " bus-off --node controller").status, 0);
  EXPECT_EQ(ctl->health().state, drivers::BusState::kBusOff);
  ASSERT_EQ(run("inject " + name + " recover --node controller").status, 0);
  EXPECT_EQ(ctl->health().state, drivers::BusState::kErrorActive);
}

TEST(TandemCanbus, InjectUsageErrors) {
  const std::string name = bus_name("usage");
  auto bus = drivers::SimBus::create(name, {});
  ToolRun r = run("inject " + name + " silence");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("silence needs --node"), std::string::npos) << r.out;
  r = run("inject " + name + " drop --id 0xZZ");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("--id: not a CAN id: '0xZZ'"), std::string::npos) << r.out;
  r = run("inject nosuchbus-xyz drop");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("no simulated bus 'nosuchbus-xyz'"), std::string::npos) << r.out;
  r = run("inject " + name + " explode");
  EXPECT_EQ(r.status, 2) << r.out;
}

}  // namespace
}  // namespace tandem
