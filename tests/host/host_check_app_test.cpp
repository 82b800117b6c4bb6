// apps/tandem-host-check: the command line, the exit codes (0 nothing fails,
// 1 something fails, 2 bad arguments), --json, --latency-from and --fix, run
// on the captured trees; never on the live host, never with cyclictest.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
const fs::path kData = TANDEM_HOST_DATA;

struct Result {
  int code = -1;
  std::string out;  ///< stdout and stderr
};

Result run(const std::string& args) {
  Result r;
  const std::string cmd = std::string(TANDEM_HOST_CHECK) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string tree(const std::string& name) {
  return "--root " + (kData / name).string();
}
bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(HostCheckApp, RealTimeHostPasses) {
  const Result r = run(tree("rt-host") + " --core 2 --can can0");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "summary: 0 fail, 0 warn, 12 ok")) << r.out;
  EXPECT_TRUE(has(r.out, "[skip] latency")) << r.out;  // a captured tree has nothing to measure
  EXPECT_FALSE(has(r.out, "kernel command line to add"));
}

TEST(HostCheckApp, StockVmFailsOnTheKernel) {
  const Result r = run(tree("stock-vm") + " --core 1 --can can0");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(has(r.out, "[fail] kernel")) << r.out;
  EXPECT_TRUE(has(r.out, "kernel command line to add: isolcpus=1 nohz_full=1 rcu_nocbs=1")) << r.out;
}

TEST(HostCheckApp, WarningsDoNotFail) {
  const Result r = run(tree("mixed") + " --core 3 --can can0 can1 can2");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "[warn] swap")) << r.out;
}

TEST(HostCheckApp, TakesCoreAndBusesFromTheVehicleFile) {
  // Run from the project root (ctest's working directory): romeo's buses are simulated.
  const Result r = run(tree("stock-vm") + " --vehicle config/vehicles/romeo.toml");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(has(r.out, "control core 1, period 1000 us, priority 80, CAN sim:romeo_arm_a")) << r.out;
  EXPECT_TRUE(has(r.out, "[ok  ] can_irq.sim:romeo_base  simulated bus (tandem-sim)")) << r.out;
}

TEST(HostCheckApp, JsonReport) {
  const fs::path out =
      fs::temp_directory_path() / ("tandem-host-check-" + std::to_string(getpid()) + ".json");
  const Result r = run(tree("stock-vm") + " --core 1 --json " + out.string());
  EXPECT_EQ(r.code, 1) << r.out;
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  fs::remove(out);
  EXPECT_EQ(j.at("core"), 1);
  EXPECT_EQ(j.at("fail"), 1);
  EXPECT_EQ(j.at("kernel_cmdline_to_add"), "isolcpus=1 nohz_full=1 rcu_nocbs=1");
  ASSERT_TRUE(j.at("items").is_array());
  EXPECT_EQ(j.at("items").at(0).at("id"), "kernel");
  EXPECT_EQ(j.at("items").at(0).at("verdict"), "fail");
}

TEST(HostCheckApp, JudgesACapturedCyclictestRun) {
  const Result r =
      run(tree("rt-host") + " --core 2 --latency-from " + (kData / "cyclictest/stock-vm-2s.json").string());
  EXPECT_EQ(r.code, 1) << r.out;  // this VM's 2.3 ms wake-up on an otherwise perfect host
  EXPECT_TRUE(has(r.out, "[fail] latency")) << r.out;
  EXPECT_TRUE(has(r.out, "p50 36 us, p99 78 us, max 2327 us")) << r.out;
}

TEST(HostCheckApp, FixWritesIntoTheCapturedTree) {
  const fs::path dir = fs::temp_directory_path() / ("tandem-host-check-fix-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::copy(kData / "mixed", dir, fs::copy_options::recursive);
  const Result r = run("--root " + dir.string() + " --core 3 --can can0 can1 can2 --fix");
  std::ifstream in(dir / "sys/kernel/mm/transparent_hugepage/enabled");
  std::string thp;
  std::getline(in, thp);
  fs::remove_all(dir);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "--fix: wrote performance to /sys/devices/system/cpu/cpu3/cpufreq/scaling_governor"))
      << r.out;
  EXPECT_TRUE(has(r.out, "[ok  ] thp")) << r.out;  // the report is of the fixed tree
  EXPECT_TRUE(has(r.out, "[warn] swap")) << r.out;
  EXPECT_EQ(thp, "madvise");
}

TEST(HostCheckApp, BadArgumentsExitTwo) {
  EXPECT_EQ(run(tree("rt-host")).code, 2);  // neither --vehicle nor --core
  const Result not_online = run(tree("rt-host") + " --core 9");
  EXPECT_EQ(not_online.code, 2);
  EXPECT_TRUE(has(not_online.out, "control core 9 is not an online CPU of this host (0-7)"))
      << not_online.out;
  const Result no_root = run("--root /no/such/tree --core 1");
  EXPECT_EQ(no_root.code, 2);
  EXPECT_TRUE(has(no_root.out, "--root /no/such/tree: not a directory")) << no_root.out;
  EXPECT_EQ(run(tree("rt-host") + " --core 2 --seconds 0").code, 2);
  EXPECT_EQ(run("--vehicle config/vehicles/romeo.toml --core 2").code, 2);
  EXPECT_EQ(run("--vehicle /no/such.toml").code, 2);
  const fs::path bad =
      fs::temp_directory_path() / ("tandem-host-check-bad-" + std::to_string(getpid()) + ".toml");
  std::ofstream(bad) << "name = \"Bad Name\"\n[rt]\ncore = -3\n";
  const Result bad_vehicle = run(tree("rt-host") + " --vehicle " + bad.string());
  fs::remove(bad);
  EXPECT_EQ(bad_vehicle.code, 2);
  EXPECT_TRUE(has(bad_vehicle.out, "--vehicle: ")) << bad_vehicle.out;
  const Result bad_latency =
      run(tree("rt-host") + " --core 2 --latency-from " + (kData / "rt-host/proc/version").string());
  EXPECT_EQ(bad_latency.code, 2);
  EXPECT_TRUE(has(bad_latency.out, "cyclictest output: not JSON")) << bad_latency.out;
}

}  // namespace
