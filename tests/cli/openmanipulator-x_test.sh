#!/usr/bin/env bash
# ROBOTIS OpenManipulator-X end to end (issue 15's acceptance), the built-in model on its
# simulated Protocol 2.0 servos (XM430-W350, ids 11-14, gripper 15): a target from arm-fk of
# chosen joints, solved by arm-ik (numeric, position + approach axis), timed by arm-traj, drawn
# by arm-plot, encoded by arm-packet-encode and sent by arm-send --port sim, whose read-back must
# put each servo where the chosen joints are. Raw positions 2048 + deg x 4096/360 (e-manual
# xm430-w350.md, Goal Position(116): 4,096 units a turn; joint angle 0 at 2,048, the model's
# zero_units).
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
fail() { echo "FAIL: $*" >&2; exit 1; }
for t in arm-fk arm-ik arm-traj arm-plot arm-packet-encode arm-send; do [ -x "$BIN/$t" ] || fail "$t not built"; done
M=openmanipulator-x
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# The target: the tool point and approach axis (the pose's third column) of q = 30 -20 45 10.
pose=$("$BIN/arm-fk" --model $M --pose 30 -20 45 10) || fail "arm-fk: exit $?"
target=$(python3 -c 'import sys; v=[float(x) for x in sys.argv[1].split()]; print(v[3], v[7], v[11], v[2], v[6], v[10])' "$pose")
# Numeric IK from the zero seed; the arm's approach axis lies in its vertical plane, so position
# + approach is five conditions four joints can meet (docs/kinematics.md).
"$BIN/arm-ik" --model $M --task approach $target > "$tmp/q" || fail "arm-ik: exit $?: $target"
python3 - "$tmp/q" <<'PY' || fail "arm-ik's answer is not the chosen joints: $(cat "$tmp/q")"
import sys
q = [float(x) for x in open(sys.argv[1]).read().split("#")[0].split()]
assert len(q) == 4 and all(abs(a - b) < 0.01 for a, b in zip(q, [30, -20, 45, 10])), q
PY

# Timed samples from rest to the answer and the gripper closed, at 20 Hz: four joints a sample.
{ sed 's/#.*//; s/^/move /' "$tmp/q"; echo 'gripper close'; } | "$BIN/arm-traj" --model $M --rate 20 > "$tmp/samples" ||
  fail "arm-traj: exit $?"
awk '/t=/ && $1 != "gripper" && NF != 5 { bad = 1 } END { exit bad }' "$tmp/samples" || fail "a sample without 4 joints: $(head -2 "$tmp/samples")"
"$BIN/arm-plot" --model $M -o "$tmp/plot.svg" < "$tmp/samples" || fail "arm-plot: exit $?"
grep -q '<svg' "$tmp/plot.svg" && grep -q '</svg>' "$tmp/plot.svg" || fail "arm-plot wrote no SVG"

# The servos rest with the torque off: on first, then the timed packets, then read back.
{ echo 'torque all on'; cat "$tmp/samples"; } | "$BIN/arm-packet-encode" --model $M --format hex > "$tmp/hex" ||
  fail "arm-packet-encode: exit $?"
"$BIN/arm-send" --port sim --model $M --input hex --read-back < "$tmp/hex" > "$tmp/out" 2> "$tmp/err" ||
  fail "arm-send --port sim: exit $?: $(cat "$tmp/err")"
# 30 deg: 2048 + 341.33 -> 2389; -20: 2048 - 227.56 -> 1820; 45: 2048 + 512 = 2560;
# 10: 2048 + 113.78 -> 2162 (one unit of slack for IK's last digits).
python3 - "$tmp/out" <<'PY' || fail "read-back: $(grep present_position "$tmp/out")"
import re, sys
got = {int(i): int(v) for i, v in re.findall(r"^id (\d+) present_position (-?\d+) ", open(sys.argv[1]).read(), re.M)}
for ident, want in ((11, 2389), (12, 1820), (13, 2560), (14, 2162)):
    assert abs(got[ident] - want) <= 1, (ident, got.get(ident), want)
assert 15 in got, "no gripper read back"
PY
echo "OpenManipulator-X end to end: ok"
