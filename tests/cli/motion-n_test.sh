#!/usr/bin/env bash
# CLI test of motion records of n joints (issues 14, 15): arm models of 4 and 6 joints on
# Protocol 1.0 (tests/data/arm4-dxl1.toml, arm6-dxl1.toml) through arm-traj, arm-packet-encode,
# arm-packet-decode, arm-send --port sim and arm-plot; records of the wrong shape refused with the
# line named. Every expected value is worked by hand below from the model files.
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
SRC=${ARM_SRC:?ARM_SRC not set}
fail() { echo "FAIL: $*" >&2; exit 1; }
for t in arm-traj arm-packet-encode arm-packet-decode arm-send arm-plot; do [ -x "$BIN/$t" ] || fail "$t not built"; done
M4="$SRC/tests/data/arm4-dxl1.toml"; M6="$SRC/tests/data/arm6-dxl1.toml"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# arm-traj, 4 joints: joint 1 through 10 deg at 10 deg/s and 20 deg/s²: 0.5 s up (2.5 deg),
# 0.5 s cruise (5 deg), 0.5 s down (2.5 deg) = 1.5 s; at 2 Hz the samples are 2.5, 7.5, 10.
out=$(echo 'move 10 0 0 0' | "$BIN/arm-traj" --model "$M4" --max-speed 10 --max-accel 20 --rate 2) || fail "arm-traj 4: exit $?"
want=$'2.500 0.000 0.000 0.000 t=500\n7.500 0.000 0.000 0.000 t=1000\n10.000 0.000 0.000 0.000 t=1500'
[ "$out" = "$want" ] || fail "arm-traj 4 joints: got '$out', want '$want'"
# A record of the thesis arms' 5 angles is not one of this model's: the line, the shape expected.
err=$(printf 'move 1 2 3 4\nmove 1 2 3 4 5\n' | "$BIN/arm-traj" --model "$M4" 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] || fail "arm-traj 5 angles on 4 joints: exit $rc, want 1"
[ "$err" = "arm-traj: line 2: expected 4 joint angles q1 q2 q3 q4, got 5" ] || fail "arm-traj 5 angles: '$err'"
err=$(echo 'joint 5 10' | "$BIN/arm-traj" --model "$M4" 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && [ "$err" = "arm-traj: line 1: '5' is not a joint (expected 1..4)" ] || fail "joint 5 on 4 joints: exit $rc, '$err'"
err=$("$BIN/arm-traj" --model "$M4" --from 1 2 3 < /dev/null 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q -- "--from: model arm4-dxl1 has 4 joints, --from gives 3 values" <<< "$err" || fail "--from 3 of 4: exit $rc, '$err'"
# --from of the model's n joints: joint 2 from 5 deg to 0 (the others stay where --from put them);
# at 10 deg/s and 20 deg/s² speeding up to 10 deg/s covers 10² / (2 x 20) = 2.5 deg, so 5 deg is
# 0.5 s up and 0.5 s down: the last sample at t = 1000 ms.
out=$(echo 'joint 2 0' | "$BIN/arm-traj" --model "$M4" --from 1 5 3 4 --max-speed 10 --max-accel 20 --rate 2 | tail -1)
[ "$out" = "1.000 0.000 3.000 4.000 t=1000" ] || fail "--from 1 5 3 4, joint 2 0: last sample '$out'"

# arm-traj, 6 joints, CSV: n = 6 columns each of q, v, a. Joint 6 at 20 deg/s² from rest:
# t = 0.2 s: q = 20 x 0.2² / 2 = 0.4 deg, v = 20 x 0.2 = 4 deg/s; t = 0.4 s: 1.6 deg, 8 deg/s.
out=$(echo 'joint 6 10' | "$BIN/arm-traj" --model "$M6" --csv --rate 5 --max-speed 10 --max-accel 20 | head -3)
want="t_ms,arm,q1,q2,q3,q4,q5,q6,v1,v2,v3,v4,v5,v6,a1,a2,a3,a4,a5,a6
200,,0.000,0.000,0.000,0.000,0.000,0.400,0.000,0.000,0.000,0.000,0.000,4.000,0.000,0.000,0.000,0.000,0.000,20.000
400,,0.000,0.000,0.000,0.000,0.000,1.600,0.000,0.000,0.000,0.000,0.000,8.000,0.000,0.000,0.000,0.000,0.000,20.000"
[ "$out" = "$want" ] || fail "arm-traj 6 joints CSV: got '$out'"

# arm-packet-encode, 4 joints (RX-64: raw = 512 + 3.41 x deg, rounded): move 30 0 0 0 is one
# SYNC_WRITE of goal_position (30) to ids 1..4: 512 + 102.3 = 614 = 0x0266, the rest 512 = 0x0200.
# LEN = 4 x 3 + 4 = 0x10. Checksum: FE+10+83+1E+02 + 01+66+02 + 02+00+02 + 03+00+02 + 04+00+02 =
# 0x229; ~0x29 = 0xD6.
out=$("$BIN/arm-packet-encode" --model "$M4" --format hex 'move 30 0 0 0') || fail "encode 4: exit $?"
[ "$out" = "FF FF FE 10 83 1E 02 01 66 02 02 00 02 03 00 02 04 00 02 D6" ] || fail "encode move on 4 joints: '$out'"
# joint 4 -10: 512 - 34.1 = 477.9 -> 478 = 0x01DE; gripper open (40 deg) on id 5: 512 + 136.4 -> 648 = 0x0288, a WRITE.
out=$("$BIN/arm-packet-encode" --model "$M4" --format hex 'joint 4 -10' 'gripper open') || fail "encode joint/gripper: exit $?"
[ "$out" = $'FF FF FE 07 83 1E 02 04 DE 01 74\nFF FF 05 05 03 1E 88 02 4A' ] || fail "encode joint 4, gripper: '$out'"
err=$("$BIN/arm-packet-encode" --model "$M4" --format hex 'joint 5 1' 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && [ "$err" = "arm-packet-encode: line 1: '5' is not a joint (expected 1..4)" ] || fail "encode joint 5: $rc '$err'"
# 6 joints with speed=20: 20 x 1.5015 = 30.03 -> 30 = 0x001E for every servo; joint 6 at 10 deg:
# 512 + 34.1 -> 546 = 0x0222. LEN = 6 x 5 + 4 = 0x22.
out=$("$BIN/arm-packet-encode" --model "$M6" --format hex 'move 30 0 0 0 0 10 speed=20')
[ "$out" = "FF FF FE 22 83 1E 04 01 66 02 1E 00 02 00 02 1E 00 03 00 02 1E 00 04 00 02 1E 00 05 00 02 1E 00 06 22 02 1E 00 DD" ] ||
  fail "encode 6 joints with speed: '$out'"
# ... decoded back with the model: the six joint targets (614 -> (614 - 512) / 3.41 = 29.912 deg,
# 546 -> 9.971 deg).
out=$("$BIN/arm-packet-encode" --model "$M6" 'move 30 0 0 0 0 10' | "$BIN/arm-packet-decode" --model "$M6")
grep -q "targets: q1=29.912 q2=0.000 q3=0.000 q4=0.000 q5=0.000 q6=9.971 deg" <<< "$out" || fail "decode 6 joints: '$out'"

# arm-send --port sim: the 4-joint arm's servos move there; --read-back reads 4 joints and the
# tool position by FK. Raw goals 614, 444, 546, 529 read back as 29.912, -19.941, 9.971, 4.985 deg.
# FK by hand (base alpha 90, d 80; then a planar chain a = 130, 120, 100 in the vertical plane):
# the planar angles are -19.941, -9.970, -4.985 deg; reach r = 130 cos 19.941 + 120 cos 9.970 +
# 100 cos 4.985 = 122.206 + 118.188 + 99.622 = 340.016; z = 80 - (130 sin 19.941 + 120 sin 9.970 +
# 100 sin 4.985) = 80 - (44.334 + 20.777 + 8.690) = 6.199; x = r cos 29.912 = 294.719,
# y = r sin 29.912 = 169.555.
out=$("$BIN/arm-packet-encode" --model "$M4" 'move 30 -20 10 5' | "$BIN/arm-send" --port sim --model "$M4" --read-back) ||
  fail "arm-send sim 4 joints: exit $?"
grep -qx "joints 29.912 -19.941 9.971 4.985" <<< "$out" || fail "read-back joints: '$out'"
python3 - "$(grep '^position' <<< "$out")" <<'PY' || fail "read-back position: $(grep '^position' <<< "$out")"
import sys
x, y, z = map(float, sys.argv[1].split()[1:])
want = (294.719, 169.555, 6.199)
assert all(abs(a - b) < 0.02 for a, b in zip((x, y, z), want)), ((x, y, z), want)
PY
# --sequential settles on 6 joints (the sixth too: a joint past the thesis arms' five).
out=$("$BIN/arm-packet-encode" --model "$M6" 'move 0 0 0 0 0 -40' | "$BIN/arm-send" --port sim --model "$M6" --sequential --read-back) ||
  fail "arm-send sim 6 joints: exit $?"
grep -q "= settled after" <<< "$out" || fail "6 joints did not settle: '$out'"
# -40 deg: 512 - 136.4 = 375.6 -> 376; back: (376 - 512) / 3.41 = -39.883 deg.
grep -qx "joints 0.000 0.000 0.000 0.000 0.000 -39.883" <<< "$out" || fail "6-joint read-back: '$out'"
# The guard refuses a raw goal outside joint 6's limits (-140..140 deg: raw 34.6..989.4): 1000 is
# (1000 - 512) / 3.41 = 143.109 deg.
err=$("$BIN/arm-packet-encode" --protocol dxl1 --servo RX-64 'write 6 goal_position 1000' |
      "$BIN/arm-send" --port sim --model "$M6" 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && grep -q "joint 6 (wrist-roll) goal 143.109 deg is outside its limits -140.0..140.0 deg" <<< "$err" ||
  fail "guard on joint 6: exit $rc, '$err'"

# arm-plot: a time plot of the 4-joint arm's samples draws 4 joint series.
echo 'move 10 20 30 40' | "$BIN/arm-traj" --model "$M4" --rate 10 | "$BIN/arm-plot" --model "$M4" > "$tmp/p.svg" ||
  fail "arm-plot 4 joints: exit $?"
n=$(grep -c '<polyline' "$tmp/p.svg"); [ "$n" -eq 4 ] || fail "arm-plot drew $n series, want 4"
err=$(echo '1 2 3 4 5' | "$BIN/arm-plot" --model "$M4" 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && grep -q "arm-plot: line 1: expected 4 joint angles q1 q2 q3 q4, got 5" <<< "$err" || fail "arm-plot 5 of 4: $rc '$err'"

# A kinematics-only model without a gripper: gripper records are bad records; a prismatic joint
# has no place in records of joint angles (exit 2 before any record).
cat > "$tmp/k2.toml" <<'EOF'
name = "k2"
protocol = "none"
[[joint]]
name = "a"
dh = { alpha_deg = 0, a_mm = 100, d_mm = 0, theta_offset_deg = 0 }
limits_deg = [-90, 90]
max_speed_deg_s = 10
max_accel_deg_s2 = 20
[[joint]]
name = "b"
dh = { alpha_deg = 0, a_mm = 100, d_mm = 0, theta_offset_deg = 0 }
limits_deg = [-90, 90]
max_speed_deg_s = 10
max_accel_deg_s2 = 20
EOF
err=$(printf 'move 1 2\ngripper open\n' | "$BIN/arm-traj" --model "$tmp/k2.toml" 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && [ "$err" = "arm-traj: line 2: the model has no gripper (its file has no [gripper])" ] || fail "gripper on k2: $rc '$err'"
sed 's/^name = "b"/name = "b"\ntype = "prismatic"/; s/limits_deg = \[-90, 90\]$/&/' "$tmp/k2.toml" |
  python3 -c 'import sys; t=sys.stdin.read(); i=t.rfind("limits_deg"); print(t[:i] + t[i:].replace("limits_deg","limits_mm",1).replace("max_speed_deg_s","max_speed_mm_s").replace("max_accel_deg_s2","max_accel_mm_s2"))' > "$tmp/kp.toml"
err=$(echo 'move 1 2' | "$BIN/arm-traj" --model "$tmp/kp.toml" 2>&1 >/dev/null); rc=$?
[ $rc -eq 2 ] && grep -q "joint\[2\] of model k2 is prismatic" <<< "$err" || fail "prismatic in arm-traj: $rc '$err'"
echo "motion records of n joints: ok"
