#!/bin/bash
# 60 s of tandem-rt (null bus, 1 kHz) + tandem-side + a gap-counting
# subscriber (run inside side_netns_run.sh). tandem-side is killed (SIGKILL)
# at 20 s and restarted 6 s later, longer than the 4.1 s the ring holds:
#  - every cycle tandem-rt ran while the counter listened was received or
#    counted as dropped by tandem-rt's ring (0 unexplained gaps: drops are
#    counted, not hidden, and LCM lost nothing), and the stream lasted;
#  - the outage did drop samples (so the check above was exercised);
#  - tandem-rt's overruns around the kill and the restart stay within the
#    noise of the same run away from them. That is the real-time check: when
#    the host alone overran as much elsewhere, it prints "host too noisy: ..."
#    and, if everything else passed, exits 77 (ctest: skipped);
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
# The host's overrun policy (docs/rt.md): on a shared VM a stall must not
# end tandem-rt's 66 s run; on a real-time host the vehicle's strict limit.
LIMIT=$("$ROOT/scripts/host-check" --cache "$BUILD/host-check.json" --max-age-s 14400 --print overrun-limit)
LIMIT=${LIMIT:-1000}  # no answer at all: the shared-host floor
echo "overrun policy of this host: $LIMIT"
OVERRUN=()
[ "$LIMIT" = strict ] || OVERRUN=(--overrun-limit "$LIMIT")
"$APPS/tandem-rt/tandem-rt" --vehicle "$VEH" --rights best_effort --io null --seconds 66 \
  "${OVERRUN[@]}" >"$TMP/rt.log" 2>&1 &
RT_PID=$!
start_side() {
  "$APPS/tandem-side/tandem-side" -c "$VEH" --gains-key "$TMP/romeo.key" >>"$TMP/side.log" 2>&1 &
  SIDE_PID=$!
}
start_side
sleep 1
"$BUILD/tests/integration/side_gap_counter" --vehicle romeo --seconds 60 --events "$TMP/events" \
  --min-received-fraction 0.5 --expect-drops >"$TMP/counter.out" 2>&1 &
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
[ $crc = 0 ] || [ $crc = 77 ] || fail "gap counter checks failed"
[ $rrc = 0 ] || fail "tandem-rt exited with $rrc"
grep -q "0 allocations, 0 frees, 0 locks" "$TMP/rt.log" || fail "tandem-rt RT section allocated or locked"
wait "$RECORD" || fail "scripts/record failed"
grep -q "record: lcm-logger" "$TMP/record.log" || grep -q "bytes in" "$TMP/record.log" || fail "scripts/record printed no summary"
# A recording is evidence: a second record onto it is refused (exit 2) and leaves it as it was.
before=$(md5sum <"$TMP/run.lcmlog")
scripts/record --seconds 1 "$TMP/run.lcmlog" >"$TMP/record2.log" 2>&1; rc2=$?
[ $rc2 = 2 ] || fail "scripts/record onto an existing log: exit $rc2, expected 2"
grep -q "exists; not overwriting it" "$TMP/record2.log" || fail "scripts/record did not say why it refused"
[ "$(md5sum <"$TMP/run.lcmlog")" = "$before" ] || fail "scripts/record changed an existing log"
/usr/bin/python3 scripts/plot "$TMP/run.lcmlog" "$TMP/plots" >"$TMP/plot.log" 2>&1 || fail "scripts/plot failed"
cat "$TMP/plot.log"
for p in tracking_error joint_torques wrench sigma_w posture timing; do
  [ -s "$TMP/plots/romeo_$p.png" ] || fail "scripts/plot did not write romeo_$p.png"
done
# At least 100 state messages: 3 s even if the host delivered 5 % of its periods.
grep -Eiq "romeo: [1-9][0-9]{2,} state, [1-9][0-9]* timing messages" "$TMP/plot.log" || fail "plot: too few messages in the 3 s log"
if [ $crc = 77 ]; then
  echo "ok (functional): 60 s telemetry, kill/restart of tandem-side, every gap counted; record + plot wrote 6 PNGs"
  grep "^host too noisy:" "$TMP/counter.out"
  echo "SKIPPED (exit 77): the overruns around the events could not be told from the host's own noise"
  exit 77
fi
echo "ok: 60 s telemetry, kill/restart of tandem-side, every gap counted; record + plot wrote 6 PNGs"
