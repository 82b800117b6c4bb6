#!/usr/bin/python3
"""host_noise: was a scene run stopped by the host rather than by tandem?

On a shared host tandem-sim and tandem-rt run on two cores that stall apart
(docs/rt.md): a plant held for longer than the drive-feedback watchdog looks
like silent drives, and tandem-rt rightly stops (exit 7); a tandem-rt held
for RT_HELD_MS or more leaves the plant on a stale command. One judgement,
used by scripts/run-scene (--retry-held, which scripts/demo uses) and by the
scenario tests (tests/integration/scenario_test.py), so the demo and the
tests call the same runs the host's doing.

  judge(out_dir, vehicle_file, rc, text)  the reason as a sentence, or None
  judge_team(out_dir, vehicles_dir, rc)   the same for a scripts/run-team
                                          run on the real-time clock

out_dir is a run-scene output directory (sim.json, rt-timing.json), rc
tandem-rt's exit code, text what tandem-rt and tandem-sim printed.
"""
import json
import os
import re
import subprocess

import vehicle_toml

# A run whose RT thread the host held for this long (20 control periods) is
# the host's doing, whatever its exit code (a held controller misses
# feedback, so its own figures can look fine while the plant's do not): the
# plant, in lock-step with the SYNCs the held controller no longer sends on
# time, or on its own clock, runs on a stale command (issue 13 saw a
# whiteboard run press 1611 N into the board that way). A real-time host
# never holds it (scripts/host-check). Limit: a controller that itself blocks
# for 20 ms now and then, with a fast median, looks the same; the RT guard
# (allocations, locks) and --check-rt (system calls) are what catch that.
RT_HELD_MS = 20.0


def watchdog_ms(vehicle_file):
    """The shortest pause of tandem-sim that can fire one of tandem-rt's drive
    watchdogs (the vehicle file's, never relaxed: docs/rt.md):
    rt.feedback_timeout_ms, or a heartbeat timeout minus its period."""
    v = vehicle_toml.load(vehicle_file)
    least = v["rt"]["feedback_timeout_ms"]
    for n in v.get("nodes", {}).values():
        if n.get("heartbeat_timeout_ms"):
            least = min(least, n["heartbeat_timeout_ms"] - n.get("heartbeat_ms", 0))
    return least


def _load(out_dir, name):
    p = os.path.join(out_dir, name)
    try:
        with open(p) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def run_figures(out_dir):
    """sim.json of the run plus tandem-rt's longest wake-up latency (how long
    the host held its RT thread) and median cycle, in ms."""
    sim = _load(out_dir, "sim.json")
    phases = _load(out_dir, "rt-timing.json").get("phases", {})
    sim["rt_wakeup_max_ms"] = phases.get("wakeup", {}).get("max_us", 0.0) / 1e3
    sim["rt_cycle_p50_ms"] = phases.get("cycle", {}).get("p50_us", 1e9) / 1e3
    return sim


def stopped_by_host(rc, sim, text, vehicle_file):
    """Why the run was the host's doing, or None. Either tandem-rt's RT thread
    was held RT_HELD_MS or more while its median cycle stayed well inside the
    period (a controller slow on its own is not the host); or all of:
    tandem-rt stopped on drive-silent; tandem-sim's longest loop pause was at
    least the watchdog time; tandem-sim was held, not busy, during it (under a
    quarter of it on its CPU: a slow plant loop of its own is not the host);
    and the safe stop reached the plant right after that pause (within the
    watchdog time + 50 ms of simulated time: after the pause the plant works
    off the SYNC rounds queued meanwhile, one step each)."""
    held = sim.get("rt_wakeup_max_ms", 0.0)
    if held >= RT_HELD_MS and sim.get("rt_cycle_p50_ms", 1e9) < 0.5:
        return (f"tandem-rt's RT thread was held {held:.1f} ms by the host (wake-up latency >= {RT_HELD_MS:.0f} "
                f"control periods): the plant ran on a stale command meanwhile")
    gap = sim.get("max_loop_gap_ms") or 0.0
    cpu = sim.get("max_loop_gap_cpu_ms", gap)
    end, stop = sim.get("max_loop_gap_end_s", -1.0), sim.get("safe_stop_seen_s", -1.0)
    wd = watchdog_ms(vehicle_file)
    if (rc == 7 and "drive-silent" in text and gap >= wd and cpu < 0.25 * gap and end >= 0 and stop >= 0
            and -0.01 <= stop - end <= (wd + 50) / 1000):
        node = re.search(r"watchdog: node (\w+) stopped answering", text)
        return (f"tandem-sim's plant loop was held {gap:.1f} ms ({cpu:.1f} ms on its CPU) >= the {wd} ms "
                f"drive watchdog, which then stopped tandem-rt (node {node.group(1) if node else '?'})")
    return None


def judge(out_dir, vehicle_file, rc, text):
    """stopped_by_host() on a run-scene output directory."""
    return stopped_by_host(rc, run_figures(out_dir), text, vehicle_file)


def judge_team(out_dir, vehicles_dir, rc):
    """stopped_by_host() per vehicle of a scripts/run-team output directory
    (team.json: the world's loop gaps and safe stop; <vehicle>-timing.json
    and <vehicle>.log: its tandem-rt): the reasons joined, or None."""
    truth = _load(out_dir, "team.json")
    try:
        with open(os.path.join(out_dir, "tandem-sim.log")) as f:
            sim_log = f.read()
    except OSError:
        sim_log = ""
    reasons = []
    for v in truth.get("members", {}):
        figs = dict(truth)
        phases = _load(out_dir, f"{v}-timing.json").get("phases", {})
        figs["rt_wakeup_max_ms"] = phases.get("wakeup", {}).get("max_us", 0.0) / 1e3
        figs["rt_cycle_p50_ms"] = phases.get("cycle", {}).get("p50_us", 1e9) / 1e3
        try:
            with open(os.path.join(out_dir, f"{v}.log")) as f:
                log = f.read()
        except OSError:
            log = ""
        own_rc = truth.get("rt_exit_codes", {}).get(v, rc)  # this vehicle's tandem-rt, when run-team recorded it
        why = stopped_by_host(own_rc, figs, log + sim_log, os.path.join(vehicles_dir, v + ".toml"))
        if why:
            reasons.append(f"{v}: {why}")
    return "; ".join(reasons) or None


def host_policy(build, what, fallback, tool):
    """One figure of this host's policy (scripts/host-check, cached per build
    directory for 4 h): "strict" or the shared-host value, as a string.
    `tool` names the caller in the line that says which was taken."""
    root = os.path.dirname(os.path.abspath(__file__))
    r = subprocess.run([os.path.join(root, "host-check"), "--cache", os.path.join(build, "host-check.json"),
                        "--max-age-s", "14400", "--print", what], capture_output=True, text=True)
    value = r.stdout.strip() or fallback
    print(f"{tool}: {what} of this host (scripts/host-check): {value}", flush=True)
    return value
