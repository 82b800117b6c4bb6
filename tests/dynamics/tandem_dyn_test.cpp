// tandem-dyn end to end: the JSON has every field of issue 3 with numbers that
// round-trip exactly, text fields escaped, and every bad input gives one
// line on stderr and exit status 2.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "dynamics/op_space.hpp"
#include "dynamics/sigma.hpp"
#include "dynamics/urdf/urdf_model.hpp"
#include "tests/dynamics/support.hpp"

namespace tandem::dynamics {
namespace {

struct Result {
  int status = -1;
  std::string out, err;
};

Result run(const std::string& args) {
  // Per process: ctest runs the cases of this file as parallel processes.
  const std::string err_file = ::testing::TempDir() + "tandem_dyn_err_" + std::to_string(::getpid()) + ".txt";
  const std::string cmd = std::string(TANDEM_DYN_BIN) + " " + args + " 2>" + err_file;
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t got = 0;
  while ((got = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), got);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  if (FILE* e = std::fopen(err_file.c_str(), "r")) {
    while ((got = fread(buf.data(), 1, buf.size(), e)) > 0) r.err.append(buf.data(), got);
    std::fclose(e);
  }
  return r;
}

const std::string kUrdf = testing::robot_path("xr4000_puma560.urdf");
const std::string kQ = "0.3,-0.2,0.4,0.1,0.785,-3.14,0.2,0.785,0.1";
const std::string kQd = "0.1,0.2,-0.1,0.2,-0.3,0.1,0.5,-0.2,0.1";

TEST(TandemDyn, TextFieldsAreEscapedAsJson) {
  // A path with a quote, a backslash and a tab: the writer before
  // nlohmann_json escaped only the first two, so the output did not parse.
  const std::string dir = ::testing::TempDir() + "tandem dyn \"q\" \\ \t" + std::to_string(::getpid());
  ASSERT_EQ(std::system(("mkdir -p '" + dir + "'").c_str()), 0);
  const std::string urdf = dir + "/robot.urdf";
  std::ifstream in(kUrdf);
  std::ofstream(urdf) << in.rdbuf();
  const Result r = run("--urdf '" + urdf + "' --frame tool --q " + kQ + " --qd " + kQd + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["urdf"].get<std::string>(), urdf);
  std::remove(urdf.c_str());
  std::remove(dir.c_str());
}

TEST(TandemDyn, JsonHasEveryFieldWithFullPrecision) {
  const Result r =
      run("--urdf " + kUrdf + " --frame tool --q " + kQ + " --qd " + kQd + " --w 0,0,1,1,0,0 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"A", "b", "g", "tau", "J", "Jdot_qdot", "Lambda", "Lambda_inv", "mu", "p", "Jbar",
                          "N", "sigma_w", "sigma_w_arm", "min_inverse_effective_mass", "convention"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_NE(j["convention"].get<std::string>().find("angular first"), std::string::npos);
  // Same numbers as the library, bit for bit (17 significant digits round-trip).
  ModelOptions opt;
  opt.armature = testing::theory_armature(9);
  const Model model = load_urdf_model(kUrdf, opt);
  Workspace ws(model);
  Eigen::VectorXd q(9), qd(9);
  q << 0.3, -0.2, 0.4, 0.1, 0.785, -3.14, 0.2, 0.785, 0.1;
  qd << 0.1, 0.2, -0.1, 0.2, -0.3, 0.1, 0.5, -0.2, 0.1;
  ASSERT_EQ(operational_space(model, ws, model.frame("tool"), q, qd), Status::kOk);
  ASSERT_EQ(j["A"].size(), 9u);
  for (int r2 = 0; r2 < 9; ++r2)
    for (int c = 0; c < 9; ++c)
      EXPECT_EQ(j["A"][static_cast<std::size_t>(r2)][static_cast<std::size_t>(c)].get<double>(), ws.A(r2, c));
  for (int r2 = 0; r2 < 6; ++r2)
    for (int c = 0; c < 6; ++c)
      EXPECT_EQ(j["Lambda"][static_cast<std::size_t>(r2)][static_cast<std::size_t>(c)].get<double>(),
                ws.task.Lambda(r2, c));
  EXPECT_EQ(j["min_inverse_effective_mass"].get<double>(), ws.task.m_min);
  null_space_projector(ws.task);
  for (int r2 = 0; r2 < 9; ++r2)
    for (int c = 0; c < 9; ++c)
      EXPECT_EQ(j["N"][static_cast<std::size_t>(r2)][static_cast<std::size_t>(c)].get<double>(),
                ws.task.N(r2, c));
  VecT w(6);
  w << 0, 0, 1, 1, 0, 0;
  EXPECT_EQ(j["sigma_w"].get<double>(), sigma_w(ws.task.M_scaled, w));
  EXPECT_LE(j["sigma_w"].get<double>(), j["sigma_w_arm"].get<double>());
  EXPECT_EQ(j["J"].size(), 6u);
  EXPECT_EQ(j["J"][0].size(), 9u);
  EXPECT_EQ(j["Jbar"].size(), 9u);
}

TEST(TandemDyn, BadInputsGiveOneLineAndExitTwo) {
  const std::string base = "--urdf " + kUrdf + " --frame tool ";
  const std::string bad_urdf =
      ::testing::TempDir() + "tandem_dyn_bad_" + std::to_string(::getpid()) + ".urdf";
  std::ofstream(bad_urdf) << "<robot name=\"x\"><link name=\"a\">";
  const std::pair<std::string, std::string> cases[] = {
      {base + "--q 1,2 --qd " + kQd, "--q: expected 9 values"},
      {base + "--q nan,0,0,0,0,0,0,0,0 --qd " + kQd, "--q: item 1 is not finite"},
      {base + "--q " + kQ + " --qd 0,0,0,0,inf,0,0,0,0", "--qd: item 5 is not finite"},
      {base + "--q " + kQ + " --qd " + kQd + " --w 1,2", "--w: expected 6 values"},
      {"--urdf " + kUrdf + " --frame nope --q " + kQ + " --qd " + kQd, "link 'nope': no such link"},
      {"--urdf " + bad_urdf + " --frame tool --q " + kQ + " --qd " + kQd, "malformed URDF"},
      {"--urdf /nonexistent.urdf --frame tool --q 0 --qd 0", "cannot be read"},
      {base + "--q " + kQ + " --qd " + kQd + " --arm-from nope", "--arm-from: no joint 'nope'"},
      {base + "--q " + kQ, "--qd is required"},
  };
  for (const auto& [args, expect] : cases) {
    const Result r = run(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_TRUE(r.out.empty()) << args;
    EXPECT_NE(r.err.find(expect), std::string::npos) << args << " -> " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
}  // namespace tandem::dynamics
