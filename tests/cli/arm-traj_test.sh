#!/usr/bin/env bash
# CLI test of arm-traj: timed samples of arm-grasp's plan never exceed the speed and
# acceleration limits, hit every commanded configuration exactly, are continuous, and arrive
# together; hand-worked durations; CSV; bad records and exit statuses.
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
SRC=${ARM_SRC:?ARM_SRC not set}
T="$BIN/arm-traj"; G="$BIN/arm-grasp"
fail() { echo "FAIL: $*" >&2; exit 1; }
[ -x "$T" ] || fail "$T not built"
[ -x "$G" ] || fail "$G not built"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# Hand-worked: joint 1 through 90 deg at 30 deg/s and 60 deg/s²: 0.5 s up, 2.5 s cruise,
# 0.5 s down = 3.5 s. A triangle: 10 deg needs 2·√(10/60) = 0.8165 s -> 0.82 s at 100 Hz.
last=$(echo "joint 1 90" | "$T" --model dc-arm --rate 100 --max-speed 30 --max-accel 60 | tail -1)
[ "$last" = "90.000 0.000 0.000 0.000 0.000 t=3500" ] || fail "90 deg trapezoid ends '$last', want t=3500"
last=$(echo "joint 2 10" | "$T" --model dc-arm --rate 100 --max-speed 30 --max-accel 60 | tail -1)
[ "$last" = "0.000 10.000 0.000 0.000 0.000 t=820" ] || fail "10 deg triangle ends '$last', want t=820"
# Quintic: 90 deg at 30 deg/s peak = 15/8 · 90/30 = 5.625 s.
last=$(echo "joint 1 90" | "$T" --model dc-arm --rate 100 --max-speed 30 --max-accel 60 --profile quintic | tail -1)
[ "$last" = "90.000 0.000 0.000 0.000 0.000 t=5630" ] || fail "quintic ends '$last', want t=5630 (5.625 s rounded up to a sample)"

"$G" --model dc-arm bottle 76.35 1.62 438.5 > "$tmp/plan" || fail "arm-grasp: exit $?"
for profile in trapezoid quintic; do
  "$T" --model dc-arm --rate 100 --max-speed 30 --max-accel 60 --precision 6 --profile $profile < "$tmp/plan" > "$tmp/traj" \
    || fail "$profile: exit $?"
  python3 - "$tmp/plan" "$tmp/traj" $profile <<'PY' || fail "$profile: property check failed"
import sys
plan = [l.split() for l in open(sys.argv[1]) if l.strip()]
rows = [l.split() for l in open(sys.argv[2]) if l.strip()]
vmax, amax, dt = 30.0, 60.0, 0.01
samples = []
for r in rows:
    t = float([x for x in r if x.startswith("t=")][0][2:])
    if r[0] == "gripper":
        assert samples and abs(t - samples[-1][0] * 1000) < 1e-9, ("gripper not at a sample time", r)
        continue
    samples.append((t / 1000.0, [float(x) for x in r[:5]]))
# Times: strictly increasing whole samples (the gripper's hold leaves a gap of whole samples).
for (t0, _), (t1, _) in zip(samples, samples[1:]):
    assert t1 > t0 and abs(round(t1 / dt) - t1 / dt) < 1e-6, (t0, t1)
# Speed: |dq/dt| <= vmax between successive samples (printing rounds to 1e-6 deg).
v = []
for (t0, a), (t1, b) in zip(samples, samples[1:]):
    vv = [(y - x) / (t1 - t0) for x, y in zip(a, b)]
    assert all(abs(x) <= vmax * (1 + 1e-9) + 1e-3 for x in vv), ("speed", t0, vv)
    v.append((t1 - t0, vv))
# Acceleration: successive mean velocities over equal steps differ by at most amax·dt.
for (h0, v0), (h1, v1) in zip(v, v[1:]):
    if abs(h0 - dt) > 1e-9 or abs(h1 - dt) > 1e-9: continue  # across a gripper hold
    assert all(abs(y - x) <= amax * dt * (1 + 1e-9) + 2e-3 for x, y in zip(v0, v1)), ("accel", v0, v1)
# Endpoints exact: every commanded configuration of the plan is a sample, in order.
q = [0.0] * 5; k = 0
for p in plan:
    if p[0] == "gripper": continue
    if p[0] == "move": q = [float(x) for x in p[1:6]]
    elif p[0] == "joint": q[int(p[1]) - 1] = float(p[2])
    while k < len(samples) and max(abs(x - y) for x, y in zip(samples[k][1], q)) > 1e-6: k += 1
    assert k < len(samples), ("commanded configuration never reached", p)
assert max(abs(x - y) for x, y in zip(samples[-1][1], q)) <= 1e-6, "the last sample is not the last record"
# Together: in the multi-joint grasp move, every moving joint reaches its end at the same sample.
gi = [i for i, p in enumerate(plan) if p[0] == "gripper" and p[1] == "close"][0]
target = [float(x) for x in plan[gi - 1][1:6]]
start = [0.0] * 5
for p in plan[:gi - 1]:
    if p[0] == "move": start = [float(x) for x in p[1:6]]
    elif p[0] == "joint": start[int(p[1]) - 1] = float(p[2])
moving = [j for j in range(5) if abs(start[j] - target[j]) > 1e-6]
assert len(moving) >= 2, moving
arrive = next(i for i, (t, s) in enumerate(samples) if max(abs(x - y) for x, y in zip(s, target)) <= 1e-6)
first = {j: arrive for j in moving}
for j in moving:
    assert abs(samples[arrive - 1][1][j] - target[j]) > 1e-6, ("joint arrived early", j)
assert len(set(first.values())) == 1, ("joints do not arrive together", first)
PY
done
# At 30 Hz the timestamps are not whole milliseconds.
echo "joint 1 10" | "$T" --model dc-arm --rate 30 | head -1 | grep -q 't=33.333$' || fail "30 Hz: first sample not at t=33.333"
# CSV: a header and 17 columns, speeds within the limit.
"$T" --model dc-arm --csv --max-speed 30 < "$tmp/plan" > "$tmp/csv" || fail "--csv: exit $?"
head -1 "$tmp/csv" | grep -qx 't_ms,arm,q1,q2,q3,q4,q5,v1,v2,v3,v4,v5,a1,a2,a3,a4,a5' || fail "--csv header: $(head -1 "$tmp/csv")"
awk -F, 'NR > 1 && (NF != 17 || $8 > 30.0005 || $8 < -30.0005 || $11 > 30.0005 || $11 < -30.0005) { bad = 1 } END { exit bad }' "$tmp/csv" \
  || fail "--csv: a row without 17 columns or with a speed above 30 deg/s"
# Two arms (a tray plan): each arm keeps its own state and its tag.
"$G" --model dc-arm tray 281.1 -62.2 533 -145.8 -62.2 533 | "$T" --model dc-arm > "$tmp/tray" || fail "tray: exit $?"
[ "$(tail -1 "$tmp/tray" | awk '{print $NF}')" = "arm=left" ] || fail "tray: last sample not tagged arm=left"
grep -q 'arm=right$' "$tmp/tray" || fail "tray: no arm=right samples"
# speed= lowers one move's limit.
last=$(echo "joint 1 90 speed=15" | "$T" --model dc-arm --rate 100 --max-speed 30 --max-accel 60 | tail -1)
[ "$last" = "90.000 0.000 0.000 0.000 0.000 t=6250" ] || fail "speed=15: ends '$last', want t=6250 (6 s cruise + 0.25 s)"
# Bad records stop the output (it may drive hardware).
printf 'joint 1 10\nping 1\njoint 1 20\n' | "$T" --model dc-arm > "$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc = 1 ] && grep -q "line 2: 'ping' is not a motion record" "$tmp/err" || fail "ping: exit $rc, '$(cat "$tmp/err")'"
grep -q "^20.000" "$tmp/out" && fail "records after the bad one were timed"
echo "joint 4 200" | "$T" --model dc-arm >/dev/null 2>"$tmp/err"; rc=$?
[ $rc = 1 ] && grep -q "outside its limits" "$tmp/err" || fail "joint 4 200: exit $rc"
echo "joint 9 1" | "$T" --model dc-arm >/dev/null 2>"$tmp/err"; rc=$?
[ $rc = 1 ] || fail "joint 9: exit $rc"
"$T" --rate 0 </dev/null >/dev/null 2>&1; [ $? = 2 ] || fail "--rate 0: want exit 2"
# A long move streams: 90 deg at 0.005 deg/s with dc-arm's 300 deg/s² is 90/0.005 + 0.005/300 =
# 18000.0000167 s, rounded up to 18000.02 s: 900001 samples at 50 Hz (some 50 MB of records, just
# within arm::kMaxSamplesPerMove), written as they are computed, in constant memory.
echo "joint 1 90 speed=0.005" | /usr/bin/time -f %M -o "$tmp/rss" "$T" --model dc-arm > "$tmp/long" 2>"$tmp/err" ||
    fail "a 900001-sample move: exit $?, $(cat "$tmp/err")"
[ "$(wc -l < "$tmp/long")" = 900001 ] || fail "a 900001-sample move wrote $(wc -l < "$tmp/long") samples"
[ "$(tail -1 "$tmp/long")" = "90.000 0.000 0.000 0.000 0.000 t=18000020" ] || fail "long move ends '$(tail -1 "$tmp/long")'"
# Against the same tool on a 1-sample move, so that what the process needs anyway (and a
# sanitizer's shadow memory, ARM_SANITIZE=1) is not counted: holding the samples took 55 MB more.
echo "joint 1 0" | /usr/bin/time -f %M -o "$tmp/rss0" "$T" --model dc-arm > /dev/null 2>&1 || fail "a 1-sample move"
grown=$(( $(cat "$tmp/rss") - $(cat "$tmp/rss0") ))
[ "$grown" -lt 10000 ] || fail "a 900001-sample move held $grown kB more than a 1-sample one (wanted < 10 MB: streamed)"
"$T" --help > "$tmp/help" || fail "--help: exit $?"
grep -q "^Usage: arm-traj \[OPTIONS\]" "$tmp/help" || fail "--help usage changed"
# The man page against --help: tests/cli/man-pages_test.sh.
echo "arm-traj: all passed"
