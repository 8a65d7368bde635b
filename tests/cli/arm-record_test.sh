#!/usr/bin/env bash
# arm-record: the simulated thesis arm in this process (--port sim) and over a pty (arm-bus-sim):
# timed joint records that arm-packet-encode reads back, JSON Lines, registry servos in degrees
# by their unit, a record per sample on a pipe at once, SIGINT (130, every record read written),
# a silent servo (4, named with its sample times), the refusals with docs/cli.md's statuses, and
# --teach against a simulated hand (arm-bus-sim --hand): a servo with its torque on holds against
# the hand, with --teach the hand's motion is recorded, and the torque is back on at the end.
set -euo pipefail
source "$(dirname "$0")/sim_lib.sh"
man -l "${ARM_SRC:?}/man/arm-record.1" > /dev/null 2>&1 || fail "man/arm-record.1 does not render"
R() { timeout 60 "$B/arm-record" "$@"; }

# The simulated arm rests at joint zero (sim/model_bus.hpp): five joints of 0, t from 0 in ms,
# each at least a period (20 ms at 50 Hz) after the one before.
expect_rc 0 R --port sim -n 5 -r 50
[ "$(wc -l < "$T/out")" = 5 ] || fail "5 records: $(cat "$T/out")"
grep -qvxE '0\.000 0\.000 0\.000 0\.000 0\.000 t=[0-9]+\.[0-9]{3}' "$T/out" && fail "record shape: $(cat "$T/out")"
head -1 "$T/out" | grep -q ' t=0\.000$' || fail "first t: $(head -1 "$T/out")"
awk '{ sub("t=", "", $6); if (NR > 1 && $6 - last < 20) exit 1; last = $6 }' "$T/out" || fail "times: $(cat "$T/out")"
grep -q '^arm-record: 5 samples of 5 joints in [0-9.]* s: [0-9.]* Hz achieved of 50.00 Hz; missed sample times: ' "$T/err" \
    || fail "summary: $(cat "$T/err")"
# The records are what arm-packet-encode reads (docs/cli.md): one timed packet line each.
"$B/arm-packet-encode" --model ai-arm --format hex < "$T/out" > "$T/hex" || fail "arm-packet-encode refused the records"
[ "$(grep -c ' t=' "$T/hex")" -ge 5 ] || fail "timed packets: $(cat "$T/hex")"

# JSON Lines: t_ms and the five joints.
expect_rc 0 R --port sim -n 3 --json --precision 2
python3 - "$T/out" <<'PY' || fail "json: $(cat "$T/out")"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert len(rows) == 3 and rows[0]["t_ms"] == 0 and all(r["q"] == [0, 0, 0, 0, 0] for r in rows), rows
assert rows[1]["t_ms"] > rows[0]["t_ms"], rows
PY

# Registry servos without an arm: the XM430-W350 rests at 2048 x 0.088 = 180.224 deg, the RX-64
# at 512 x 0.29 = 148.48 deg (servo_bus.hpp; units from data/servos).
expect_rc 0 R --port sim --servos XM430-W350:1-2,RX-64:7 -n 2
[ "$(head -1 "$T/out")" = '180.224 180.224 148.480 t=0.000' ] || fail "servos: $(cat "$T/out")"
expect_rc 0 R --port sim --servos XM430-W350:1 --rad -n 1
[ "$(cat "$T/out")" = '3.146 t=0.000' ] || fail "--rad: 180.224 deg is 3.1455 rad: $(cat "$T/out")"

# On a pipe each record leaves at once: the first line arrives while arm-record still runs.
python3 - "$B/arm-record" <<'PY' || fail "records on a pipe are not flushed one by one"
import select, signal, subprocess, sys
p = subprocess.Popen([sys.argv[1], "--port", "sim", "--rate", "20"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
ready, _, _ = select.select([p.stdout], [], [], 10)
assert ready, "no record within 10 s"
line = p.stdout.readline()
assert line.endswith(b"t=0.000\n"), line
assert p.poll() is None, "arm-record ended"
p.send_signal(signal.SIGINT)
assert p.wait(10) == 130
PY

# stopped_by SIG STATUS NAME: a recording stopped by SIG after 1 s exits STATUS with its records
# ($T/NAME.out, at least two) and the summary ($T/NAME.err).
stopped_by() {
    timeout 60 "$B/arm-record" --port sim --rate 100 > "$T/$3.out" 2> "$T/$3.err" &
    local pid=$! rc
    sleep 1
    kill -"$1" "$pid"
    set +e; wait "$pid"; rc=$?; set -e
    [ "$rc" = "$2" ] || fail "SIG$1: exit $rc: $(cat "$T/$3.err")"
    [ "$(wc -l < "$T/$3.out")" -ge 2 ] || fail "SIG$1: records: $(cat "$T/$3.out")"
    grep -q '^arm-record: [0-9]* samples of 5 joints' "$T/$3.err" || fail "SIG$1: summary: $(cat "$T/$3.err")"
}

# SIGINT: 130, every record read written whole, and the summary.
stopped_by INT 130 int
grep -qvxE '(0\.000 ){5}t=[0-9]+\.[0-9]{3}' "$T/int.out" && fail "SIGINT: a cut record: $(tail -2 "$T/int.out")"

# SIGHUP (a dropped session): 129, the records and the summary, as for SIGINT.
stopped_by HUP 129 hup

# Refusals (docs/cli.md): usage 2, a port that cannot be opened 3.
expect_rc 2 R --port sim --servos XM430-W350:1@57600 -n 1
grep -q -- '@BAUD (57600 bit/s for XM430-W350): one port has one rate, give --baud' "$T/err" || fail "@BAUD: $(cat "$T/err")"
expect_rc 2 R --port sim --keep-limp
grep -q -- '--keep-limp goes with --teach' "$T/err" || fail "--keep-limp: $(cat "$T/err")"
expect_rc 2 R --port sim --model dc-arm -n 1
grep -q 'no Dynamixel servos' "$T/err" || fail "dc-arm: $(cat "$T/err")"
expect_rc 2 R --port sim --servos XM999:1 -n 1
grep -q -- '--servos' "$T/err" || fail "bad --servos: $(cat "$T/err")"
expect_rc 2 R --port sim --servos XM430-W350:1 --model ai-arm -n 1
expect_rc 2 R --port sim --servos XM430-W350:1 --protocol dxl1 -n 1
grep -q 'speaks Protocol 2.0, not --protocol dxl1' "$T/err" || fail "--protocol: $(cat "$T/err")"
expect_rc 2 R --port sim --rate 0 -n 1
expect_rc 3 R --port "$T/no-such-port" -n 1
[ ! -s "$T/out" ] || fail "nothing on stdout after a failed open"

# A servo that does not answer (arm-bus-sim --dead 4): no record, exit 4, the id and the times named.
start_sim dead --model ai-arm --dead 4
expect_rc 4 R --port "$PTY" --latency-ms 100 --retries 0 -n 3 -r 10
[ ! -s "$T/out" ] || fail "records without joint 3: $(cat "$T/out")"
grep -q '3 samples of 5 joints.*; id 4 gave no position at 3 of them: ' "$T/err" || fail "dead servo: $(cat "$T/err")"
# Three samples in a row: one run, though each waited out its timeout (monitor/time_runs.hpp).
grep -qE 'id 4 gave no position at 3 of them: 0\.\.[0-9.]+ ms \(3\);' "$T/err" || fail "dead servo's runs: $(cat "$T/err")"
# What went wrong, said once at the first sample (not once a sample) and counted in the summary.
[ "$(grep -c '^arm-record: sample at .*no reply from id 4' "$T/err")" = 1 ] || fail "the problem said once: $(cat "$T/err")"
grep -q '^arm-record: sample at 0.000 ms: ' "$T/err" || fail "the first problem's time: $(cat "$T/err")"
grep -qE '; problems: .*no reply from id 4.* \(3 samples\)$' "$T/err" || fail "problems in the summary: $(cat "$T/err")"
kill "$SIM_PID"

# --teach against a hand. Joint 1 is servo 1: raw = 512 + 1023/300 x angle (model.cpp), and the
# registry's 0.29 deg per unit (data/servos/RX-64.toml) puts 512 at 148.48 deg and 612 at 177.48
# deg, joint angles 0 and (612 - 512) x 300 / 1023 = 29.326 deg; 562 is 162.98 deg, joint 1 at
# 50 x 300 / 1023 = 14.663 deg. Each check has its own simulator, started when the check needs
# it, so that no check depends on how long the ones before it took on a loaded machine.
S() { timeout 60 "$B/arm-servo" --port "$PTY" --latency-ms 100 -b 1000000 "$@"; }
# seconds_since T: the time since T (date +%s.%N) [s].
seconds_since() { python3 -c "import sys, time; print(time.time() - float(sys.argv[1]))" "$1"; }
# wait_past T S: until S seconds have passed since T.
wait_past() { until python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) > float(sys.argv[2]) else 1)" "$(seconds_since "$1")" "$2"; do sleep 0.1; done; }

# Torque on holds against the hand: the hand takes servo 1 from 512 to 612 in the first 2 s and
# holds it there. Switched on (before the hand moves or while it does: a 1.0 servo then drives
# back to its goal, 512, in 100 / 1309 units/s = 76 ms), the servo reads 512 once the hand is
# at 612 (after 2.5 s) and the drive is over (0.5 s after the switch), whenever that was.
printf '0 1 148.48\n2 1 177.48\n' > "$T/hold-hand.txt"
start_sim hold --model ai-arm --hand "$T/hold-hand.txt"
started=$(date +%s.%N)
expect_rc 0 S -i 1 set torque_enable 1
on=$(date +%s.%N)
wait_past "$started" 2.5
wait_past "$on" 0.5
expect_rc 0 R --port "$PTY" --latency-ms 100 -n 1
awk '{ exit !($1 > -0.3 && $1 < 0.3) }' "$T/out" || fail "torque on does not hold against the hand: $(cat "$T/out")"
kill "$SIM_PID"

# --teach records the hand's motion: a simulator whose hand has servo 1 at 612 (29.326 deg) from
# its start, holds it there until 8 s and brings it to 562 (14.663 deg) from 8 to 10 s. The
# recording starts as soon as the simulator is up (well before 8 s) and lasts 12 s (past 10 s):
# the torque off, the hand has it at 612 at once, then the whole ramp, then 562.
printf '0 1 177.48\n8 1 177.48\n10 1 162.98\n' > "$T/hand.txt"
start_sim teach --model ai-arm --hand "$T/hand.txt"
expect_rc 0 R --port "$PTY" --latency-ms 100 --teach -r 20 --duration 12
cp "$T/out" "$T/teach.out"
python3 - "$T/teach.out" <<'PY' || fail "teach: $(cat "$T/teach.out")"
import sys
q1 = [float(l.split()[0]) for l in open(sys.argv[1])]
assert len(q1) >= 70, len(q1)
# One RX-64 unit is 300 / 1023 = 0.293 deg of the joint: the simulator's resolution.
assert abs(q1[0] - 29.326) <= 0.3, q1[:3]
# A ramp over 2 s at 20 Hz, not a jump: many samples on the way.
assert sum(1 for q in q1 if 16 < q < 28) >= 20, q1
assert abs(q1[-1] - 14.663) <= 0.3, q1[-3:]
assert all(b <= a + 0.3 for a, b in zip(q1, q1[1:])), "not monotone"
PY
grep -q '^arm-record: [0-9]* samples of 5 joints' "$T/err" || fail "teach summary: $(cat "$T/err")"
# The torque is back on on every servo, and id 1's goal is where the hand left it (562).
for id in 1 2 3 4 5 6 7; do
    expect_rc 0 S -i "$id" get torque_enable
    grep -q '^torque_enable = 1' "$T/out" || fail "id $id torque after --teach: $(cat "$T/out")"
done
expect_rc 0 S -i 1 get goal_position
grep -q '^goal_position = 562' "$T/out" || fail "goal after --teach: $(cat "$T/out")"
# --keep-limp leaves it off.
expect_rc 0 R --port "$PTY" --latency-ms 100 --teach --keep-limp -n 1
expect_rc 0 S -i 1 get torque_enable
grep -q '^torque_enable = 0' "$T/out" || fail "--keep-limp: $(cat "$T/out")"

# A bad hand file: the line and the problem, exit 2.
printf '0 1 148.48\n1 1 nan\n' > "$T/bad-hand.txt"
expect_rc 2 "$B/arm-bus-sim" --model ai-arm --hand "$T/bad-hand.txt"
grep -q "line 2: " "$T/err" || fail "bad hand file: $(cat "$T/err")"
printf '0 9 10\n' > "$T/bad-hand.txt"
expect_rc 2 "$B/arm-bus-sim" --model ai-arm --hand "$T/bad-hand.txt"
grep -q "line 1: id 9 is no simulated Dynamixel servo" "$T/err" || fail "hand id: $(cat "$T/err")"

# --teach past a position limit: an XM430-W350 with max_position_limit 3000 (264 deg), which the
# hand holds at 300 deg (300 / 0.088 = 3409.09: raw 3409) from the start. Back on, the goal is
# clamped to 3000 (a goal of 3409 would get the data limit error and leave the torque off), said
# on stderr, and the torque is on.
printf '0 1 300\n' > "$T/far-hand.txt"
start_sim far --servos XM430-W350:1 --hand "$T/far-hand.txt"
expect_rc 0 S -i 1 set max_position_limit 3000
expect_rc 0 R --port "$PTY" --latency-ms 100 --servos XM430-W350:1 --teach -n 3
grep -q '^299.992 t=' "$T/out" || fail "past the limit: the hand's 3409 x 0.088 = 299.992 deg: $(cat "$T/out")"
grep -q -- '--teach: id 1: present_position 3409 is outside min_position_limit ~ max_position_limit (0 ~ 3000): goal_position clamped from 3409 to 3000' "$T/err" \
    || fail "clamp not said: $(cat "$T/err")"
expect_rc 0 S -i 1 get torque_enable
grep -q '^torque_enable = 1' "$T/out" || fail "torque after a clamped --teach: $(cat "$T/out")"
# Velocity mode: goal_position would hold nothing; --teach is refused (1) before any torque is
# switched off (the servo's torque, on at goal_velocity 0, stays on) with the mode named.
expect_rc 0 S -i 1 set torque_enable 0
expect_rc 0 S -i 1 set operating_mode 1
expect_rc 0 S -i 1 set torque_enable 1
# Refused before anything was sent: 1, as arm-servo's refusals (docs/cli.md, Exit statuses).
expect_rc 1 R --port "$PTY" --latency-ms 100 --servos XM430-W350:1 --teach -n 3
grep -q -- '--teach: id 1 is in velocity mode (operating_mode 1), where goal_position does not hold it' "$T/err" \
    || fail "velocity mode: $(cat "$T/err")"
[ ! -s "$T/out" ] || fail "records after a refused --teach: $(cat "$T/out")"
expect_rc 0 S -i 1 get torque_enable
grep -q '^torque_enable = 1' "$T/out" || fail "a refused --teach switched the torque off: $(cat "$T/out")"
kill "$SIM_PID"
# A failed start (arm-bus-sim --dead 2): --teach exits 4 naming id 2, and id 1, its torque on
# before, has it on after (a start that fails leaves no servo limp; torque.hpp's start_teaching,
# whose part-way failure the unit test Torque.AFailedStartPutsTheTorqueBackOn shows).
start_sim deadteach --servos XM430-W350:1-2 --dead 2
expect_rc 0 S -i 1 set torque_enable 1
expect_rc 4 R --port "$PTY" --latency-ms 100 --retries 0 --servos XM430-W350:1-2 --teach -n 3
grep -q -- '--teach: .*id 2' "$T/err" || fail "dead servo at --teach: $(cat "$T/err")"
[ ! -s "$T/out" ] || fail "records after a failed --teach start: $(cat "$T/out")"
expect_rc 0 S -i 1 get torque_enable
grep -q '^torque_enable = 1' "$T/out" || fail "a failed --teach start left id 1 limp: $(cat "$T/out")"
kill "$SIM_PID"
echo "arm-record: ok"
