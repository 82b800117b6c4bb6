#!/usr/bin/python3
"""scripts/host_noise.py's judgement on made-up run directories: the runs it
must call the host's doing (and so repeat, in scripts/run-scene --retry-held
and the scenario tests) and the runs it must leave to their checks.
Usage: host_noise_test.py SOURCE_DIR"""
import json
import os
import sys
import tempfile
import unittest

SRC = sys.argv.pop(1)
sys.path.insert(0, os.path.join(SRC, "scripts"))
import host_noise  # noqa: E402

ROMEO = os.path.join(SRC, "config/vehicles/romeo.toml")
SILENT = "tandem-rt romeo: stopped on fault drive-silent\nwatchdog: node j1 stopped answering\n"


def run_dir(sim, wakeup_max_us, cycle_p50_us):
    d = tempfile.mkdtemp(prefix="tandem-host-noise-")
    with open(os.path.join(d, "sim.json"), "w") as f:
        json.dump(sim, f)
    with open(os.path.join(d, "rt-timing.json"), "w") as f:
        json.dump({"phases": {"wakeup": {"max_us": wakeup_max_us}, "cycle": {"p50_us": cycle_p50_us}}}, f)
    return d


# romeo's shortest watchdog is the 50 ms feedback timeout.
PAUSE = {"max_loop_gap_ms": 80.0, "max_loop_gap_cpu_ms": 2.0, "max_loop_gap_end_s": 3.0, "safe_stop_seen_s": 3.05}


class Judge(unittest.TestCase):
    def test_a_clean_run_is_judged_by_its_checks(self):
        self.assertIsNone(host_noise.judge(run_dir({}, 900.0, 40.0), ROMEO, 0, ""))

    def test_a_held_controller_with_a_fast_median_is_the_host(self):
        why = host_noise.judge(run_dir({}, 25000.0, 40.0), ROMEO, 0, "")
        self.assertIn("held 25.0 ms", why)

    def test_a_controller_slow_on_its_own_is_not_the_host(self):
        self.assertIsNone(host_noise.judge(run_dir({}, 25000.0, 800.0), ROMEO, 0, ""))

    def test_a_held_plant_that_fired_the_watchdog_is_the_host(self):
        why = host_noise.judge(run_dir(PAUSE, 900.0, 40.0), ROMEO, 7, SILENT)
        self.assertIn("plant loop was held 80.0 ms", why)
        self.assertIn("node j1", why)

    def test_a_busy_plant_is_not_the_host(self):
        busy = {**PAUSE, "max_loop_gap_cpu_ms": 60.0}
        self.assertIsNone(host_noise.judge(run_dir(busy, 900.0, 40.0), ROMEO, 7, SILENT))

    def test_a_pause_shorter_than_the_watchdog_is_not_the_host(self):
        short = {**PAUSE, "max_loop_gap_ms": 30.0, "max_loop_gap_cpu_ms": 1.0}
        self.assertIsNone(host_noise.judge(run_dir(short, 900.0, 40.0), ROMEO, 7, SILENT))

    def test_a_safe_stop_long_after_the_pause_is_not_the_host(self):
        late = {**PAUSE, "safe_stop_seen_s": 5.0}
        self.assertIsNone(host_noise.judge(run_dir(late, 900.0, 40.0), ROMEO, 7, SILENT))

    def test_another_fault_is_not_the_host(self):
        self.assertIsNone(host_noise.judge(run_dir(PAUSE, 900.0, 40.0), ROMEO, 7, "stopped on fault limits\n"))

    def test_missing_reports_are_not_the_host(self):
        self.assertIsNone(host_noise.judge(tempfile.mkdtemp(), ROMEO, 1, "tandem-sim failed"))


if __name__ == "__main__":
    unittest.main(verbosity=2)
