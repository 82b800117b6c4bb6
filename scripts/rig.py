"""rig: what scripts/timing-budget and scripts/soak share.

  cyclictest(seconds, core, priority)   one cyclictest thread on the control
                                        core: p50/p99/p99.9/max and the
                                        histogram (1 us bins)
  Scene(...)                            scripts/run-scene for a number of
                                        seconds in the background, with the
                                        pids of its processes
  proc_sample(pid)                      RSS (KiB) and open file descriptors
  vehicle_rt(vehicle_file)              the vehicle's rt.core, rt.priority,
                                        period and bus names
  budgets()                             the per-phase budgets of DESIGN.md

Nothing here decides pass or fail: each script states its own factors.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vehicle_toml  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The design's per-phase budgets at 1 kHz (restated in docs/performance.md
# "Timing budget"), in µs; None = host-dependent (compared with cyclictest
# instead). The dynamics budget is for 9 joints.
BUDGET_US = {"wakeup": None, "receive": 20.0, "dynamics": 5.0, "control": 5.0, "send": 20.0, "ipc": 2.0,
             "cycle": None}


def budgets():
    return dict(BUDGET_US)


def vehicle_rt(vehicle_file):
    v = vehicle_toml.load(vehicle_file)
    rt = v.get("rt", {})
    return {"name": v["name"], "core": int(rt.get("core", 1)), "priority": int(rt.get("priority", 80)),
            "period_us": float(rt.get("period_us", 1000)), "buses": sorted(v.get("buses", {}).keys()),
            "feedback_timeout_ms": rt.get("feedback_timeout_ms", 20)}


def _percentile(hist, total, q):
    """Upper edge (µs) of the 1 µs bin holding the q-quantile."""
    if total <= 0:
        return 0.0
    need = q * total
    seen = 0
    for us in sorted(hist):
        seen += hist[us]
        if seen >= need:
            return float(us + 1)
    return float(max(hist) + 1)


def cyclictest(seconds, core, priority, period_us=1000):
    """cyclictest on `core` at SCHED_FIFO `priority` (memory locked), as the
    control thread runs; without the rights, at SCHED_OTHER, and says so."""
    if shutil.which("cyclictest") is None:
        return {"error": "cyclictest not found (rt-tests; scripts/setup-deps installs it)"}
    core = core if core < (os.cpu_count() or 1) else 0
    res = None
    for fifo in (True, False):
        with tempfile.TemporaryDirectory(prefix="tandem-rig-") as d:
            jpath = os.path.join(d, "c.json")
            cmd = ["cyclictest", "-q", "-t", "1", "-a", str(core), "-i", str(int(period_us)), "-D",
                   f"{int(seconds)}s", "-h", "20000", f"--histfile={os.path.join(d, 'h.txt')}", f"--json={jpath}"]
            if fifo:
                cmd[1:1] = ["-m", "-p", str(priority)]
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=seconds + 60)
            if r.returncode == 0 and os.path.exists(jpath):
                res = json.load(open(jpath))
                sched = f"SCHED_FIFO {priority}, memory locked" if fifo else "SCHED_OTHER (no rights for SCHED_FIFO)"
                break
    if res is None:
        return {"error": "cyclictest failed: " + ((r.stderr or r.stdout).strip().splitlines() or ["?"])[-1]}
    t = res["thread"]["0"]
    hist = {int(k): int(v) for k, v in t.get("histogram", {}).items()}
    total = sum(hist.values())
    return {"sched": sched, "core": core, "seconds": seconds, "wakeups": int(t.get("cycles", total)),
            "p50_us": _percentile(hist, total, 0.50), "p99_us": _percentile(hist, total, 0.99),
            "p999_us": _percentile(hist, total, 0.999), "max_us": float(t["max"]), "histogram_us": hist}


def proc_sample(pid):
    """(RSS KiB, open fds) of a live process, or None."""
    try:
        rss = 0
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    rss = int(line.split()[1])
        fds = len(os.listdir(f"/proc/{pid}/fd"))
        return rss, fds
    except (OSError, ValueError):
        return None


def pids_of(run_name):
    """{"tandem-rt": pid, ...} of the processes started with --name run_name."""
    found = {}
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            argv = open(f"/proc/{d}/cmdline", "rb").read().split(b"\0")
        except OSError:
            continue
        args = [a.decode(errors="replace") for a in argv if a]
        if not args or "--name" not in args:
            continue
        i = args.index("--name")
        if i + 1 < len(args) and args[i + 1] == run_name:
            exe = os.path.basename(args[0])
            if exe.startswith("tandem-"):
                found[exe] = int(d)
    return found


class Scene:
    """scripts/run-scene running a scene for `seconds` in the background
    (tandem-sim on its real-time clock, tandem-rt, tandem-side), under the
    unique vehicle name `run_name` (its own shm, buses sim:<run_name>_<bus>)."""

    def __init__(self, build, vehicle_file, scene, seconds, out, run_name, overrun_limit="100000"):
        self.out = out
        self.run_name = run_name
        os.makedirs(out, exist_ok=True)
        cmd = [os.path.join(ROOT, "scripts/run-scene"), "--scene", scene, "--vehicle", vehicle_file, "--build",
               build, "--out", out, "--name", run_name, "--side", "--sim-clock", "realtime", "--seconds",
               str(seconds), "--overrun-limit", overrun_limit]
        self.log = open(os.path.join(out, "run-scene.log"), "w")
        self.proc = subprocess.Popen(cmd, cwd=ROOT, stdout=self.log, stderr=subprocess.STDOUT,
                                     start_new_session=True)

    def running(self):
        return self.proc.poll() is None

    def pids(self):
        return pids_of(self.run_name)

    def wait_started(self, timeout_s=60):
        """True once tandem-rt and tandem-side run."""
        t_end = time.time() + timeout_s
        while time.time() < t_end and self.running():
            p = self.pids()
            if "tandem-rt" in p and "tandem-side" in p:
                return True
            time.sleep(0.2)
        return False

    def wait(self):
        rc = self.proc.wait()
        self.log.close()
        return rc

    def stop(self):
        """Stops the run early (Ctrl-C, SIGTERM, a failure): SIGINT to
        run-scene's process group, whose own cleanup stops tandem-rt (safe
        stop), tandem-side and tandem-sim; SIGKILL after 20 s."""
        import signal
        if self.proc.poll() is not None:
            return
        try:
            os.killpg(self.proc.pid, signal.SIGINT)
            self.proc.wait(20)
        except subprocess.TimeoutExpired:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait()
        except OSError:
            pass


    def load(self, name):
        p = os.path.join(self.out, name)
        try:
            return json.load(open(p))
        except (OSError, ValueError):
            return {}


def sigterm_is_interrupt():
    """SIGTERM (systemd, a CI timeout) ends a run like Ctrl-C: cleanup runs."""
    import signal

    def raise_interrupt(signum, frame):
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, raise_interrupt)


def hogs(other_core, run_name, key, vehicle_file, build, bus_names):
    """The --stress load of scripts/timing-budget, started now; returns the
    processes and a list of what each is. A CPU hog and a memory hog on the
    other core, a flood of signed gains requests (valid, so each reaches the
    RT thread's mailbox), and a babbling node on every bus (id 0x7FF, the
    lowest priority: it takes every idle bit of the wire)."""
    procs, what = [], []
    py = sys.executable
    procs.append(subprocess.Popen(["taskset", "-c", str(other_core), py, "-c", "while True: pass"],
                                  start_new_session=True))
    what.append(f"CPU hog (a busy loop) on core {other_core}")
    mem = ("import time\nb = bytearray(256 << 20)\nn = len(b)\nwhile True:\n"
           "    for i in range(0, n, 4096): b[i] = (b[i] + 1) & 255\n")
    procs.append(subprocess.Popen(["taskset", "-c", str(other_core), py, "-c", mem], start_new_session=True))
    what.append(f"memory hog (256 MiB, every page written over and over) on core {other_core}")
    gains = os.path.join(build, "apps/tandem-gains/tandem-gains")
    # The vehicle's own value: every request is accepted (a step of 0) and
    # reaches the mailbox without changing how the robot moves.
    kv = vehicle_toml.load(vehicle_file).get("gains", {}).get("task_kv_lin_1_s", 40.0)
    flood = ("while :; do " + f"'{gains}' set -v '{run_name}' --key '{key}' --timeout-ms 200 "
             f"task_kv_lin_1_s={kv} >/dev/null 2>&1; done")
    procs.append(subprocess.Popen(["taskset", "-c", str(other_core), "bash", "-c", flood], start_new_session=True))
    what.append("a flood of signed gains requests (tandem-gains set in a loop, each one verified and acked)")
    canbus = os.path.join(build, "apps/tandem-canbus/tandem-canbus")
    for b in bus_names:
        # A node of its own (a candump attached to the bus): babbling from a
        # drive's node would starve that node's own TPDOs in its queue.
        dump = subprocess.Popen(["taskset", "-c", str(other_core), canbus, "dump", f"{run_name}_{b}"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        procs.append(dump)
        node = f"dump-{dump.pid}"
        r = None
        for _ in range(50):  # until the dump has attached
            time.sleep(0.05)
            r = subprocess.run([canbus, "inject", f"{run_name}_{b}", "babble", "--node", node, "--id", "0x7FF"],
                               capture_output=True, text=True)
            if r.returncode == 0:
                break
        what.append(f"babbling node on bus {b} (id 0x7FF, back to back, from its own node): "
                    + (r.stdout.strip() or r.stderr.strip()))
    return procs, what


def stop(procs):
    import signal
    for p in procs:
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except OSError:
            pass
        p.wait()
