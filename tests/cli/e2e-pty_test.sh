#!/usr/bin/env bash
# End to end over a real pty: arm-bus-sim in the background, every pipeline of docs/cli.md against
# it, present positions read back and compared with what was commanded.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/sim_lib.sh"
source "$(dirname "${BASH_SOURCE[0]}")/check_lib.sh"
SIM_TIMEOUT=200  # the pipelines here run longer than the other tests
for t in arm-ik arm-grasp arm-packet-encode arm-packet-decode arm-send arm-bus-sim arm-fk; do
    [ -x "$B/$t" ] || fail "$t is not built"
done

# --- ai-arm: arm-ik | arm-packet-encode | arm-send --port PTY -----------------------------
start_sim ai --model ai-arm --log "$T/capture.log"
AI_PTY=$PTY
q=$(timeout 20 "$B/arm-ik" --model ai-arm 221 468 90) || fail "arm-ik failed"
timeout 20 "$B/arm-ik" --model ai-arm 221 468 90 | timeout 20 "$B/arm-packet-encode" --model ai-arm |
    timeout 30 "$B/arm-send" --port "$AI_PTY" > "$T/ai.out" || fail "ai-arm pipeline over the pty failed"
grep -q "sync_write" "$T/ai.out" || fail "no SYNC_WRITE was sent"
# A second client reads the present positions back from the same simulated servos.
got=$(timeout 30 "$B/arm-send" --port "$AI_PTY" --read-back --quiet < /dev/null | sed -n 's/^joints //p')
[ -n "$got" ] || fail "no read-back"
# One RX-64 unit is 0.293 deg: rounding to it leaves at most half of that.
near "$q" "$got" 0.15 || fail "joints reached ($got) are not the commanded ones ($q)"
pos=$(timeout 30 "$B/arm-send" --port "$AI_PTY" --read-back --quiet < /dev/null | sed -n 's/^position //p')
near "$pos" "$(echo "$got" | timeout 10 "$B/arm-fk" --model ai-arm)" 0.01 || fail "read-back position is not FK of the joints"
# Each servo answers a raw READ of present_position with the commanded goal.
echo "read 4 present_position" | timeout 10 "$B/arm-packet-encode" --model ai-arm |
    timeout 10 "$B/arm-send" --port "$AI_PTY" --json > "$T/read4.json" || fail "raw read over the pty"
python3 - "$T/read4.json" "$q" <<'PY' || fail "present_position of servo 4 is not the goal of joint 3"
import json, sys
t = json.loads(open(sys.argv[1]).readline())
q3 = float(sys.argv[2].split()[2])
raw = t["replies"][0]["fields"]["present_position"] if "fields" in t["replies"][0] else t["replies"][0]["present_position"]
expected = 512 + 1023 / 300 * q3   # ai-arm: zero 512, 1023/300 units per degree, direction +1
assert abs(raw - expected) <= 0.5 + 1e-9, (raw, expected)
PY

# --- dc-arm: arm-grasp | arm-packet-encode | arm-send --port PTY --sequential -------------
start_sim dc --model dc-arm
DC_PTY=$PTY
timeout 20 "$B/arm-grasp" --model dc-arm bottle 76.35 1.62 438.5 > "$T/grasp.txt" || fail "arm-grasp failed"
timeout 20 "$B/arm-packet-encode" --model dc-arm < "$T/grasp.txt" |
    timeout 150 "$B/arm-send" --model dc-arm --port "$DC_PTY" --sequential --json > "$T/dc.json" || fail "dc-arm pipeline over the pty failed"
# The last joint targets arm-send sent, from its own decoding of the requests.
want=$(python3 - "$T/dc.json" <<'PY'
import json, sys
last = None
for line in open(sys.argv[1]):
    t = json.loads(line)
    # Only transaction lines carry a request; a retry adds a {"summary": ...} line at the end.
    if "request" not in t: continue
    q = t["request"].get("targets", {}).get("q")
    if q and all(v is not None for v in q): last = q
assert last, "no packet set all five joints"
print(" ".join(str(v) for v in last))
PY
) || fail "no full joint target in the dc-arm run"
got=$(timeout 30 "$B/arm-send" --model dc-arm --port "$DC_PTY" --read-back --quiet < /dev/null | sed -n 's/^joints //p')
[ -n "$got" ] || fail "no dc-arm read-back"
# DC positions are 0.5 deg units.
near "$want" "$got" 0.5 || fail "dc-arm joints reached ($got) are not the commanded ones ($want)"

# --- arm-packet-decode --input socat < capture.log ----------------------------------------
kill "${PIDS[0]}"; wait "${PIDS[0]}" 2>/dev/null || true
timeout 10 "$B/arm-packet-decode" --input socat < "$T/capture.log" > "$T/decoded.txt" || fail "arm-packet-decode --input socat"
grep -q "> dxl sync_write" "$T/decoded.txt" || fail "the capture lacks the SYNC_WRITE"
grep -q "< dxl status id=4 .*present_position" "$T/decoded.txt" || fail "the capture lacks the present_position reply"
echo "e2e-pty: ok"
