#!/usr/bin/python3
"""Issue 7 scenarios as processes: tandem-sim (MuJoCo behind simulated CiA 402
drives on the simulated CAN buses, lock-step on SYNC) driven by tandem-rt
(--io can, whole-body controller) through scripts/run-scene. Each case checks
the controller's own task report (rt-task.json) and the plant's ground truth
(sim.json: MuJoCo's tool pose and contact force), against the thresholds of
issue 7. Usage: scenario_test.py SOURCE_DIR BUILD_DIR CASE

On a shared host tandem-sim and tandem-rt run on two cores that stall apart.
A run that scripts/host_noise.py judges the host's doing (the same judgement
scripts/run-scene --retry-held and so scripts/demo make) is reported as
"host too noisy: ..." and run again, up to 3 times. If the last run was
stopped that way too, the case exits 77 (ctest: skipped, named in
scripts/test's summary). A run that was not stopped by the host is judged
by its checks; a failure is never turned into a skip.
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import tomllib

SRC, BUILD, CASE = sys.argv[1], sys.argv[2], sys.argv[3]
# A vehicle file is read on top of its robot type: vehicle_toml merges the two as tandem does.
sys.path.insert(0, os.path.join(SRC, "scripts"))
import host_noise  # noqa: E402
import vehicle_toml  # noqa: E402
# "<case>@<vehicle>" runs the case with config/vehicles/<vehicle>.toml
# (default romeo, 9 joints; mercutio has a 7-joint arm: 10).
CASE, _, VEHICLE = CASE.partition("@")
VEHICLE = VEHICLE or "romeo"
VEHICLE_FILE = os.path.join(SRC, "config/vehicles", f"{VEHICLE}.toml")
failures = []
MAX_TRIES = 3
last_run_noisy = [False]


def check(what, ok, detail):
    print(f"  {'ok  ' if ok else 'FAIL'} {what}: {detail}")
    if not ok:
        failures.append(what)


def run_detail(rc, task, sim):
    """Why a run ended, for a failed "task done" check: the exit code and, if
    the plant process itself paused, for how long (a paused tandem-sim looks
    like silent drives to the controller, whose watchdog then rightly stops)."""
    gap = sim.get("max_loop_gap_ms")
    return f"rc {rc}, done {task.get('done')}" + (f"; tandem-sim's longest pause {gap:.1f} ms" if gap else "")


def run(scene, tag, extra=()):
    out = tempfile.mkdtemp(prefix=f"tandem-scenario-{tag}-")
    # The host's overrun policy (scripts/host-check, docs/rt.md): strict on a
    # real-time host; on a shared VM a stall is not a controller fault.
    cmd = [os.path.join(SRC, "scripts/run-scene"), "--scene", scene, "--vehicle", VEHICLE_FILE, "--build", BUILD,
           "--out", out, "--name", f"{VEHICLE}_{tag}{os.getpid()}", "--overrun-limit", "host", "--timeout", "150",
           *extra]
    r = subprocess.run(cmd, cwd=SRC, capture_output=True, text=True)
    print(r.stdout[-6000:])
    print(r.stderr[-3000:], file=sys.stderr)
    def load(name):
        p = os.path.join(out, name)
        return json.load(open(p)) if os.path.exists(p) else {}
    sim = host_noise.run_figures(out)
    return r.returncode, load("rt-task.json"), sim, r.stdout + r.stderr


def stopped_by_host(rc, sim, text):
    return host_noise.stopped_by_host(rc, sim, text, VEHICLE_FILE)


def run_on_host(scene, tag, extra=(), noise=None):
    """run(), again while the host stopped it (up to MAX_TRIES)."""
    noise = noise or (lambda rc, task, sim, text: stopped_by_host(rc, sim, text))
    for attempt in range(1, MAX_TRIES + 1):
        rc, task, sim, text = run(scene, f"{tag}{attempt}", extra)
        why = noise(rc, task, sim, text)
        last_run_noisy[0] = why is not None
        if why is None:
            break
        print(f"host too noisy: {why} (run {attempt} of {MAX_TRIES})")
    return rc, task, sim, text


def scene_path(name):
    return os.path.join(SRC, "config/scenes", f"{name}.toml")


def vehicle_joints():
    """The joint count of the vehicle file (its per-joint arrays)."""
    return len(vehicle_toml.load(VEHICLE_FILE)["limits"]["q_min"])


def check_joints(task, sim):
    n = vehicle_joints()
    check(f"{VEHICLE}: the controller's model and MuJoCo's plant have its {n} joints",
          task.get("joints") == n and sim.get("joints") == n,
          f"controller {task.get('joints')}, plant {sim.get('joints')}")


def wipe(name):
    rc, task, sim, _ = run_on_host(scene_path(name), name[:4])
    truth = sim.get("truth", {})
    check_joints(task, sim)
    check("exit 0 and task done", rc == 0 and task.get("done") is True, run_detail(rc, task, sim))
    check("in-plane position RMS <= 2 mm (controller)", task.get("rms_pos_mm", 1e9) <= 2.0,
          f"{task.get('rms_pos_mm')} mm")
    check("in-plane position RMS <= 2 mm (MuJoCo tool pose)", truth.get("rms_pos_mm", 1e9) <= 2.0,
          f"{truth.get('rms_pos_mm')} mm")
    check("normal force RMS error <= 1 N (MuJoCo contact)", truth.get("rms_force_err_N", 1e9) <= 1.0,
          f"{truth.get('rms_force_err_N')} N, mean {truth.get('mean_force_N')} N")
    check("normal force RMS error <= 1 N (sensed, filtered)", task.get("rms_force_err_N", 1e9) <= 1.0,
          f"{task.get('rms_force_err_N')} N")
    check("base travel >= 0.5 m", sim.get("base_travel_m", 0) >= 0.5, f"{sim.get('base_travel_m')} m")
    check("sigma_w(vehicle+arm) <= sigma_w(arm) at every sample",
          task.get("sigma_violations", 1) == 0
          and task.get("sigma_samples", 0) > 10000 / task.get("sigma_every_cycles", 1),
          f"{task.get('sigma_violations')} violations in {task.get('sigma_samples')} samples "
          f"(one every {task.get('sigma_every_cycles')} cycles)")
    check("no hard limit crossed", task.get("limit_fault_cycles", 1) == 0, f"{task.get('limit_fault_cycles')}")
    # Issue 17: an eraser's friction (whiteboard μ 0.4, desk 0.3), overcome.
    with open(scene_path(name), "rb") as f:
        plant = tomllib.load(f)["plant"]
    mu = plant["friction"]
    check(f"the tip slides (not sticks): the plant's friction / MuJoCo's normal force while sliding is the scene's mu {mu}",
          sim.get("sliding_samples", 0) > 10000 and abs(sim.get("mean_mu_sliding", 0.0) - mu) <= 0.02,
          f"{sim.get('mean_mu_sliding')} over {sim.get('sliding_samples')} samples, "
          f"mean friction {sim.get('mean_friction_N')} N")
    check("the F/T sensor sees it: the law's estimate of mu from the sensed wrench",
          abs(task.get("friction_mu_hat", 0.0) - mu) <= 0.03, f"{task.get('friction_mu_hat')}")
    check("the path holds through the reversals, where the pad sticks: max in-plane error <= 5 mm (MuJoCo)",
          truth.get("max_pos_mm", 1e9) <= 5.0, f"{truth.get('max_pos_mm')} mm")
    # THEORY 6.3: the base keeps the arm in its posture band all along.
    check("posture |q_arm - q_nom| within the vehicle's band all task",
          task.get("posture_exits", 1) == 0 and 0.0 < task.get("max_posture_rad", 1e9) <= task.get("posture_band_rad", 0),
          f"max {task.get('max_posture_rad')} rad, mean {task.get('mean_posture_rad')} rad, "
          f"band {task.get('posture_band_rad')} rad, left {task.get('posture_exits')} times")


def reach():
    # Issue 17 (THEORY 6.3): the reach moves the arm up to ~0.4 rad from its
    # nominal posture; this romeo's posture band is 0.2 rad (the shipped
    # 1.5 rad otherwise), so tandem-rt must warn, and the warning must not
    # stop or change the task (the band is read by nothing but the warning).
    romeo = vehicle_toml.load(VEHICLE_FILE)
    with tempfile.TemporaryDirectory() as tmp:
        variant = os.path.join(tmp, "narrow_band.toml")
        vehicle_toml.write(variant, {**romeo, "limits": {**romeo["limits"], "posture_band_rad": 0.2}})
        rc, task, sim, text = run_on_host(scene_path("reach"), "reach", ["--vehicle", variant])
    check("tandem-rt warns when the posture leaves its band",
          "warning: the arm's posture left its band" in text and task.get("posture_exits", 0) >= 1
          and task.get("posture_out_cycles", 0) > 0 and task.get("max_posture_rad", 0) > 0.2,
          f"max {task.get('max_posture_rad')} rad, left the band {task.get('posture_exits')} times, "
          f"{task.get('posture_out_cycles')} cycles outside")
    check("m_min in the task report", 0.0 < task.get("min_m_min_1_kg", 0.0) < 1e3, f"{task.get('min_m_min_1_kg')} 1/kg")
    truth = sim.get("truth", {})
    check_joints(task, sim)
    check("exit 0 and task done", rc == 0 and task.get("done") is True, run_detail(rc, task, sim))
    check("position RMS after settling <= 2 mm (MuJoCo)", truth.get("rms_pos_mm", 1e9) <= 2.0,
          f"{truth.get('rms_pos_mm')} mm, controller {task.get('rms_pos_mm')} mm")
    check("orientation RMS after settling <= 0.5 deg (MuJoCo)", truth.get("rms_ang_deg", 1e9) <= 0.5,
          f"{truth.get('rms_ang_deg')} deg, controller {task.get('rms_ang_deg')} deg")
    check("settled samples measured", truth.get("samples", 0) > 1000, f"{truth.get('samples')}")
    check("no hard limit crossed", task.get("limit_fault_cycles", 1) == 0, f"{task.get('limit_fault_cycles')}")


def sideways():
    """THEORY 10 test 28 over CAN (config/scenes/sideways.toml): the hand 1.5 m
    along world y in 9.4 s, 20 N on it for 0.2 s mid-move. MuJoCo's ground
    truth: the base ends within 1 cm of its start + 1.5 m, the hand within
    1 mm at rest; the arm's posture stays within 0.05 rad all along."""
    rc, task, sim, _ = run_on_host(scene_path("sideways"), "side")
    truth, base = sim.get("truth", {}), sim.get("base_final", {})
    check_joints(task, sim)
    check("exit 0 and task done", rc == 0 and task.get("done") is True, run_detail(rc, task, sim))
    check("the push acted on the hand (20 N for 0.2 s)", abs(sim.get("push_applied_s", 0.0) - 0.2) <= 0.002,
          f"{sim.get('push_applied_s')} s")
    check("the base ends within 1 cm of its start + 1.5 m along y (MuJoCo)",
          abs(base.get("y_m", 0.0) - 1.5) <= 0.01 and abs(base.get("x_m", 1.0)) <= 0.01,
          f"x {base.get('x_m')} m, y {base.get('y_m')} m")
    check("posture |q_arm - q_nom| < 0.05 rad throughout, the push included", task.get("max_posture_rad", 1.0) < 0.05,
          f"max {task.get('max_posture_rad')} rad, mean {task.get('mean_posture_rad')} rad")
    check("hand within 1 mm at rest (MuJoCo)", truth.get("max_pos_mm", 1e9) <= 1.0 and truth.get("samples", 0) > 1000,
          f"max {truth.get('max_pos_mm')} mm over {truth.get('samples')} samples")
    check("no hard limit crossed", task.get("limit_fault_cycles", 1) == 0, f"{task.get('limit_fault_cycles')}")


def turn():
    """A turning task over CAN (config/scenes/turn.toml): the hand a quarter
    circle while it turns 90 deg. The base must yaw with it (MuJoCo's base
    yaw at the end) and keep the arm near its nominal posture."""
    rc, task, sim, _ = run_on_host(scene_path("turn"), "turn")
    truth, base = sim.get("truth", {}), sim.get("base_final", {})
    check_joints(task, sim)
    check("exit 0 and task done", rc == 0 and task.get("done") is True, run_detail(rc, task, sim))
    check("the base yawed the quarter turn with the hand (MuJoCo): pi/2 +- 0.03 rad",
          abs(base.get("yaw_rad", 0.0) - math.pi / 2) <= 0.03, f"{base.get('yaw_rad')} rad")
    check("posture |q_arm - q_nom| < 0.1 rad throughout", task.get("max_posture_rad", 1.0) < 0.1,
          f"max {task.get('max_posture_rad')} rad")
    check("hand within 1 mm, 0.1 deg at rest (MuJoCo)",
          truth.get("max_pos_mm", 1e9) <= 1.0 and truth.get("max_ang_deg", 1e9) <= 0.1 and truth.get("samples", 0) > 1000,
          f"max {truth.get('max_pos_mm')} mm, {truth.get('max_ang_deg')} deg over {truth.get('samples')} samples")
    check("no hard limit crossed", task.get("limit_fault_cycles", 1) == 0, f"{task.get('limit_fault_cycles')}")


def stretch():
    """The singularity sweep over CAN (config/scenes/stretch.toml): the hand
    0.5 m up and back through the wrist singularity (MuJoCo's q5 passes 0).
    The command's torque stays within every drive's limit without the clamp
    and changes by at most 0.05 of a drive's limit per cycle; no NaN (the
    drives would fault); the hand tracks (MuJoCo, at rest)."""
    rc, task, sim, _ = run_on_host(scene_path("stretch"), "stre")
    truth, q_min = sim.get("truth", {}), sim.get("min_abs_q", [])
    check_joints(task, sim)
    check("exit 0 and task done", rc == 0 and task.get("done") is True, run_detail(rc, task, sim))
    check("the wrist passed its singularity: MuJoCo's |q5| came within 0.02 rad of 0",
          len(q_min) > 7 and q_min[7] < 0.02, f"min |q5| {q_min[7] if len(q_min) > 7 else None} rad")
    check("|tau| within every drive's limit, never clamped",
          0.0 < task.get("max_tau_ratio", 9.0) <= 1.0 and task.get("torque_clamped_cycles", 1) == 0,
          f"max |tau|/tau_max {task.get('max_tau_ratio')}, clamped in {task.get('torque_clamped_cycles')} cycles")
    check("no torque step above 0.05 of a drive's limit per cycle", task.get("max_tau_step_ratio", 9.0) <= 0.05,
          f"{task.get('max_tau_step_ratio')}")
    check("hand within 1 mm at rest (MuJoCo)", truth.get("max_pos_mm", 1e9) <= 1.0 and truth.get("samples", 0) > 1000,
          f"max {truth.get('max_pos_mm')} mm over {truth.get('samples')} samples; whole task (controller) "
          f"max {task.get('max_pos_all_mm')} mm")
    check("the whole-task error stays bounded (controller): <= 5 mm", task.get("max_pos_all_mm", 1e9) <= 5.0,
          f"{task.get('max_pos_all_mm')} mm")
    check("no hard limit crossed", task.get("limit_fault_cycles", 1) == 0, f"{task.get('limit_fault_cycles')}")


def reach_realtime():
    # tandem-sim on its own 1 kHz wall clock instead of lock-step: the same
    # task must work when plant and controller run on separate clocks (the
    # ground-truth replay is then only as aligned as the two clocks, so the
    # controller's report is what is checked here).
    rc, task, sim, _ = run_on_host(scene_path("reach"), "rtclk", ["--sim-clock", "realtime"])
    check("exit 0 and task done", rc == 0 and task.get("done") is True, run_detail(rc, task, sim))
    check("position RMS after settling <= 2 mm", task.get("rms_pos_mm", 1e9) <= 2.0, f"{task.get('rms_pos_mm')} mm")
    check("orientation RMS after settling <= 0.5 deg", task.get("rms_ang_deg", 1e9) <= 0.5,
          f"{task.get('rms_ang_deg')} deg")
    check("the plant stepped on its own clock", sim.get("steps", 0) > 0 and sim.get("base_travel_m", 1e9) < 5.0,
          f"{sim.get('steps')} steps, base travel {sim.get('base_travel_m')} m")
    # The drives answer the SYNCs they received on their own bus, once each:
    # on this clock every bus used to be answered whenever any bus's SYNC
    # came in, up to 1.6x the frames the bus-load proof counts (found by
    # scripts/timing-budget: arm_b measured 62 % against a 54 % proof).
    buses = sim.get("buses", [])
    check("every bus's SYNCs reached the plant", len(buses) == 3 and all(b["syncs"] > 1000 for b in buses),
          ", ".join(f"{b['bus']} {b['syncs']}" for b in buses))
    check("no bus answered more SYNCs than it carried", buses and all(b["answers"] <= b["syncs"] for b in buses),
          ", ".join(f"{b['bus']} {b['answers']} answers / {b['syncs']} SYNCs" for b in buses))
    # On the bus clock: SYNC to SYNC is the controller's period.
    check("SYNC to SYNC median is the 1 ms period on every bus",
          buses and all(abs(b["sync_interval"]["p50_us"] - 1000.0) <= 20.0 for b in buses),
          ", ".join(f"{b['bus']} {b['sync_interval']['p50_us']} us" for b in buses))


def payload():
    # +20 % on every arm link and a 0.5 kg payload the controller does not
    # know. The PD task law has no integral action, so the hand settles where
    # K_p Λ e balances the gravity model error at the hand: ~10-15 N against
    # 400 s^-2 × 2.5-4 kg (Λ along the worst axis here) is 6-15 mm. Bound:
    # max 15 mm over the whole task, orientation RMS 1.5 deg. Measured over
    # CAN: max 10.6 mm, RMS 8.0 mm, 1.04 deg (in one process, tests/sim, at
    # a slightly different timing: 8.0 mm max).
    rc, task, sim, _ = run_on_host(scene_path("reach_payload"), "pay")
    check("exit 0 and task done (stable)", rc == 0 and task.get("done") is True, run_detail(rc, task, sim))
    check("max position error over the whole task <= 15 mm", task.get("max_pos_all_mm", 1e9) <= 15.0,
          f"{task.get('max_pos_all_mm')} mm")
    check("orientation RMS after settling <= 1.5 deg", task.get("rms_ang_deg", 1e9) <= 1.5,
          f"{task.get('rms_ang_deg')} deg")
    check("no hard limit crossed", task.get("limit_fault_cycles", 1) == 0, f"{task.get('limit_fault_cycles')}")


def beyond_reach():
    # 1.2 m straight up: the arm stretches out, the base cannot help in z.
    d = tempfile.mkdtemp(prefix="tandem-scenario-beyond-")
    scene = os.path.join(d, "beyond.toml")
    with open(scene, "w") as f:
        f.write('name = "beyond_reach"\n[task]\nkind = "reach"\nfinal_hold_s = 3.0\n'
                '[[task.waypoints]]\ndp_m = [0.0, 0.0, 1.2]\n')
    rc, task, sim, text = run_on_host(scene, "beyond")
    check("exit 0: no fault, no safe stop", rc == 0 and "stopped on fault" not in text, f"rc {rc}")
    check("no hard limit crossed (no fault storm)", task.get("limit_fault_cycles", 1) == 0,
          f"{task.get('limit_fault_cycles')} cycles")
    check("stopped short of the target", task.get("final_pos_err_mm", 0) > 100.0,
          f"{task.get('final_pos_err_mm')} mm from it")
    check("at rest at the end (hand speed < 5 mm/s)", task.get("final_speed_mm_s", 1e9) < 5.0,
          f"{task.get('final_speed_mm_s')} mm/s")
    check("joint speeds bounded (< 3 rad/s)", sim.get("max_joint_speed_rad_s", 1e9) < 3.0,
          f"{sim.get('max_joint_speed_rad_s')} rad/s")


def silent_drive():
    # Drive j3 stops answering (no TPDO, no heartbeat) 2 s into the reach.
    # A stall of the plant that fires the watchdog on another node, or
    # before j3 fell silent, is the host's doing.
    def noise(rc, task, sim, text):
        why = stopped_by_host(rc, sim, text)
        if why is None:
            return None
        silenced, stop = sim.get("silenced_at_s", -1), sim.get("safe_stop_seen_s", -1)
        early = silenced < 0 or stop < silenced
        return why if early or "watchdog: node j3 stopped answering" not in text else None
    rc, task, sim, text = run_on_host(scene_path("reach"), "silent",
                                      ["--silence", "j3@2.0"], noise)
    check("tandem-rt stops on the fault (exit 7)", rc == 7, f"rc {rc}")
    check("the watchdog names the node", "watchdog: node j3 stopped answering" in text, "")
    check("fault bits name it", "drive-silent" in text, "")
    silenced, stop = sim.get("silenced_at_s", -1), sim.get("safe_stop_seen_s", -1)
    # romeo: rt.feedback_timeout_ms = 50; the drives see the disable one
    # cycle after the fault (RPDO, then SYNC): 50 ms + 2 cycles.
    check("safe stop (drives disabled) within the 50 ms watchdog + 2 cycles",
          silenced >= 0 and stop >= silenced and stop - silenced <= 0.052, f"silenced {silenced} s, safe stop {stop} s")
    off = sim.get("all_disabled_s", -1)
    check("every drive ended with its torque off, the silent one too (MuJoCo's drive ends)",
          off >= stop >= 0 and off - silenced <= 0.2, f"all disabled at {off} s")


def early_stop_noise(rc, task, sim, text):
    """A run the host stopped before the drive event happened is the host's doing."""
    why = stopped_by_host(rc, sim, text)
    if why is None:
        return None
    event, stop = sim.get("drive_event_s", -1), sim.get("safe_stop_seen_s", -1)
    return why if event < 0 or stop < event else None


def drive_dropout():
    """Issue 16: a drive that leaves operation-enabled on its own without a
    fault (its quick stop, STO) was not a fault: tandem-rt's master walked it
    back up, with the law's torque. Now it is one (drive-dropped-out), and
    the safe stop ends confirmed by every drive's statusword."""
    for event in ("quick-stop", "sto"):
        print(f"--- j2: {event} 2 s into the reach")
        rc, task, sim, text = run_on_host(scene_path("reach"), f"drop{event[:2]}",
                                          ["--drive-event", f"j2@2.0:{event}"], early_stop_noise)
        check(f"{event}: tandem-rt stops on the fault (exit 7)", rc == 7, f"rc {rc}")
        check(f"{event}: fault bits name it", "drive-dropped-out" in text, "")
        check(f"{event}: the drive is named", "drive j2 left operation-enabled without a fault" in text, "")
        check(f"{event}: the safe stop is confirmed by the statuswords",
              "safe state reached: every drive's own feedback says disabled" in text, "")
        at, off = sim.get("drive_event_s", -1), sim.get("all_disabled_s", -1)
        # Seen in the feedback to the next SYNC, disabled by the RPDOs of the
        # cycle after: a few cycles, 10 ms bounds it.
        check(f"{event}: every drive disabled (MuJoCo's drives) within 10 ms", at >= 0 and 0 <= off - at <= 0.010,
              f"event at {at} s, all disabled at {off} s")
        check(f"{event}: the brakes hold (no joint moves more than 0.05 after)",
              sim.get("max_joint_travel_after_stop", 1.0) <= 0.05,
              f"{sim.get('max_joint_travel_after_stop', 1.0):.4f} rad (or m)")


def stuck_drive():
    """Issue 16: the safe stop said "safe state reached" after 20 cycles
    without reading a statusword. A drive that ignores its disabling
    controlwords (from 0.5 s on) now keeps the stop unconfirmed: after 200 ms
    tandem-rt sends NMT stop, the drive's abort-connection reaction (0x6007)
    disables it, and tandem-rt exits 7 naming the drive."""
    rc, task, sim, text = run_on_host(scene_path("reach"), "stuck", ["--drive-event", "j2@0.5:ignore-disable"])
    check("the task ran to its end first", task.get("done") is True, run_detail(rc, task, sim))
    check("exit 7: the stop was not confirmed", rc == 7, f"rc {rc}")
    check("tandem-rt names the drive that stayed enabled", "j2 (operation-enabled)" in text and
          "safe stop NOT confirmed" in text, "")
    check("and says it sent NMT stop", "NMT stop sent to every node" in text, "")
    check("no false confirmation", "safe state reached" not in text, "")
    first, off = sim.get("safe_stop_seen_s", -1), sim.get("all_disabled_s", -1)
    # The others disable at once; j2 only on the NMT stop, 200 ms later.
    check("j2 disabled by the NMT stop 200 ms after the others", first >= 0 and 0.195 <= off - first <= 0.215,
          f"first drive off at {first} s, all off at {off} s ({(off - first) * 1e3:.0f} ms)")


def braked_joints():
    """Indices in q of the joints with a brake: the base and the CiA 402 arm
    joints always; a QDD joint (mit, moteus, odrive) when its node says
    `brake = true` (docs/drives.md); the others are free once the torque is off."""
    nodes = vehicle_toml.load(VEHICLE_FILE)["nodes"]
    out = [0, 1, 2]
    for name, n in nodes.items():
        kind = n.get("type", "cia402_cst")
        if kind == "cia402_cst" or (kind in ("mit", "moteus", "odrive") and n.get("brake", False)):
            out.append(2 + (n.get("joint", 0) or n["node_id"]))
    return sorted(out)


def check_brakes_hold(sim):
    """After the safe stop the brakes hold the robot (MuJoCo's joints): every
    joint that has one."""
    held = braked_joints()
    travel = sim.get("joint_travel_after_stop", [])
    moved = max((travel[i] for i in held if i < len(travel)), default=0.0)
    free = [i for i in range(len(travel)) if i not in held]
    check("the brakes hold: no braked joint moves more than 0.05 after", bool(travel) and moved <= 0.05,
          f"{moved:.4f} rad (or m) over joints {held}" + (f"; q indices {free} have no brake (free)" if free else ""))


def check_own_watchdog_not_needed(sim):
    """tandem-rt disabled the drives itself: no drive's SYNC watchdog fired."""
    check("the drives' own SYNC watchdog did not have to fire", sim.get("sync_watchdog_s", 0.0) < 0,
          f"{sim.get('sync_watchdog_node')} at {sim.get('sync_watchdog_s')}")


def realtime_pair(tag, rt_extra, sim_extra=(), idle_exit_s=2.0):
    """tandem-sim on its real-time clock (the reach scene) and tandem-rt
    driving it, as processes (the plant steps on whatever tandem-rt does);
    returns (out_dir, sim, rt) once both run."""
    import time
    out = tempfile.mkdtemp(prefix=f"tandem-scenario-{tag}-")
    name = f"{VEHICLE}_{tag}{os.getpid()}"
    ready = os.path.join(out, "sim.ready")
    sim = subprocess.Popen([os.path.join(BUILD, "apps/tandem-sim/tandem-sim"), "--vehicle", VEHICLE_FILE, "--name",
                            name, "--scene", scene_path("reach"), "--clock", "realtime", "--rt-priority", "70",
                            "--core", "0", "--ready-file", ready, "--idle-exit", str(idle_exit_s), "--report-json",
                            os.path.join(out, "sim.json"), *sim_extra], cwd=SRC, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
    t0 = time.time()
    while not os.path.exists(ready) and sim.poll() is None and time.time() - t0 < 30:
        time.sleep(0.05)
    rt_cmd = [os.path.join(BUILD, "apps/tandem-rt/tandem-rt"), "--vehicle", VEHICLE_FILE, "--name", name, "--scene",
              scene_path("reach"), "--rights", "best_effort", "--timing-json", os.path.join(out, "rt-timing.json"),
              *rt_extra]
    rt = subprocess.Popen(rt_cmd, cwd=SRC, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return out, sim, rt, t0


def host_limit():
    """The host's overrun policy as tandem-rt options (docs/rt.md)."""
    limit = host_noise.host_policy(BUILD, "overrun-limit", "1000", "scenario_test")
    return [] if limit == "strict" else ["--overrun-limit", limit]


def retried_on_host(attempt_fn):
    """Runs attempt_fn(tag) (it makes its checks and returns why the host
    stopped the run, or None) up to MAX_TRIES times while a run with failed
    checks was the host's doing; such a run's failures are dropped. The last
    verdict sets last_run_noisy (exit 77 when it failed that way)."""
    for attempt in range(1, MAX_TRIES + 1):
        before = len(failures)
        why = attempt_fn(str(attempt))
        last_run_noisy[0] = why is not None and len(failures) > before
        if not last_run_noisy[0]:
            return
        print(f"host too noisy: {why} (run {attempt} of {MAX_TRIES})")
        if attempt < MAX_TRIES:
            del failures[before:]


def load_sim(out):
    return host_noise.run_figures(out)


def finish_pair(sim, rt):
    """Both processes' output once they ended (each stopped if it does not)."""
    import signal
    outs = []
    for p in (rt, sim):
        try:
            outs.append(p.communicate(timeout=30)[0])
        except subprocess.TimeoutExpired:
            p.send_signal(signal.SIGINT)
            try:
                outs.append(p.communicate(timeout=10)[0])
            except subprocess.TimeoutExpired:
                p.kill()
                outs.append(p.communicate()[0])
    print(outs[0][-3000:])
    print(outs[1][-2000:])
    return outs


def drive_watchdogs_s():
    """Each drive's own watchdog (s), from the vehicle file: a CiA 402 drive's
    SYNC-loss time (sync_timeout_ms, 200 ms by default), a QDD drive's
    watchdog_ms (100 ms by default; docs/drives.md)."""
    nodes = vehicle_toml.load(VEHICLE_FILE)["nodes"]
    out = []
    for n in nodes.values():
        if n.get("type") in ("cia402_cst", "base_drive"):
            out.append(n.get("sync_timeout_ms", 200) / 1000.0)
        elif n.get("type") in ("mit", "moteus", "odrive"):
            out.append(n.get("watchdog_ms", 100) / 1000.0)
    return out


def rt_killed(sig=None):
    """Issue 16: tandem-rt SIGKILLed 3 s into the reach scene on tandem-sim's
    real-time clock (the plant steps on without it). Every drive's own
    watchdog takes the torque off: a CiA 402 drive's SYNC-loss reaction
    (sync_timeout_ms, 200 ms; 0x6007 = 1, which tandem-rt wrote at start-up),
    a QDD drive's (issue 19: watchdog_ms; moteus's as tandem-rt writes it in
    every command): all disabled within 50 ms of the longest, and the brakes
    hold: no joint moves more than 0.05 rad (or m) after. Before, all 7
    drives stayed enabled on their last torques; q2 fell 1.3 rad."""
    import signal
    import time
    sig = sig or signal.SIGKILL
    timeouts = drive_watchdogs_s()
    first, last_off = min(timeouts), max(timeouts)
    out, sim, rt, _ = realtime_pair("killed" if sig == signal.SIGKILL else "crashed", host_limit())
    time.sleep(3.0)
    alive = rt.poll() is None
    rt.send_signal(sig)  # SIGSEGV: a crash, which nothing in tandem-rt catches
    finish_pair(sim, rt)
    check("tandem-rt was running when killed", alive, "after 3 s")
    check(f"it died of the signal ({signal.Signals(sig).name})", rt.returncode == -sig, f"rc {rt.returncode}")
    r = json.load(open(os.path.join(out, "sim.json"))) if os.path.exists(os.path.join(out, "sim.json")) else {}
    last = r.get("last_sync_s", -1.0)
    check("every drive was enabled", r.get("first_enabled_s", -1.0) >= 0, f"at {r.get('first_enabled_s')} s")
    # The simulated CiA 402 drives ship with 0x6007 = 0 (no reaction): only
    # tandem-rt's start-up SDO write (CanRobotBus::start) arms them.
    check("every drive's own watchdog was armed (CiA 402: tandem-rt wrote 0x6007; moteus: 0x027 in its commands)",
          r.get("drives", 0) > 0 and r.get("drives_abort_armed") == r.get("drives"),
          f"{r.get('drives_abort_armed')} of {r.get('drives')}")
    check("the plant stepped on after the last SYNC", r.get("sim_time_s", 0.0) >= last + 1.0,
          f"last SYNC {last:.3f} s, plant time {r.get('sim_time_s', 0.0):.3f} s")
    fired, off = r.get("sync_watchdog_s", -1.0), r.get("all_disabled_s", -1.0)
    check(f"a drive's own watchdog fired after the shortest, {first * 1e3:.0f} ms",
          fired >= 0 and first - 0.01 <= fired - last <= first + 0.05,
          f"{r.get('sync_watchdog_node')} at {fired:.3f} s, {(fired - last) * 1e3:.0f} ms after the last SYNC")
    check(f"every drive disabled within 50 ms of the longest, {last_off * 1e3:.0f} ms",
          off >= 0 and off - last <= last_off + 0.05, f"at {off:.3f} s ({(off - last) * 1e3:.0f} ms)")
    check_brakes_hold(r)


def rt_stalled():
    """Issue 16: tandem-rt held (SIGSTOP) for 100 ms, 3 s into the reach
    scene on tandem-sim's real-time clock, then let go. The hold is twice
    the feedback timeout (rt.feedback_timeout_ms, 50 ms) and half the
    drives' own SYNC watchdog (200 ms), so it is tandem-rt that must stop
    the robot: its feedback watchdog ages the feedback by the frames' own
    stamps, and what queued during the hold is 100 ms old. Before, one
    stall was one overrun and the run went on."""
    import signal
    import time

    def attempt(tag):
        # Overruns never stop this run (limit 100000): what stops it must be the watchdog.
        out, sim, rt, t0 = realtime_pair(f"stalled{tag}", ["--overrun-limit", "100000", "--seconds", "20"])
        time.sleep(3.0)
        alive = rt.poll() is None
        t_hold = time.time() - t0
        rt.send_signal(signal.SIGSTOP)
        time.sleep(0.1)
        rt.send_signal(signal.SIGCONT)
        t_go = time.time() - t0
        rt_out, _ = finish_pair(sim, rt)
        r = load_sim(out)
        if not alive:  # stopped before the hold: by the host, never by this test
            check("tandem-rt was running when held", False, f"it had ended with {rt.returncode}")
            # The host's doing if host_noise says so; otherwise a failure.
            return host_noise.stopped_by_host(rt.returncode, r, rt_out, VEHICLE_FILE)
        check("exit 7: stopped on a fault", rt.returncode == 7, f"rc {rt.returncode}")
        check("the fault is drive-silent (the feedback watchdog)", "drive-silent" in rt_out, "")
        check("the safe stop was confirmed by every drive", "safe state reached" in rt_out, "")
        check_own_watchdog_not_needed(r)
        # Plant time never runs ahead of the wall time since tandem-sim started:
        # disabled after the hold began, and within 0.5 s of its end. Before
        # the fix they were disabled only when the run ended (20 s).
        off = r.get("all_disabled_s", -1.0)
        check("every drive disabled right after the hold (MuJoCo's drives)", t_hold - 1.0 <= off <= t_go + 0.5,
              f"hold {t_hold:.3f}..{t_go:.3f} s after tandem-sim started, all disabled at {off:.3f} s of plant time")
        check_brakes_hold(r)
        return None

    retried_on_host(attempt)


def corrupt_1pct():
    """Issue 16: 1 % of the frames on every bus destroyed at the CRC check
    (tandem-canbus inject corrupt --every 100, from 1 s into the reach scene
    on tandem-sim's real-time clock): CAN's own error handling retransmits
    each one, the error counters stay error-active, and the task ends as
    without them: no fault, no stop."""
    import re
    import time

    def attempt(tag):
        out, sim, rt, _ = realtime_pair(f"corrupt{tag}", ["--exit-when-done", "--seconds", "60", "--task-json",
                                                          os.path.join("/tmp", f"corrupt-{os.getpid()}-{tag}.json"),
                                                          *host_limit()])
        task_json = os.path.join("/tmp", f"corrupt-{os.getpid()}-{tag}.json")
        time.sleep(1.0)
        name = f"{VEHICLE}_corrupt{tag}{os.getpid()}"
        canbus = os.path.join(BUILD, "apps/tandem-canbus/tandem-canbus")
        buses = sorted(vehicle_toml.load(VEHICLE_FILE)["buses"])
        injected = [subprocess.run([canbus, "inject", f"{name}_{b}", "corrupt", "--every", "100"],
                                   capture_output=True, text=True).returncode for b in buses]
        time.sleep(3.0)
        errors = {}
        for b in buses:
            st = subprocess.run([canbus, "stats", f"{name}_{b}"], capture_output=True, text=True).stdout
            m = re.search(r"error frames (\d+)", st)
            errors[b] = int(m.group(1)) if m else -1
            print(st[-800:])
        rt_out, _ = finish_pair(sim, rt)
        task = json.load(open(task_json)) if os.path.exists(task_json) else {}
        check("the corruption was injected on every bus", injected == [0] * len(buses), f"{injected}")
        check("error frames on every bus (the frames were destroyed and sent again)",
              all(n > 0 for n in errors.values()), f"{errors}")
        check("exit 0 and task done: no fault, no stop", rt.returncode == 0 and task.get("done") is True,
              f"rc {rt.returncode}, done {task.get('done')}")
        check("position RMS after settling <= 2 mm", task.get("rms_pos_mm", 1e9) <= 2.0, f"{task.get('rms_pos_mm')} mm")
        return host_noise.stopped_by_host(rt.returncode, load_sim(out), rt_out, VEHICLE_FILE)

    retried_on_host(attempt)


def ft_saturated():
    """Issue 16: a wrist F/T sensor that saturates (a romeo whose wrist_ft
    saturates at 5 N or 5 N m: the tool's own weight at the sensor already
    exceeds it). A saturated sample is a fault at once (CanRobotBus::read:
    kFaultFtSensor), before any force task (the stale-sample fault counts
    only during one): exit 7, ft-sensor, every MuJoCo drive disabled, the
    brakes hold. The same scene with the vehicle's own range is
    scenario.whiteboard (no fault)."""
    romeo = vehicle_toml.load(VEHICLE_FILE)
    ft = romeo["nodes"]["wrist_ft"]
    with tempfile.TemporaryDirectory() as tmp:
        variant = os.path.join(tmp, "ft_saturates.toml")
        nodes = {**romeo["nodes"], "wrist_ft": {**ft, "saturation_counts": int(5.0 * ft["counts_per_N"])}}
        vehicle_toml.write(variant, {**romeo, "nodes": nodes})
        rc, task, sim, text = run_on_host(scene_path("whiteboard"), "ftsat", ["--vehicle", variant])
    check("exit 7: stopped on a fault", rc == 7, run_detail(rc, task, sim))
    check("the fault is the F/T sensor", "ft-sensor" in text, "")
    check("before any contact (so not the force task's stale-sample fault)", sim.get("max_contact_N", 1.0) == 0.0,
          f"max contact {sim.get('max_contact_N')} N")
    check("every MuJoCo drive disabled", sim.get("all_disabled_s", -1.0) >= 0, f"at {sim.get('all_disabled_s')} s")
    check_brakes_hold(sim)


def second_controller_on_a_bus():
    """Issue 16: one controller per CAN interface. A second tandem-rt under
    another vehicle name whose file names the same interfaces (a copied
    vehicle file, or --name on one of them) is refused before it opens a
    bus: exit 5, naming the interface and the pid driving it; the first
    runs on."""
    import time

    def attempt(tag):
        out, sim, rt, _ = realtime_pair(f"twice{tag}", ["--seconds", "5", *host_limit()])
        running = f"{VEHICLE}_twice{tag}{os.getpid()}"
        time.sleep(1.5)
        romeo = vehicle_toml.load(VEHICLE_FILE)
        with tempfile.TemporaryDirectory() as tmp:
            intruder = os.path.join(tmp, "intruder.toml")
            buses = {b: {**c, "interface": f"sim:{running}_{b}"} for b, c in romeo["buses"].items()}
            vehicle_toml.write(intruder, {**romeo, "name": f"intruder{os.getpid()}", "buses": buses})
            r = subprocess.run([os.path.join(BUILD, "apps/tandem-rt/tandem-rt"), "--vehicle", intruder,
                                "--rights", "best_effort", "--seconds", "1"], cwd=SRC, capture_output=True,
                               text=True, timeout=60)
        print(r.stderr[-1500:])
        rt_out, _ = finish_pair(sim, rt)
        check("the second controller is refused: exit 5", r.returncode == 5, f"rc {r.returncode}")
        check("it names the interface and the pid driving it",
              f"CAN interface sim:{running}_arm_a (bus arm_a) is already driven by pid {rt.pid}" in r.stderr,
              r.stderr.strip().splitlines()[-1][:300] if r.stderr.strip() else "")
        check("the first runs on to its end: exit 0", rt.returncode == 0, f"rc {rt.returncode}")
        return host_noise.stopped_by_host(rt.returncode, load_sim(out), rt_out, VEHICLE_FILE)

    retried_on_host(attempt)


def late_feedback():
    """Issue 16: every TPDO of j3 a full cycle late (tandem-canbus inject
    delay --delay-us 1500 on its id, from 1 s into the reach on tandem-sim's
    real-time clock). Each cycle still gets a command, from the last state;
    late is not silent: no fault, the task ends within its bounds."""
    import time

    def attempt(tag):
        task_json = os.path.join("/tmp", f"late-{os.getpid()}-{tag}.json")
        out, sim, rt, _ = realtime_pair(f"late{tag}", ["--exit-when-done", "--seconds", "60", "--task-json",
                                                       task_json, *host_limit()])
        time.sleep(1.0)
        name = f"{VEHICLE}_late{tag}{os.getpid()}"
        inj = subprocess.run([os.path.join(BUILD, "apps/tandem-canbus/tandem-canbus"), "inject", f"{name}_arm_a",
                              "delay", "--id", "0x183", "--delay-us", "1500"], capture_output=True, text=True)
        print(inj.stdout, inj.stderr)
        rt_out, _ = finish_pair(sim, rt)
        task = json.load(open(task_json)) if os.path.exists(task_json) else {}
        can = task.get("can", {})
        check("the delay was injected", inj.returncode == 0, inj.stderr.strip())
        check("exit 0 and task done: late feedback is no fault", rt.returncode == 0 and task.get("done") is True,
              f"rc {rt.returncode}, done {task.get('done')}")
        check("the late cycles were counted", can.get("incomplete_cycles", 0) > 0,
              f"{can.get('incomplete_cycles')} with feedback missing, longest {can.get('max_missed_cycles')}")
        check("position RMS after settling <= 2 mm", task.get("rms_pos_mm", 1e9) <= 2.0, f"{task.get('rms_pos_mm')} mm")
        return host_noise.stopped_by_host(rt.returncode, load_sim(out), rt_out, VEHICLE_FILE)

    retried_on_host(attempt)


def busoff_recovers():
    """Issue 16: the controller goes bus-off on arm_a 3 s into the reach
    (tandem-canbus inject bus-off), and its bus recovers 50 ms later
    (recover: restart-ms on a real interface). The fault stops the robot;
    the disabling command, repeated every cycle, goes out once the bus is
    back, so every drive confirms the stop by its statusword: "safe state
    reached", no NMT stop."""
    import time

    def attempt(tag):
        out, sim, rt, _ = realtime_pair(f"busoff{tag}", ["--seconds", "20", *host_limit()])
        time.sleep(3.0)
        alive = rt.poll() is None
        name = f"{VEHICLE}_busoff{tag}{os.getpid()}"
        canbus = os.path.join(BUILD, "apps/tandem-canbus/tandem-canbus")
        off = subprocess.run([canbus, "inject", f"{name}_arm_a", "bus-off", "--node", "controller"],
                             capture_output=True, text=True)
        time.sleep(0.05)
        back = subprocess.run([canbus, "inject", f"{name}_arm_a", "recover", "--node", "controller"],
                              capture_output=True, text=True)
        rt_out, _ = finish_pair(sim, rt)
        r = load_sim(out)
        check("tandem-rt was running, the bus went off and came back", alive and off.returncode == 0 and
              back.returncode == 0, f"{off.stderr.strip()} {back.stderr.strip()}")
        check("exit 7 on bus-off", rt.returncode == 7 and "bus-off" in rt_out, f"rc {rt.returncode}")
        check("the stop was confirmed by every drive once the bus was back (no NMT stop)",
              "safe state reached" in rt_out and "NOT confirmed" not in rt_out, "")
        check_own_watchdog_not_needed(r)
        check_brakes_hold(r)
        return None if alive else host_noise.stopped_by_host(rt.returncode, r, rt_out, VEHICLE_FILE)

    retried_on_host(attempt)


def iface_down():
    """Issue 16: the controller's interface of bus arm_a goes down 3 s into
    the reach scene on tandem-sim's real-time clock (tandem-canbus inject
    link-down: sends fail as SocketCAN's ENETDOWN, nothing comes in). It is
    a bus fault at once (bus health link_down, kFaultBusOff: "bus-off"), not
    50 ms later as silent drives. Nothing reaches arm_a's drives any more,
    so no statusword there can confirm the stop: NMT stop after 200 ms
    (exit 7) and those drives' own SYNC-loss watchdog (0x6007) disables
    them; the other buses' drives are disabled by the controller."""
    import time

    def attempt(tag):
        out, sim, rt, t0 = realtime_pair(f"ifdown{tag}", ["--seconds", "20", *host_limit()])
        time.sleep(3.0)
        alive = rt.poll() is None
        name = f"{VEHICLE}_ifdown{tag}{os.getpid()}"
        t_down = time.time() - t0
        inj = subprocess.run([os.path.join(BUILD, "apps/tandem-canbus/tandem-canbus"), "inject", f"{name}_arm_a",
                              "link-down", "--node", "controller"], capture_output=True, text=True)
        t_done = time.time() - t0
        print(inj.stdout, inj.stderr)
        rt_out, _ = finish_pair(sim, rt)
        r = load_sim(out)
        check("tandem-rt was running when the link went down", alive and inj.returncode == 0,
              f"inject rc {inj.returncode}")
        check("exit 7: stopped on a fault", rt.returncode == 7, f"rc {rt.returncode}")
        check("the fault is the bus (bus-off: its interface is down), not only silent drives", "bus-off" in rt_out,
              "")
        check("the stop could not be confirmed on that bus: NMT stop", "safe stop NOT confirmed" in rt_out, "")
        # Plant time never runs ahead of the wall time since tandem-sim started.
        off = r.get("all_disabled_s", -1.0)
        check("every MuJoCo drive disabled within 0.5 s of the link going down", t_down - 1.0 <= off <= t_done + 0.5,
              f"link down {t_down:.3f}..{t_done:.3f} s after tandem-sim started, all disabled at {off:.3f} s of "
              f"plant time; {r.get('sync_watchdog_node')}'s own watchdog at {r.get('sync_watchdog_s')}")
        check_brakes_hold(r)
        return None if alive else host_noise.stopped_by_host(rt.returncode, r, rt_out, VEHICLE_FILE)

    retried_on_host(attempt)


def restart_after_nmt_stop():
    """Issue 16: a safe stop that no statusword confirmed ends with NMT stop
    to every node (exit 7); a stopped node answers no SDO, so the next
    tandem-rt cannot configure it (exit 8). Deliberately an operator's
    action; the message must say that this is the cause and what to do,
    from the node's own heartbeat. It used to say only "no response"."""
    import signal

    def attempt(tag):
        out, sim, rt, _ = realtime_pair(f"restart{tag}", ["--seconds", "3", *host_limit()],
                                        ["--drive-event", "j2@1.0:ignore-disable"], idle_exit_s=30.0)
        try:
            first = rt.communicate(timeout=30)[0]
            print(first[-1500:])
            r = subprocess.run([os.path.join(BUILD, "apps/tandem-rt/tandem-rt"), "--vehicle", VEHICLE_FILE, "--name",
                                f"{VEHICLE}_restart{tag}{os.getpid()}", "--scene", scene_path("reach"), "--rights",
                                "best_effort", "--seconds", "1"], cwd=SRC, capture_output=True, text=True, timeout=60)
            print(r.stderr[-1500:])
        finally:
            for p in (rt, sim):
                if p.poll() is None:
                    p.send_signal(signal.SIGINT)
            sim.communicate(timeout=30)
        check("the first run ends unconfirmed: exit 7", rt.returncode == 7 and "NOT confirmed" in first,
              f"rc {rt.returncode}")
        check("the next start is refused: exit 8 (bus / node not available)", r.returncode == 8, f"rc {r.returncode}")
        check("it names the node and says it is NMT stopped", "node j1" in r.stderr and "NMT stopped" in r.stderr,
              r.stderr.strip().splitlines()[-1][:300] if r.stderr.strip() else "")
        check("it says what to do", "reset the drives" in r.stderr, "")
        return host_noise.stopped_by_host(rt.returncode, load_sim(out), first, VEHICLE_FILE)

    retried_on_host(attempt)


def no_sim():
    # --io can with nothing serving the simulated buses: refused before the
    # RT thread starts, naming the bus and what to do.
    r = subprocess.run([os.path.join(BUILD, "apps/tandem-rt/tandem-rt"), "--vehicle",
                        os.path.join(SRC, "config/vehicles/romeo.toml"), "--name", f"romeo_nosim{os.getpid()}",
                        "--rights", "best_effort", "--seconds", "1"], cwd=SRC, capture_output=True, text=True)
    print(r.stderr)
    check("exit 8 (bus not available)", r.returncode == 8, f"rc {r.returncode}")
    check("names the bus and tandem-sim", "bus arm_a" in r.stderr and "is tandem-sim running" in r.stderr, "")
    # A robot model that does not fit the vehicle file (the 6-joint arm
    # alone under a 9-joint vehicle) is a configuration error (exit 3),
    # found before any bus is opened: the error's kind sets the exit code.
    # romeo written out in full (robot.urdf made absolute), so that a changed copy can live in tmp.
    romeo = vehicle_toml.load(os.path.join(SRC, "config/vehicles/romeo.toml"))
    with tempfile.TemporaryDirectory() as tmp:
        arm = os.path.join(SRC, "config/robots/puma560.urdf")
        bad = os.path.join(tmp, "arm_only.toml")
        vehicle_toml.write(bad, {**romeo, "robot": {**romeo["robot"], "urdf": arm}})
        r = subprocess.run([os.path.join(BUILD, "apps/tandem-rt/tandem-rt"), "--vehicle", bad, "--name",
                            f"romeo_badurdf{os.getpid()}", "--rights", "best_effort", "--seconds", "1"], cwd=SRC,
                           capture_output=True, text=True)
    print(r.stderr)
    check("exit 3 (configuration) for a URDF that does not fit", r.returncode == 3, f"rc {r.returncode}")
    check("names the URDF", "puma560.urdf" in r.stderr, "")
    # An operational frame the control law refuses (on no moving body): the
    # law's own check (std::invalid_argument in control/) is a configuration
    # error too, exit 3 (it was 1 once the exit code followed the error kind).
    with tempfile.TemporaryDirectory() as tmp:
        bad = os.path.join(tmp, "world_frame.toml")
        vehicle_toml.write(bad, {**romeo, "robot": {**romeo["robot"], "operational_frame": "world_frame"}})
        r = subprocess.run([os.path.join(BUILD, "apps/tandem-rt/tandem-rt"), "--vehicle", bad, "--name",
                            f"romeo_badframe{os.getpid()}", "--rights", "best_effort", "--seconds", "1"], cwd=SRC,
                           capture_output=True, text=True)
    print(r.stderr)
    check("exit 3 (configuration) for an operational frame the law refuses", r.returncode == 3,
          f"rc {r.returncode}")


{"no_sim": no_sim, "reach_realtime": reach_realtime, "whiteboard": lambda: wipe("whiteboard"), "desk": lambda: wipe("desk"), "reach": reach, "sideways": sideways, "turn": turn, "stretch": stretch,
 "payload": payload, "beyond_reach": beyond_reach, "silent_drive": silent_drive, "rt_killed": rt_killed,
 "rt_stalled": rt_stalled, "restart_after_nmt_stop": restart_after_nmt_stop, "iface_down": iface_down, "late_feedback": late_feedback, "second_controller_on_a_bus": second_controller_on_a_bus, "ft_saturated": ft_saturated, "busoff_recovers": busoff_recovers,
 "rt_crashed": lambda: rt_killed(__import__("signal").SIGSEGV), "corrupt_1pct": corrupt_1pct, "drive_dropout": drive_dropout, "stuck_drive": stuck_drive}[CASE]()
if failures and last_run_noisy[0]:
    print(f"scenario {CASE}: SKIPPED (exit 77): every run was stopped by the host; "
          f"{len(failures)} check(s) could not be judged: {', '.join(failures)}")
    sys.exit(77)
if failures:
    print(f"scenario {CASE}: {len(failures)} check(s) failed: {', '.join(failures)}")
    sys.exit(1)
print(f"scenario {CASE}: all checks passed")
