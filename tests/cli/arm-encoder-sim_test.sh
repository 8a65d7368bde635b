#!/usr/bin/env bash
# arm-encoder-sim end to end: the issue's checks (830,000 x4 counts per shoulder-pitch turn,
# 223,333 edges/s at 6,700 rpm, 290,133 on the wrist at 8,500 rpm, a sampled decoder at twice
# the edge rate misses nothing and below it reports what it missed), the VCD's pulses and its
# reading by sigrok-cli, every counter wrap in the JSON, bad input, and --help vs the man page.
set -u
bin=${ARM_BIN:?ARM_BIN must point at build/bin}/arm-encoder-sim
src=${ARM_SRC:?ARM_SRC must point at the source tree}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok:   $*"; }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
val() { awk -v k="$1" '$1 == k { print $2 }' "$2"; }
expect_eq() { if [[ "$2" == "$3" ]]; then ok "$1 = $3"; else bad "$1: got '$2', expected '$3'"; fi; }

# 1. One joint revolution of shoulder pitch: 415 x 500 x 4 = 830,000 x4 counts.
"$bin" --joint shoulder-pitch --move 0 360 --speed 90 --accel 900 --counts-only >"$tmp/rev" || bad "move exit $?"
expect_eq "x4 for one shoulder-pitch turn" "$(val x4 "$tmp/rev")" 830000
expect_eq "x2" "$(val x2 "$tmp/rev")" 415000
expect_eq "x1" "$(val x1 "$tmp/rev")" 207500
expect_eq "counts_per_joint_rev" "$(val counts_per_joint_rev "$tmp/rev")" 830000
# 830,000 = 12 x 65,536 + 43,568: the thesis's 16-bit CW counter wraps 12 times.
expect_eq "thesis_cw_wraps" "$(val thesis_cw_wraps "$tmp/rev")" 12
expect_eq "thesis_cw_counter" "$(val thesis_cw_counter "$tmp/rev")" 43568

# 2. Peak edge rate at 6,700 rpm: 6700 / 60 x 2000 = 223,333.3 edges/s.
"$bin" --joint shoulder-pitch --rpm 6700 --duration 0.05 --counts-only >"$tmp/fast" || bad "rpm exit $?"
expect_eq "peak_edge_rate_hz at 6700 rpm" "$(val peak_edge_rate_hz "$tmp/fast")" 223333.333
# 65,536 / 223,333.3 = 0.293 s to a 16-bit wrap.
expect_eq "wrap16_time_s" "$(val wrap16_time_s "$tmp/fast")" 0.293

# 3. Sampled decoder: twice the edge rate misses nothing; below it, it reports what it missed.
"$bin" --rpm 6700 --duration 0.05 --sample-rate 446667 --counts-only >"$tmp/s2" || bad "sampled exit $?"
expect_eq "sampled_missed at 2x" "$(val sampled_missed "$tmp/s2")" 0
expect_eq "sampled_illegal at 2x" "$(val sampled_illegal "$tmp/s2")" 0
expect_eq "sampled_keeps_up at 2x" "$(val sampled_keeps_up "$tmp/s2")" yes
"$bin" --rpm 6700 --duration 0.05 --sample-rate 150000 --counts-only >"$tmp/s1" || bad "sampled exit $?"
m=$(val sampled_missed "$tmp/s1")
[[ -n $m && $m -gt 0 ]] && ok "sampled_missed below the edge rate = $m" || bad "sampled_missed below the edge rate: '$m'"
expect_eq "sampled_keeps_up below" "$(val sampled_keeps_up "$tmp/s1")" no
# illegal transitions x 2 = missed counts when every miss is a double step
i=$(val sampled_illegal "$tmp/s1")
expect_eq "missed = 2 x illegal" "$m" "$((2 * i))"

# 4. VCD and CSV and edges: sigrok-cli reads the VCD and shows the channels.
"$bin" --joint wrist --rpm 200 --duration 0.005 --vcd "$tmp/e.vcd" --csv "$tmp/e.csv" --csv-rate 200000 \
  --edges "$tmp/e.txt" >"$tmp/w" || bad "vcd exit $?"
if command -v sigrok-cli >/dev/null; then
  sigrok-cli -I vcd -i "$tmp/e.vcd" --show >"$tmp/show" 2>&1 || bad "sigrok-cli failed: $(cat "$tmp/show")"
  for ch in A B Z CW CCW; do grep -q -- "- $ch: logic" "$tmp/show" && ok "sigrok-cli shows channel $ch" || bad "sigrok-cli lacks $ch"; done
else
  bad "sigrok-cli not installed (scripts/setup installs it)"
fi
expect_eq "edge lines = A/B edges + index edges" "$(grep -c -E ' [AB] ' "$tmp/e.txt")" "$(val edges "$tmp/w")"
expect_eq "CSV header" "$(head -1 "$tmp/e.csv")" "t_s,A,B,Z"
# samples at 0, 5 us, ..., 5 ms inclusive: 0.005 s x 200 kHz + 1
expect_eq "CSV rows (0.005 s at 200 kHz)" "$(($(wc -l <"$tmp/e.csv") - 1))" 1001
# IE2-512 on the wrist: 512 x 4 = 2,048 counts per motor turn.
expect_eq "wrist counts_per_motor_rev" "$(val counts_per_motor_rev "$tmp/w")" 2048

# 4b. The CW/CCW pulses as the counters get them, read back from the VCD of a 90-degree
# shoulder-pitch move: each 1 us wide (the pulse former's, man page), so at least the 120 ns high
# the PIC18F4520's Timer0/Timer1 external clock needs at 20 MHz (0.5 Tcy + 20 ns, Tcy = 200 ns),
# and low at least 120 ns between; nothing changes at the time of $dumpvars; and every pulse
# is there: 90 deg x 830,000 / 360 = 207,500, counted by sigrok-cli's counter decoder too.
vcd_check() {  # vcd file, expected CW pulses, expected CCW pulses
  python3 - "$@" <<'PY'
import sys, re
lines = open(sys.argv[1]).read().split("\n")
ts = next(l for l in lines if l.startswith("$timescale")).split()[1]
m = re.fullmatch(r"(1|10|100)(s|ms|us|ns|ps)", ts)
assert m, ts
unit_ns = int(m[1]) * {"s": 1e9, "ms": 1e6, "us": 1e3, "ns": 1, "ps": 1e-3}[m[2]]
wires = {l.split()[3]: l.split()[4] for l in lines if l.startswith("$var")}
now, dump_time, in_dump = None, None, False
changes = {n: [] for n in wires.values()}
for l in lines[lines.index("$enddefinitions $end") + 1:]:
    if not l: continue
    if l[0] == "#": now = int(l[1:]); continue
    if l == "$dumpvars": dump_time, in_dump = now, True; continue
    if l == "$end": in_dump = False; continue
    if in_dump: continue
    assert now != dump_time, ("a change at the $dumpvars time", l)
    changes[wires[l[1:]]].append((now * unit_ns, int(l[0])))
for name, want in (("CW", int(sys.argv[2])), ("CCW", int(sys.argv[3]))):
    ch = changes[name]
    assert len(ch) == 2 * want, (name, len(ch), want)
    for i in range(0, len(ch), 2):
        (t1, v1), (t0, v0) = ch[i], ch[i + 1]
        assert (v1, v0) == (1, 0), (name, ch[i:i + 2])
        assert t0 - t1 == 1000 and t0 - t1 >= 120, (name, "high", t0 - t1)
        if i + 2 < len(ch): assert ch[i + 2][0] - t0 >= 120, (name, "low", ch[i + 2][0] - t0)
PY
}
"$bin" --joint shoulder-pitch --move 0 90 --vcd "$tmp/m90.vcd" --json >"$tmp/m90.json" || bad "90-degree move exit $?"
vcd_check "$tmp/m90.vcd" 207500 0 && ok "VCD pulses 1 us, none at \$dumpvars (90-degree move)" || bad "VCD pulses of the 90-degree move"
# A reverse run from phase 0 has an edge at the motion's first instant: after $dumpvars.
"$bin" --joint shoulder-pitch --rpm -100 --duration 0.002 --vcd "$tmp/rev.vcd" >"$tmp/rev.txt" || bad "reverse exit $?"
vcd_check "$tmp/rev.vcd" 0 "$(val thesis_ccw_pulses "$tmp/rev.txt")" && ok "VCD of a reverse run from phase 0" || bad "VCD of a reverse run from phase 0"
expect_eq "vcd_lost_pulses (90-degree move)" "$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["vcd_lost_pulses"])' "$tmp/m90.json")" 0
if command -v sigrok-cli >/dev/null; then
  start=$(date +%s.%N)
  sigrok-cli -I vcd -i "$tmp/m90.vcd" -P counter:data=CW:data_edge=rising -A counter=edge_count >"$tmp/sr" 2>&1 \
    || bad "sigrok-cli counter: $(tail -3 "$tmp/sr")"
  took=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  expect_eq "sigrok-cli counts the CW pulses" "$(tail -1 "$tmp/sr" | grep -oE '[0-9]+$')" 207500
  echo "      (sigrok-cli took $took s)"
fi
# The wraps: every one listed, as a JSON array. 90 deg: 207,500 / 65,536 = 3.17, 3 wraps; one
# turn: 830,000 / 65,536 = 12.7, 12 wraps.
wraps_check() {  # json file, expected wraps
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); w=d["thesis_wrap_times_s"]; n=int(sys.argv[2])
assert isinstance(w, list) and len(w) == n == d["thesis_cw_wraps"] + d["thesis_ccw_wraps"], (w, n)
assert w == sorted(w) and all(0 < t <= d["duration_s"] for t in w), w' "$@"
}
wraps_check "$tmp/m90.json" $((207500 / 65536)) && ok "JSON lists the 3 wraps of 90 degrees" || bad "wraps of 90 degrees: $(cat "$tmp/m90.json")"
"$bin" --joint shoulder-pitch --move 0 360 --speed 90 --accel 900 --counts-only --json >"$tmp/rev.json" || bad "turn exit $?"
wraps_check "$tmp/rev.json" $((830000 / 65536)) && ok "JSON lists the 12 wraps of a turn" || bad "wraps of a turn: $(cat "$tmp/rev.json")"
"$bin" --joint shoulder-pitch --move 0 1 --counts-only --json >"$tmp/one.json" || bad "1-degree exit $?"
wraps_check "$tmp/one.json" 0 && ok "no wrap: an empty array" || bad "no wrap: $(cat "$tmp/one.json")"

# 4c. The fastest edges: the wrist's IE2-512 (512 lines, x4 = 2,048 edges a turn) at its
# motor's 8,500 rpm: 8,500 / 60 x 2,048 = 290,133.3 edges/s.
"$bin" --joint wrist --rpm 8500 --duration 0.01 --counts-only >"$tmp/wr" || bad "wrist exit $?"
expect_eq "wrist peak_edge_rate_hz at 8500 rpm" "$(val peak_edge_rate_hz "$tmp/wr")" 290133.333
expect_eq "wrist full_speed_edge_rate_hz" "$(val full_speed_edge_rate_hz "$tmp/wr")" 290133.333

# 5. A profile file, and its errors.
printf '# t_ms angle_deg\n0 0\n100 1\n200 0.5\n' >"$tmp/p"
"$bin" --profile "$tmp/p" --counts-only >"$tmp/pr" || bad "profile exit $?"
# 0.5 deg x 2,305.556 counts/deg = 1,152.8: the x4 count is its floor.
expect_eq "profile x4" "$(val x4 "$tmp/pr")" 1152
printf '0 0\n100 x\n' >"$tmp/pbad"
"$bin" --profile "$tmp/pbad" >/dev/null 2>"$tmp/err"; rc=$?
expect_eq "bad profile exit" "$rc" 1
grep -q '^arm-encoder-sim: line 2: ' "$tmp/err" && ok "bad profile message names line 2" || bad "message: $(cat "$tmp/err")"
printf '0 0\n0 1\n' >"$tmp/pbad2"
"$bin" --profile "$tmp/pbad2" >/dev/null 2>"$tmp/err"; rc=$?
expect_eq "non-increasing time exit" "$rc" 1
"$bin" --joint elbow-x --rpm 1 >/dev/null 2>"$tmp/err"; rc=$?
expect_eq "unknown joint exit" "$rc" 2
# The joints are the model's (arm-fk --print-model writes them), every one with a DC drive.
names=$("$(dirname "$bin")/arm-fk" --print-model dc-arm | sed -n 's/^name = "\(.*\)"$/\1/p' | grep -vx dc-arm | paste -sd, | sed 's/,/, /g')
grep -qxF "arm-encoder-sim: no joint named 'elbow-x' in model dc-arm; joints are $names" "$tmp/err" \
  && ok "unknown joint: no joint named it, the joints listed" || bad "message: $(cat "$tmp/err") (joints: $names)"
# An RX-64 joint exists but has no drive: it is not called unknown, and no joint is offered as
# valid (issue 12: ai-arm's elbow was listed among the valid joints while rejected).
"$bin" --model ai-arm --joint elbow --rpm 1 >/dev/null 2>"$tmp/err"; rc=$?
expect_eq "RX-64 elbow exit" "$rc" 2
grep -qxF "arm-encoder-sim: joint 'elbow' of model ai-arm has no DC drive (gear and encoder) to simulate; no joint of the model has one" "$tmp/err" \
  && ok "RX-64 joint: no DC drive, none offered" || bad "message: $(cat "$tmp/err")"
"$bin" --model ai-arm --joint elbw --rpm 1 >/dev/null 2>"$tmp/err"
grep -q "^arm-encoder-sim: no joint named 'elbw' in model ai-arm; joints are base, .*; none of them has a DC drive" "$tmp/err" \
  && ok "typo on ai-arm: no joint named it" || bad "message: $(cat "$tmp/err")"
"$bin" --no-such-option >/dev/null 2>&1; expect_eq "bad option exit" "$?" 2
"$bin" --rpm 1 --move 0 1 >/dev/null 2>&1; expect_eq "two motions exit" "$?" 2
"$bin" --model ai-arm --joint shoulder >/dev/null 2>&1; expect_eq "RX-64 joint (no DC drive) exit" "$?" 2

# 6. JSON.
"$bin" --rpm 6700 --duration 0.01 --json --counts-only >"$tmp/j" || bad "json exit $?"
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["counts_per_motor_rev"]==2000, d; assert d["sampled_keeps_up"]=="yes"' "$tmp/j" \
  && ok "JSON parses with the same figures" || bad "JSON: $(cat "$tmp/j")"

# 7. --help and the man page list the same options.
man=$src/man/arm-encoder-sim.1
"$bin" --help >"$tmp/help" || bad "--help exit"
for opt in $(grep -oE -- '--[a-z][a-z0-9-]+' "$tmp/help" | sort -u); do
  grep -q -- "${opt//-/\\\\-}" "$man" || grep -q -- "$opt" "$man" || bad "option $opt of --help is not in the man page"
done
for opt in $(grep -oE -- '\\-\\-[a-z][a-z0-9]*(\\-[a-z0-9]+)*' "$man" | sed 's/\\//g' | sort -u); do
  [[ $opt == --show ]] && continue  # sigrok-cli's option, quoted in the man page
  grep -q -- "$opt" "$tmp/help" || bad "option $opt of the man page is not in --help"
done
ok "--help and man page compared"

if ((fails)); then echo "$fails check(s) failed"; exit 1; fi
echo "all checks passed"
