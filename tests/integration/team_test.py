#!/usr/bin/python3
"""Issue 15 over CAN: a team of vehicles carries one object, as processes
(scripts/run-team): tandem-sim --team (one MuJoCo world, each vehicle behind
its own simulated buses) and one tandem-rt per vehicle running its own
grasp law on the plant clock. Checked on MuJoCo's ground truth (team.json):
the object's pose during the carry, the internal forces (the welds' wrenches
decomposed by the virtual linkage) against the desired ones, each base's
travel; against the centralized baseline run in one process
(baseline.json); and, read from /proc during the carry, that no controller
process maps or opens anything of another vehicle (no sockets at all: on
the simulated buses tandem-rt has none, and it links no LCM).

Usage: team_test.py SOURCE_DIR BUILD_DIR CASE, CASE = basket | basket3 |
refusals (a team task that does not fit is refused before anything moves:
each program exits with its configuration or usage code and names the
problem) | heavier (the basket, its object 20 % heavier than its model) |
via_lcm (the team task sent once over LCM by tandem-team, every tandem-side
killed once it is accepted: the carry goes on as with the file) |
juliet_silent (one of juliet's drives goes silent mid-carry,
with a tandem-side per vehicle: every vehicle reaches its safe state
within 100 ms of plant time and the object is not thrown) |
realtime (the basket with every tandem-rt on its real-time 1 kHz clock, as
on the vehicles: CLOCK_REALTIME is the team clock, the common start given
to each; the same bounds as on the plant clock. A run the host stopped or
held, judged per vehicle as the scenario tests judge theirs, exits 77).
"""
import json
import os
import subprocess
import sys
import tempfile
import time

SRC, BUILD, CASE = sys.argv[1], sys.argv[2], sys.argv[3]
# Issue 15's bounds; base travel: the object moves 3 m (basket) and 1.6 m
# (basket3), beyond what the arms reach, so the bases must carry it.
MIN_BASE_TRAVEL_M = {"basket": 2.5, "basket3": 1.2, "heavier": 2.5}.get(CASE, 0.0)
# heavier: the basket with the plant's object 20 % heavier (mass and
# inertia) than the model every controller keeps. The 0.8 kg it lacks is
# carried by the motion loops, and the proportional force loop (K_f = 0.1)
# rejects only part of what that puts into the squeeze: the tension bound
# is 3 N there, as in the in-process test (tests/sim/team_carry_test.cpp).
TENSION_BOUND_N = 3.0 if CASE == "heavier" else 2.0
failures = []


def check(what, ok, detail):
    print(f"  {'ok  ' if ok else 'FAIL'} {what}: {detail}")
    if not ok:
        failures.append(what)


def refused(what, cmd, code, needles):
    r = subprocess.run(cmd, cwd=SRC, capture_output=True, text=True, timeout=60)
    text = r.stdout + r.stderr
    check(what, r.returncode == code and all(n in text for n in needles),
          f"exit {r.returncode} (expected {code}); {text.strip().splitlines()[-1] if text.strip() else ''}")


def refusals():
    rt = os.path.join(BUILD, "apps/tandem-rt/tandem-rt")
    sim = os.path.join(BUILD, "apps/tandem-sim/tandem-sim")
    basket = os.path.join(SRC, "config/teams/basket.toml")
    name = ["--name", f"refused_{os.getpid()}"]
    refused("a team on the real-time clock without its common start",
            [rt, "--vehicle", "config/vehicles/romeo.toml", "--team", basket, *name], 2,
            ["--team on the real-time clock needs --team-start"])
    refused("a common start too close", [rt, "--vehicle", "config/vehicles/romeo.toml", "--team", basket,
                                         "--team-start", f"{time.time() + 0.5:.3f}", *name], 2,
            ["s from now (allowed: at least 1.5 s ahead"])
    refused("a vehicle that holds no grasp", [rt, "--vehicle", "config/vehicles/benvolio.toml", "--team", basket,
                                              "--clock", "plant", "--rights", "best_effort", *name], 3,
            ['no grasp is held by vehicle "benvolio"'])
    text = open(basket).read()
    bad = tempfile.mkdtemp(prefix="tandem-team-bad-")
    cases = {"coincident": ('point_m = [0.35, 0.0, 0.0]', 'point_m = [-0.35, 0.0, 0.0]', "coincident"),
             "unknown": ('vehicle = "juliet"', 'vehicle = "nobody"', "nobody")}  # no config/vehicles/nobody.toml
    for label, (old, new, needle) in cases.items():
        path = os.path.join(bad, f"{label}.toml")
        assert old in text, old
        open(path, "w").write(text.replace(old, new))
        refused(f"tandem-sim refuses a team file with {label} grasps", [sim, "--team", path], 3, [path, needle])
        if label == "coincident":  # a vehicle knows itself only: the other members are tandem-sim's (or the sender's) to check
            refused(f"tandem-rt refuses a team file with {label} grasps",
                    [rt, "--vehicle", "config/vehicles/romeo.toml", "--team", path, "--clock", "plant", *name], 3,
                    [path, needle])
    print(f"team {CASE}: {len(failures)} failure(s)")
    return 1 if failures else 0


def juliet_silent():
    """j3 of juliet stops answering 8 s into the basket (the carry's first
    half: the object moves at ~0.15 m/s). juliet's watchdog stops juliet;
    its tandem-side publishes the fault; romeo's tandem-side, told juliet is
    its peer, stops romeo. "Not thrown": once the first drive stops, the
    object never moves faster than it did then (+0.05 m/s), travels at most
    5 cm, and no grasp carries more than 100 N (2.5x the basket's weight;
    the carry's own peak is ~30 N)."""
    out = tempfile.mkdtemp(prefix="tandem-team-silent-")
    suffix = f"_s{os.getpid() % 100000}"
    r = subprocess.run([os.path.join(SRC, "scripts/run-team"), "--team", os.path.join(SRC, "config/teams/basket.toml"),
                        "--build", BUILD, "--out", out, "--suffix", suffix, "--side", "--silence", "juliet/j3@8",
                        "--baseline", "none"], cwd=SRC, capture_output=True, text=True)
    print(r.stdout[-4000:])
    print(r.stderr[-2000:], file=sys.stderr)
    check("run-team reports the fault", r.returncode == 7, f"exit {r.returncode} (7: stopped on a fault)")
    logs = {n: open(os.path.join(out, n)).read() if os.path.exists(os.path.join(out, n)) else ""
            for n in ("juliet.log", "romeo.log", "romeo-side.log")}
    check("juliet stopped on its watchdog", "drive-silent" in logs["juliet.log"] and "node j3" in logs["juliet.log"],
          "drive-silent, node j3")
    check("romeo stopped with the team", "team-stop" in logs["romeo.log"], "team-stop in romeo's summary")
    check("romeo's tandem-side names the cause", f"stopped with the team: juliet{suffix}" in logs["romeo-side.log"],
          next((ln for ln in logs["romeo-side.log"].splitlines() if "stopped with the team" in ln), "no line"))
    truth = json.load(open(os.path.join(out, "team.json")))
    silenced = truth["members"]["juliet"]["silenced_at_s"]
    done = truth["all_disabled_s"]
    check("j3 went silent mid-carry", 7.9 < silenced < 8.1, f"at {silenced:.3f} s")
    check("every drive of every vehicle disabled within 100 ms", done >= 0 and done - silenced <= 0.1,
          f"{(done - silenced) * 1e3:.0f} ms after the silence (plant time)")
    v0 = truth["object_speed_at_stop_m_s"]
    check("the object is not sped up by the stop", truth["max_object_speed_after_stop_m_s"] <= v0 + 0.05,
          f"{truth['max_object_speed_after_stop_m_s']:.3f} m/s after, {v0:.3f} m/s at the stop")
    check("the object travels <= 5 cm after the stop", truth["object_travel_after_stop_m"] <= 0.05,
          f"{truth['object_travel_after_stop_m'] * 1e3:.1f} mm")
    check("no grasp carries more than 100 N", truth["max_grasp_force_after_stop_N"] <= 100.0,
          f"{truth['max_grasp_force_after_stop_N']:.1f} N after the stop (whole run {truth['max_grasp_force_N']:.1f} N)")
    print(f"team {CASE}: {len(failures)} failure(s)")
    return 1 if failures else 0


def via_lcm():
    """The basket twice: each tandem-rt reading the team file itself, and
    the team task sent over LCM by tandem-team (signed per vehicle, a common
    start on the plant clock) with every tandem-side killed as soon as both
    vehicles accepted it: the team channel silenced after the start. Nothing
    changes: the same bounds, and the same errors within 0.1 mm and 0.3 N
    (the two runs differ only in when each vehicle took the task)."""
    runs = {}
    for label, extra in (("file", []), ("lcm", ["--via-lcm", "--silence-team-channel"])):
        out = tempfile.mkdtemp(prefix=f"tandem-team-{label}-")
        r = subprocess.run([os.path.join(SRC, "scripts/run-team"), "--team",
                            os.path.join(SRC, "config/teams/basket.toml"), "--build", BUILD, "--out", out,
                            "--suffix", f"_{label[0]}{os.getpid() % 100000}", "--baseline", "none", *extra],
                           cwd=SRC, capture_output=True, text=True)
        open(os.path.join(out, "run-team.out"), "w").write(r.stdout)
        print(r.stdout[-3000:])
        print(r.stderr[-2000:], file=sys.stderr)
        check(f"{label}: every vehicle finished", r.returncode == 0, f"run-team exit {r.returncode}")
        if r.returncode != 0:
            return 1
        runs[label] = (out, json.load(open(os.path.join(out, "team.json"))))
    out, lcm = runs["lcm"]
    team_log = open(os.path.join(out, "tandem-team.log")).read()
    for v in ("romeo", "juliet"):
        check(f"{v} accepted the team task", any(ln.split()[0].startswith(v) and "accepted" in ln
                                                 for ln in team_log.splitlines() if ln.startswith("  ")), "tandem-team's table")
    check("the tandem-sides were killed once the task was accepted",
          "every tandem-side killed" in open(os.path.join(out, "run-team.out")).read(), "run-team's line")
    start = float(team_log.split("common start at ")[1].split()[0])
    check("the common start came from the vehicles' clocks", 3.0 <= start < 5.0, f"{start:.3f} s on the team clock")
    for label, (o, t) in runs.items():
        check(f"{label}: object RMS <= 5 mm, <= 1 deg; tension <= 2 N",
              t["rms_pos_m"] <= 5e-3 and t["rms_ang_deg"] <= 1.0 and t["rms_tension_err_N"] <= 2.0,
              f"{t['rms_pos_m'] * 1e3:.3f} mm, {t['rms_ang_deg']:.4f} deg, {t['rms_tension_err_N']:.3f} N")
    f = runs["file"][1]
    check("nothing changes without the team channel: position", abs(lcm["rms_pos_m"] - f["rms_pos_m"]) <= 1e-4,
          f"{lcm['rms_pos_m'] * 1e3:.3f} vs {f['rms_pos_m'] * 1e3:.3f} mm")
    check("nothing changes without the team channel: tension",
          abs(lcm["rms_tension_err_N"] - f["rms_tension_err_N"]) <= 0.3,
          f"{lcm['rms_tension_err_N']:.3f} vs {f['rms_tension_err_N']:.3f} N")
    print(f"team {CASE}: {len(failures)} failure(s)")
    return 1 if failures else 0


def realtime():
    """The basket over CAN with both tandem-rt on the real-time clock. The
    same bounds as the plant-clock run; a run the host stopped or held
    (scripts/host_noise.py, per vehicle) is skipped with its figures."""
    sys.path.insert(0, os.path.join(SRC, "scripts"))
    import host_noise
    out = tempfile.mkdtemp(prefix="tandem-team-realtime-")
    r = subprocess.run([os.path.join(SRC, "scripts/run-team"), "--team", os.path.join(SRC, "config/teams/basket.toml"),
                        "--build", BUILD, "--out", out, "--suffix", f"_r{os.getpid() % 100000}", "--baseline", "none",
                        "--clock", "realtime"], cwd=SRC, capture_output=True, text=True)
    print(r.stdout[-5000:])
    print(r.stderr[-2000:], file=sys.stderr)
    truth = {}
    if os.path.exists(os.path.join(out, "team.json")):
        truth = json.load(open(os.path.join(out, "team.json")))
    held = host_noise.judge_team(out, os.path.join(SRC, "config/vehicles"), r.returncode)
    check("every vehicle finished", r.returncode == 0, f"run-team exit {r.returncode}")
    if truth:
        check("the reference ran on CLOCK_REALTIME", truth.get("start_clock_s", 0.0) > 1.6e9,
              f"common start {truth.get('start_clock_s', 0.0):.3f} s")
        check("carry window measured", truth.get("samples", 0) > 1000, f"{truth.get('samples', 0)} samples")
        check("object position RMS <= 5 mm", truth.get("rms_pos_m", 1.0) <= 5e-3,
              f"{truth.get('rms_pos_m', 1.0) * 1e3:.3f} mm")
        check("object orientation RMS <= 1 deg", truth.get("rms_ang_deg", 99.0) <= 1.0,
              f"{truth.get('rms_ang_deg', 99.0):.4f} deg")
        check("worst tension error RMS <= 2 N", truth.get("rms_tension_err_N", 99.0) <= 2.0,
              f"{truth.get('rms_tension_err_N', 99.0):.3f} N")
        # Each member's drives answer the SYNCs of their own bus, once each
        # (every bus used to be answered whenever any bus had a SYNC).
        buses = [(m, b) for m, r in truth.get("members", {}).items() for b in r.get("buses", [])]
        check("every member's buses carried SYNCs", len(buses) >= 4 and all(b["syncs"] > 1000 for _, b in buses),
              ", ".join(f"{m}/{b['bus']} {b['syncs']}" for m, b in buses))
        check("no bus answered more SYNCs than it carried", bool(buses) and all(b["answers"] <= b["syncs"]
                                                                               for _, b in buses),
              ", ".join(f"{m}/{b['bus']} {b['answers']}/{b['syncs']}" for m, b in buses))
    for v in ("romeo", "juliet"):
        # On its real-time clock: one grid period per ms of its life (the
        # plant clock runs 2-3x faster), every one a cycle or a counted skip.
        t = {}
        if os.path.exists(os.path.join(out, f"{v}-timing.json")):
            t = json.load(open(os.path.join(out, f"{v}-timing.json")))
        rate = t.get("grid_periods", 0) / t["seconds"] if t.get("seconds") else 0.0
        check(f"{v} ran on the 1 kHz grid", 950.0 <= rate <= 1001.0 and
              t.get("cycles", 0) + t.get("skipped_periods", 0) == t.get("grid_periods", -1),
              f"{rate:.1f} periods/s, {t.get('cycles', 0)} cycles + {t.get('skipped_periods', 0)} skipped")
    check("tandem-sim wrote its report", bool(truth), "team.json")
    if failures and held:
        print(f"host too noisy: {held}")
        print(f"team {CASE}: skipped: the host stopped or held the run ({len(failures)} check(s) failed with it)")
        return 77
    print(f"team {CASE}: {len(failures)} failure(s)")
    return 1 if failures else 0


def main():
    if CASE == "realtime":
        return realtime()
    if CASE == "via_lcm":
        return via_lcm()
    if CASE == "refusals":
        return refusals()
    if CASE == "juliet_silent":
        return juliet_silent()
    out = tempfile.mkdtemp(prefix=f"tandem-team-{CASE}-")
    suffix = f"_t{os.getpid() % 100000}"
    team_file = os.path.join(SRC, "config/teams", "basket.toml" if CASE == "heavier" else f"{CASE}.toml")
    extra = ["--object-mass-scale", "1.2"] if CASE == "heavier" else []
    r = subprocess.run([os.path.join(SRC, "scripts/run-team"), "--team", team_file, "--build", BUILD, "--out", out,
                        "--suffix", suffix, *extra], cwd=SRC, capture_output=True, text=True)
    print(r.stdout[-5000:])
    print(r.stderr[-3000:], file=sys.stderr)
    check("every vehicle finished", r.returncode == 0, f"run-team exit {r.returncode}")
    if r.returncode != 0:
        return 1
    truth = json.load(open(os.path.join(out, "team.json")))
    base = json.load(open(os.path.join(out, "baseline.json")))
    exchange = json.load(open(os.path.join(out, "exchange.json")))
    check("carry window measured", truth["samples"] > 1000, f"{truth['samples']} samples")
    check("object position RMS <= 5 mm", truth["rms_pos_m"] <= 5e-3, f"{truth['rms_pos_m'] * 1e3:.3f} mm")
    check("object orientation RMS <= 1 deg", truth["rms_ang_deg"] <= 1.0, f"{truth['rms_ang_deg']:.4f} deg")
    check(f"worst tension error RMS <= {TENSION_BOUND_N:.0f} N", truth["rms_tension_err_N"] <= TENSION_BOUND_N,
          f"{truth['rms_tension_err_N']:.3f} N")
    if CASE == "heavier":
        check("the plant's object was heavier", abs(truth["object_mass_scale"] - 1.2) < 1e-9,
              f"scale {truth['object_mass_scale']}")
    for i in truth["internal"]:
        bound = TENSION_BOUND_N if i["name"].startswith("t_") else 2.0
        check(f"internal {i['name']} RMS error <= {bound:.0f}", i["rms_err"] <= bound, f"{i['rms_err']:.3f}")
    # Decentralized within 2x the centralized errors (issue 15), with the
    # floors the in-process test uses (tests/sim/team_carry_test.cpp): 0.5 mm
    # and 0.5 N where the centralized figure is tiny (its tension error is
    # exact to the solver: ~0.002 N).
    check("position within 2x the centralized baseline", truth["rms_pos_m"] <= max(2 * base["rms_pos_m"], 0.5e-3),
          f"{truth['rms_pos_m'] * 1e3:.3f} mm vs {base['rms_pos_m'] * 1e3:.3f} mm")
    check("tension within 2x the centralized baseline",
          truth["rms_tension_err_N"] <= max(2 * base["rms_tension_err_N"], 0.5),
          f"{truth['rms_tension_err_N']:.3f} N vs {base['rms_tension_err_N']:.3f} N")
    check("the baseline meets the bounds too",
          base["rms_pos_m"] <= 5e-3 and base["rms_tension_err_N"] <= TENSION_BOUND_N,
          f"{base['rms_pos_m'] * 1e3:.3f} mm, {base['rms_tension_err_N']:.3f} N")
    for v, m in truth["members"].items():
        check(f"{v}'s base carried the object", m["base_travel_m"] >= MIN_BASE_TRAVEL_M,
              f"{m['base_travel_m']:.2f} m (>= {MIN_BASE_TRAVEL_M})")
    check("the object ended where its motion ends", truth["end_pos_err_m"] <= 5e-3,
          f"{truth['end_pos_err_m'] * 1e3:.2f} mm")
    # No real-time exchange: each controller can read only its own vehicle.
    check("every controller was sampled during the carry", set(exchange) == set(truth["members"]),
          f"{sorted(exchange)}")
    for v, view in exchange.items():
        own = v + suffix
        foreign = [n for n in view["shm"] if not (n.startswith(f"tandem-{own}-") or
                                                   n.startswith(f"tandem-canbus-{own}_"))]
        check(f"{v} maps only its own shared memory and buses", not foreign and view["shm"],
              f"{len(view['shm'])} objects, foreign: {foreign}")
        check(f"{v} has no socket", view["sockets"] == 0, f"{view['sockets']} sockets")
    print(f"team {CASE}: {len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
