#!/usr/bin/env bash
# Faults on demand: a dropped reply is retried and the run succeeds; a dead servo gives exit 4
# naming it; a corrupt reply is never accepted; an error status gives exit 5 with the bits
# named; the port disappearing mid-run (the pty's other end closed) gives exit 3.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/sim_lib.sh"

# 40 READs of present_position: 40 lines of hex, ids 1..7 in turn.
reads() {
    python3 - "$@" <<'PY'
import sys
for i in range(int(sys.argv[1])):
    ident = 1 + i % 7
    b = [ident, 4, 2, 36, 2]
    print(" ".join(f"{x:02x}" for x in [0xFF, 0xFF] + b + [(~sum(b)) & 0xFF]))
PY
}

# 1. Dropped replies are retried; every transaction succeeds; the seed makes it reproducible.
start_sim drop --drop 0.4 --seed 11
reads 40 > "$T/reads.hex"
timeout 60 "$B/arm-send" --port "$PTY" --input hex --json --retries 10 --latency-ms 5 < "$T/reads.hex" > "$T/drop.json" \
    || fail "with --drop 0.4 and --retries 10 the run failed (exit $?)"
[ "$(grep -c '"status":"ok"' "$T/drop.json")" = 40 ] || fail "not every transaction succeeded"
grep -q '"attempts":[2-9]' "$T/drop.json" || fail "no transaction needed a retry with --drop 0.4"
kill "$SIM_PID"

# 2. A dead servo: exit 4, the message names the port, the packet and the id.
start_sim dead --dead 3
set +e
printf 'ff ff 01 02 01 fb\nff ff 03 02 01 f9\nff ff 05 02 01 f7\n' |
    timeout 30 "$B/arm-send" --port "$PTY" --input hex --retries 2 --latency-ms 5 > "$T/dead.out" 2> "$T/dead.err"
rc=$?
set -e
[ $rc = 4 ] || fail "dead servo: exit $rc, expected 4"
grep -q "id 3" "$T/dead.err" || fail "dead servo: message does not name id 3: $(cat "$T/dead.err")"
grep -q "$PTY" "$T/dead.err" || fail "dead servo: message does not name the port"
grep -q "packet 2" "$T/dead.err" || fail "dead servo: message does not name the packet"
grep -q "after 3 attempts" "$T/dead.err" || fail "dead servo: not retried twice"
grep -q "#1 < dxl status id=1" "$T/dead.out" || fail "the packet before the dead servo was answered"
kill "$SIM_PID"

# 3. Corrupt replies are never accepted: with every reply corrupt nothing is accepted (exit 4,
#    corrupt replies counted); with some corrupt, every accepted reply is intact.
start_sim corrupt --corrupt 1 --seed 5
set +e
printf 'ff ff 02 02 01 fa\n' | timeout 30 "$B/arm-send" --port "$PTY" --input hex --retries 3 --latency-ms 5 \
    > "$T/c1.out" 2> "$T/c1.err"
rc=$?
set -e
[ $rc = 4 ] || fail "all replies corrupt: exit $rc, expected 4 (a corrupt reply was accepted?)"
grep -q "corrupt" "$T/c1.err" || fail "the message does not say the replies were corrupt: $(cat "$T/c1.err")"
grep -q "#1 <" "$T/c1.out" && fail "a corrupt reply was printed as accepted"
kill "$SIM_PID"
start_sim corrupt2 --corrupt 0.3 --seed 9
timeout 60 "$B/arm-send" --port "$PTY" --input hex --json --retries 10 --latency-ms 5 < "$T/reads.hex" > "$T/c2.json" \
    || fail "with --corrupt 0.3 the run failed"
[ "$(grep -c '"status":"ok"' "$T/c2.json")" = 40 ] || fail "not every transaction succeeded with --corrupt 0.3"
grep -q '"corrupt":[1-9]' "$T/c2.json" || fail "no corrupt reply was seen with --corrupt 0.3"
# Every accepted reply has a good checksum and the id asked for (checked here, in Python).
python3 - "$T/c2.json" <<'PY' || fail "an accepted reply was not intact"
import json, sys
for line in open(sys.argv[1]):
    t = json.loads(line)
    if "summary" in t:
        continue
    assert len(t["replies"]) == 1 and t["replies"][0]["checksum"] == "ok", t
    assert t["replies"][0]["id"] == t["request"]["id"], t
    assert t["replies"][0]["present_position"] == 512 if "present_position" in t["replies"][0] else True
PY
kill "$SIM_PID"

# 3b. A reply is taken only in the shape the request calls for. With this seed a servo's corrupted
#    reply carries another id (an id bit flipped), that servo answers it with a checksum-error
#    status, and the status reaches the host while it waits for the next READ of that id: a
#    6-byte status is no reply to a READ of 2 bytes (and says the request was corrupt), so the
#    READ is sent again and answered (the old id-only match stopped at packet 64 with exit 5).
#    The run ends with a summary that counts it.
start_sim corrupt3 --corrupt 0.3 --seed 24
reads 64 > "$T/reads64.hex"
timeout 60 "$B/arm-send" --port "$PTY" --input hex --json --retries 10 --latency-ms 5 < "$T/reads64.hex" > "$T/c3.json" \
    || fail "a checksum-error status was taken for a READ reply (exit $?)"
python3 - "$T/c3.json" <<'PY' || fail "the checksum-error status was not retried and reported"
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
summary = lines[-1]["summary"]
transactions = lines[:-1]
assert len(transactions) == 64 and all(t["status"] == "ok" for t in transactions)
for t in transactions:  # every reply taken is the READ's: its id, its 2 bytes
    assert [r["id"] for r in t["replies"]] == [t["request"]["id"]], t
    assert "present_position" in t["replies"][0]["fields"], t
retried = [t for t in transactions if t["request_corrupt"] > 0]
assert retried and all(t["attempts"] >= 2 for t in retried), retried
assert summary["request_corrupt"] == sum(t["request_corrupt"] for t in transactions) >= 1, summary
assert summary["attempts"] == sum(t["attempts"] for t in transactions), summary
assert summary["corrupt"] == sum(t["corrupt"] for t in transactions), summary
PY
timeout 60 "$B/arm-send" --port "$PTY" --input hex --retries 10 --latency-ms 5 < "$T/reads64.hex" > "$T/c3.out" \
    || fail "text run failed"
tail -1 "$T/c3.out" | grep -Eq '^summary transactions=64 attempts=[0-9]+ failed=0 corrupt=[1-9]' \
    || fail "no text summary: $(tail -1 "$T/c3.out")"
kill "$SIM_PID"

# 4. Error status: exit 5 with the bits named.
start_sim errors
# ACTION to id 1 without a REG_WRITE: instruction error (0x40).
set +e
printf 'ff ff 01 02 05 f7\n' | timeout 20 "$B/arm-send" --port "$PTY" --input hex > "$T/e.out" 2> "$T/e.err"
rc=$?
set -e
[ $rc = 5 ] || fail "error status: exit $rc, expected 5"
grep -q "instruction" "$T/e.err" || fail "error bits not named: $(cat "$T/e.err")"
grep -q "id 1" "$T/e.err" || fail "error message does not name the id"
# CCW limit of servo 4 to 600, then a goal of 700: angle limit (0x02).
python3 - > "$T/limit.hex" <<'PY'
def p(i, ins, *par):
    b = [i, len(par) + 2, ins, *par]
    return " ".join(f"{x:02x}" for x in [0xFF, 0xFF] + b + [(~sum(b)) & 0xFF])
print(p(4, 3, 8, 0x58, 0x02))
print(p(4, 3, 30, 0xBC, 0x02))
PY
set +e
timeout 20 "$B/arm-send" --port "$PTY" --input hex --unsafe < "$T/limit.hex" > "$T/l.out" 2> "$T/l.err"
rc=$?
set -e
[ $rc = 5 ] || fail "angle limit: exit $rc, expected 5"
grep -q "angle_limit" "$T/l.err" || fail "angle limit not named: $(cat "$T/l.err")"
kill "$SIM_PID"

# 5. The port disappears mid-run: exit 3. arm-send reads packets from a FIFO; after the first
#    transaction the simulator (the pty's other end) is killed; the next packet finds it gone.
start_sim gone
mkfifo "$T/fifo"
timeout 30 "$B/arm-send" --port "$PTY" --input hex < "$T/fifo" > "$T/g.out" 2> "$T/g.err" &
SEND_PID=$!
PIDS+=("$SEND_PID")
exec 3> "$T/fifo"
echo "ff ff 01 02 01 fb" >&3
for _ in $(seq 100); do grep -q "#1 =" "$T/g.out" 2>/dev/null && break; sleep 0.05; done
grep -q "#1 < dxl status id=1" "$T/g.out" || fail "the first transaction did not complete"
kill -TERM "$SIM_PID"
wait "$SIM_PID" || true
echo "ff ff 02 02 01 fa" >&3
exec 3>&-
set +e
wait "$SEND_PID"
rc=$?
set -e
[ $rc = 3 ] || fail "port gone mid-run: exit $rc, expected 3 ($(cat "$T/g.err"))"
grep -q "device gone\|hung up" "$T/g.err" || fail "the message does not say the device is gone: $(cat "$T/g.err")"
grep -q "$PTY" "$T/g.err" || fail "the message does not name the port"
echo "faults: ok"
