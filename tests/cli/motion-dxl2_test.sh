#!/usr/bin/env bash
# CLI test of a Protocol 2.0 arm model (issue 15): tests/data/arm4-dxl2.toml, four XM430-W350
# joints (ids 11-14) and a gripper (15). arm-traj | arm-packet-encode --format hex | arm-send
# --port sim moves the simulated servos (each its registry model, the X series' motion), whose
# present positions are read back; arm-packet-decode shows the joint targets; arm-send refuses a
# goal outside a joint's limits. Raw positions: 2048 + deg x 4096/360 (xm430-w350.md, Goal
# Position(116): 4096 units a turn; joint angle 0 at 2048, the model's zero_units).
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
SRC=${ARM_SRC:?ARM_SRC not set}
fail() { echo "FAIL: $*" >&2; exit 1; }
for t in arm-traj arm-packet-encode arm-packet-decode arm-send; do [ -x "$BIN/$t" ] || fail "$t not built"; done
M="$SRC/tests/data/arm4-dxl2.toml"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# The pipeline: torque on (the servos rest torque off), then a timed move and the gripper.
{ echo 'torque all on'; printf 'move 30 -20 45 10\ngripper close\n' | "$BIN/arm-traj" --model "$M" --rate 20; } |
  "$BIN/arm-packet-encode" --model "$M" --format hex > "$tmp/hex" || fail "arm-traj | arm-packet-encode: exit $?"
grep -q ' t=' "$tmp/hex" || fail "no timed packet lines: $(head -3 "$tmp/hex")"
"$BIN/arm-send" --port sim --model "$M" --input hex --read-back < "$tmp/hex" > "$tmp/out" 2> "$tmp/err" ||
  fail "arm-send --port sim: exit $?: $(cat "$tmp/err")"
# Each joint where the move sent it: 30 deg: 2048 + 341.3 -> 2389; -20: 2048 - 227.6 -> 1820;
# 45: 2048 + 512 = 2560; 10: 2048 + 113.8 -> 2162; the gripper closed at -10 deg: 2048 - 113.8 -> 1934.
for want in "id 11 present_position 2389 " "id 12 present_position 1820 " "id 13 present_position 2560 " \
            "id 14 present_position 2162 " "id 15 present_position 1934 "; do
  grep -q "^$want" "$tmp/out" || fail "read-back lacks '$want': $(grep present_position "$tmp/out")"
done

# arm-packet-decode with the model: the joint targets of a SYNC_WRITE (90 deg = 3072 -> 90.000;
# speed=30 deg/s -> profile_velocity 30 / 1.374 -> 22).
out=$("$BIN/arm-packet-encode" --model "$M" 'move 90 0 0 0 speed=30' | "$BIN/arm-packet-decode" --model "$M")
grep -q "11:profile_velocity=22 (5.0 rpm) goal_position=3072" <<< "$out" || fail "decode fields: '$out'"
grep -q "targets: q1=90.000 q2=0.000 q3=0.000 q4=0.000 deg" <<< "$out" || fail "decode targets: '$out'"
out=$("$BIN/arm-packet-encode" --model "$M" 'move 90 0 0 0' | "$BIN/arm-packet-decode" --model "$M" --json)
python3 -c 'import json,sys; o=json.loads(sys.argv[1]); assert o["targets"]["q"] == [90, 0, 0, 0], o' "$out" ||
  fail "decode --json targets: '$out'"

# A raw goal outside joint 1's limits (-160..160 deg): 4000 = (4000 - 2048) / 11.378 = 171.562 deg.
# arm-packet-encode --model refuses it as a record; a packet made without the arm is refused by
# arm-send's guard (exit 1, nothing sent), --dry-run too.
err=$("$BIN/arm-packet-encode" --model "$M" 'write 11 goal_position 4000' 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && grep -q "joint 1 (joint1) = 171.562 deg is outside its limits -160.0..160.0 deg" <<< "$err" ||
  fail "encode of a goal outside the limits: exit $rc, '$err'"
"$BIN/arm-packet-encode" --protocol dxl2 --servo XM430-W350 'write 11 goal_position 4000' > "$tmp/bad" || fail "raw encode: exit $?"
for extra in "--port sim" "--dry-run"; do
  err=$("$BIN/arm-send" $extra --model "$M" < "$tmp/bad" 2>&1 >/dev/null); rc=$?
  [ $rc -eq 1 ] && grep -q "arm-send: packet 1: .*joint 1 (joint1) goal 171.562 deg is outside its limits -160.0..160.0 deg (refused; --unsafe sends it)" <<< "$err" ||
    fail "arm-send $extra of a goal outside the limits: exit $rc, '$err'"
done
# Inside the limits the same kind of packet goes through: 2048 (0 deg) to id 11, answered.
"$BIN/arm-packet-encode" --protocol dxl2 --servo XM430-W350 'write 11 goal_position 2048' |
  "$BIN/arm-send" --port sim --model "$M" > "$tmp/ok" || fail "arm-send of a goal inside the limits: exit $?"
grep -q "targets: q1=0.000 deg" "$tmp/ok" || fail "arm-send's request line lacks the target: $(cat "$tmp/ok")"
# --port sim:FILE names the 2.0 model as well.
echo 'ping 11' | "$BIN/arm-packet-encode" --model "$M" | "$BIN/arm-send" --port "sim:$M" > "$tmp/ping" ||
  fail "arm-send --port sim:FILE ping: exit $?"
grep -q "^#1 < dxl2 status id=11" "$tmp/ping" || fail "ping 11 on sim:FILE: $(cat "$tmp/ping")"
# --sequential follows 1.0 and DC arms only: a usage error, said so.
err=$(echo 'move 0 0 0 0' | "$BIN/arm-packet-encode" --model "$M" | "$BIN/arm-send" --port sim --model "$M" --sequential 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "speaks Protocol 2.0" <<< "$err" || fail "--sequential on a 2.0 model: exit $rc, '$err'"
# arm-bus-sim --model serves the 2.0 model's servos on a pty: each joint's XM430-W350 at its id
# (14: joint 4; 15: the gripper) answers a PING; id 1 is no servo there.
timeout 60 "$BIN/arm-bus-sim" -q --model "$M" > "$tmp/sim.out" 2> "$tmp/sim.err" &
sim=$!
trap 'kill $sim 2>/dev/null; rm -rf "$tmp"' EXIT
for _ in $(seq 100); do [ -s "$tmp/sim.out" ] && break; sleep 0.05; done
pty=$(head -1 "$tmp/sim.out")
[ -n "$pty" ] || fail "arm-bus-sim --model printed no pty: $(cat "$tmp/sim.err")"
"$BIN/arm-packet-encode" --model "$M" 'ping 14' 'ping 15' | "$BIN/arm-send" --port "$pty" --model "$M" > "$tmp/pty" ||
  fail "ping over the pty: exit $?"
grep -q "^#1 < dxl2 status id=14" "$tmp/pty" && grep -q "^#2 < dxl2 status id=15" "$tmp/pty" || fail "pty pings: $(cat "$tmp/pty")"
"$BIN/arm-packet-encode" --model "$M" 'ping 1' | "$BIN/arm-send" --port "$pty" --model "$M" --retries 0 > /dev/null 2>&1; rc=$?
[ $rc -eq 4 ] || fail "ping 1 (no such servo) over the pty: exit $rc, want 4"
kill $sim 2>/dev/null
echo "Protocol 2.0 arm model: ok"
