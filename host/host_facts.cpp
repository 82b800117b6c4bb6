#include "host/host_facts.hpp"

#include <sys/resource.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>

#include "error/error.hpp"

namespace tandem::host {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())) != 0) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())) != 0) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = s.find(sep, start);
    if (end == std::string_view::npos) {
      out.push_back(s.substr(start));
      break;
    }
    out.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

std::vector<std::string_view> words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i])) != 0) ++i;
    const std::size_t start = i;
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i])) == 0) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

template <typename T>
std::optional<T> to_number(std::string_view s) {
  T v{};
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || p != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

std::optional<std::string> read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  // A sysfs file that exists but cannot be read (EIO, EPERM) is as good as absent.
  if (in.bad()) return std::nullopt;
  return std::string(trim(ss.str()));
}

bool is_word_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

// limits.conf values: "unlimited", "infinity", "-1" or a number.
LimitSetting limits_conf_value(std::string_view v, std::string source) {
  LimitSetting s;
  s.source = std::move(source);
  if (v == "unlimited" || v == "infinity" || v == "-1") {
    s.kind = LimitSetting::Kind::kUnlimited;
  } else if (const auto n = to_number<std::uint64_t>(v)) {
    s.kind = LimitSetting::Kind::kValue;
    s.value = *n;
  } else {
    s.kind = LimitSetting::Kind::kUnset;
  }
  return s;
}

// systemd's LimitMEMLOCK= takes bytes with K/M/G/T suffixes (base 1024) or "infinity".
LimitSetting unit_value(std::string_view v, std::string source, bool bytes) {
  LimitSetting s;
  s.source = std::move(source);
  const std::size_t colon = v.find(':');
  if (colon != std::string_view::npos) v = v.substr(0, colon);  // soft part of "soft:hard"
  v = trim(v);
  if (v == "infinity") {
    s.kind = LimitSetting::Kind::kUnlimited;
    return s;
  }
  std::uint64_t scale = 1;
  if (bytes && !v.empty()) {
    const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(v.back())));
    const std::string_view units = "KMGTPE";
    const std::size_t at = units.find(u);
    if (at != std::string_view::npos) {
      scale = std::uint64_t{1} << (10 * (at + 1));
      v.remove_suffix(1);
    }
  }
  if (const auto n = to_number<std::uint64_t>(v)) {
    s.kind = LimitSetting::Kind::kValue;
    s.value = *n * scale;
  }
  return s;
}

LimitSetting rlimit_setting(int resource) {
  LimitSetting s;
  s.source = "getrlimit";
  rlimit r{};
  if (getrlimit(resource, &r) != 0) return s;
  if (r.rlim_cur == RLIM_INFINITY) {
    s.kind = LimitSetting::Kind::kUnlimited;
  } else {
    s.kind = LimitSetting::Kind::kValue;
    s.value = static_cast<std::uint64_t>(r.rlim_cur);
  }
  return s;
}

}  // namespace

std::optional<CpuSet> parse_cpu_list(std::string_view text, int n_cpus) {
  CpuSet out;
  text = trim(text);
  if (text.empty() || text == "(null)") return out;
  for (std::string_view tok : split(text, ',')) {
    tok = trim(tok);
    if (tok.empty()) continue;
    if (tok == "nohz" || tok == "domain" || tok == "managed_irq") continue;
    if (tok == "all") {
      for (int c = 0; c < n_cpus; ++c) out.push_back(c);
      continue;
    }
    const std::size_t dash = tok.find('-');
    if (dash == std::string_view::npos) {
      const auto c = to_number<int>(tok);
      if (!c || *c < 0) return std::nullopt;
      out.push_back(*c);
      continue;
    }
    const auto lo = to_number<int>(tok.substr(0, dash));
    const auto hi = to_number<int>(tok.substr(dash + 1));
    if (!lo || !hi || *lo < 0 || *hi < *lo || *hi - *lo > 65535) return std::nullopt;
    for (int c = *lo; c <= *hi; ++c) out.push_back(c);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string format_cpu_list(const CpuSet& cpus) {
  std::string out;
  for (std::size_t i = 0; i < cpus.size();) {
    std::size_t j = i;
    while (j + 1 < cpus.size() && cpus[j + 1] == cpus[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(cpus[i]);
    if (j > i) out += '-' + std::to_string(cpus[j]);
    i = j + 1;
  }
  return out;
}

bool contains(const CpuSet& cpus, int cpu) noexcept {
  return std::binary_search(cpus.begin(), cpus.end(), cpu);
}

CpuSet set_union(const CpuSet& a, const CpuSet& b) {
  CpuSet out;
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

CpuSet set_difference(const CpuSet& a, const CpuSet& b) {
  CpuSet out;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

std::optional<std::string> cmdline_param(std::string_view cmdline, std::string_view key) {
  std::optional<std::string> found;
  for (std::string_view w : words(cmdline)) {
    if (w == "--") break;
    if (w.size() > key.size() && w.substr(0, key.size()) == key && w[key.size()] == '=') {
      found = std::string(w.substr(key.size() + 1));
    } else if (w == key) {
      found = std::string();
    }
  }
  return found;
}

std::vector<IrqLine> irqs_naming(std::string_view proc_interrupts, std::string_view iface) {
  std::vector<IrqLine> out;
  if (iface.empty()) return out;
  for (std::string_view line : split(proc_interrupts, '\n')) {
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) continue;
    const auto irq = to_number<int>(trim(line.substr(0, colon)));
    if (!irq) continue;  // NMI, LOC, ERR: not device interrupts
    std::string_view rest = line.substr(colon + 1);
    // Skip the per-CPU counters; what follows names the chip and the actions.
    std::size_t i = 0;
    while (i < rest.size()) {
      while (i < rest.size() && rest[i] == ' ') ++i;
      std::size_t j = i;
      while (j < rest.size() && std::isdigit(static_cast<unsigned char>(rest[j])) != 0) ++j;
      if (j == i || (j < rest.size() && rest[j] != ' ')) break;
      i = j;
    }
    const std::string_view names = trim(rest.substr(std::min(i, rest.size())));
    for (std::size_t at = names.find(iface); at != std::string_view::npos; at = names.find(iface, at + 1)) {
      const bool start_ok = at == 0 || !is_word_char(names[at - 1]);
      const std::size_t end = at + iface.size();
      const bool end_ok = end == names.size() || !is_word_char(names[end]);
      if (start_ok && end_ok) {
        out.push_back({*irq, std::string(names)});
        break;
      }
    }
  }
  return out;
}

PamLimits pam_limits_for(const std::vector<LimitsFile>& files, std::string_view user,
                         const std::vector<std::string>& groups) {
  // pam_limits' precedence: user (0) before group (1) before "*" (2).
  PamLimits out, hard;
  int memlock_rank = 99, rtprio_rank = 99, memlock_hard_rank = 99, rtprio_hard_rank = 99;
  for (const LimitsFile& f : files) {
    int line_no = 0;
    for (std::string_view line : split(f.text, '\n')) {
      ++line_no;
      const std::size_t hash = line.find('#');
      if (hash != std::string_view::npos) line = line.substr(0, hash);
      const auto w = words(line);
      if (w.size() != 4) continue;
      const std::string_view domain = w[0], type = w[1], item = w[2], value = w[3];
      int rank = 99;
      if (domain == user) {
        rank = 0;
      } else if (domain.size() > 1 && domain[0] == '@' &&
                 std::find(groups.begin(), groups.end(), domain.substr(1)) != groups.end()) {
        rank = 1;
      } else if (domain == "*") {
        rank = 2;
      }
      if (rank == 99 || (type != "soft" && type != "hard" && type != "-")) continue;
      const std::string source = f.name + ":" + std::to_string(line_no);
      // "-" sets both; each kind keeps its own precedence.
      const auto set = [&](LimitSetting& soft_slot, int& soft_rank, LimitSetting& hard_slot, int& hard_rank) {
        if (type != "hard" && rank <= soft_rank) {
          soft_slot = limits_conf_value(value, source);
          soft_rank = rank;
        }
        if (type != "soft" && rank <= hard_rank) {
          hard_slot = limits_conf_value(value, source);
          hard_rank = rank;
        }
      };
      if (item == "memlock") set(out.memlock_kib, memlock_rank, hard.memlock_kib, memlock_hard_rank);
      if (item == "rtprio") set(out.rtprio, rtprio_rank, hard.rtprio, rtprio_hard_rank);
    }
  }
  // The process gets the soft limit, which pam_limits lowers to the hard one.
  const auto clamp = [](LimitSetting& soft, const LimitSetting& h) {
    if (soft.kind == LimitSetting::Kind::kUnset || h.kind != LimitSetting::Kind::kValue) return;
    if (soft.kind == LimitSetting::Kind::kUnlimited || soft.value > h.value) {
      soft.kind = LimitSetting::Kind::kValue;
      soft.value = h.value;
      soft.source += ", lowered to the hard limit of " + h.source;
    }
  };
  clamp(out.memlock_kib, hard.memlock_kib);
  clamp(out.rtprio, hard.rtprio);
  return out;
}

UnitLimits unit_limits_from(std::string_view unit_text, const std::string& path) {
  UnitLimits out;
  out.path = path;
  int line_no = 0;
  for (std::string_view line : split(unit_text, '\n')) {
    ++line_no;
    line = trim(line);
    const std::string source = path + ":" + std::to_string(line_no);
    if (line.starts_with("LimitMEMLOCK=")) {
      out.memlock_bytes = unit_value(line.substr(13), source, true);
    } else if (line.starts_with("LimitRTPRIO=")) {
      out.rtprio = unit_value(line.substr(12), source, false);
    }
  }
  return out;
}

std::filesystem::path under_root(const std::filesystem::path& root, std::string_view abs_path) {
  while (!abs_path.empty() && abs_path.front() == '/') abs_path.remove_prefix(1);
  return root / std::filesystem::path(abs_path);
}

CpuSet online_cpus(const HostFacts& facts) {
  if (facts.cpus_online) {
    if (auto s = parse_cpu_list(*facts.cpus_online, 0); s && !s->empty()) return *s;
  }
  return {facts.core};
}

CpuSet smt_siblings(const HostFacts& facts) {
  if (!facts.thread_siblings) return {};
  auto s = parse_cpu_list(*facts.thread_siblings, 0);
  if (!s) return {};
  return set_difference(*s, {facts.core});
}

HostFacts read_host_facts(const HostQuery& q) {
  std::error_code ec;
  if (!std::filesystem::is_directory(q.root, ec)) {
    throw Error(ErrorKind::kUsage, "--root " + q.root.string() + ": not a directory");
  }
  if (q.core < 0) throw Error(ErrorKind::kUsage, "control core " + std::to_string(q.core) + ": must be >= 0");
  HostFacts f;
  f.root = q.root;
  f.live = std::filesystem::equivalent(q.root, "/", ec);
  f.core = q.core;
  f.user = q.user;
  const auto rd = [&](std::string_view p) { return read_text(under_root(q.root, p)); };
  f.sys_realtime = rd("/sys/kernel/realtime");
  f.proc_version = rd("/proc/version");
  if (f.live) {
    utsname u{};
    if (uname(&u) == 0) f.uname_version = std::string(u.version);
  }
  f.cmdline = rd("/proc/cmdline");
  f.cpus_online = rd("/sys/devices/system/cpu/online");
  f.isolated = rd("/sys/devices/system/cpu/isolated");
  f.nohz_full = rd("/sys/devices/system/cpu/nohz_full");
  const std::string cpu_dir = "/sys/devices/system/cpu/cpu" + std::to_string(q.core);
  f.thread_siblings = rd(cpu_dir + "/topology/thread_siblings_list");
  CpuSet gov_cpus = set_union({q.core}, smt_siblings(f));
  for (int cpu : gov_cpus) {
    const std::string dir = "/sys/devices/system/cpu/cpu" + std::to_string(cpu) + "/cpufreq";
    f.governors.push_back({cpu, rd(dir + "/scaling_governor"), rd(dir + "/scaling_available_governors")});
  }

  const std::optional<std::string> interrupts = rd("/proc/interrupts");
  for (const std::string& iface : q.can_ifaces) {
    CanFact c;
    c.iface = iface;
    c.simulated = iface.starts_with("sim:");
    if (!c.simulated) {
      c.present = std::filesystem::exists(under_root(q.root, "/sys/class/net/" + iface), ec);
      std::vector<std::pair<int, std::string>> found;
      if (interrupts) {
        for (const IrqLine& l : irqs_naming(*interrupts, iface)) {
          found.emplace_back(l.irq, "/proc/interrupts: " + l.names);
        }
      }
      // Drivers that name their IRQ after the device (SPI, PCI) and not the
      // interface: the device's own IRQ numbers from sysfs.
      if (found.empty()) {
        const auto dev = under_root(q.root, "/sys/class/net/" + iface + "/device");
        if (const auto legacy = read_text(dev / "irq")) {
          if (const auto n = to_number<int>(*legacy); n && *n > 0) found.emplace_back(*n, "sysfs device/irq");
        }
        std::vector<int> msi;
        for (const auto& e : std::filesystem::directory_iterator(dev / "msi_irqs", ec)) {
          if (const auto n = to_number<int>(e.path().filename().string())) msi.push_back(*n);
        }
        std::sort(msi.begin(), msi.end());  // directory order is no order
        for (int n : msi) found.emplace_back(n, "sysfs device/msi_irqs");
      }
      for (const auto& [irq, source] : found) {
        const std::string dir = "/proc/irq/" + std::to_string(irq);
        c.irqs.push_back({irq, source, rd(dir + "/smp_affinity_list"), rd(dir + "/effective_affinity_list")});
      }
    }
    f.can.push_back(std::move(c));
  }

  f.thp_enabled = rd("/sys/kernel/mm/transparent_hugepage/enabled");
  f.swaps = rd("/proc/swaps");
  f.rt_runtime_us = rd("/proc/sys/kernel/sched_rt_runtime_us");
  f.rt_period_us = rd("/proc/sys/kernel/sched_rt_period_us");

  // The user, its groups, and what pam_limits would give it.
  std::vector<std::string> groups;
  std::optional<std::uint32_t> uid;
  std::string primary_gid;
  if (const auto passwd = rd("/etc/passwd")) {
    for (std::string_view line : split(*passwd, '\n')) {
      const auto fields = split(line, ':');
      if (fields.size() >= 4 && fields[0] == q.user) {
        f.user_exists = true;
        uid = to_number<std::uint32_t>(fields[2]);
        primary_gid = std::string(fields[3]);
      }
    }
  }
  if (const auto group = rd("/etc/group"); group && f.user_exists) {
    for (std::string_view line : split(*group, '\n')) {
      const auto fields = split(line, ':');
      if (fields.size() < 4) continue;
      bool member = fields[2] == primary_gid;
      for (std::string_view m : split(fields[3], ',')) member = member || trim(m) == q.user;
      if (member) groups.emplace_back(fields[0]);
    }
  }
  std::vector<LimitsFile> files;
  if (const auto conf = rd("/etc/security/limits.conf"))
    files.push_back({"/etc/security/limits.conf", *conf});
  std::vector<std::filesystem::path> dropins;
  for (const auto& e :
       std::filesystem::directory_iterator(under_root(q.root, "/etc/security/limits.d"), ec)) {
    if (e.path().extension() == ".conf") dropins.push_back(e.path());
  }
  std::sort(dropins.begin(), dropins.end());
  for (const auto& p : dropins) {
    if (const auto t = read_text(p)) files.push_back({"/etc/security/limits.d/" + p.filename().string(), *t});
  }
  f.pam = pam_limits_for(files, q.user, groups);

  // The unit the package installs; an administrator's copy in /etc wins, as in systemd.
  for (const char* p : {"/etc/systemd/system/tandem-rt@.service", "/lib/systemd/system/tandem-rt@.service",
                        "/usr/lib/systemd/system/tandem-rt@.service"}) {
    if (const auto t = rd(p)) {
      f.unit = unit_limits_from(*t, p);
      break;
    }
  }

  if (f.live && q.measure_process_limits && uid && *uid == getuid()) {
    f.process.measured = true;
    f.process.memlock_bytes = rlimit_setting(RLIMIT_MEMLOCK);
    f.process.rtprio = rlimit_setting(RLIMIT_RTPRIO);
  }
  return f;
}

}  // namespace tandem::host
