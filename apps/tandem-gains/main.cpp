// tandem-gains: read, change or secure a vehicle's gains over LCM.
//   tandem-gains keygen --vehicle romeo [--key FILE]
//   tandem-gains get    --vehicle romeo            (or --vehicle-file FILE: name + [lcm] url)
//   tandem-gains set    --vehicle romeo [--key FILE | --unsigned] name=value ...
// get/set wait for the vehicle's ack; exit 0 = accepted, 2 = rejected (the
// reason is printed), 3 = no ack before the timeout, 1 = usage or setup error.
// With a key (set always, get with --key) only an ack signed with the
// vehicle's key counts; others are named and ignored.
#include <lcm/lcm-cpp.hpp>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "gains/auth.hpp"
#include "gains/lcm_codec.hpp"
#include "schema/config_error.hpp"
#include "schema/parse.hpp"
#include "side/channels.hpp"
#include "side/clock.hpp"
#include "tandem/lcmt_gains_ack.hpp"
#include "vehicle/vehicle_config.hpp"

namespace {

using namespace tandem;

constexpr int kExitRejected = 2;
constexpr int kExitTimeout = 3;

void parse_assignment(const std::string& text, gains::GainsRequest& req) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw schema::UsageError("expected name=value, got '" + text + "'");
  }
  const std::vector<double> v =
      schema::parse_doubles(std::string_view(text).substr(eq + 1), text.substr(0, eq), 1);
  req.names.push_back(text.substr(0, eq));
  req.values.push_back(v[0]);
}

/// Waits for the ack to `seq`. With the vehicle's key, only an ack whose
/// MAC verifies counts: anyone on the LCM group can publish "accepted"
/// (issue 16); those are counted and named, never believed.
struct AckWaiter {
  std::int64_t seq = 0;
  std::optional<gains::GainsKey> key;
  std::optional<tandem::lcmt_gains_ack> ack;
  int forged = 0;
  void on(const lcm::ReceiveBuffer*, const std::string&, const tandem::lcmt_gains_ack* a) {
    if (a->seq != seq || ack) return;
    if (key && !gains::verify_ack(*a, *key)) {
      ++forged;
      return;
    }
    ack = *a;
  }
};

void print_gains(const tandem::lcmt_gains_ack& a) {
  for (std::size_t i = 0; i < a.name.size() && i < a.value.size(); ++i) {
    const auto idx = gains::find_gain(a.name[i]);
    std::printf("  %-22s = %-12.6g %s\n", a.name[i].c_str(), a.value[i],
                idx ? std::string(gains::kGainFields[*idx].unit).c_str() : "");
  }
}

int exchange(const std::string& url, const std::string& vehicle, const gains::GainsRequest& req,
             int timeout_ms, bool is_get, const std::optional<gains::GainsKey>& key) {
  lcm::LCM lc(url);
  if (!lc.good()) {
    std::fprintf(stderr, "tandem-gains: cannot open LCM at %s (no multicast route? see docs/lcm.md)\n",
                 url.c_str());
    return 1;
  }
  AckWaiter w;
  w.seq = req.seq;
  w.key = key;
  lc.subscribe(side::channel(vehicle, "GAINS_ACK"), &AckWaiter::on, &w);
  const tandem::lcmt_gains msg = gains::to_lcm(req);
  if (lc.publish(side::channel(vehicle, "GAINS"), &msg) != 0) {
    std::fprintf(stderr, "tandem-gains: publish failed\n");
    return 1;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!w.ack && std::chrono::steady_clock::now() < deadline) {
    lc.handleTimeout(20);
  }
  if (w.forged > 0)
    std::fprintf(
        stderr,
        "tandem-gains: ignored %d ack(s) to seq %lld that failed authentication (not signed with %s's "
        "key: forged, or another key)\n",
        w.forged, static_cast<long long>(req.seq), vehicle.c_str());
  if (!w.ack) {
    std::fprintf(stderr, "tandem-gains: no %sack from %s within %d ms (is tandem-side running?)\n",
                 key ? "authentic " : "", vehicle.c_str(), timeout_ms);
    return kExitTimeout;
  }
  const tandem::lcmt_gains_ack& a = *w.ack;
  if (!key)
    std::fprintf(stderr, "tandem-gains: the ack was not verified (no key for %s: --key FILE)\n",
                 vehicle.c_str());
  if (!a.warning.empty()) {
    std::fprintf(stderr, "!!! %s !!!\n", a.warning.c_str());
  }
  if (!a.accepted) {
    std::printf("rejected: %s%s%s: %s\n", a.reason.c_str(), a.field.empty() ? "" : " ", a.field.c_str(),
                a.detail.c_str());
    return kExitRejected;
  }
  if (is_get) {
    std::printf("%s gains (version %lld, cycle %lld):\n", a.vehicle.c_str(),
                static_cast<long long>(a.gains_version), static_cast<long long>(a.cycle_received));
  } else {
    std::printf("accepted: seq %lld applied at cycle %lld (received at cycle %lld), gains version %lld\n",
                static_cast<long long>(a.seq), static_cast<long long>(a.cycle_applied),
                static_cast<long long>(a.cycle_received), static_cast<long long>(a.gains_version));
  }
  print_gains(a);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tandem-gains: read, change or secure a vehicle's gains over LCM"};
  app.require_subcommand(1);
  std::string vehicle;
  std::string vehicle_file;
  std::string url;
  std::string key_file;
  int timeout_ms = 2000;
  bool unsigned_req = false;
  std::vector<std::string> assignments;

  auto* keygen =
      app.add_subcommand("keygen", "create a vehicle's gains key file (mode 0600; never overwrites)");
  auto* get = app.add_subcommand("get", "print the running gains");
  auto* set = app.add_subcommand("set", "change gains: name=value ...");
  for (CLI::App* sub : {keygen, get, set}) {
    auto* v = sub->add_option("--vehicle,-v", vehicle, "vehicle name");
    auto* f = sub->add_option("--vehicle-file,-c", vehicle_file, "vehicle file: its name and [lcm] url");
    v->excludes(f);
    f->excludes(v);
    sub->add_option("--key,-k", key_file, "key file (default ~/.config/tandem/keys/<vehicle>.key)");
  }
  for (CLI::App* sub : {get, set}) {
    sub->add_option("--lcm-url", url,
                    "LCM URL (default: the vehicle file's, else " + std::string(side::kDefaultLcmUrl) + ")");
    sub->add_option("--timeout-ms", timeout_ms, "how long to wait for the ack")->capture_default_str();
  }
  set->add_flag("--unsigned", unsigned_req, "send without a MAC (accepted only by a lab-bench vehicle)");
  set->add_option("assignments", assignments, "name=value ...")->required();
  CLI11_PARSE(app, argc, argv);
  if (vehicle.empty() && vehicle_file.empty()) {
    std::fprintf(stderr, "tandem-gains: give --vehicle NAME or --vehicle-file FILE\n");
    return 1;
  }

  try {
    if (!vehicle_file.empty()) {
      const vehicle::VehicleConfig vc = vehicle::load_vehicle(vehicle_file);
      vehicle = vc.name;
      if (url.empty()) {
        url = vc.lcm.url;
      }
    }
    if (url.empty()) {
      url = std::string(side::kDefaultLcmUrl);
    }
    const std::filesystem::path key_path =
        std::filesystem::path(key_file.empty() ? side::default_gains_key_path(vehicle) : key_file);
    if (keygen->parsed()) {
      std::filesystem::create_directories(key_path.parent_path().empty() ? "." : key_path.parent_path());
      gains::write_gains_key(key_path, gains::generate_gains_key());
      std::printf("wrote %s (mode 0600); give tandem-side the same file: --gains-key %s\n", key_path.c_str(),
                  key_path.c_str());
      return 0;
    }
    gains::GainsRequest req;
    req.vehicle = vehicle;
    req.stamp_us = side::realtime_us();
    // The wall clock in µs is monotonic enough across invocations and needs no
    // client-side state; tandem-side refuses anything not above the last seq.
    req.seq = req.stamp_us;
    // The key verifies the ack (and signs a set). A get reads one only when
    // given --key: without, it still works, its answer marked unverified.
    std::optional<gains::GainsKey> key;
    if (!unsigned_req && (set->parsed() || !key_file.empty())) key = gains::read_gains_key(key_path);
    if (get->parsed()) {
      req.op = static_cast<std::int8_t>(gains::GainsOp::kGet);
      return exchange(url, vehicle, req, timeout_ms, true, key);
    }
    req.op = static_cast<std::int8_t>(gains::GainsOp::kSet);
    for (const std::string& a : assignments) {
      parse_assignment(a, req);
    }
    if (key) gains::sign_request(req, *key);
    return exchange(url, vehicle, req, timeout_ms, false, key);
  } catch (const schema::UsageError& e) {
    std::fprintf(stderr, "tandem-gains: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tandem-gains: %s\n", e.what());
    return 1;
  }
}
