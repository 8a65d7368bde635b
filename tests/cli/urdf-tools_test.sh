#!/usr/bin/env bash
# CLI test of URDF models in arm-traj and arm-plot (--model X.urdf --tip LINK [--base LINK]),
# against the built-in model the URDF was written from (arm-fk --print-model ur5 --format urdf):
# arm-traj's samples are the built-in's when the limits agree (the URDF gives the velocities; it
# has no accelerations, so --max-accel is required and taken as given), a URDF velocity of 0
# needs --max-speed; arm-plot's time plot is the built-in's and its views draw each pose's tool
# where arm-fk puts it; no --tip lists the leaf links, a bad link is named, and the tools that
# talk to a bus refuse a URDF saying it names no servos.
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
FK="$BIN/arm-fk"; T="$BIN/arm-traj"; P="$BIN/arm-plot"
fail() { echo "FAIL: $*" >&2; exit 1; }
for t in "$FK" "$T" "$P"; do [ -x "$t" ] || fail "$t not built"; done
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$FK" --print-model ur5 --format urdf > "$tmp/ur5.urdf" || fail "--print-model ur5 --format urdf: exit $?"
# The built-in's acceleration limit, read from its model file (one value for every joint).
accel=$("$FK" --print-model ur5 | python3 -c "
import sys, tomllib
v = {j['max_accel_deg_s2'] for j in tomllib.loads(sys.stdin.read())['joint']}
assert len(v) == 1, v
print(v.pop())") || fail "ur5's max_accel_deg_s2"
printf 'move 10 20 30 40 50 60\njoint 2 -45\nmove -30 -60 90 0 45 10 speed=40\nmove 0 0 0 0 0 0\n' > "$tmp/moves"

# same_samples A B: the 'q1 .. qn t=MS' records of files A and B agree, t exactly, q within 1e-6 deg.
same_samples() {
  python3 - "$1" "$2" <<'PY'
import sys
a, b = (open(p).read().split("\n") for p in sys.argv[1:3])
assert len(a) == len(b) and len(a) > 10, (len(a), len(b))
for k, (u, v) in enumerate(zip(a, b)):
    u, v = u.split(), v.split()
    assert len(u) == len(v), k
    assert [x for x in u if "=" in x] == [x for x in v if "=" in x], (k, u, v)
    for x, y in zip(u, v):
        if "=" not in x:
            assert abs(float(x) - float(y)) <= 1e-6, (k + 1, x, y)
PY
}

# --- arm-traj: the URDF's samples are the built-in's ----------------------------------------
for profile in trapezoid quintic; do
  "$T" --model ur5 --profile $profile --precision 9 < "$tmp/moves" > "$tmp/builtin" || fail "arm-traj ur5: exit $?"
  "$T" --model "$tmp/ur5.urdf" --tip tool --max-accel "$accel" --profile $profile --precision 9 < "$tmp/moves" \
    > "$tmp/urdf" || fail "arm-traj on the URDF ($profile): exit $?"
  same_samples "$tmp/builtin" "$tmp/urdf" || fail "arm-traj $profile: the URDF's samples differ from ur5's"
done
# A lower --max-accel (and --max-speed) lowers both alike: the URDF's joints take it as given.
"$T" --model ur5 --max-accel 90 --max-speed 60 --precision 9 < "$tmp/moves" > "$tmp/builtin"
"$T" --model "$tmp/ur5.urdf" --tip tool --max-accel 90 --max-speed 60 --precision 9 < "$tmp/moves" > "$tmp/urdf" ||
  fail "arm-traj URDF --max-accel 90: exit $?"
same_samples "$tmp/builtin" "$tmp/urdf" || fail "arm-traj --max-accel 90: the URDF's samples differ from ur5's"
# ... and the slower limit did make it slower (the moves take longer than at ur5's limits).
[ "$(wc -l < "$tmp/urdf")" -gt "$("$T" --model ur5 < "$tmp/moves" | wc -l)" ] || fail "--max-accel 90 not slower"
# ARMKIT_MODEL names the URDF as --model does.
ARMKIT_MODEL="$tmp/ur5.urdf" "$T" --tip tool --max-accel "$accel" --precision 9 < "$tmp/moves" > "$tmp/env" ||
  fail "ARMKIT_MODEL=URDF: exit $?"
"$T" --model ur5 --precision 9 < "$tmp/moves" > "$tmp/builtin"
same_samples "$tmp/builtin" "$tmp/env" || fail "ARMKIT_MODEL=URDF: samples differ"
# --base: the chain from link_1 has the last five joints.
echo "move 1 2 3 4 5" | "$T" --model "$tmp/ur5.urdf" --base link_1 --tip tool --max-accel "$accel" > "$tmp/five" ||
  fail "arm-traj --base link_1: exit $?"
[ "$(tail -1 "$tmp/five" | cut -d' ' -f1-5)" = "1.000 2.000 3.000 4.000 5.000" ] || fail "--base link_1: $(tail -1 "$tmp/five")"

# No acceleration in a URDF: without --max-accel a usage error naming the joint and the option.
"$T" --model "$tmp/ur5.urdf" --tip tool < "$tmp/moves" > "$tmp/out" 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && [ ! -s "$tmp/out" ] && grep -q "model ur5 gives joint 1 (base) no acceleration limit (a URDF has none): give --max-accel" "$tmp/err" ||
  fail "URDF without --max-accel: exit $rc: $(cat "$tmp/err")"
# A velocity of 0 gives no speed limit: --max-speed is needed, then the samples are the built-in's.
sed 's/velocity="[^"]*"/velocity="0"/' "$tmp/ur5.urdf" > "$tmp/slow.urdf"
"$T" --model "$tmp/slow.urdf" --tip tool --max-accel "$accel" < "$tmp/moves" > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "gives joint 1 (base) no speed limit (its URDF velocity is 0): give --max-speed" "$tmp/err" ||
  fail "URDF velocity 0 without --max-speed: exit $rc: $(cat "$tmp/err")"
speed=$("$FK" --print-model ur5 | sed -n 's/^max_speed_deg_s = //p' | sort -u)
[ "$(echo "$speed" | wc -l)" -eq 1 ] || fail "ur5's speeds differ: $speed"
"$T" --model "$tmp/slow.urdf" --tip tool --max-accel "$accel" --max-speed "$speed" --precision 9 < "$tmp/moves" > "$tmp/urdf" ||
  fail "velocity 0 with --max-speed: exit $?"
same_samples "$tmp/builtin" "$tmp/urdf" || fail "velocity 0 with --max-speed $speed: samples differ from ur5's"

# --- arm-plot ---------------------------------------------------------------------------------
# The time plot of the same samples is the same picture (the model is named by the file's stem).
"$T" --model ur5 < "$tmp/moves" | "$P" --model ur5 > "$tmp/builtin.svg" || fail "arm-plot ur5 joints"
"$T" --model "$tmp/ur5.urdf" --tip tool --max-accel "$accel" < "$tmp/moves" | "$P" --model "$tmp/ur5.urdf" --tip tool \
  > "$tmp/urdf.svg" || fail "arm-plot URDF joints: exit $?"
cmp -s "$tmp/builtin.svg" "$tmp/urdf.svg" || fail "arm-plot: the URDF's time plot differs from ur5's"
# The views: the URDF's intermediate frames are DH frames rebuilt from its axes (not ur5's), so
# the pictures differ; each pose's tool point is drawn where arm-fk of the built-in puts the tool.
"$P" --model "$tmp/ur5.urdf" --tip tool < "$tmp/moves" > "$tmp/views.svg" || fail "arm-plot URDF views: exit $?"
awk 'BEGIN { for (j = 1; j <= 6; j++) q[j] = 0 }
     $1 == "move" { for (j = 1; j <= 6; j++) q[j] = $(j + 1) }
     $1 == "joint" { q[$2] = $3 }
     { print q[1], q[2], q[3], q[4], q[5], q[6] }' "$tmp/moves" | "$FK" --model ur5 --precision 9 > "$tmp/tool"
python3 - "$tmp/views.svg" "$tmp/tool" <<'PY' || fail "arm-plot URDF views: the tool is not where arm-fk puts it"
import sys, xml.etree.ElementTree as ET
ns = {"s": "http://www.w3.org/2000/svg"}
tools = [[float(x) for x in l.split()] for l in open(sys.argv[2])]
views = ET.parse(sys.argv[1]).getroot().findall(".//s:g[@class='view']", ns)
assert len(views) == 3
for v in views:
    u = [float(x) for x in v.get("data-axis-u").split(",")]; w = [float(x) for x in v.get("data-axis-v").split(",")]
    s, cx, cy = (float(v.get(k)) for k in ("data-scale", "data-cx", "data-cy"))
    arms = v.findall(".//s:polyline[@class='arm']", ns)
    assert len(arms) == len(tools), (len(arms), len(tools))
    for line, p in zip(arms, tools):
        x, y = (float(c) for c in line.get("points").split()[-1].split(","))
        want = (cx + s * sum(a * b for a, b in zip(u, p)), cy - s * sum(a * b for a, b in zip(w, p)))
        assert abs(x - want[0]) < 2e-3 and abs(y - want[1]) < 2e-3, (v.get("id"), (x, y), want)
PY

# --- errors -------------------------------------------------------------------------------------
for tool in "$T" "$P"; do
  name=$(basename "$tool")
  "$tool" --model "$tmp/ur5.urdf" < "$tmp/moves" > /dev/null 2> "$tmp/err"; rc=$?
  [ $rc -eq 2 ] && grep -q "$name: .*ur5.urdf: a URDF model needs --tip LINK, the tool's link: one of its leaf links tool" "$tmp/err" ||
    fail "$name without --tip: exit $rc: $(cat "$tmp/err")"
  "$tool" --model "$tmp/ur5.urdf" --tip nowhere < "$tmp/moves" > /dev/null 2> "$tmp/err"; rc=$?
  [ $rc -eq 2 ] && grep -q "$name: .*no link named 'nowhere'" "$tmp/err" || fail "$name --tip nowhere: exit $rc: $(cat "$tmp/err")"
  "$tool" --model "$tmp/ur5.urdf" --base nowhere --tip tool < "$tmp/moves" > /dev/null 2> "$tmp/err"; rc=$?
  [ $rc -eq 2 ] && grep -q "$name: .*no link named 'nowhere'" "$tmp/err" || fail "$name --base nowhere: exit $rc: $(cat "$tmp/err")"
done
# A tool on a bus refuses a URDF and says why: it names no servos.
for cmd in "arm-send --port sim" "arm-packet-encode" "arm-bus-sim" "arm-record --port sim" \
           "arm-packet-decode"; do
  set -- $cmd
  [ -x "$BIN/$1" ] || fail "$1 not built"
  tool=$1; shift
  timeout 20 "$BIN/$tool" "$@" --model "$tmp/ur5.urdf" < /dev/null > /dev/null 2> "$tmp/err"; rc=$?
  [ $rc -eq 2 ] && grep -q "$tool: .*ur5.urdf: $tool reads no URDF model here: a URDF names no servos (no ids, protocol or baud rate), which $tool needs for the arm's bus" "$tmp/err" ||
    fail "$tool on a URDF: exit $rc: $(cat "$tmp/err")"
done
# The grasp planner needs the thesis structure, and says that.
"$BIN/arm-grasp" --model "$tmp/ur5.urdf" < /dev/null > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "arm-grasp needs the thesis's joint structure" "$tmp/err" || fail "arm-grasp on a URDF: exit $rc: $(cat "$tmp/err")"
echo "urdf tools: all checks passed"
