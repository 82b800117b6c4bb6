#!/bin/bash
# 60 s of tandem-rt (null bus, 1 kHz) + tandem-side + a gap-counting
# subscriber (run inside side_netns_run.sh). tandem-side is killed (SIGKILL)
# at 20 s and restarted 6 s later, longer than the 4.1 s the ring holds:
#  - every gap in the received cycles equals tandem-rt's ring-drop growth
#    (0 unexplained gaps: drops are counted, not hidden, and LCM lost nothing);
#  - the outage did drop samples (so the check above was exercised);
#  - tandem-rt's overruns around the kill and the restart stay within noise;
#  - tandem-rt ran with 0 allocations / 0 locks and exited cleanly;
#  - scripts/record logs 3 s of it and scripts/plot turns the log into PNGs.
#   side_telemetry_test.sh ROOT BUILD_DIR
set -u
ROOT=$1 BUILD=$2
APPS=$BUILD/apps
TMP=$(mktemp -d)
RT_PID= SIDE_PID=
cleanup() { for p in $SIDE_PID $RT_PID; do kill "$p" 2>/dev/null; done; rm -rf "$TMP"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; for l in "$TMP"/*.log; do echo "--- $l"; tail -n 30 "$l"; done; exit 1; }
now_us() { date +%s%6N; }
cd "$ROOT"

VEH=config/vehicles/romeo.toml
"$APPS/tandem-gains/tandem-gains" keygen -v romeo --key "$TMP/romeo.key" >/dev/null || fail keygen
"$APPS/tandem-rt/tandem-rt" --vehicle "$VEH" --rights best_effort --io null --seconds 66 \
  --overrun-limit 1000 >"$TMP/rt.log" 2>&1 &
# (--overrun-limit: a VM stall, 10 consecutive overruns were seen in CI, must
# not end tandem-rt's 66 s run and fail this test on noise.)
RT_PID=$!
start_side() {
  "$APPS/tandem-side/tandem-side" -c "$VEH" --gains-key "$TMP/romeo.key" >>"$TMP/side.log" 2>&1 &
  SIDE_PID=$!
}
start_side
sleep 1
"$BUILD/tests/integration/side_gap_counter" --vehicle romeo --seconds 60 --events "$TMP/events" \
  --min-messages 50000 --expect-drops >"$TMP/counter.out" 2>&1 &
COUNTER=$!
sleep 1
scripts/record --seconds 3 "$TMP/run.lcmlog" >"$TMP/record.log" 2>&1 &
RECORD=$!
sleep 18
now_us >>"$TMP/events"; kill -9 "$SIDE_PID"; wait "$SIDE_PID" 2>/dev/null
echo "killed tandem-side at 20 s"
sleep 6
now_us >>"$TMP/events"; start_side
echo "restarted tandem-side at 26 s"
wait "$COUNTER"; crc=$?
cat "$TMP/counter.out"
kill "$SIDE_PID" 2>/dev/null; wait "$SIDE_PID" 2>/dev/null; SIDE_PID=
wait "$RT_PID"; rrc=$?; RT_PID=
grep -E "cycles in|overruns|allocations" "$TMP/rt.log"
grep -E "published|attached|gone" "$TMP/side.log"
[ $crc = 0 ] || fail "gap counter checks failed"
[ $rrc = 0 ] || fail "tandem-rt exited with $rrc"
grep -q "0 allocations, 0 frees, 0 locks" "$TMP/rt.log" || fail "tandem-rt RT section allocated or locked"
wait "$RECORD" || fail "scripts/record failed"
/usr/bin/python3 scripts/plot "$TMP/run.lcmlog" "$TMP/plots" >"$TMP/plot.log" 2>&1 || fail "scripts/plot failed"
cat "$TMP/plot.log"
for p in tracking_error joint_torques wrench sigma_w timing; do
  [ -s "$TMP/plots/romeo_$p.png" ] || fail "scripts/plot did not write romeo_$p.png"
done
grep -Eiq "romeo: [0-9]{4} state, [1-9][0-9]* timing messages" "$TMP/plot.log" || fail "plot: too few messages in the 3 s log"
echo "ok: 60 s telemetry, kill/restart of tandem-side, every gap counted; record + plot wrote 5 PNGs"
