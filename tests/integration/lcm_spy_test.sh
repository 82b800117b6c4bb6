#!/bin/bash
# lcm-spy under Xvfb (run inside side_netns_run.sh):
#  1. scripts/lcm-spy starts Spy: "Found N LCM types" (N: every msgs/*.lcm), no Java error, still alive after 4 s;
#  2. with a 1 kHz lcmt_state publisher, Spy's own channel table (read by
#     LcmSpyProbe in Spy's JVM, started through the same script) lists
#     TANDEM_ROMEO_STATE decoded as lcmt_state at about 1 kHz, none undecodable.
#   lcm_spy_test.sh ROOT BUILD_DIR PUBLISHER
set -u
ROOT=$1 BUILD=$2 PUB=$3
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"; [ -n "${PUB_PID:-}" ] && kill "$PUB_PID" 2>/dev/null' EXIT
fail() { echo "FAIL: $*"; echo "--- spy output:"; cat "$TMP"/*.log 2>/dev/null; exit 1; }
# Every type of msgs/ must be in the jar Spy loads.
NTYPES=$(ls "$ROOT"/msgs/*.lcm | wc -l)

javac -nowarn -cp /usr/share/java/lcm.jar -d "$TMP" "$ROOT/tests/integration/LcmSpyProbe.java" || fail "javac LcmSpyProbe"

xvfb-run -a -s '-screen 0 1024x768x24' sh -c "
  '$ROOT/scripts/lcm-spy' --build-dir '$BUILD' >'$TMP/spy.log' 2>&1 & J=\$!
  sleep 4
  if kill -0 \$J 2>/dev/null; then echo alive >'$TMP/alive'; kill \$J; fi
  wait \$J 2>/dev/null; true"
[ -f "$TMP/alive" ] || fail "Spy exited within 4 s"
grep -q "Found $NTYPES LCM types" "$TMP/spy.log" || fail "Spy did not find the $NTYPES tandem types"
if grep -Eq "Exception|Error:|Unrecognized option|Could not create" "$TMP/spy.log"; then fail "Java error"; fi
echo "ok: scripts/lcm-spy started Spy without a Java error"

"$PUB" 9 & PUB_PID=$!
sleep 0.5
xvfb-run -a -s '-screen 0 1024x768x24' \
  "$ROOT/scripts/lcm-spy" --build-dir "$BUILD" --main LcmSpyProbe --class-path "$TMP" --main-args 4 \
  >"$TMP/probe.log" 2>&1 || fail "probe run failed"
grep -q "Found $NTYPES LCM types" "$TMP/probe.log" || fail "probe: types not found"
row=$(grep "^ROW|TANDEM_ROMEO_STATE|" "$TMP/probe.log") || fail "Spy's table has no TANDEM_ROMEO_STATE row"
echo "spy row: $row"
grep "^HEADER" "$TMP/probe.log"
IFS='|' read -r _ _chan type msgs hz _inv _jit _bw undecodable <<<"$row"
# Spy shows the simple class name of the type it decoded the channel with.
[ "$type" = "lcmt_state" ] || fail "state channel not decoded (type column '$type')"
[ "$undecodable" = "0" ] || fail "Spy could not decode $undecodable messages"
awk -v hz="$hz" 'BEGIN { exit !(hz + 0 > 500) }' || fail "Spy shows $hz Hz, expected about 1000"
awk -v n="$msgs" 'BEGIN { exit !(n + 0 > 2000) }' || fail "Spy counted only $msgs messages"
echo "ok: Spy decodes TANDEM_ROMEO_STATE as $type, $msgs messages, $hz Hz"
