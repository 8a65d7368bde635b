#!/usr/bin/env bash
# CLI test of arm-plot: the SVG is well formed (python's XML parser), every drawn arm point is
# where FK (arm-fk, an independent tool) and the documented projection put it (a tray plan's two
# arms each from its own base, placed by the calibration files), the legend lists exactly what
# is drawn, the coordinate ticks are where their values project, the target is where the
# thesis's camera point maps, the time plot's lines are the samples, and the picture renders to
# PNG (rsvg-convert).
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
SRC=${ARM_SRC:?ARM_SRC not set}
P="$BIN/arm-plot"; FK="$BIN/arm-fk"; G="$BIN/arm-grasp"; T="$BIN/arm-traj"
fail() { echo "FAIL: $*" >&2; exit 1; }
for t in "$P" "$FK" "$G" "$T"; do [ -x "$t" ] || fail "$t not built"; done
command -v rsvg-convert >/dev/null || fail "rsvg-convert missing: run scripts/setup (librsvg2-bin)"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$G" --model dc-arm bottle 76.35 1.62 438.5 > "$tmp/plan" || fail "arm-grasp: exit $?"
"$P" --model dc-arm --target 76.35 1.62 438.5 < "$tmp/plan" > "$tmp/views.svg" || fail "views: exit $?"
# The configurations the records reach, one a line, and their frame origins from arm-fk.
awk 'BEGIN { for (j = 1; j <= 5; j++) q[j] = 0 }
     $1 == "move" { for (j = 1; j <= 5; j++) q[j] = $(j + 1) }
     $1 == "joint" { q[$2] = $3 }
     $1 == "move" || $1 == "joint" { print q[1], q[2], q[3], q[4], q[5] }' "$tmp/plan" > "$tmp/poses"
"$FK" --model dc-arm --frames --precision 9 < "$tmp/poses" > "$tmp/frames" || fail "arm-fk --frames"
python3 - "$tmp/views.svg" "$tmp/frames" <<'PY' || fail "views: the SVG does not match FK"
import sys, xml.etree.ElementTree as ET
ns = {"s": "http://www.w3.org/2000/svg"}
root = ET.parse(sys.argv[1]).getroot()          # well formed, or this raises
frames = [[float(x) for x in l.split()] for l in open(sys.argv[2])]
views = root.findall(".//s:g[@class='view']", ns)
assert [v.get("id") for v in views] == ["front", "side", "top"], [v.get("id") for v in views]
# Default calibration (hand-worked from the brief): base = (cx - 40.75, cz - 16.7, -cy - 56.68).
cam = (76.35, 1.62, 438.5)
target = (cam[0] + (35.6 - 76.35), cam[2] + (421.8 - 438.5), -cam[1] + (-58.3 + 1.62))
for v in views:
    u = [float(x) for x in v.get("data-axis-u").split(",")]
    w = [float(x) for x in v.get("data-axis-v").split(",")]
    s, cx, cy = (float(v.get(k)) for k in ("data-scale", "data-cx", "data-cy"))
    px = lambda p: (cx + s * sum(a * b for a, b in zip(p, u)), cy - s * sum(a * b for a, b in zip(p, w)))
    arms = v.findall("s:g/s:polyline[@class='arm']", ns)
    assert len(arms) == len(frames), (v.get("id"), len(arms), len(frames))
    for k, (pl, f) in enumerate(zip(arms, frames)):
        assert pl.get("data-pose") == str(k)
        pts = [tuple(map(float, xy.split(","))) for xy in pl.get("points").split()]
        origins = [f[i:i + 3] for i in range(0, 18, 3)]
        distinct = [o for i, o in enumerate(origins) if i == 0 or max(abs(a - b) for a, b in zip(o, origins[i - 1])) > 1e-6]
        want = [px(o) for o in distinct]
        assert len(pts) == len(want) == 3, (k, pts, want)   # shoulder, elbow, tool
        for a, b in zip(pts, want):
            assert abs(a[0] - b[0]) < 0.01 and abs(a[1] - b[1]) < 0.01, (v.get("id"), k, a, b)
    tg = v.find("s:g/s:g[@class='target']", ns)
    tx, ty = px(target)
    assert abs(float(tg.get("data-x")) - tx) < 0.01 and abs(float(tg.get("data-y")) - ty) < 0.01, (v.get("id"), tg.attrib, tx, ty)
    names = [o.get("data-name") for o in v.findall("s:g/s:polygon[@class='obstacle']", ns)]
    assert "platform" in names, (v.get("id"), names)
# Views are true projections (not mirrored): u x v points at the viewer (front: forward = +y,
# side: the robot's right = -x, top: up = -z in the default base frame).
for v, toward in zip(views, ([0, 1, 0], [-1, 0, 0], [0, 0, -1])):
    u = [float(x) for x in v.get("data-axis-u").split(",")]; w = [float(x) for x in v.get("data-axis-v").split(",")]
    n = [u[1]*w[2] - u[2]*w[1], u[2]*w[0] - u[0]*w[2], u[0]*w[1] - u[1]*w[0]]
    assert max(abs(a - b) for a, b in zip(n, toward)) < 1e-9, (v.get("id"), n)
PY
rsvg-convert "$tmp/views.svg" -o "$tmp/views.png" || fail "rsvg-convert cannot render the views"
head -c 8 "$tmp/views.png" | od -An -tx1 | grep -q "89 50 4e 47" || fail "views.png is not a PNG"

# The time plot: arm-traj's samples; every line point is a sample (t s, angle deg).
"$T" --model dc-arm --rate 20 < "$tmp/plan" > "$tmp/traj" || fail "arm-traj: exit $?"
"$P" --model dc-arm -o "$tmp/joints.svg" < "$tmp/traj" || fail "joints: exit $?"
python3 - "$tmp/joints.svg" "$tmp/traj" <<'PY' || fail "joints: the SVG does not match the samples"
import sys, xml.etree.ElementTree as ET
ns = {"s": "http://www.w3.org/2000/svg"}
root = ET.parse(sys.argv[1]).getroot()
rows = [l.split() for l in open(sys.argv[2]) if l.strip() and not l.startswith("gripper")]
samples = [(float(r[5][2:]) / 1000.0, [float(x) for x in r[:5]]) for r in rows]
g = root.find(".//s:g[@class='plot']", ns)
t0, sx, y0, sy = (float(g.get(k)) for k in ("data-t0", "data-sx", "data-y0", "data-sy"))
lines = g.findall("s:polyline[@class='joint']", ns)
assert len(lines) == 5
for j, pl in enumerate(lines):
    assert pl.get("data-joint") == str(j + 1)
    pts = [tuple(map(float, xy.split(","))) for xy in pl.get("points").split()]
    assert len(pts) == len(samples), (len(pts), len(samples))
    for (x, y), (t, q) in zip(pts, samples):
        assert abs((x - t0) / sx - t) < 1e-3 and abs((y0 - y) / sy - q[j]) < 0.01, (j, x, y, t, q)
PY
rsvg-convert "$tmp/joints.svg" -o "$tmp/joints.png" || fail "rsvg-convert cannot render the time plot"
# A tray plan, both arms in one picture: each arm is drawn from its own base. Where the left
# base is in the right arm's frame follows from the two calibration files (read here with
# tomllib, not through armkit): base = R·camera + t for each arm, so the left base's origin is at
# camera c = Rl^T (0 - tl), and in the right frame at Rr·c + tr. Every vertex of each arm is then
# arm-fk's frame origin of that arm's pose, placed the same way and projected.
"$G" --model dc-arm tray 281.1 -62.2 533 -145.8 -62.2 533 > "$tmp/tray" || fail "arm-grasp tray: exit $?"
"$P" --model dc-arm < "$tmp/tray" > "$tmp/tray.svg" || fail "tray views: exit $?"
for side in right left; do
  awk -v side="$side" 'BEGIN { for (j = 1; j <= 5; j++) q[j] = 0 }
       $NF != "arm=" side { next }
       $1 == "move" { for (j = 1; j <= 5; j++) q[j] = $(j + 1) }
       $1 == "joint" { q[$2] = $3 }
       $1 == "move" || $1 == "joint" { print q[1], q[2], q[3], q[4], q[5] }' "$tmp/tray" > "$tmp/poses-$side"
done
"$FK" --model dc-arm --frames --precision 9 < "$tmp/poses-right" > "$tmp/frames-right" || fail "arm-fk right"
"$FK" --model dc-arm-left --frames --precision 9 < "$tmp/poses-left" > "$tmp/frames-left" || fail "arm-fk left"
python3 - "$tmp/tray.svg" "$tmp/frames-right" "$tmp/frames-left" "$SRC/data/calibration" <<'PY' || fail "tray: the arms are not drawn from their own bases"
import sys, tomllib, xml.etree.ElementTree as ET
ns = {"s": "http://www.w3.org/2000/svg"}
root = ET.parse(sys.argv[1]).getroot()
cal = {m: tomllib.load(open(f"{sys.argv[4]}/{m}.toml", "rb"))["camera_to_base"] for m in ("dc-arm", "dc-arm-left")}
def to_base(c, p):   # R p + t
    return [sum(c["rotation"][i][k] * p[k] for k in range(3)) + c["translation_mm"][i] for i in range(3)]
def to_camera(c, p): # R^T (p - t)
    d = [p[i] - c["translation_mm"][i] for i in range(3)]
    return [sum(c["rotation"][k][i] * d[k] for k in range(3)) for i in range(3)]
place = {"right": lambda p: p, "left": lambda p: to_base(cal["dc-arm"], to_camera(cal["dc-arm-left"], p))}
left_base = place["left"]([0, 0, 0])
assert max(abs(a - b) for a, b in zip(left_base, (94.55 - 40.75, 0, 0))) < 1e-9, left_base  # 53.8 mm to the left
frames = {side: [[float(x) for x in l.split()] for l in open(f)] for side, f in (("right", sys.argv[2]), ("left", sys.argv[3]))}
for v in root.findall(".//s:g[@class='view']", ns):
    u = [float(x) for x in v.get("data-axis-u").split(",")]
    w = [float(x) for x in v.get("data-axis-v").split(",")]
    s, cx, cy = (float(v.get(k)) for k in ("data-scale", "data-cx", "data-cy"))
    px = lambda p: (cx + s * sum(a * b for a, b in zip(p, u)), cy - s * sum(a * b for a, b in zip(p, w)))
    for side in ("right", "left"):
        arms = v.findall(f"s:g/s:polyline[@class='arm'][@data-arm='{side}']", ns)
        assert len(arms) == len(frames[side]), (v.get("id"), side, len(arms), len(frames[side]))
        for pl, f in zip(arms, frames[side]):
            pts = [tuple(map(float, xy.split(","))) for xy in pl.get("points").split()]
            base = px(place[side]([0, 0, 0]))
            assert abs(pts[0][0] - base[0]) < 0.01 and abs(pts[0][1] - base[1]) < 0.01, (v.get("id"), side, pts[0], base)
            origins = [f[i:i + 3] for i in range(0, 18, 3)]
            distinct = [o for i, o in enumerate(origins) if i == 0 or max(abs(a - b) for a, b in zip(o, origins[i - 1])) > 1e-6]
            want = [px(place[side](o)) for o in distinct]
            assert len(pts) == len(want), (side, pts, want)
            for a, b in zip(pts, want):
                assert abs(a[0] - b[0]) < 0.01 and abs(a[1] - b[1]) < 0.01, (v.get("id"), side, a, b)
# The front view puts the left base 53.8 mm to the robot's left of the right one (u = base x).
front = root.find(".//s:g[@id='front']", ns)
r0 = front.find("s:g/s:polyline[@data-arm='right']", ns).get("points").split()[0]
l0 = front.find("s:g/s:polyline[@data-arm='left']", ns).get("points").split()[0]
dx = (float(l0.split(",")[0]) - float(r0.split(",")[0])) / float(front.get("data-scale"))
assert abs(dx - 53.8) < 0.01, dx  # pixels to 3 decimals: 0.005 mm at 0.23 px/mm
PY
# The legend lists the series drawn, and only those: each arm's last and earlier poses and the
# obstacles here (no target was given); with one pose, no obstacles and no target, just the pose.
legend_check() {  # svg, expected series (space separated)
  python3 - "$1" "$2" <<'PY'
import sys, xml.etree.ElementTree as ET
ns = {"s": "http://www.w3.org/2000/svg"}
root = ET.parse(sys.argv[1]).getroot()
legend = [g.get("data-series") for g in root.findall(".//s:g[@class='legend-entry']", ns)]
drawn = {e.get("data-series") for e in root.iter() if e.get("data-series") and e.get("class") != "legend-entry"}
assert sorted(legend) == sorted(set(legend)), legend
assert set(legend) == drawn, (legend, drawn)
assert set(legend) == set(sys.argv[2].split()), (legend, sys.argv[2])
PY
}
legend_check "$tmp/tray.svg" "right-arm-last right-arm-earlier left-arm-last left-arm-earlier obstacles" || fail "tray legend"
"$P" --model dc-arm --no-obstacles 0 0 0 0 0 > "$tmp/lone.svg" || fail "one pose: exit $?"
legend_check "$tmp/lone.svg" "arm-last" || fail "one-pose legend"
legend_check "$tmp/views.svg" "arm-last arm-earlier obstacles target" || fail "bottle legend"
# Coordinate ticks in mm: on both axes of every view, evenly spaced by a 1-2-5 step, each label
# where its value projects, and covering the axis's range (the panel's extent in mm) to within
# one step at each end.
python3 - "$tmp/views.svg" <<'PY' || fail "ticks"
import sys, math, xml.etree.ElementTree as ET
ns = {"s": "http://www.w3.org/2000/svg"}
root = ET.parse(sys.argv[1]).getroot()
for v in root.findall(".//s:g[@class='view']", ns):
    s, cx, cy = (float(v.get(k)) for k in ("data-scale", "data-cx", "data-cy"))
    panel = v.find("s:rect[@class='panel']", ns)
    x0, y0, size = float(panel.get("x")), float(panel.get("y")), float(panel.get("width"))
    rng = {"u": ((x0 - cx) / s, (x0 + size - cx) / s), "v": ((cy - y0 - size) / s, (cy - y0) / s)}
    for axis in ("u", "v"):
        g = v.find(f"s:g[@class='ticks'][@data-axis='{axis}']", ns)
        assert g is not None, (v.get("id"), axis)
        labels = g.findall("s:text[@class='tick-label']", ns)
        vals = [float(t.text) for t in labels]
        assert len(vals) >= 3, (v.get("id"), axis, vals)
        step = vals[1] - vals[0]
        mant = step / 10 ** math.floor(math.log10(step))
        assert any(abs(mant - m) < 1e-9 for m in (1, 2, 5)), step
        assert all(abs((b - a) - step) < 1e-9 for a, b in zip(vals, vals[1:])), vals
        assert 0.0 in vals, vals
        lo, hi = rng[axis]
        assert lo - 1e-6 <= vals[0] < lo + step and hi - step < vals[-1] <= hi + 1e-6, (v.get("id"), axis, vals, lo, hi)
        for t, val in zip(labels, vals):
            at = float(t.get("x")) if axis == "u" else float(t.get("y"))
            want = cx + s * val if axis == "u" else cy - s * val
            assert abs(at - want) < 0.01, (v.get("id"), axis, val, at, want)
PY
# One arm at a time: --arm left with the left arm's model.
"$P" --model dc-arm-left --arm left < "$tmp/tray" > "$tmp/left.svg" || fail "--arm left: exit $?"
python3 -c "import xml.etree.ElementTree as E; E.parse('$tmp/left.svg')" || fail "left.svg not well formed"
# Where the left base is needs its calibration: a left model without one is refused (exit 2).
"$FK" --print-model dc-arm-left | sed '0,/^name = .*/s//name = "my-left"/' > "$tmp/my-left.toml"
"$P" --model dc-arm --left-model "$tmp/my-left.toml" < "$tmp/tray" > /dev/null 2> "$tmp/err"; rc=$?
[ $rc = 2 ] && grep -q "my-left" "$tmp/err" || fail "left model without a calibration: exit $rc, '$(cat "$tmp/err")'"
"$P" --model dc-arm 40 80 -110 -110 -30 --title 'Table 5.2 <pose> & "grasp"' > "$tmp/one.svg" || fail "one pose: exit $?"
python3 -c "import xml.etree.ElementTree as E; r = E.parse('$tmp/one.svg').getroot(); assert 'Table 5.2 <pose>' in ''.join(r.itertext())" \
  || fail "a title with markup characters is not escaped"
# Bad input.
printf '1 2 3 4 5\nbogus\n' | "$P" --model dc-arm > "$tmp/bad.svg" 2>"$tmp/err"; rc=$?
[ $rc = 1 ] && grep -q "line 2:" "$tmp/err" || fail "bad record: exit $rc, '$(cat "$tmp/err")'"
python3 -c "import xml.etree.ElementTree as E; E.parse('$tmp/bad.svg')" || fail "with a bad record the good ones are still drawn"
"$P" --model dc-arm </dev/null >/dev/null 2>"$tmp/err"; rc=$?
[ $rc = 1 ] && grep -q "no poses" "$tmp/err" || fail "no records: exit $rc"
"$P" --model dc-arm -o /no/such/dir/x.svg 1 2 3 4 5 2>/dev/null; [ $? = 3 ] || fail "unwritable -o: want exit 3"
"$P" --help > "$tmp/help" || fail "--help: exit $?"
grep -q "^Usage: arm-plot \[OPTIONS\] \[record...\]" "$tmp/help" || fail "--help usage changed"
# The man page against --help: tests/cli/man-pages_test.sh.
echo "arm-plot: all passed"
