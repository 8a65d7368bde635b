#!/usr/bin/env bash
# CLI test of arm-traj --keep-times (issue 16): a recording ('q1 .. qn t=MS' of the ai-arm's five
# joints every 10 ms, as arm-record writes it) replayed with its timing: within the limits every
# waypoint comes out at its time, shifted by the move to its start; resampled linearly at other
# rates; a too-fast jump slowed to the model's max_speed and said so; each bad record named by
# line with exit 1 and nothing written; the hint without --keep-times; the t= through
# arm-packet-encode.
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
T="$BIN/arm-traj"; FK="$BIN/arm-fk"; E="$BIN/arm-packet-encode"
fail() { echo "FAIL: $*" >&2; exit 1; }
for x in "$T" "$FK" "$E"; do [ -x "$x" ] || fail "$x not built"; done
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# The ai-arm's limits from its model (arm-fk --print-model), not copied here.
"$FK" --print-model ai-arm > "$tmp/model.toml" || fail "arm-fk --print-model ai-arm: exit $?"
vmax=$(awk -F' *= *' '$1 == "max_speed_deg_s" { print $2; exit }' "$tmp/model.toml")
amax=$(awk -F' *= *' '$1 == "max_accel_deg_s2" { print $2; exit }' "$tmp/model.toml")
[ -n "$vmax" ] && [ -n "$amax" ] || fail "no max_speed_deg_s / max_accel_deg_s2 in the ai-arm model"

# A recording within the limits: a rest-to-rest bump q = A (1 - cos(2π t / 1 s)) / 2 per joint
# (A up to 30 deg: peak speed π A = 94 deg/s, peak acceleration 2π² A = 592 deg/s², the first
# step from rest 0.3 deg/s over 10 ms = 30 deg/s², all within the ai-arm's), 101 records every
# 10 ms from t=5000 (an origin of its own), three decimals as arm-record writes them.
python3 - > "$tmp/rec" <<'PY'
import math
amp = [30, -20, 10, 0, 25]
for k in range(101):
    s = (1 - math.cos(2 * math.pi * k * 0.01)) / 2
    print(" ".join(f"{a * s:.3f}" for a in amp) + f" t={5000 + 10 * k}")
PY

# check.py RECORDING OUTPUT SHIFT_MS: every recorded waypoint k is an output sample at
# SHIFT + (t_k - t_0) within 1e-3 deg, every output sample after SHIFT lies on the recording's
# linear interpolation within 1e-3 deg, and the last sample is the last waypoint at its time.
cat > "$tmp/check.py" <<'PY'
import sys
def rows(path):
    out = []
    for l in open(path):
        f = l.split()
        if f: out.append((float(f[-1][2:]), [float(x) for x in f[:-1]]))
    return out
rec, outp, shift = rows(sys.argv[1]), rows(sys.argv[2]), float(sys.argv[3])
t0 = rec[0][0]
wp = [(t - t0 + shift, q) for t, q in rec]
at = {round(t, 3): q for t, q in outp}
for t, q in wp:
    assert round(t, 3) in at, f"no sample at t={t} for the waypoint"
    assert max(abs(a - b) for a, b in zip(at[round(t, 3)], q)) <= 1e-3, (t, at[round(t, 3)], q)
k = 0
for t, q in outp:
    if t < shift - 1e-9: continue
    while k + 2 < len(wp) and wp[k + 1][0] <= t: k += 1
    (ta, qa), (tb, qb) = wp[k], wp[k + 1]
    u = min(1.0, max(0.0, (t - ta) / (tb - ta)))
    lin = [a + (b - a) * u for a, b in zip(qa, qb)]
    assert max(abs(a - b) for a, b in zip(q, lin)) <= 1e-3, ("not linear", t, q, lin)
assert abs(outp[-1][0] - wp[-1][0]) < 1e-9 and outp[-1][1] == wp[-1][1], ("last sample", outp[-1], wp[-1])
ts = [t for t, _ in outp]
assert all(b > a for a, b in zip(ts, ts[1:])), "times not increasing"
PY

# Without smoothing (--smooth 0; the default smooths over 60 ms, below), at 100 Hz from home,
# where the recording starts: one sample per record, at t - 5000 ms.
"$T" --keep-times --smooth 0 --rate 100 < "$tmp/rec" > "$tmp/out" 2> "$tmp/err" || fail "--keep-times: exit $?, $(cat "$tmp/err")"
[ -s "$tmp/err" ] && fail "--keep-times within the limits said: $(cat "$tmp/err")"
[ "$(wc -l < "$tmp/out")" = 101 ] || fail "--keep-times at 100 Hz wrote $(wc -l < "$tmp/out") samples, want 101"
[ "$(head -1 "$tmp/out")" = "0.000 0.000 0.000 0.000 0.000 t=0" ] || fail "first sample '$(head -1 "$tmp/out")'"
python3 "$tmp/check.py" "$tmp/rec" "$tmp/out" 0 || fail "100 Hz: the recording is not reproduced at its times"
# At 50 Hz every second waypoint; at 300 Hz (3.333 ms) between them, on the straight line.
"$T" --keep-times --smooth 0 --rate 50 < "$tmp/rec" > "$tmp/out50" || fail "--rate 50: exit $?"
[ "$(wc -l < "$tmp/out50")" = 51 ] || fail "--rate 50 wrote $(wc -l < "$tmp/out50") samples, want 51"
python3 - "$tmp/rec" "$tmp/out50" <<'PY' || fail "--rate 50: not every second waypoint"
import sys
rec = [l.split() for l in open(sys.argv[1])]
out = [l.split() for l in open(sys.argv[2])]
for m, o in enumerate(out):
    r = rec[2 * m]
    assert o[-1] == f"t={20 * m}", o
    assert max(abs(float(a) - float(b)) for a, b in zip(o[:5], r[:5])) <= 1e-3, (o, r)
PY
"$T" --keep-times --smooth 0 --rate 300 --precision 6 < "$tmp/rec" > "$tmp/out300" || fail "--rate 300: exit $?"
[ "$(wc -l < "$tmp/out300")" = 301 ] || fail "--rate 300 wrote $(wc -l < "$tmp/out300") samples, want 301"
python3 "$tmp/check.py" "$tmp/rec" "$tmp/out300" 0 || fail "300 Hz: not the linear interpolation"

# From elsewhere (--from 20 0 0 0 0): first today's planned move to the recording's start (the
# same samples as a 'move' record to it), then the recording shifted by that move's duration.
first=$(head -1 "$tmp/rec" | sed 's/ t=.*//')
echo "$first" | "$T" --rate 100 --from 20 0 0 0 0 > "$tmp/move" || fail "the move to the start: exit $?"
shift_ms=$(tail -1 "$tmp/move" | sed 's/.* t=//')
[ "$shift_ms" -gt 0 ] 2>/dev/null || fail "the move to the start ends at t='$shift_ms'"
"$T" --keep-times --smooth 0 --rate 100 --from 20 0 0 0 0 < "$tmp/rec" > "$tmp/outfrom" || fail "--from: exit $?"
n=$(wc -l < "$tmp/move")
head -"$n" "$tmp/outfrom" | cmp -s - "$tmp/move" || fail "--from: the output does not begin with the planned move"
[ "$(wc -l < "$tmp/outfrom")" = $((n + 100)) ] || fail "--from: $(wc -l < "$tmp/outfrom") samples, want $n + 100"
python3 "$tmp/check.py" "$tmp/rec" "$tmp/outfrom" "$shift_ms" || fail "--from: the recording is not shifted by ${shift_ms} ms"

# --smooth: the default is 60 ms, which a curved recording shows; a ramp (5 deg/s, from rest:
# 500 deg/s² at its ends) keeps its interior under a 40 ms window, and the output is the same ramp.
"$T" --keep-times --rate 100 < "$tmp/rec" > "$tmp/out-default"
"$T" --keep-times --rate 100 --smooth 60 < "$tmp/rec" | cmp -s - "$tmp/out-default" || fail "the default is not --smooth 60"
cmp -s "$tmp/out" "$tmp/out-default" && fail "the default does not smooth"
# Why the default smooths: a recording's angles are whole servo units. OpenManipulator-X's
# XM430-W350 at 100 Hz resolves 1 / 11.378 = 0.088 deg: a joint at 20 deg/s moves 2 or 3 units a
# record, so the velocity between records jumps by 8.8 deg/s in 10 ms, 880 deg/s² against the
# model's 600: unsmoothed, many segments of a smooth move are slowed; over 60 ms the unit steps
# average out and the recorded timing is kept.
python3 - > "$tmp/quantized" <<'PY'
import math
units = 4096 / 360  # XM430-W350 units a joint degree (openmanipulator-x: 11.378)
for k in range(201):  # 2 s at 100 Hz: joint 1 from 0 to 30 deg along a half cosine (peak 23.6 deg/s)
    q = 15 * (1 - math.cos(math.pi * k / 200))
    print(f"{round(q * units) / units:.3f} 0 0 0 t={10 * k}")
PY
OMX=(--model openmanipulator-x --keep-times --rate 100)
"$T" "${OMX[@]}" --smooth 0 < "$tmp/quantized" > /dev/null 2> "$tmp/err"
grep -qE '^arm-traj: --keep-times: [0-9]+ of 200 segments slowed' "$tmp/err" || fail "quantized, --smooth 0: '$(cat "$tmp/err")'"
"$T" "${OMX[@]}" < "$tmp/quantized" > "$tmp/q-out" 2> "$tmp/err"
[ -s "$tmp/err" ] && fail "quantized, default smoothing: '$(cat "$tmp/err")'"
# The last record is kept as recorded, at its time: 341 units = 29.971 deg at 2000 ms.
[ "$(tail -1 "$tmp/q-out")" = "29.971 0.000 0.000 0.000 t=2000" ] || fail "quantized: last sample '$(tail -1 "$tmp/q-out")'"
awk 'BEGIN { for (k = 0; k <= 50; k++) printf "%.3f 0 0 0 0 t=%d\n", 0.05 * k, 10 * k }' > "$tmp/ramp"
"$T" --keep-times --rate 100 --smooth 40 < "$tmp/ramp" > "$tmp/ramp-out" 2> "$tmp/err" || fail "--smooth 40: exit $?"
python3 "$tmp/check.py" "$tmp/ramp" "$tmp/ramp-out" 0 || fail "--smooth 40 bent a ramp"
"$T" --smooth 40 < "$tmp/ramp" > /dev/null 2>&1; [ $? = 2 ] || fail "--smooth without --keep-times: want exit 2"
"$T" --keep-times --smooth -1 < "$tmp/ramp" > /dev/null 2>&1; [ $? = 2 ] || fail "--smooth -1: want exit 2"

# A too-fast jump: joint 2 through 20 deg in 10 ms (2000 deg/s) in a recording that holds still
# around it. Slowed: the stderr line counts the stretched segments of 60 and the time added, the
# output ends later by that time, and no step is faster than the model's max_speed.
python3 - > "$tmp/jump" <<'PY'
for k in range(61):
    q2 = 0.0 if k <= 30 else 20.0
    print(f"0 {q2:.3f} 0 0 0 t={10 * k}")
PY
"$T" --keep-times --smooth 0 --rate 100 < "$tmp/jump" > "$tmp/jout" 2> "$tmp/err" || fail "jump: exit $?"
grep -qE '^arm-traj: --keep-times: [0-9]+ of 60 segments slowed to the joint limits, \+[0-9]+ ms$' "$tmp/err" ||
    fail "jump: stderr '$(cat "$tmp/err")'"
added=$(sed -E 's/.*\+([0-9]+) ms$/\1/' "$tmp/err")
python3 - "$tmp/jout" "$vmax" "$added" <<'PY' || fail "jump: the replay is not slowed to max_speed"
import sys
rows = [l.split() for l in open(sys.argv[1])]
vmax, added = float(sys.argv[2]), float(sys.argv[3])
s = [(float(r[-1][2:]) / 1000, [float(x) for x in r[:5]]) for r in rows]
# 20 deg at 382 deg/s needs 52.4 ms at least: the jump's segment alone adds 42 ms and more.
assert added >= 42, added
assert abs(s[-1][0] * 1000 - (600 + added)) <= 1, ("end", s[-1][0], added)
assert s[-1][1] == [0, 20, 0, 0, 0], s[-1]
for (t0, a), (t1, b) in zip(s, s[1:]):
    v = max(abs(y - x) for x, y in zip(a, b)) / (t1 - t0)
    assert v <= vmax * (1 + 1e-9) + 1e-3 / (t1 - t0), ("faster than max_speed", t0, t1, v)
PY

# Bad records, each named by its line, exit 1, and nothing written (the replay starts only once
# the whole recording is read). bad NAME REGEX: the recording in $tmp/bad-in (a file, not a
# pipe: a function at the end of a pipeline runs in a subshell, where fail could not end the test).
bad() {
    "$T" --keep-times < "$tmp/bad-in" > "$tmp/bad-out" 2> "$tmp/bad-err"; local rc=$?
    [ $rc = 1 ] || fail "$1: exit $rc, want 1 ($(cat "$tmp/bad-err"))"
    grep -qE "$2" "$tmp/bad-err" || fail "$1: stderr '$(cat "$tmp/bad-err")', want /$2/"
    [ -s "$tmp/bad-out" ] && fail "$1: wrote output"
    return 0
}
printf '0 0 0 0 0 t=0\n1 0 0 0 0 t=10\n2 0 0 0 0\n' > "$tmp/bad-in"
bad "no t=" '^arm-traj: line 3: no t=MS: --keep-times needs the time of every record'
printf '0 0 0 0 0 t=0\n1 0 0 0 0 t=10\n2 0 0 0 0 t=20\n3 0 0 0 0 t=20\n' > "$tmp/bad-in"
bad "t not increasing" "^arm-traj: line 4: t=20 is not after the previous record's t=20 \(expected strictly increasing times, at least 0.001 ms apart\)$"
printf '0 0 0 0 0 t=0\n1 0 0 0 0 t=10\n2 0 0 0 0 t=5\n' > "$tmp/bad-in"
bad "t going back" "^arm-traj: line 3: t=5 is not after the previous record's t=10"
# Closer than the output's resolution (t= in whole us): a velocity over 1e-318 ms would overflow.
printf '0 0 0 0 0 t=0\n1e-318 0 0 0 0 t=1e-318\n' > "$tmp/bad-in"
bad "t too close" "^arm-traj: line 2: t=1e-318 is not after the previous record's t=0 .*at least 0.001 ms apart"
printf '0 0 0 0 0 t=0\n0 0 0 0 150 t=10\n' > "$tmp/bad-in"
bad "outside the limits" '^arm-traj: line 2: joint 5 \(wrist\) = 150.000 deg is outside its limits'
printf '0 0 0 0 0 t=0\ngripper open t=10\n' > "$tmp/bad-in"
bad "gripper" "^arm-traj: line 2: 'gripper' is not supported in keep-times mode"
printf '0 0 0 0 0 t=0\njoint 2 5 t=10\n' > "$tmp/bad-in"
bad "joint J" "^arm-traj: line 2: 'joint' is not supported in keep-times mode"
printf '# a comment\n0 0 0 0 0 t=0 arm=left\n' > "$tmp/bad-in"
bad "arm=" '^arm-traj: line 2: arm= is not supported in keep-times mode'
printf '0 0 0 0 0 t=0 speed=10\n' > "$tmp/bad-in"
bad "speed=" '^arm-traj: line 1: speed= is not supported in keep-times mode'
printf '0 0 0 0 0 t=0\n1 0 0 0 t=10\n' > "$tmp/bad-in"
bad "four angles" '^arm-traj: line 2: expected 5 joint angles'
# The cap (arm::kMaxTimedWaypoints, 10^6 records, in the man page): record 1000001 is refused.
awk 'BEGIN { for (k = 0; k <= 1000000; k++) printf "0 0 0 0 0 t=%d\n", 10 * k }' > "$tmp/bad-in"
bad "the cap" '^arm-traj: line 1000001: more than 1e\+06 timed records'
# A recording that would take more samples than one replay may write (10^7): two records 10^9 ms
# apart at 50 Hz (5 10^7 samples) are refused at the last record.
printf '0 0 0 0 0 t=0\n0 0 0 0 0 t=1000000000\n' > "$tmp/bad-in"
bad "too many samples" '^arm-traj: line 2: the recording takes 1e\+06 s, 5e\+07 samples at 50 Hz'

# A recording ending 0.4 us past a sample of the grid: that sample would print with the end's
# t=20 (t= in whole us), so the end alone is written, and the output reads back as a recording.
printf '0 0 0 0 0 t=0\n0.01 0 0 0 0 t=20.0004\n' > "$tmp/near-end"
"$T" --keep-times --smooth 0 --rate 100 < "$tmp/near-end" > "$tmp/near-out" || fail "near end: exit $?"
[ "$(awk '{ print $NF }' "$tmp/near-out" | tr '\n' ' ')" = "t=0 t=10 t=20 " ] || fail "near end: $(cat "$tmp/near-out")"
"$T" --keep-times --smooth 0 --rate 100 < "$tmp/near-out" > /dev/null || fail "near end: its output does not read back"

# Without --keep-times the t= are ignored, and said so once; the exit status is the same.
"$T" --rate 100 < "$tmp/rec" > /dev/null 2> "$tmp/err" || fail "without --keep-times: exit $?"
[ "$(grep -c "hint: the records' t= are ignored" "$tmp/err")" = 1 ] && grep -q -- "--keep-times replays them" "$tmp/err" ||
    fail "without --keep-times: stderr '$(cat "$tmp/err")', want one hint"
echo "joint 1 10" | "$T" 2> "$tmp/err" > /dev/null || fail "joint 1 10: exit $?"
[ -s "$tmp/err" ] && fail "records without t= got a hint: $(cat "$tmp/err")"

# Down the pipeline: arm-packet-encode --format hex carries every sample's t= onto its packet line.
"$E" --model ai-arm --format hex < "$tmp/out" > "$tmp/hex" || fail "arm-packet-encode: exit $?"
sed 's/.* t=/t=/' "$tmp/out" > "$tmp/t-traj"
grep -o 't=[0-9.]*$' "$tmp/hex" | uniq > "$tmp/t-hex"
cmp -s "$tmp/t-traj" "$tmp/t-hex" || fail "arm-packet-encode lost or changed a t=: $(diff "$tmp/t-traj" "$tmp/t-hex" | head -3)"
[ "$(wc -l < "$tmp/hex")" = "$(wc -l < "$tmp/out")" ] || fail "arm-packet-encode: not one packet line per sample"

"$T" --help | grep -q -- "--keep-times" || fail "--help does not list --keep-times"
echo "arm-traj-keep-times: all passed"
