#!/usr/bin/env bash
# scripts/demo says what it is doing while it builds: scripts/progress turns the build's output
# into "building: N%" lines (CMake's Makefiles and Ninja formats), keeps the whole output in its
# log, and scripts/demo announces each step (packages, configuring and building through
# scripts/progress, the demo) before it starts.
set -euo pipefail
SRC=${ARM_SRC:?ARM_SRC not set}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
P=$SRC/scripts/progress
[ -x "$P" ] || fail "scripts/progress missing"

# Makefiles: "[ NN%]" lines among others; shown once per 10 points, and 100% at the end.
printf '%s\n' '-- ignored' '[  0%] Building CXX a.o' '[  4%] Building CXX b.o' '[ 11%] Linking x' \
    'warning: something' '[ 11%] Built target x' '[ 37%] Building y' '[ 99%] z' '[100%] Built target all' |
    "$P" "$T/make.log" > "$T/make.out"
grep -q '^   configuring (cmake)$' "$T/make.out" || fail "no 'configuring' line: $(cat "$T/make.out")"
got=$(grep -oE 'building: [0-9]+%' "$T/make.out" | tr '\n' ' ')
[ "$got" = "building: 0% building: 11% building: 37% building: 99% building: 100% " ] || fail "make progress: '$got'"
[ "$(wc -l < "$T/make.log")" = 9 ] || fail "the log does not hold every line: $(wc -l < "$T/make.log")"
# Ninja: "[done/total]": 3/12 = 25%, 12/12 = 100%.
printf '%s\n' '[3/12] Building a' '[6/12] Building b' '[12/12] Linking c' | "$P" "$T/ninja.log" > "$T/ninja.out"
got=$(grep -oE 'building: [0-9]+%' "$T/ninja.out" | tr '\n' ' ')
[ "$got" = "building: 25% building: 50% building: 100% " ] || fail "ninja progress: '$got'"

# scripts/demo: every step announced before it runs, the build through scripts/progress, not
# silenced.
D=$SRC/scripts/demo
grep -q '^scripts/build >/dev/null' "$D" && fail "scripts/demo silences the build"
grep -q 'scripts/build 2>&1 | scripts/progress ' "$D" || fail "scripts/demo does not show the build's progress"
awk '/^step "/ { n++; s = s " " NR } /^scripts\/setup/ { setup = NR } /scripts\/build 2>&1/ { build = NR }
     /^say "1\./ { demo = NR }
     END { split(s, at, " "); if (n != 3 || !(at[1] < setup && setup < at[2] && at[2] < build && build < at[3] && at[3] < demo)) exit 1 }' "$D" ||
    fail "scripts/demo does not announce its steps (packages, build, demo) in order"
echo "demo-progress_test: passed"
