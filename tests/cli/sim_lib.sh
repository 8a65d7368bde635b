# Sourced by the CLI tests that run arm-bus-sim in the background (not a test itself: CTest runs
# only *_test.sh). Sets B (the built tools), T (a scratch directory) and PIDS (background
# processes), both cleaned up on exit; defines fail, expect_rc, hex and start_sim; puts this
# folder on PYTHONPATH for the tests' Python (dxl2_reference.py).
B=${ARM_BIN:?ARM_BIN not set}
export PYTHONPATH="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)${PYTHONPATH:+:$PYTHONPATH}"
T=$(mktemp -d)
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null; rm -rf "$T"; }
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
expect_rc() {  # expect_rc WANT COMMAND...: runs it (stdout/stderr in $T/out, $T/err)
    local want=$1; shift
    set +e
    "$@" > "$T/out" 2> "$T/err"
    local rc=$?
    set -e
    [ "$rc" = "$want" ] || fail "'$*' exited $rc, expected $want: $(cat "$T/err")"
}
# hex PACKET-SPEC...: Dynamixel packets "id instr p1 p2 ..." with the checksum computed here.
hex() {
    python3 - "$@" <<'PY'
import sys
for spec in sys.argv[1:]:
    b = [int(x, 0) for x in spec.split()]
    b = [b[0], len(b)] + b[1:]
    print(" ".join(f"{x:02x}" for x in [0xFF, 0xFF] + b + [(~sum(b)) & 0xFF]))
PY
}

# start_sim NAME OPTIONS...: starts `arm-bus-sim -q OPTIONS` in the background, for at most
# SIM_TIMEOUT seconds (default 120, so a stuck test cannot hang CI), its output in $T/NAME.out
# and .err; waits up to 5 s for the pty path on its first line; sets PTY and SIM_PID.
start_sim() {
    local name=$1; shift
    timeout "${SIM_TIMEOUT:-120}" "$B/arm-bus-sim" -q "$@" > "$T/$name.out" 2> "$T/$name.err" &
    SIM_PID=$!
    PIDS+=("$SIM_PID")
    for _ in $(seq 100); do [ -s "$T/$name.out" ] && break; sleep 0.05; done
    PTY=$(head -1 "$T/$name.out")
    [ -n "$PTY" ] || fail "$name: arm-bus-sim printed no pty path"
}
