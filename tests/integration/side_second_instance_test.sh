#!/bin/bash
# Issue 16: two tandem-side instances of one vehicle both wrote the gains
# mailbox, whose seqlock has one writer: they could leave it odd for good.
# A second tandem-side is now refused (exit 5, naming the first's pid) while
# the first runs, and starts once the first is gone. Run inside
# side_netns_run.sh (LCM on loopback only).
#   side_second_instance_test.sh ROOT BUILD_DIR
set -u
ROOT=$1 BUILD=$2
SIDE=$BUILD/apps/tandem-side/tandem-side
TMP=$(mktemp -d)
export TANDEM_LOCK_DIR=$TMP  # this test's locks only
FIRST=
cleanup() { [ -n "$FIRST" ] && kill "$FIRST" 2>/dev/null; wait 2>/dev/null; rm -rf "$TMP"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; cat "$TMP"/*.log 2>/dev/null; exit 1; }
cd "$ROOT"
# No tandem-rt: the first waits for one (--attach-wait-s), holding its lock.
"$SIDE" -c config/vehicles/romeo.toml --allow-unsigned-gains --seq-file "$TMP/seq" --attach-wait-s 30 \
  >"$TMP/first.log" 2>&1 &
FIRST=$!
sleep 1
kill -0 "$FIRST" 2>/dev/null || fail "the first tandem-side did not stay up"
"$SIDE" -c config/vehicles/romeo.toml --allow-unsigned-gains --seq-file "$TMP/seq2" --attach-wait-s 1 \
  >"$TMP/second.log" 2>&1
rc=$?
[ $rc = 5 ] || fail "second tandem-side: exit $rc, expected 5"
grep -q "another tandem-side serves romeo: vehicle side-romeo is already run by pid $FIRST" "$TMP/second.log" ||
  fail "the refusal does not name the first's pid"
t0=$(date +%s%N)
kill "$FIRST"; wait "$FIRST"; frc=$?; FIRST=
waited_ms=$(( ($(date +%s%N) - t0) / 1000000 ))
# SIGTERM while it waits for tandem-rt: it stops then (it used to sit out its 30 s wait), exit 0.
[ $frc = 0 ] || fail "the first tandem-side, SIGTERMed while waiting for tandem-rt: exit $frc, expected 0"
[ $waited_ms -lt 5000 ] || fail "the first tandem-side took $waited_ms ms to stop on SIGTERM"
grep -q "stopped while waiting for tandem-rt" "$TMP/first.log" || fail "the first did not say why it stopped"
# The lock goes with its holder: the next one starts (and, with no tandem-rt, gives up after 1 s: exit 1).
"$SIDE" -c config/vehicles/romeo.toml --allow-unsigned-gains --seq-file "$TMP/seq3" --attach-wait-s 1 \
  >"$TMP/third.log" 2>&1
rc=$?
[ $rc = 1 ] || fail "after the first exited: exit $rc, expected 1 (no tandem-rt)"
grep -q "already run" "$TMP/third.log" && fail "still refused after the first exited"
echo "ok: a second tandem-side is refused (exit 5, pid named); after the first exits the next one starts"
