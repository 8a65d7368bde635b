#!/usr/bin/env bash
# Leader and follower over two simulated buses: arm-record --clock monotonic reads the leader (a
# simulated thesis arm moved by a hand, --teach), arm-packet-encode turns each record into its
# timed packet, and arm-send --clock monotonic writes it to the follower (a second simulated arm)
# as soon as it comes, measuring the latency from the leader's read (t=, CLOCK_MONOTONIC) to its
# write. The follower ends where the leader was left, and the latency is printed for every
# record the leader wrote.
set -euo pipefail
source "$(dirname "$0")/sim_lib.sh"

# The hand: servo 1 (joint 1) from 512 to 612 units and servo 4 (joint 3) from 512 to 412
# between 1 and 3 s; RX-64 0.29 deg per unit (data/servos/RX-64.toml): 148.48 -> 177.48 and
# 148.48 -> 119.48 deg; joint angles (raw - 512) x 300 / 1023 (model.cpp): +29.326 and -29.326 deg.
printf '0 1 148.48\n1 1 148.48\n3 1 177.48\n0 4 148.48\n1 4 148.48\n3 4 119.48\n' > "$T/hand.txt"
start_sim leader --model ai-arm --hand "$T/hand.txt"
PA=$PTY
start_sim follower --model ai-arm
PB=$PTY
L=(--latency-ms 100)
set +e
timeout 60 "$B/arm-record" --port "$PA" "${L[@]}" --teach --rate 50 --duration 4 --clock monotonic 2> "$T/rec.err" |
    tee "$T/leader.txt" |
    timeout 60 "$B/arm-packet-encode" --model ai-arm --format hex 2> "$T/enc.err" |
    timeout 60 "$B/arm-send" --input hex --port "$PB" "${L[@]}" --clock monotonic > "$T/send.out" 2> "$T/send.err"
rc=("${PIPESTATUS[@]}")
set -e
[ "${rc[*]}" = "0 0 0 0" ] || fail "pipeline exits ${rc[*]}: $(cat "$T/rec.err" "$T/enc.err" "$T/send.err")"
n=$(wc -l < "$T/leader.txt")
[ "$n" -ge 150 ] || fail "leader records: $n"
# t= is CLOCK_MONOTONIC in ms: far past the 4 s of the run (the machine has been up longer than
# that), increasing by about 20 ms.
awk '{ t = substr($6, 3); if (t < 4000 || (NR > 1 && t <= last)) exit 1; last = t }' "$T/leader.txt" \
    || fail "monotonic t=: $(head -3 "$T/leader.txt")"
grep -q "^arm-send: latency from t= (CLOCK_MONOTONIC) to the write: $n packets, min [0-9.]* ms, median [0-9.]* ms, p99 [0-9.]* ms, max [0-9.]* ms$" \
    "$T/send.err" || fail "latency line for $n packets: $(cat "$T/send.err")"
# Positive: no write comes before the read it carries.
grep -q 'min -' "$T/send.err" && fail "a negative latency: $(cat "$T/send.err")"

# The follower ends where the leader is: give it the time to get to the last goal (at the
# RX-64's 382 deg/s a joint crosses its whole range in under a second), then read both. One
# RX-64 unit, 300 / 1023 = 0.293 deg, is the resolution both share; the follower's goal is the
# leader's raw value back (arm-packet-encode rounds the 3-decimal angle to the same unit).
sleep 1
timeout 60 "$B/arm-record" --port "$PA" "${L[@]}" -q -n 1 > "$T/a.txt"
timeout 60 "$B/arm-record" --port "$PB" "${L[@]}" -q -n 1 > "$T/b.txt"
python3 - "$T/a.txt" "$T/b.txt" "$T/leader.txt" <<'PY' || fail "follower: $(cat "$T/a.txt" "$T/b.txt")"
import sys
a, b = ([float(x) for x in open(f).read().split()[:5]] for f in sys.argv[1:3])
last = [float(x) for x in open(sys.argv[3]).read().splitlines()[-1].split()[:5]]
assert abs(a[0] - 29.326) <= 0.3 and abs(a[2] + 29.326) <= 0.3, a
assert all(abs(x - y) <= 0.3 for x, y in zip(a, last)), (a, last)
assert all(abs(x - y) <= 0.3 for x, y in zip(a, b)), (a, b)
PY
echo "arm-record leader and follower, ai-arm: ok"

# The same for OpenManipulator-X (Protocol 2.0: one FAST_SYNC_READ a sample, one SYNC_WRITE a
# goal): a hand turns joint 1 to 30 deg and joint 3 to -25 deg between 1 and 3 s (the servos'
# degrees from the model's actuators, tests/cli/joint_history.py); the follower's torque goes on
# first, as 2.0 servos rest with it off and a goal does not switch it on.
M=openmanipulator-x
PLAN='{1: [(1.0, 0.0), (3.0, 30.0)], 3: [(1.0, 0.0), (3.0, -25.0)]}'
python3 "$(dirname "$0")/joint_history.py" hand "$B" "${ARM_SRC:?}" "$M" "$PLAN" > "$T/hand2.txt"
start_sim leader2 --model $M --hand "$T/hand2.txt"
PA=$PTY
start_sim follower2 --model $M
PB=$PTY
set +e
{ echo 'torque all on'
  timeout 60 "$B/arm-record" --model $M --port "$PA" "${L[@]}" --teach --rate 50 --duration 4 --clock monotonic 2> "$T/rec2.err" |
      tee "$T/leader2.txt"; } |
    timeout 60 "$B/arm-packet-encode" --model $M --format hex 2> "$T/enc2.err" |
    timeout 60 "$B/arm-send" --model $M --input hex --port "$PB" "${L[@]}" --clock monotonic > "$T/send2.out" 2> "$T/send2.err"
rc=("${PIPESTATUS[@]}")
set -e
[ "${rc[*]}" = "0 0 0" ] || fail "$M: pipeline exits ${rc[*]}: $(cat "$T/rec2.err" "$T/enc2.err" "$T/send2.err")"
n=$(wc -l < "$T/leader2.txt")
[ "$n" -ge 150 ] || fail "$M: leader records: $n"
grep -q "^arm-send: latency from t= (CLOCK_MONOTONIC) to the write: $n packets, min [0-9.]* ms, median [0-9.]* ms, p99 [0-9.]* ms, max [0-9.]* ms$" \
    "$T/send2.err" || fail "$M: latency line for $n packets: $(cat "$T/send2.err")"
grep -q 'min -' "$T/send2.err" && fail "$M: a negative latency: $(cat "$T/send2.err")"
sleep 1
timeout 60 "$B/arm-record" --model $M --port "$PA" "${L[@]}" -q -n 1 > "$T/a2.txt"
timeout 60 "$B/arm-record" --model $M --port "$PB" "${L[@]}" -q -n 1 > "$T/b2.txt"
python3 - "$T/a2.txt" "$T/b2.txt" <<'PY' || fail "$M follower: $(cat "$T/a2.txt" "$T/b2.txt")"
import sys
a, b = ([float(x) for x in open(f).read().split()[:4]] for f in sys.argv[1:3])
# One XM430-W350 unit is 360 / 4096 = 0.088 deg of these joints.
assert abs(a[0] - 30) <= 0.1 and abs(a[2] + 25) <= 0.1, a
assert all(abs(x - y) <= 0.1 for x, y in zip(a, b)), (a, b)
PY
echo "arm-record leader and follower, $M: ok"
