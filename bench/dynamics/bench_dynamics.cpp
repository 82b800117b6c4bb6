// bench-dynamics: medians of tandem, Orocos KDL and MuJoCo on the same states
// for RNEA, the mass matrix, the Jacobian and the operational-space bundle, on
// the 9-DOF vehicle and the 6-DOF arm; ratios measured in the same run.
// Usage: bench-dynamics [--quick] [--out FILE.json] [--markdown FILE.md] [benchmark flags]
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dynamics/crba.hpp"
#include "dynamics/jacobian.hpp"
#include "dynamics/lambda_inv_recursive.hpp"
#include "dynamics/model.hpp"
#include "dynamics/op_space.hpp"
#include "dynamics/rnea.hpp"
#include "dynamics/urdf/urdf_model.hpp"
#include "tests/dynamics/oracle/oracle.hpp"
#include "tests/dynamics/support.hpp"

namespace {

namespace dyn = tandem::dynamics;
constexpr int kStates = 64;
constexpr double kPumaArmature[6] = {0.7840, 2.3248, 0.5769, 0.1908, 0.1707, 0.1941};

/// One robot with its three implementations and a fixed set of random states
/// (plain arrays, so nothing Eigen crosses into the baseline-x86-64 oracle code).
struct Setup {
  std::string name;
  dyn::Model model;
  std::unique_ptr<dyn::Workspace> ws;
  dyn::OpFrame frame;
  std::unique_ptr<tandem::oracle::KdlOracle> kdl;
  std::unique_ptr<tandem::oracle::MujocoOracle> mj;
  std::vector<std::vector<double>> q, qd, qdd;
  std::vector<double> out;
  int n = 0;
};

std::map<std::string, std::unique_ptr<Setup>>& setups() {
  static std::map<std::string, std::unique_ptr<Setup>> s;
  return s;
}

/// kStates random states (q = 1.5 u, q̇ = u, q̈ = 5 u, u uniform in [-1, 1])
/// from `seed`; then `s` joins the setups.
void add_setup(std::unique_ptr<Setup> s, unsigned seed) {
  s->n = s->model.n;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < kStates; ++k) {
    std::vector<double> q(static_cast<std::size_t>(s->n)), qd(q.size()), qdd(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) {
      q[i] = 1.5 * u(rng);
      qd[i] = u(rng);
      qdd[i] = 5 * u(rng);
    }
    s->q.push_back(q);
    s->qd.push_back(qd);
    s->qdd.push_back(qdd);
  }
  s->out.resize(static_cast<std::size_t>(s->n * s->n + 64));
  const std::string key = s->name;
  setups()[key] = std::move(s);
}

void make_setup(const std::string& key, const std::string& file, const std::string& tip) {
  auto s = std::make_unique<Setup>();
  const std::string path = std::string(TANDEM_SOURCE_DIR) + "/config/robots/" + file;
  s->name = key;
  // Armature 0: KDL has none, so all three compute the same quantities.
  s->model = dyn::load_urdf_model(path);
  s->ws = std::make_unique<dyn::Workspace>(s->model);
  s->frame = s->model.frame(tip);
  s->kdl = std::make_unique<tandem::oracle::KdlOracle>(path, tip);
  s->mj = std::make_unique<tandem::oracle::MujocoOracle>(path, tip, s->model.joint_names);
  add_setup(std::move(s), 5);
}

/// The cost-against-joint-count chains: tests/dynamics/support.hpp's
/// generic chain (tilted axes, the code path a user's robot of that size
/// takes), seeded by n so that every run builds the same chains.
void make_chain_setup(int n) {
  auto s = std::make_unique<Setup>();
  s->name = "chain" + std::to_string(n);
  s->model = tandem::dynamics::testing::generic_chain(n, static_cast<unsigned>(1000 + n));
  s->ws = std::make_unique<dyn::Workspace>(s->model);
  s->frame = tandem::dynamics::testing::chain_tip(s->model, n);
  add_setup(std::move(s), static_cast<unsigned>(1000 + n));
}

Eigen::Map<const Eigen::VectorXd> vec(const std::vector<double>& v) {
  return {v.data(), static_cast<Eigen::Index>(v.size())};
}

template <typename F>
void loop(benchmark::State& state, Setup& /*s*/, F&& f) {
  int k = 0;
  for (auto _ : state) {
    f(static_cast<std::size_t>(k));
    benchmark::ClobberMemory();
    k = (k + 1) % kStates;
  }
}

#define TANDEM_CHECK(expr) \
  if ((expr) != dyn::Status::kOk) state.SkipWithError(#expr)

void tandem_rnea(benchmark::State& state, Setup* s) {
  loop(state, *s, [&](std::size_t k) {
    TANDEM_CHECK(dyn::rnea(s->model, *s->ws, vec(s->q[k]), vec(s->qd[k]), vec(s->qdd[k])));
  });
}
void tandem_crba(benchmark::State& state, Setup* s) {
  loop(state, *s, [&](std::size_t k) { TANDEM_CHECK(dyn::crba(s->model, *s->ws, vec(s->q[k]))); });
}
void tandem_jacobian(benchmark::State& state, Setup* s) {
  loop(state, *s,
       [&](std::size_t k) { TANDEM_CHECK(dyn::frame_jacobian(s->model, *s->ws, s->frame, vec(s->q[k]))); });
}
void tandem_bundle(benchmark::State& state, Setup* s) {
  loop(state, *s, [&](std::size_t k) {
    TANDEM_CHECK(dyn::operational_space(s->model, *s->ws, s->frame, vec(s->q[k]), vec(s->qd[k])));
  });
}
void tandem_bundle_with_n(benchmark::State& state, Setup* s) {
  // The bundle plus the explicit projector N = I − J̄J, which the 1 kHz cycle
  // does not form (it applies Nᵀ Γ₀ = Γ₀ − Jᵀ(J̄ᵀ Γ₀)): reported for comparison.
  loop(state, *s, [&](std::size_t k) {
    TANDEM_CHECK(dyn::operational_space(s->model, *s->ws, s->frame, vec(s->q[k]), vec(s->qd[k])));
    dyn::null_space_projector(s->ws->task);
  });
}
void tandem_lambda_inv_cholesky(benchmark::State& state, Setup* s) {
  // The 3.3 route to Λ⁻¹ alone: kinematics, CRBA, J, Cholesky, Y = L⁻¹Jᵀ, YᵀY.
  loop(state, *s, [&](std::size_t k) {
    dyn::Workspace& ws = *s->ws;
    TANDEM_CHECK(dyn::crba(s->model, ws, vec(s->q[k])));
    TANDEM_CHECK(dyn::frame_jacobian(s->model, ws, s->frame, vec(s->q[k])));
    ws.llt.compute(ws.A);
    ws.task.Y = ws.J.transpose();
    ws.llt.matrixL().solveInPlace(ws.task.Y);
    ws.task.Lambda_inv.noalias() = ws.task.Y.transpose() * ws.task.Y;
  });
}
void tandem_lambda_inv_recursive(benchmark::State& state, Setup* s) {
  loop(state, *s, [&](std::size_t k) {
    TANDEM_CHECK(dyn::lambda_inv_recursive(s->model, *s->ws, s->frame, vec(s->q[k])));
  });
}
void kdl_rnea(benchmark::State& state, Setup* s) {
  loop(state, *s, [&](std::size_t k) {
    s->kdl->inverse_dynamics(s->q[k].data(), s->qd[k].data(), s->qdd[k].data(), s->out.data());
  });
}
void kdl_crba(benchmark::State& state, Setup* s) {
  loop(state, *s, [&](std::size_t k) { s->kdl->mass_matrix(s->q[k].data(), s->out.data()); });
}
void kdl_jacobian(benchmark::State& state, Setup* s) {
  loop(state, *s, [&](std::size_t k) { s->kdl->jacobian(s->q[k].data(), s->out.data()); });
}
void kdl_bundle(benchmark::State& state, Setup* s) {
  const double cap = 10 * s->model.total_mass_kg;
  loop(state, *s, [&](std::size_t k) {
    s->kdl->op_space_bundle(s->q[k].data(), s->qd[k].data(), 0.5, cap, s->out.data(), s->out.data() + 36,
                            s->out.data() + 42);
  });
}
void mujoco_rnea(benchmark::State& state, Setup* s) {
  loop(state, *s, [&](std::size_t k) {
    s->mj->inverse_dynamics(s->q[k].data(), s->qd[k].data(), s->qdd[k].data(), s->out.data());
  });
}
void mujoco_crba(benchmark::State& state, Setup* s) {
  loop(state, *s, [&](std::size_t k) { s->mj->mass_matrix_crb(s->q[k].data(), s->out.data()); });
}

/// Collects the median CPU time of every benchmark (aggregate "median").
class Collector : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.aggregate_name == "median")
        medians[r.run_name.function_name] = r.GetAdjustedCPUTime();  // CPU time: the shared machine preempts
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> medians;  ///< ns
};

struct Row {
  std::string quantity, reference, robot;
  double target;  ///< required reference/tandem ratio (0: none)
};

/// v with `digits` decimals.
std::string fmt(int digits, double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string out_json = "build/bench/dynamics.json", out_md;
  std::vector<char*> rest = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
      out_json = argv[++i];
    } else if (std::strcmp(argv[i], "--markdown") == 0 && i + 1 < argc) {
      out_md = argv[++i];
    } else {
      rest.push_back(argv[i]);
    }
  }
  make_setup("vehicle9", "xr4000_puma560.urdf", "tool");
  make_setup("arm6", "puma560.urdf", "flange");
  // Repetitions randomly interleaved across all benchmarks (Google
  // Benchmark's random interleaving), so a tandem median and the KDL or
  // MuJoCo median it is divided by sample the same host phases. Run in
  // registration order they were seconds apart, and a slow phase of this
  // shared VM on one side moved a ratio by 20 % (docs/performance.md).
  // A later --benchmark_enable_random_interleaving=false still wins.
  const int reps = quick ? 3 : 15;
  const double min_time = quick ? 0.02 : 0.05;
  static char interleave[] = "--benchmark_enable_random_interleaving=true";
  rest.insert(rest.begin() + 1, interleave);
  struct Reg {
    const char* name;
    void (*fn)(benchmark::State&, Setup*);
  };
  const Reg regs[] = {{"tandem_rnea", tandem_rnea},
                      {"tandem_crba", tandem_crba},
                      {"tandem_jacobian", tandem_jacobian},
                      {"tandem_bundle", tandem_bundle},
                      {"tandem_bundle_with_n", tandem_bundle_with_n},
                      {"tandem_lambda_inv_cholesky", tandem_lambda_inv_cholesky},
                      {"tandem_lambda_inv_recursive", tandem_lambda_inv_recursive},
                      {"kdl_rnea", kdl_rnea},
                      {"kdl_crba", kdl_crba},
                      {"kdl_jacobian", kdl_jacobian},
                      {"kdl_bundle", kdl_bundle},
                      {"mujoco_rnea", mujoco_rnea},
                      {"mujoco_crba", mujoco_crba}};
  constexpr int kCurveFirst = 6, kCurveLast = dyn::kMaxDof;
  for (int n = kCurveFirst; n <= kCurveLast; ++n) make_chain_setup(n);
  const Reg curve_regs[] = {
      {"tandem_rnea", tandem_rnea}, {"tandem_crba", tandem_crba}, {"tandem_bundle", tandem_bundle}};
  for (const auto& [key, setup] : setups()) {
    const bool chain = key.rfind("chain", 0) == 0;
    for (const Reg& r : regs) {
      if (chain && std::none_of(std::begin(curve_regs), std::end(curve_regs),
                                [&](const Reg& c) { return std::strcmp(c.name, r.name) == 0; }))
        continue;
      benchmark::RegisterBenchmark((std::string(r.name) + "/" + key).c_str(), r.fn, setup.get())
          ->Repetitions(reps)
          ->ReportAggregatesOnly(true)
          ->MinTime(min_time)
          ->Unit(benchmark::kNanosecond);
    }
  }
  int bargc = static_cast<int>(rest.size());
  benchmark::Initialize(&bargc, rest.data());
  Collector collector;
  benchmark::RunSpecifiedBenchmarks(&collector);

  auto med = [&](const std::string& impl, const std::string& q, const std::string& robot) {
    const auto it = collector.medians.find(impl + "_" + q + "/" + robot);
    return it == collector.medians.end() ? 0.0 : it->second;
  };
  const std::vector<Row> rows = {
      {"rnea", "kdl", "vehicle9", 4},    {"rnea", "mujoco", "vehicle9", 4},  {"crba", "kdl", "vehicle9", 5},
      {"crba", "mujoco", "vehicle9", 3}, {"jacobian", "kdl", "vehicle9", 6}, {"bundle", "kdl", "vehicle9", 6},
      {"rnea", "kdl", "arm6", 4},        {"rnea", "mujoco", "arm6", 4},      {"crba", "kdl", "arm6", 5},
      {"crba", "mujoco", "arm6", 3},     {"jacobian", "kdl", "arm6", 6},     {"bundle", "kdl", "arm6", 6}};
  std::ostringstream md;
  md << "| quantity | robot | tandem median (ns) | reference | reference median (ns) | ratio | target | met "
        "|\n"
     << "|---|---|---|---|---|---|---|---|\n";
  std::ostringstream js;
  js << "{\n  \"native\": " << (TANDEM_NATIVE_BUILD ? "true" : "false")
     << ",\n  \"quick\": " << (quick ? "true" : "false") << ",\n  \"medians_ns\": {";
  bool first = true;
  for (const auto& [name, ns] : collector.medians) {
    js << (first ? "\n" : ",\n") << "    \"" << name << "\": " << fmt(3, ns);
    first = false;
  }
  js << "\n  },\n  \"ratios\": [";
  bool all_met = true;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    const double t = med("tandem", r.quantity, r.robot), ref = med(r.reference, r.quantity, r.robot);
    const double ratio = t > 0 ? ref / t : 0.0;
    const bool met = ratio >= r.target;
    all_met = all_met && met;
    md << "| " << r.quantity << " | " << r.robot << " | " << fmt(0, t) << " | " << r.reference << " | "
       << fmt(0, ref) << " | " << fmt(2, ratio) << "x | >= " << fmt(0, r.target) << "x | "
       << (met ? "yes" : "no") << " |\n";
    js << (i ? ",\n" : "\n") << "    {\"quantity\": \"" << r.quantity << "\", \"robot\": \"" << r.robot
       << "\", \"reference\": \"" << r.reference << "\", \"tandem_ns\": " << fmt(3, t)
       << ", \"reference_ns\": " << fmt(3, ref) << ", \"ratio\": " << fmt(4, ratio)
       << ", \"target\": " << fmt(1, r.target) << ", \"met\": " << (met ? "true" : "false") << "}";
  }
  const double bundle9 = med("tandem", "bundle", "vehicle9");
  const bool bundle_abs = bundle9 > 0 && bundle9 <= 2500.0;
  md << "| bundle | vehicle9 | " << fmt(0, bundle9) << " | absolute | | | <= 2500 ns | "
     << (bundle_abs ? "yes" : "no") << " |\n";
  const double lc9 = med("tandem", "lambda_inv_cholesky", "vehicle9"),
               lr9 = med("tandem", "lambda_inv_recursive", "vehicle9");
  const double lc6 = med("tandem", "lambda_inv_cholesky", "arm6"),
               lr6 = med("tandem", "lambda_inv_recursive", "arm6");
  md << "\nLambda^-1 routes (tandem): Cholesky (3.3, incl. CRBA and J) " << fmt(0, lc9)
     << " ns vs O(n) recursion (3.4) " << fmt(0, lr9) << " ns on vehicle9; " << fmt(0, lc6) << " vs "
     << fmt(0, lr6) << " ns on arm6.\n";
  const double bn9 = med("tandem", "bundle_with_n", "vehicle9"), bn6 = med("tandem", "bundle_with_n", "arm6");
  const double k9 = med("kdl", "bundle", "vehicle9"), k6 = med("kdl", "bundle", "arm6");
  md << "Bundle plus the explicit N = I - Jbar J (not formed on the 1 kHz path; no target): " << fmt(0, bn9)
     << " ns on vehicle9 (" << fmt(2, bn9 > 0 ? k9 / bn9 : 0.0) << "x KDL's bundle), " << fmt(0, bn6)
     << " ns on arm6 (" << fmt(2, bn6 > 0 ? k6 / bn6 : 0.0) << "x).\n";
  js << "\n  ],\n  \"bundle_vehicle9_ns\": " << fmt(3, bundle9)
     << ",\n  \"bundle_absolute_target_met\": " << (bundle_abs ? "true" : "false")
     << ",\n  \"lambda_inv_ns\": {\"cholesky_vehicle9\": " << fmt(3, lc9)
     << ", \"recursive_vehicle9\": " << fmt(3, lr9) << ", \"cholesky_arm6\": " << fmt(3, lc6)
     << ", \"recursive_arm6\": " << fmt(3, lr6)
     << "},\n  \"all_targets_met\": " << ((all_met && bundle_abs) ? "true" : "false");
  // Cost against joint count: every n within 1.2x of the straight line
  // through the 6- and 9-DOF chains (issue 14).
  md << "\nCost against joint count (generic chains, tilted axes; tandem medians, ns): line = straight line "
        "through n = 6 and 9\n\n"
     << "| n | RNEA | CRBA | bundle | bundle on the line | bundle / line | within 1.2x |\n"
     << "|---|---|---|---|---|---|---|\n";
  const auto chain = [](int n) { return "chain" + std::to_string(n); };
  const double c6 = med("tandem", "bundle", chain(6)), c9 = med("tandem", "bundle", chain(9));
  bool curve_met = c6 > 0 && c9 > 0;
  js << ",\n  \"curve\": [";
  for (int n = kCurveFirst; n <= kCurveLast; ++n) {
    const double bn = med("tandem", "bundle", chain(n));
    const double line = c6 + (c9 - c6) * (n - 6) / 3.0;
    const double ratio = line > 0 ? bn / line : 0.0;
    const bool ok = bn > 0 && ratio <= 1.2;
    curve_met = curve_met && ok;
    md << "| " << n << " | " << fmt(0, med("tandem", "rnea", chain(n))) << " | "
       << fmt(0, med("tandem", "crba", chain(n))) << " | " << fmt(0, bn) << " | " << fmt(0, line) << " | "
       << fmt(2, ratio) << " | " << (ok ? "yes" : "no") << " |\n";
    js << (n > kCurveFirst ? ", " : "") << "{\"n\": " << n << ", \"bundle_ns\": " << fmt(3, bn)
       << ", \"line_ns\": " << fmt(3, line) << ", \"ratio\": " << fmt(4, ratio) << "}";
  }
  js << "],\n  \"curve_target_met\": " << (curve_met ? "true" : "false") << "\n}\n";
  std::printf("\n%s", md.str().c_str());
  std::printf("build: %s\n", TANDEM_NATIVE_BUILD ? "-march=native (tandem code; oracle glue baseline x86-64)"
                                                 : "baseline x86-64");
  std::ofstream(out_json) << js.str();
  if (!out_md.empty()) std::ofstream(out_md) << md.str();
  std::printf("wrote %s\n", out_json.c_str());
  benchmark::Shutdown();
  return 0;
}
