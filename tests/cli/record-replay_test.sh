#!/usr/bin/env bash
# Record and replay over simulated buses (issue 16): a hand moves a simulated arm A along a plan
# while `arm-record --teach` records it; `arm-traj --keep-times | arm-packet-encode --format hex |
# arm-send` replays the recording on a fresh simulated arm B; both simulators write their arm's
# true joint history (arm-bus-sim --trace, read off the servos). Checked against the plan, the
# hand-worked motion both arms should make:
# - A's trace is the plan (the hand, the trace and the model's actuators agree);
# - the recording is the plan shifted by when it started;
# - B's trace is the plan shifted by when the replay started, with the plan's timing: the time
#   between the motion's first and last landmark (a joint crossing a planned angle) is the plan's,
#   and B ends where A ended.
# For the thesis arm (Protocol 1.0, RX-64: a READ per servo) and OpenManipulator-X (2.0,
# XM430-W350: FAST_SYNC_READ).
set -euo pipefail
source "$(dirname "$0")/sim_lib.sh"
SRC=${ARM_SRC:?ARM_SRC not set}
L=(--latency-ms 100)

# The plan, smooth moves as a hand makes them (joint_history.smooth_plan: half cosines, within
# both models' speed and acceleration limits: at most 31 deg/s and 74 deg/s^2): joint 1 waits 1 s,
# turns to 30 deg by 2.5 s and back to 15 deg by 3.5 s; joint 3 turns to -25 deg from 1.5 s to 3 s.
RAMPS='{1: [(1.0, 2.5, 0.0, 30.0), (2.5, 3.5, 30.0, 15.0)], 3: [(1.5, 3.0, 0.0, -25.0)]}'
PLAN=$(python3 -c "import ast, sys, joint_history as jh; print(jh.smooth_plan(ast.literal_eval(sys.argv[1])))" "$RAMPS")

replay() {
    local M=$1
    python3 "$(dirname "$0")/joint_history.py" hand "$B" "$SRC" "$M" "$PLAN" > "$T/$M.hand"
    start_sim "A-$M" --model "$M" --hand "$T/$M.hand" --trace "$T/$M.A.trace"
    local sim_a=$SIM_PID pa=$PTY
    # 4.5 s: the plan's 3.5 s and the start's lag.
    timeout 60 "$B/arm-record" --model "$M" --port "$pa" "${L[@]}" --teach --rate 50 --duration 4.5 \
        > "$T/$M.demo" 2> "$T/$M.rec.err" || fail "$M: arm-record: $(cat "$T/$M.rec.err")"
    start_sim "B-$M" --model "$M" --trace "$T/$M.B.trace"
    local sim_b=$SIM_PID pb=$PTY
    # 2.0 servos rest with the torque off and a goal does not switch it on (1.0 servos do).
    set +e
    { echo 'torque all on'; timeout 60 "$B/arm-traj" --model "$M" --keep-times --rate 50 < "$T/$M.demo" 2> "$T/$M.traj.err"; } |
        timeout 60 "$B/arm-packet-encode" --model "$M" --format hex 2> "$T/$M.enc.err" |
        timeout 60 "$B/arm-send" --model "$M" --input hex --port "$pb" "${L[@]}" > "$T/$M.send.out" 2> "$T/$M.send.err"
    local rc=("${PIPESTATUS[@]}")
    set -e
    [ "${rc[*]}" = "0 0 0" ] ||
        fail "$M: replay exits ${rc[*]}: $(cat "$T/$M.traj.err" "$T/$M.enc.err" "$T/$M.send.err")"
    # B gets to its last goal (at 20 deg/s it is there at once), then both traces end.
    sleep 0.5
    kill "$sim_a" "$sim_b"
    wait "$sim_a" "$sim_b" 2> /dev/null || true
    python3 - "$B" "$M" "$PLAN" "$T/$M" <<'PY' || fail "$M: $(tail -3 "$T/$M.demo")"
import ast, sys, joint_history as jh
bin_dir, m, plan, base = sys.argv[1], sys.argv[2], ast.literal_eval(sys.argv[3]), sys.argv[4]
model = jh.model_toml(bin_dir, m)
n = len(model["joint"])
unit = max(jh.resolution_deg(model, j) for j in plan)
a, demo, b = (jh.read_history(f"{base}.{k}") for k in ("A.trace", "demo", "B.trace"))
# A trace samples every 10 ms (--trace-rate 100) whether or not the line is busy: B's line is
# quiet until the replay starts and after it ends, A's for seconds after the recording ends. (A
# loaded machine may keep the simulator from its core for a while: up to 110 ms seen at load 6.)
for name, h in (("A", a), ("B", b)):
    gaps = [t1 - t0 for (t0, _), (t1, _) in zip(h, h[1:])]
    assert len(h) >= 0.8 * (h[-1][0] - h[0][0]) / 10 and max(gaps) <= 300, (name, len(h), max(gaps))
# A's trace is the hand's plan to the servo's raw unit (the trace's t= is the simulator's clock).
err_a = max(jh.plan_errors(a, plan, n, 0))
assert err_a <= unit / 2 + 1e-3, f"A's trace is {err_a:.3f} deg off the plan"
# The recording: its t= counts from its first sample, which came after the simulator's start.
d, rms, worst = jh.best_offset(demo, plan, n, 0, 3000)
print(f"{m}: recording {len(demo)} samples, {d:.1f} ms after the start, RMS {rms:.3f} deg, max {worst:.3f} deg")
# Each sample's servos are read one after another (1.0: a READ each), while the joint moves at up
# to 31 deg/s: 0.3 deg per 10 ms of skew.
assert rms <= 0.5 and worst <= 2.5, (d, rms, worst)
# B: the replay, somewhere in its simulator's time; its shape and timing are the plan's.
d, rms, worst = jh.best_offset(b, plan, n, -10000, 10000)
print(f"{m}: replay {len(b)} trace samples, shifted {d:.1f} ms, RMS {rms:.3f} deg, max {worst:.3f} deg")
assert rms <= 0.6 and worst <= 3.0, (d, rms, worst)
def landmarks(history, shift):
    """The times [s] joint 1 first passes 15 deg, joint 3 first passes -12.5 deg and joint 1
    falls back through 22.5 deg: the middles of their moves (plan: 1.75, 2.25 and 3.0 s)."""
    out = []
    for joint, level, rising, after in ((1, 15.0, True, 0), (3, -12.5, False, 0), (1, 22.5, False, 2.6)):
        prev = None
        for t, q in history:
            t_s = (t + shift) / 1e3
            v = q[joint - 1] - level
            if prev and t_s > after and (prev[1] < 0 <= v if rising else prev[1] > 0 >= v):
                out.append(prev[0] + (t_s - prev[0]) * prev[1] / (prev[1] - v))
                break
            prev = (t_s, v)
        else:
            raise AssertionError(f"joint {joint} never passes {level} deg")
    return out
# The timing kept: the replay spans what the recording spans (a replay 3 % slower or faster spans
# 37 ms more or less), and the recording what the plan does (its samples' times are those of
# their reads, late on a loaded machine only by how long a read waited for its core).
planned = [1.75, 2.25, 3.0]
rec = landmarks(demo, 0)
got = landmarks(b, 0)
span_plan, span_rec, span_got = (x[-1] - x[0] for x in (planned, rec, got))
print(f"{m}: landmarks: recording {', '.join(f'{x:.3f}' for x in rec)} s, replay "
      f"{', '.join(f'{x:.3f}' for x in got)} s; spans {span_rec:.3f} s and {span_got:.3f} s (plan {span_plan:.3f} s)")
assert abs(span_got - span_rec) <= 0.03, (rec, got)
assert abs(span_rec - span_plan) <= 0.05, (rec, planned)
# Where A was left, B ends.
assert all(abs(x - y) <= unit + 1e-3 for x, y in zip(a[-1][1], b[-1][1])), (a[-1], b[-1])
PY
}

# --trace's refusals: no model's joints to read (exit 2, before any pty), a file it cannot write
# (exit 3), a rate out of its range (exit 2).
expect_rc 2 timeout 10 "$B/arm-bus-sim" --servos XM430-W350:1 --trace "$T/x.trace"
grep -q -- "--trace needs a model" "$T/err" || fail "--trace with --servos: $(cat "$T/err")"
expect_rc 2 timeout 10 "$B/arm-bus-sim" --model dc-arm --trace "$T/x.trace"
grep -q "joint 1 has no simulated Dynamixel servo" "$T/err" || fail "--trace on dc-arm: $(cat "$T/err")"
expect_rc 3 timeout 10 "$B/arm-bus-sim" --model ai-arm --trace "$T/no/such/dir/x.trace"
expect_rc 2 timeout 10 "$B/arm-bus-sim" --model ai-arm --trace "$T/x.trace" --trace-rate 0

replay ai-arm
replay openmanipulator-x
echo "record and replay: ok"
