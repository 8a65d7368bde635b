#!/usr/bin/env bash
# CLI test of arm-ik on models without the thesis's closed form (numeric IK, docs/kinematics.md
# "Which solver arm-ik uses"), checked by arm-fk: a 6-joint model file's random poses come back
# (FK of the answer is the pose) within the limits; a 4-joint arm's positions, and its approach
# axes with --task approach, while a pose or an approach record it cannot meet is refused naming
# the line; out of reach, a joint limit and no convergence named; --all's solutions distinct and
# each a solution; the thesis arms' closed form and --solver numeric agree; URDF models in and
# out (arm-fk --print-model --format urdf read back with --tip, check_urdf accepting it).
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
SRC=${ARM_SRC:?ARM_SRC not set}
IK="$BIN/arm-ik"
FK="$BIN/arm-fk"
M6="$SRC/tests/data/six-joint.toml"
M4="$SRC/tests/data/four-joint.toml"
fail() { echo "FAIL: $*" >&2; exit 1; }
[ -x "$IK" ] || fail "$IK not built"
[ -x "$FK" ] || fail "$FK not built"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# random_joints MODEL COUNT SEED: joint records inside the model's limits (read from the file).
random_joints() {
  python3 - "$1" "$2" "$3" <<'PY'
import random, re, sys
limits = [tuple(map(float, m)) for m in re.findall(r'limits_deg = \[(-?[\d.]+), (-?[\d.]+)\]', open(sys.argv[1]).read())]
random.seed(int(sys.argv[3]))
for _ in range(int(sys.argv[2])):
    print(" ".join("%.6f" % random.uniform(lo + 1, hi - 1) for lo, hi in limits))
PY
}

# close_poses A B MM: the pose records of files A and B agree (positions within MM, rotation
# entries within 1e-4), line by line.
close_poses() {
  python3 - "$1" "$2" "$3" <<'PY'
import sys
a = [[float(x) for x in l.split()] for l in open(sys.argv[1])]
b = [[float(x) for x in l.split()] for l in open(sys.argv[2])]
mm = float(sys.argv[3])
assert len(a) == len(b) and a, (len(a), len(b))
for k, (u, v) in enumerate(zip(a, b)):
    for i, (x, y) in enumerate(zip(u, v)):
        tol = mm if i % 4 == 3 else 1e-4
        assert abs(x - y) <= tol, f"line {k + 1}, value {i + 1}: {x} vs {y}"
PY
}

# --- a 6-joint model file: FK(IK(pose)) = pose ---------------------------------------------
random_joints "$M6" 100 5 > "$tmp/q6"
"$FK" --model "$M6" --pose --precision 6 < "$tmp/q6" > "$tmp/poses6" || fail "arm-fk poses"
"$IK" --model "$M6" --restarts 100 --precision 6 < "$tmp/poses6" > "$tmp/answers6" 2> "$tmp/err"; rc=$?
[ $rc -eq 0 ] || fail "6-joint poses: exit $rc: $(head -3 "$tmp/err")"
[ "$(wc -l < "$tmp/answers6")" -eq 100 ] || fail "6-joint poses: $(wc -l < "$tmp/answers6") answers"
python3 - "$M6" "$tmp/answers6" <<'PY' || fail "6-joint answers outside the limits"
import re, sys
limits = [tuple(map(float, m)) for m in re.findall(r'limits_deg = \[(-?[\d.]+), (-?[\d.]+)\]', open(sys.argv[1]).read())]
for l in open(sys.argv[2]):
    q = [float(x) for x in l.split()]
    assert len(q) == 6 and all(lo - 1e-6 <= v <= hi + 1e-6 for v, (lo, hi) in zip(q, limits)), q
PY
"$FK" --model "$M6" --pose --precision 6 < "$tmp/answers6" > "$tmp/back6" || fail "arm-fk back"
# The solver's tolerance is 0.01 mm and 1e-4 rad; the answers are printed to 1e-6 deg.
close_poses "$tmp/poses6" "$tmp/back6" 0.011 || fail "6-joint: FK of the answers is not the pose"
# The same answers on another run: --restarts is a budget of its own, not of time.
"$IK" --model "$M6" --restarts 100 --precision 6 < "$tmp/poses6" | cmp -s - "$tmp/answers6" ||
  fail "--restarts: another run gave other answers"
# JSON: the record, n joint values, the errors reached.
head -1 "$tmp/poses6" | "$IK" --model "$M6" --restarts 100 --json > "$tmp/j" || fail "--json: exit $?"
python3 -c '
import json, sys
o = json.loads(open(sys.argv[1]).read())
assert len(o["pose"]) == 12 and len(o["q"]) == 6, o
assert 0 <= o["position_error"] <= 0.01 and 0 <= o["orientation_error"] <= 0.0058, o
' "$tmp/j" || fail "--json: $(cat "$tmp/j")"

# --- --all: distinct solutions, each a solution --------------------------------------------
head -5 "$tmp/poses6" > "$tmp/five"
for k in 1 2 3 4 5; do
  sed -n "${k}p" "$tmp/five" | "$IK" --model "$M6" --all --restarts 80 --precision 6 > "$tmp/all" || fail "--all: exit $?"
  n=$(wc -l < "$tmp/all")
  [ "$n" -ge 2 ] || fail "--all pose $k: $n solutions, a 6R arm of this kind has up to 8"
  "$FK" --model "$M6" --pose --precision 6 < "$tmp/all" > "$tmp/allback"
  for i in $(seq "$n"); do sed -n "${k}p" "$tmp/five"; done > "$tmp/want"
  close_poses "$tmp/want" "$tmp/allback" 0.011 || fail "--all pose $k: a solution misses the pose"
  python3 - "$tmp/all" <<'PY' || fail "--all pose $k: two solutions are the same (0.1 deg)"
import sys
q = [[float(x) for x in l.split()] for l in open(sys.argv[1])]
for i in range(len(q)):
    for j in range(i):
        assert max(abs(a - b) for a, b in zip(q[i], q[j])) > 0.1, (q[i], q[j])
PY
done

# --- a 4-joint arm: position; approach with --task approach ---------------------------------
random_joints "$M4" 100 7 > "$tmp/q4"
"$FK" --model "$M4" --precision 6 < "$tmp/q4" > "$tmp/points4" || fail "arm-fk points"
"$IK" --model "$M4" --restarts 50 --precision 6 < "$tmp/points4" > "$tmp/answers4" || fail "4-joint points: exit $?"
[ "$(awk '{print NF}' "$tmp/answers4" | sort -u)" = "4" ] || fail "4-joint answers are not 4 values"
"$FK" --model "$M4" --precision 6 < "$tmp/answers4" > "$tmp/back4"
python3 - "$tmp/points4" "$tmp/back4" <<'PY' || fail "4-joint: FK of the answers is not the point"
import sys
a = [[float(x) for x in l.split()] for l in open(sys.argv[1])]
b = [[float(x) for x in l.split()] for l in open(sys.argv[2])]
assert len(a) == len(b) == 100
assert max(sum((x - y) ** 2 for x, y in zip(u, v)) ** 0.5 for u, v in zip(a, b)) <= 0.011
PY
# Approach records "x y z ax ay az": the position and the tool's z axis (column 3) of FK poses.
"$FK" --model "$M4" --pose --precision 9 < "$tmp/q4" | awk '{print $4, $8, $12, $3, $7, $11}' > "$tmp/approach4"
"$IK" --model "$M4" < "$tmp/approach4" > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "approach records on 4 joints without --task: exit $rc, want 1"
grep -q "^arm-ik: line 1: a record of 6 numbers asks for the position and approach axis (5 conditions), which the 4 joints of model four-joint cannot meet in general: give --task position" "$tmp/err" ||
  fail "approach refusal: $(head -2 "$tmp/err")"
"$IK" --model "$M4" --task approach --restarts 50 --precision 6 < "$tmp/approach4" > "$tmp/answers4a" || fail "--task approach: exit $?"
cut -d'#' -f1 "$tmp/answers4a" | "$FK" --model "$M4" --pose --precision 9 > "$tmp/back4a"
python3 - "$tmp/approach4" "$tmp/back4a" "$tmp/answers4a" <<'PY' || fail "4-joint approach: FK of the answers misses"
import math, sys
want = [[float(x) for x in l.split()] for l in open(sys.argv[1])]
got = [[float(x) for x in l.split()] for l in open(sys.argv[2])]
assert len(want) == len(got) == 100
for w, g in zip(want, got):
    p = (g[3], g[7], g[11]); z = (g[2], g[6], g[10])
    assert math.dist(p, w[:3]) <= 0.011, (w, g)
    cos = sum(a * b for a, b in zip(z, w[3:])) / math.hypot(*w[3:])
    assert math.degrees(math.acos(min(1, cos))) <= 0.0058 + 1e-6, (w, g)
# The comment states the approach error left (deg), as for the thesis arms: within 1e-4 rad.
errs = [float(l.split("# approach error ")[1].split()[0]) for l in open(sys.argv[3])]
assert len(errs) == 100 and all(0 <= e <= 0.0058 for e in errs), errs
PY
# A pose record on 4 joints: refused without --task, solved as a position with --task position.
head -1 "$tmp/q4" | "$FK" --model "$M4" --pose > "$tmp/pose4"
"$IK" --model "$M4" < "$tmp/pose4" > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -q "^arm-ik: line 1: a record of 12 numbers asks for the position and orientation (6 conditions)" "$tmp/err" ||
  fail "pose on 4 joints: exit $rc: $(cat "$tmp/err")"
"$IK" --model "$M4" --task position --restarts 50 < "$tmp/pose4" > /dev/null || fail "pose record, --task position: exit $?"
# A task the record does not carry.
"$IK" --model "$M4" --task approach 300 0 200 > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -q "^arm-ik: line 1: --task approach asks for the position and approach axis, which a record of 3 numbers does not carry" "$tmp/err" ||
  fail "--task approach on a point: exit $rc: $(cat "$tmp/err")"

# --- failures named, on their lines; the good lines still answered ---------------------------
# The four-joint arm's reach bound: tool 100 mm + d1 80 + a 200 + a 180 = 560 mm.
# (-300, 0, 150) lies behind the yaw (limits ±160 deg): reachable only at yaw ±180 deg, or with
# the shoulder (±100 deg) tipped back further than it goes.
printf '300 0 200\n2000 0 0\n-300 0 150\n' | "$IK" --model "$M4" --restarts 20 > "$tmp/out" 2> "$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "failures: exit $rc, want 1"
[ "$(wc -l < "$tmp/out")" -eq 1 ] || fail "failures: $(wc -l < "$tmp/out") answers, want 1"
grep -qx "arm-ik: line 2: (2000, 0, 0) is out of reach: 2000.0 mm from the base, the arm reaches at most 560.0 mm" "$tmp/err" ||
  fail "out of reach: $(cat "$tmp/err")"
grep -qE "^arm-ik: line 3: \(-300, 0, 150\) is reachable only outside the joint limits: joint (1 \(yaw\) would be -?180.0 deg, its limits are -160.0 deg to 160.0 deg|2 \(shoulder\) would be 1[0-9][0-9].[0-9] deg, its limits are -100.0 deg to 100.0 deg)$" "$tmp/err" ||
  fail "joint limit: $(cat "$tmp/err")"
# (0, 0, 900) on the 6-joint arm: within the 1085 mm bound (150 + 350 + 300 + 110 + 95 + 80) but
# above what it reaches with its wrist offsets; no convergence, the best error stated.
"$IK" --model "$M6" --restarts 20 0 0 900 > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "no convergence: exit $rc"
grep -qE "^arm-ik: line 1: \(0, 0, 900\): no convergence: no joint values within the limits found \(20 restarts\): the best is [0-9]+\.[0-9]{3} mm away$" "$tmp/err" ||
  fail "no convergence message: $(cat "$tmp/err")"
best=$(sed -E 's/.*the best is ([0-9.]+) mm.*/\1/' "$tmp/err")
python3 -c "import sys; sys.exit(0 if $best > 1 else 1)" || fail "no convergence: best $best mm, an answer?"

# --- the thesis arms: closed form and --solver numeric agree --------------------------------
for m in ai-arm dc-arm; do
  python3 - > "$tmp/qt" <<'PY'
import random
random.seed(4)
for _ in range(20):
    print(" ".join("%.6f" % random.uniform(-140, 140) for _ in range(5)))
PY
  while read -r q; do
    pose=$("$FK" --model $m --pose --precision 9 $q)
    seed=$(echo "$q" | awk '{for (i = 1; i <= NF; i++) printf "%s ", $i + 2}')
    closed=$("$IK" --model $m --precision 6 --seed $seed $pose) || fail "$m closed: exit $?"
    numeric=$("$IK" --model $m --solver numeric --task pose --restarts 0 --precision 6 --seed $seed $pose) ||
      fail "$m numeric: exit $?"
    # A seed 2 deg off one of the four exact solutions: both come to it (the closed form's is the
    # nearest to the seed, numeric IK's the seed's basin).
    python3 -c "
import sys
a = [float(x) for x in '$closed'.split()]; b = [float(x) for x in '$numeric'.split()]
assert len(a) == len(b) == 5 and max(abs(x - y) for x, y in zip(a, b)) < 0.01, (a, b)
" || fail "$m: closed form '$closed', numeric '$numeric' for $q"
  done < "$tmp/qt"
  # Positions: the family is infinite; both answers reach the point.
  "$FK" --model $m --precision 6 < "$tmp/qt" > "$tmp/pt"
  "$IK" --model $m --precision 6 < "$tmp/pt" | "$FK" --model $m --precision 6 > "$tmp/c"
  "$IK" --model $m --solver numeric --restarts 20 --precision 6 < "$tmp/pt" | "$FK" --model $m --precision 6 > "$tmp/n"
  python3 - "$tmp/pt" "$tmp/c" "$tmp/n" <<'PY' || fail "$m: an answer misses its point"
import math, sys
p, c, n = ([[float(x) for x in l.split()] for l in open(f)] for f in sys.argv[1:4])
assert len(p) == len(c) == len(n) == 20
assert all(math.dist(a, b) <= 0.011 for a, b in zip(p, c)) and all(math.dist(a, b) <= 0.011 for a, b in zip(p, n))
PY
done

# --- usage errors -------------------------------------------------------------------------
"$IK" --model "$M6" --solver closed 300 0 300 > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "not of the thesis's joint structure" "$tmp/err" || fail "--solver closed on 6 joints: exit $rc: $(cat "$tmp/err")"
"$IK" --model "$M6" --swivel 10 300 0 300 > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "closed form's; model six-joint is solved numerically" "$tmp/err" || fail "--swivel numeric: exit $rc: $(cat "$tmp/err")"
"$IK" --model "$M6" --seed 1 2 3 4 5 > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--seed: 5 values for the 6 joints of model six-joint" "$tmp/err" || fail "--seed count: exit $rc: $(cat "$tmp/err")"
# Six seed values, then the record: the seed is the first answer when it meets the record.
q=$(head -1 "$tmp/q6"); pose=$(head -1 "$tmp/poses6")
out=$("$IK" --model "$M6" --restarts 0 --precision 6 --seed $q $pose) || fail "--seed with 6 values: exit $?"
python3 -c "
a = [float(x) for x in '$q'.split()]; b = [float(x) for x in '$out'.split()]
assert max(abs(x - y) for x, y in zip(a, b)) < 1e-3, (a, b)
" || fail "--seed: '$out' is not the seed '$q'"

# --- URDF out and back in ------------------------------------------------------------------
for m in ai-arm dc-arm "$M6" "$M4"; do
  "$FK" --print-model "$m" --format urdf > "$tmp/m.urdf" || fail "--print-model $m --format urdf: exit $?"
  check_urdf "$tmp/m.urdf" > /dev/null || fail "check_urdf refuses the URDF of $m"
  case $m in ai-arm|dc-arm) random_joints <(printf 'limits_deg = [-140, 140]\n%.0s' 1 2 3 4 5) 50 9 > "$tmp/qu" ;;
                          *) random_joints "$m" 50 9 > "$tmp/qu" ;; esac
  "$FK" --model "$m" --pose --precision 9 < "$tmp/qu" > "$tmp/a"
  "$FK" --model "$tmp/m.urdf" --tip tool --pose --precision 9 < "$tmp/qu" > "$tmp/b" || fail "$m: the URDF read back: exit $?"
  close_poses "$tmp/a" "$tmp/b" 1e-6 || fail "$m: FK of the URDF differs from the model's"
done
# No --tip: a usage error naming the leaf links.
"$FK" --model "$tmp/m.urdf" 0 0 0 0 > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "a URDF model needs --tip LINK, the tool's link: one of its leaf links tool" "$tmp/err" ||
  fail "URDF without --tip: exit $rc: $(cat "$tmp/err")"
# arm-ik on a URDF: the 6-joint arm through its URDF solves its poses.
"$FK" --print-model "$M6" --format urdf > "$tmp/six.urdf"
head -10 "$tmp/poses6" | "$IK" --model "$tmp/six.urdf" --tip tool --restarts 100 --precision 6 > "$tmp/u6" || fail "arm-ik on a URDF: exit $?"
"$FK" --model "$M6" --pose --precision 6 < "$tmp/u6" > "$tmp/u6back"
head -10 "$tmp/poses6" > "$tmp/u6want"
close_poses "$tmp/u6want" "$tmp/u6back" 0.011 || fail "arm-ik on a URDF: FK of the answers misses"
# A tool that reads no URDF says so.
"$BIN/arm-grasp" --model "$tmp/six.urdf" < /dev/null > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "reads no URDF model here: arm-grasp needs the thesis's joint structure" "$tmp/err" || fail "arm-grasp on a URDF: exit $rc: $(cat "$tmp/err")"
echo "arm-ik numeric: all checks passed"
