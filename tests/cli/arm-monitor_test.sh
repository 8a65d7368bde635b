#!/usr/bin/env bash
# arm-monitor against arm-bus-sim --servos over a pty: the live view under a real terminal (tmux:
# capture-pane shows the table in 80 columns, an injected overheating error by name on its servo
# only, and 'q' quits with status 0), plain lines and CSV / JSON Lines logs when stdout is no
# terminal, a position set with arm-servo shown as arm-servo reads it, SIGINT (130, with the
# summary), and the refusals with docs/cli.md's statuses.
set -euo pipefail
source "$(dirname "$0")/sim_lib.sh"
command -v tmux > /dev/null || fail "tmux is not installed (scripts/setup installs it)"
man -l "${ARM_SRC:?}/man/arm-monitor.1" > /dev/null 2>&1 || fail "man/arm-monitor.1 does not render"

# Id 2 overheats from 6 s after the simulator starts; the others stay well.
started=$(date +%s.%N)
start_sim mon --servos 'XM430-W350:1-3,XL330-M288:5,RX-64:7' --fault '2:overheating@6'
# A generous latency margin: on a loaded machine the simulator's process can be kept waiting.
M() { timeout 60 "$B/arm-monitor" --port "$PTY" --latency-ms 100 "$@"; }

# Plain lines: stdout is a file here. A scan finds all five; 2 refreshes, 5 lines each, in id order.
expect_rc 0 M -n 2 -r 20 --log "$T/log.csv"
[ "$(wc -l < "$T/out")" = 10 ] || fail "plain lines: $(cat "$T/out")"
[ "$(cut -d' ' -f2 "$T/out" | head -5 | tr '\n' ' ')" = 'id=1 id=2 id=3 id=5 id=7 ' ] || fail "order: $(cat "$T/out")"
# At rest in the middle of the span: 2048 ticks x 0.088 deg = 180.224 deg (XM430-W350 page); the
# RX-64 at 512 x 0.29 deg = 148.48 deg; the XM430 reports current in mA, the RX-64 load in %.
grep -q '^t_ms=[0-9.]* id=1 model=XM430-W350 state=ok position=180.22 deg velocity=0.00 rpm current=0.0 mA voltage=[0-9.]* V temperature=[0-9]* degC moving=0 errors=' "$T/out" \
    || fail "XM430 line: $(head -1 "$T/out")"
grep -q ' id=7 model=RX-64 state=ok position=148.48 deg .* load=0.0 % ' "$T/out" || fail "RX-64 line: $(cat "$T/out")"
# Only while the fault's time is surely ahead (a loaded machine may take longer to get here).
if python3 -c "import sys, time; sys.exit(0 if time.time() - float(sys.argv[1]) < 5 else 1)" "$started"; then
    grep -q ' id=2 .* errors=none$' "$T/out" || fail "id 2 before its fault: $(cat "$T/out")"
fi
# The CSV: a header and 10 rows, each as many fields as the header.
head -1 "$T/log.csv" | grep -q '^t_ms,id,model,state,position\[deg\],velocity\[rpm\],current\[mA\],load\[%\],voltage\[V\],temperature\[degC\],moving,hardware_error,errors$' \
    || fail "csv header: $(head -1 "$T/log.csv")"
[ "$(wc -l < "$T/log.csv")" = 11 ] || fail "csv rows: $(cat "$T/log.csv")"
[ "$(awk -F, '{print NF}' "$T/log.csv" | sort -u)" = 13 ] || fail "csv fields: $(cat "$T/log.csv")"
# Missed refreshes depend on the machine's load (the simulator can be kept off the CPU): not here.
grep -q 'arm-monitor: 2 refreshes of 5 servos in .* [0-9]* missed, 0 samples without a reply' "$T/err" || fail "summary: $(cat "$T/err")"

# --id: only those, each identified by a PING; one that is not there is said and skipped.
expect_rc 0 M -n 1 -i 1,9 --log "$T/log.jsonl"
[ "$(wc -l < "$T/out")" = 1 ] && grep -q ' id=1 ' "$T/out" || fail "--id: $(cat "$T/out")"
grep -q 'no servo answers a PING at id 9' "$T/err" || fail "--id 9: $(cat "$T/err")"
python3 - "$T/log.jsonl" <<'PY' || fail "jsonl: $(cat "$T/log.jsonl")"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert len(rows) == 1 and rows[0]["id"] == 1 and rows[0]["model"] == "XM430-W350", rows
assert rows[0]["position"] == {"raw": 2048, "value": 180.22, "unit": "deg"}, rows[0]
assert rows[0]["errors"] in ("none",), rows[0]
PY
expect_rc 4 M -n 1 -i 9
grep -q 'no servo answers on' "$T/err" || fail "nobody: $(cat "$T/err")"

# A position set with arm-servo: the monitor shows what arm-servo reads back. 3072 ticks x 0.088
# = 270.336 deg.
S() { timeout 60 "$B/arm-servo" --port "$PTY" --latency-ms 100 -b 1000000 "$@"; }
expect_rc 0 S -i 3 set torque_enable 1
expect_rc 0 S -i 3 set goal_position 3072
for _ in $(seq 50); do
    expect_rc 0 S -i 3 get moving
    [ "$(cat "$T/out")" = 'moving = 0' ] && break
    sleep 0.1
done
expect_rc 0 M -n 1 -i 3
grep -q ' id=3 .* position=270.34 deg .* moving=0 ' "$T/out" || fail "moved: $(cat "$T/out")"

# The live view under a terminal of 80 x 24: the table, the fault on id 2 only, 'q' quits with 0.
tmux_sock="$T/tmux.sock"
tm() { tmux -S "$tmux_sock" "$@"; }
PIDS+=("$(tm -f /dev/null new-session -d -P -F '#{pid}' -s mon -x 80 -y 24 \
    "'$B/arm-monitor' --port '$PTY' --latency-ms 100 --rate 10 -q; echo \"rc=\$?\" > '$T/tmux.rc'; sleep 30")")
screen=""
for _ in $(seq 200); do
    screen=$(tm capture-pane -p -J -t mon)  # -J: a line the terminal wrapped comes back whole
    grep -q '^  2 XM430-W350 .* overheating *$' <<< "$screen" && break
    sleep 0.1
done
grep -q '^  2 XM430-W350 .* overheating *$' <<< "$screen" || fail "no overheating on screen: $screen"
grep -q '^ ID MODEL .*ERRORS$' <<< "$screen" || fail "titles: $screen"
grep -q '^arm-monitor .* bit/s .* Hz .* missed' <<< "$screen" || fail "status line: $screen"
for id in 1 3 5 7; do
    grep -q "^  $id [A-Z0-9-]* .* none *\$" <<< "$screen" || fail "id $id is not well on screen: $screen"
done
awk 'length > 80 { bad = 1 } END { exit bad }' <<< "$screen" || fail "wider than 80 columns: $screen"
grep -q '^  3 XM430-W350    270.34 ' <<< "$screen" || fail "id 3's position on screen: $screen"
tm send-keys -t mon q
for _ in $(seq 100); do [ -s "$T/tmux.rc" ] && break; sleep 0.1; done
[ "$(cat "$T/tmux.rc" 2>/dev/null)" = 'rc=0' ] || fail "q: $(cat "$T/tmux.rc" 2>/dev/null)"
tm kill-server 2> /dev/null || true

# SIGINT: the refresh under way finishes, the log is flushed, the summary said, status 130.
"$B/arm-monitor" --port "$PTY" --latency-ms 100 -r 50 -i 1 --log "$T/int.csv" > "$T/int.out" 2> "$T/int.err" &
pid=$!
# Once it is watching (its first line is out), so that SIGINT meets the loop, not the start-up.
for _ in $(seq 200); do [ -s "$T/int.out" ] && break; sleep 0.05; done
[ -s "$T/int.out" ] || fail "SIGINT run: no sample: $(cat "$T/int.err")"
sleep 0.3
kill -INT "$pid"
set +e
wait "$pid"
rc=$?
set -e
[ "$rc" = 130 ] || fail "SIGINT: exit $rc: $(cat "$T/int.err")"
grep -q 'refreshes of 1 servo' "$T/int.err" || fail "SIGINT summary: $(cat "$T/int.err")"
[ "$(wc -l < "$T/int.csv")" -eq "$(($(wc -l < "$T/int.out") + 1))" ] || fail "the log lost samples at SIGINT"

# A reader that goes away: arm-monitor stops (3, a failed write) instead of running on.
set +e
timeout 30 "$B/arm-monitor" --port "$PTY" --latency-ms 100 -r 50 -i 1 -q 2> "$T/pipe.err" | head -1 > /dev/null
rc=${PIPESTATUS[0]}
set -e
[ "$rc" = 3 ] || fail "a closed pipe: exit $rc (124: it ran on): $(cat "$T/pipe.err")"

# Refusals: bad options (2), a port that is not there (3).
expect_rc 2 "$B/arm-monitor" --port "$PTY" --rate 0
expect_rc 2 "$B/arm-monitor" --port "$PTY" --protocol 2 -i 253
grep -q 'id 253 is no Protocol 2.0 id' "$T/err" || fail "253: $(cat "$T/err")"
expect_rc 2 "$B/arm-monitor" --port "$PTY" --log "$T/no/such/dir/log.csv"
grep -q "log '.*no/such/dir/log.csv'" "$T/err" || fail "log: $(cat "$T/err")"
expect_rc 3 "$B/arm-monitor" --port "$T/no-such-port" -i 1
echo "arm-monitor: ok"
