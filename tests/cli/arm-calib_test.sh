#!/usr/bin/env bash
# CLI test of arm-calib: recovers a known camera-to-base transform from 20 noisy synthetic pairs
# (fixed seed) with an RMS at the noise level; exact pairs given as joint angles (FK by arm-fk,
# an independent tool) fit exactly; degenerate sets are rejected; the file it writes is a
# calibration arm-grasp accepts; joint zero offsets are recovered.
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
SRC=${ARM_SRC:?ARM_SRC not set}
C="$BIN/arm-calib"; FK="$BIN/arm-fk"; G="$BIN/arm-grasp"
fail() { echo "FAIL: $*" >&2; exit 1; }
for t in "$C" "$FK" "$G"; do [ -x "$t" ] || fail "$t not built"; done
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# The known transform: rotation 0.7 rad about (0.3, -0.5, 0.8), translation (120, -45, 310) mm
# (Rodrigues' formula, written out here independently of Eigen).
cat > "$tmp/known.py" <<'PY'
import math
ax = [0.3, -0.5, 0.8]; n = math.sqrt(sum(a * a for a in ax)); x, y, z = [a / n for a in ax]
c, s = math.cos(0.7), math.sin(0.7)
R = [[c + x*x*(1-c), x*y*(1-c) - z*s, x*z*(1-c) + y*s],
     [y*x*(1-c) + z*s, c + y*y*(1-c), y*z*(1-c) - x*s],
     [z*x*(1-c) - y*s, z*y*(1-c) + x*s, c + z*z*(1-c)]]
t = [120.0, -45.0, 310.0]
def apply(p): return [sum(R[r][k] * p[k] for k in range(3)) + t[r] for r in range(3)]
def inverse(b): d = [b[r] - t[r] for r in range(3)]; return [sum(R[k][r] * d[k] for k in range(3)) for r in range(3)]
PY
# 20 pairs, base points with Gaussian noise sigma = 0.5 mm per axis, seed 20110701.
python3 - "$tmp" > "$tmp/pairs" <<'PY'
import random, sys
sys.path.insert(0, sys.argv[1]); from known import apply
random.seed(20110701)
for i in range(20):
    p = [random.uniform(-300, 300), random.uniform(-300, 300), 400 + random.uniform(-300, 300)]
    b = [v + random.gauss(0, 0.5) for v in apply(p)]
    print(" ".join("%.4f" % v for v in p + b))
PY
"$C" --model dc-arm fit < "$tmp/pairs" > "$tmp/fit.toml" 2> "$tmp/err" || fail "fit: exit $? ($(cat "$tmp/err"))"
grep -q "20 pairs, RMS residual" "$tmp/err" || fail "fit: no RMS on stderr: $(cat "$tmp/err")"
python3 - "$tmp" <<'PY' || fail "fit: the known transform was not recovered"
import math, sys, tomllib
sys.path.insert(0, sys.argv[1]); from known import R, t
text = open(sys.argv[1] + "/fit.toml").read()
cal = tomllib.loads(text)
F = cal["camera_to_base"]["rotation"]; ft = cal["camera_to_base"]["translation_mm"]
# Rotation error: the angle of R^T F.
tr = sum(R[k][i] * F[k][i] for i in range(3) for k in range(3))
angle = math.degrees(math.acos(max(-1.0, min(1.0, (tr - 1) / 2))))
assert angle < 0.2, ("rotation off by", angle, "deg")
assert math.dist(ft, t) < 2.0, ("translation off", ft)
rms = float([l for l in text.splitlines() if l.startswith("# RMS:")][0].split()[2])
res = [float(l.split()[-1]) for l in text.splitlines() if l.startswith("#   line ")]
assert len(res) == 20, res
assert abs(math.sqrt(sum(r * r for r in res) / 20) - rms) < 2e-3, (rms, res)
# Noise level: sigma·√3·√(1 - 6/60) = 0.82 mm for a 6-parameter fit to 60 coordinates.
expected = 0.5 * math.sqrt(3) * math.sqrt(0.9)
assert 0.6 * expected < rms < 1.4 * expected, ("RMS", rms, "expected about", expected)
assert cal["model"] == "dc-arm" and "obstacle" in cal, cal.keys()
PY
# The written file is a calibration arm-grasp reads.
"$G" --model dc-arm --calib "$tmp/fit.toml" --print-calibration > /dev/null || fail "arm-grasp cannot read the fitted file"
"$C" --model dc-arm fit -o "$tmp/out.toml" < "$tmp/pairs" 2>/dev/null || fail "fit -o: exit $?"
cmp -s "$tmp/out.toml" "$tmp/fit.toml" || fail "fit -o FILE differs from standard output"

# Exact pairs from joint angles: camera = T^-1 · FK(q); the fit is exact.
for q in "10 20 30 -40 0" "-30 60 10 -90 0" "45 -20 -60 -30 0" "0 90 0 -45 0" "70 30 -20 -100 0"; do
  b=$("$FK" --model dc-arm --precision 9 $q)
  cam=$(python3 -c "import sys; sys.path.insert(0, '$tmp'); from known import inverse; print(' '.join('%.9f' % v for v in inverse([float(v) for v in '$b'.split()])))")
  echo "$cam $q"
done > "$tmp/joint-pairs"
"$C" --model dc-arm fit < "$tmp/joint-pairs" > "$tmp/j.toml" 2>/dev/null || fail "fit from joint angles: exit $?"
rms=$(awk '/^# RMS:/ { print $3 }' "$tmp/j.toml")
python3 -c "import sys; sys.exit(0 if float('$rms') < 1e-4 else 1)" || fail "fit from joint angles: RMS $rms, want ~0"

# Degenerate and short sets.
printf '0 0 400 0 0 0\n100 0 400 100 0 0\n200 0 400 200 0 0\n350 0 400 350 0 0\n' | "$C" fit > "$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc = 1 ] && grep -q "collinear" "$tmp/err" || fail "collinear set: exit $rc, '$(cat "$tmp/err")'"
[ -s "$tmp/out" ] && fail "collinear set: a calibration was written"
printf '5 5 5 1 1 1\n5 5 5 1 1 1\n5 5 5 1 1 1\n' | "$C" fit >/dev/null 2>"$tmp/err"; rc=$?
[ $rc = 1 ] && grep -q "collinear or coincide" "$tmp/err" || fail "coincident set: exit $rc"
printf '0 0 0 0 0 0\n100 0 0 100 0 0\n' | "$C" fit >/dev/null 2>"$tmp/err"; rc=$?
[ $rc = 1 ] && grep -q "at least 3" "$tmp/err" || fail "two pairs: exit $rc, '$(cat "$tmp/err")'"
printf '0 0 0 0 0\n' | "$C" fit >/dev/null 2>"$tmp/err"; rc=$?
[ $rc = 1 ] && grep -q "line 1: 5 numbers" "$tmp/err" || fail "5 numbers: exit $rc, '$(cat "$tmp/err")'"
printf '0 0 a 0 0 0\n' | "$C" fit >/dev/null 2>"$tmp/err"; rc=$?
[ $rc = 1 ] && grep -q "line 1:" "$tmp/err" || fail "not a number: exit $rc"
"$C" >/dev/null 2>&1; [ $? = 2 ] || fail "no subcommand: want exit 2"

# Joint zero offsets: measured = commanded + (2, -1, 0, 3, -0.5) deg + small noise.
python3 > "$tmp/offs" <<'PY'
import random
random.seed(5)
off = [2, -1, 0, 3, -0.5]
for i in range(30):
    c = [random.uniform(-120, 120) for _ in range(5)]
    m = [a + o + random.gauss(0, 0.05) for a, o in zip(c, off)]
    print(" ".join("%.4f" % v for v in c + m))
PY
"$C" --model dc-arm offsets < "$tmp/offs" > "$tmp/o" || fail "offsets: exit $?"
python3 - "$tmp/o" <<'PY' || fail "offsets not recovered: $(cat "$tmp/o")"
import sys
rows = [l.split() for l in open(sys.argv[1]) if not l.startswith("#")]
want = [2, -1, 0, 3, -0.5]
assert len(rows) == 5
for r, w in zip(rows, want):
    assert abs(float(r[2]) - w) < 0.05, (r, w)
    assert float(r[3]) < 0.1, r
# zero_units: the DC arm's 2 units per degree, direction +1, zero 360.
assert abs(float(rows[0][4]) - (360 + 2 * 2)) < 0.1, rows[0]
PY
"$C" --help > "$tmp/help" || fail "--help: exit $?"
grep -q "^Usage: arm-calib \[OPTIONS\] SUBCOMMAND" "$tmp/help" || fail "--help usage changed"
# The man page against --help: tests/cli/man-pages_test.sh.
echo "arm-calib: all passed"
