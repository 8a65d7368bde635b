#!/usr/bin/env bash
# arm-scan against arm-bus-sim --servos: servos of both protocols at three rates are all found,
# each with its id, model, protocol and rate as the simulator was told (the reference), in text
# and JSON; --protocol, --first-id/--last-id and --baud narrow the scan; nothing found is exit 4,
# a bad option 2, a port that cannot be opened 3 (the CLI contract, docs/cli.md).
set -euo pipefail
source "$(dirname "$0")/sim_lib.sh"

man -l "${ARM_SRC:?}/man/arm-scan.1" > /dev/null 2>&1 || fail "man/arm-scan.1 does not render"
servos='XM430-W350:1-2@57600,XL330-M288:5@1000000,RX-64:7@115200,XM540-W270:12@4000000'
start_sim scan --servos "$servos"

# What the scan must find, from the --servos list: id model protocol baud.
cat > "$T/want" <<'W'
1 XM430-W350 2 57600
2 XM430-W350 2 57600
7 RX-64 1 115200
5 XL330-M288 2 1000000
12 XM540-W270 2 4000000
W
start=$(date +%s.%N)
timeout 120 "$B/arm-scan" --port "$PTY" --json > "$T/all.json" 2> "$T/all.err" || fail "full scan: exit $?: $(cat "$T/all.err")"
end=$(date +%s.%N)
python3 - "$T/all.json" "$T/want" <<'PY' || fail "full scan found the wrong servos"
import json, sys
found = json.load(open(sys.argv[1]))
want = [l.split() for l in open(sys.argv[2]) if l.strip()]
got = [[str(f["id"]), f["model"], str(f["protocol"]), str(f["baud"])] for f in found]
if got != want:
    sys.exit(f"got {got}\nwant {want}")
for f in found:
    if not isinstance(f["model_number"], int) or f["model_number"] <= 0:
        sys.exit(f"no model number in {f}")
PY
# Progress names every one of the nine default rates.
for rate in 9600 19200 57600 115200 1000000 2000000 3000000 4000000 4500000; do
    grep -q "^arm-scan: $rate bit/s: Protocol 2.0" "$T/all.err" || fail "progress does not name $rate bit/s"
done
echo "full scan of nine rates, both protocols: $(python3 -c "print(round($end - $start, 1))") s"

# Text output: one line per servo with its rate.
timeout 60 "$B/arm-scan" --port "$PTY" -q -b 57600 > "$T/text" || fail "scan at 57600: exit $?"
[ "$(grep -c 'XM430-W350 .* 2.0  57600 bit/s' "$T/text")" = 2 ] || fail "text output: $(cat "$T/text")"

# --protocol 1 finds only the RX-64; --first-id/--last-id narrow the ids.
timeout 60 "$B/arm-scan" --port "$PTY" -q --json --protocol 1 -b 115200 -b 57600 > "$T/p1.json"
python3 -c "import json,sys; f=json.load(open('$T/p1.json')); sys.exit(0 if [(x['id'],x['protocol']) for x in f]==[(7,1)] else f'protocol 1: {f}')" ||
    fail "--protocol 1"
timeout 60 "$B/arm-scan" --port "$PTY" -q --json --first-id 2 --last-id 5 -b 57600 -b 1000000 > "$T/ids.json"
python3 -c "import json,sys; f=json.load(open('$T/ids.json')); sys.exit(0 if [x['id'] for x in f]==[2,5] else f'ids: {f}')" ||
    fail "--first-id/--last-id"

# An echoing adapter: each 1.0 PING comes back and reads as a status (error bit 0x01) from every
# id; --echo takes the echoes out.
SCAN_PTY=$PTY
start_sim echo --servos 'RX-64:7' --echo
timeout 60 "$B/arm-scan" --port "$PTY" -q --json --protocol 1 -b 1000000 --last-id 20 --echo > "$T/echo.json"
python3 -c "import json,sys; f=json.load(open('$T/echo.json')); sys.exit(0 if [x['id'] for x in f]==[7] else f'--echo: {f}')" ||
    fail "--echo"
timeout 60 "$B/arm-scan" --port "$PTY" -q --json --protocol 1 -b 1000000 --last-id 20 > "$T/noecho.json"
python3 -c "import json,sys; f=json.load(open('$T/noecho.json')); sys.exit(0 if len(f) > 1 else f'without --echo: {f}')" ||
    fail "without --echo the echoes should read as servos (the case --echo is for)"
PTY=$SCAN_PTY

# Exit statuses.
set +e
timeout 60 "$B/arm-scan" --port "$PTY" -q -b 9600 > /dev/null; rc=$?
[ "$rc" = 4 ] || fail "a scan that finds nothing: exit $rc, want 4"
timeout 10 "$B/arm-scan" --port "$PTY" --first-id 9 --last-id 3 2> "$T/e"; rc=$?
[ "$rc" = 2 ] && grep -q "above --last-id" "$T/e" || fail "--first-id above --last-id: exit $rc"
timeout 10 "$B/arm-scan" --port "$T/no-such-port" -q 2> "$T/e"; rc=$?
[ "$rc" = 3 ] || fail "a missing port: exit $rc, want 3: $(cat "$T/e")"
set -e
echo "arm-scan: every servo found at its rate and protocol; options and exit statuses as documented"
