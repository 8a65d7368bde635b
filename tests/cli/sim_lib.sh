# Sourced by the CLI tests that run arm-bus-sim in the background (not a test itself: CTest runs
# only *_test.sh). Sets B (the built tools), T (a scratch directory) and PIDS (background
# processes), both cleaned up on exit; defines fail and start_sim.
B=${ARM_BIN:?ARM_BIN not set}
T=$(mktemp -d)
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null; rm -rf "$T"; }
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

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
