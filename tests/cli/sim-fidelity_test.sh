#!/usr/bin/env bash
# arm-bus-sim behaving like the RX-64 over its pty (issue 12), against a client written here
# from the Protocol 1.0 spec: a servo answers only at the rate the client set with termios (Baud
# Rate register: 2,000,000 / (value + 1) bit/s, 3 % tolerance); two servos with one ID give
# colliding bytes, the other IDs are still served and the simulator does not spin; requests in
# one write get a reply each, in order; junk never hangs it; SIGTERM stops it within a second in
# every state.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/sim_lib.sh"
SIM_TIMEOUT=60

# stops_within_a_second NAME: SIGTERM to the simulator, which must be gone within 1 s (else it
# is killed, and the test fails).
stops_within_a_second() {
    local child
    child=$(pgrep -P "$SIM_PID" arm-bus-sim || echo "$SIM_PID")
    kill -TERM "$child"
    for _ in $(seq 20); do kill -0 "$child" 2>/dev/null || { wait "$SIM_PID" || true; return 0; }; sleep 0.05; done
    kill -KILL "$child" 2>/dev/null || true
    fail "$1: arm-bus-sim still running 1 s after SIGTERM"
}

# cpu_seconds PID: user + system CPU time the process has used [s].
cpu_seconds() { awk -v hz="$(getconf CLK_TCK)" '{ print ($14 + $15) / hz }' "/proc/$1/stat"; }

cat > "$T/client.py" <<'PY'
# The client: packets and checksums from the spec (FF FF ID LEN INSTR P.. CKS,
# CKS = ~(ID + LEN + INSTR + sum P) & 0xFF), the line rate set with termios.
import os, select, sys, termios, time
fd = os.open(sys.argv[1], os.O_RDWR | os.O_NOCTTY)

def rate(speed):
    a = termios.tcgetattr(fd)
    a[0] = a[1] = a[3] = 0
    a[2] = termios.CS8 | termios.CREAD | termios.CLOCAL
    a[4] = a[5] = speed
    termios.tcsetattr(fd, termios.TCSANOW, a)

def packet(ident, instr, params=()):
    body = [ident, len(params) + 2, instr] + list(params)
    return bytes([0xFF, 0xFF] + body + [(~sum(body)) & 0xFF])

def replies(n, wait=0.3):
    """Up to n bytes, waiting at most `wait` s for each."""
    out = b""
    while len(out) < n and select.select([fd], [], [], wait)[0]:
        out += os.read(fd, n - len(out))
    return out

def status(ident, err=0, params=()):
    return packet(ident, err, params)  # a status packet has the error byte where INSTR is

PING, READ, WRITE, RESET = 1, 2, 3, 6
exec(sys.argv[2])
print("client: ok")
PY
client() { timeout 30 python3 "$T/client.py" "$PTY" "$1" || fail "$2"; }

# --- baud rate: the servos of ai-arm at 1 Mbit/s (register 1) ------------------------------
start_sim baud --model ai-arm
client '
rate(termios.B57600); os.write(fd, packet(1, PING))
assert replies(6) == b"", "a 1 Mbit/s servo answered a 57,600 bit/s client"
rate(termios.B1000000); os.write(fd, packet(1, PING))
assert replies(6) == status(1), "no answer at 1 Mbit/s"
os.write(fd, packet(1, WRITE, (4, 34)))        # 2,000,000 / 35 = 57,143 bit/s
assert replies(6) == status(1), "the Baud Rate write is answered at the old rate"
os.write(fd, packet(1, PING))
assert replies(6) == b"", "still answering at 1 Mbit/s after the Baud Rate write"
rate(termios.B57600); os.write(fd, packet(1, PING))   # 0.8 % off: within 3 %
assert replies(6) == status(1), "no answer at the new rate"
os.write(fd, packet(2, PING)); assert replies(6) == b"", "servo 2 is still at 1 Mbit/s"
os.write(fd, packet(1, RESET)); assert replies(6) == status(1)
rate(termios.B1000000); os.write(fd, packet(2, PING)); assert replies(6) == status(2)
' "a servo answers at its own rate only"
stops_within_a_second baud

# --- two servos with one ID --------------------------------------------------------------
start_sim dup --model ai-arm
client '
rate(termios.B1000000)
os.write(fd, packet(2, WRITE, (3, 1)))        # servo 2 takes ID 1
assert replies(6) == status(2)
os.write(fd, packet(1, PING))
got = replies(64)
# FF FF 01 02 00 FC twice, the second one bit later, wired AND (docs/simulator.md)
assert got == bytes([0xFE, 0xFE, 0x00, 0x00, 0x00, 0xF8]), f"collision: {got.hex()}"
os.write(fd, packet(3, PING)); assert replies(6) == status(3), "servo 3 is no longer served"
os.write(fd, packet(1, READ, (36, 2)))
got = replies(64); assert got != status(1, 0, (0, 2)) and got, f"READ of the doubled ID: {got.hex()}"
' "duplicate IDs"
sleep 0.2
child=$(pgrep -P "$SIM_PID" arm-bus-sim || echo "$SIM_PID")
before=$(cpu_seconds "$child"); sleep 1; after=$(cpu_seconds "$child")
awk -v a="$before" -v b="$after" 'BEGIN { exit !(b - a < 0.1) }' \
    || fail "arm-bus-sim used $(awk -v a="$before" -v b="$after" 'BEGIN { print b - a }') s of CPU in 1 s with two servos on one ID"
stops_within_a_second duplicate-ids

# --- requests in one write, junk, and SIGTERM while paced --------------------------------
start_sim many --model ai-arm --pace
client '
rate(termios.B1000000)
os.write(fd, packet(1, PING) + packet(2, READ, (36, 2)) + packet(1, PING))
want = status(1) + status(2, 0, (0, 2)) + status(1)
got = replies(len(want), 1.0)
assert got == want, f"three requests in one write: {got.hex()}"
import random
random.seed(12)
os.write(fd, bytes(random.randrange(256) for _ in range(4096)))
time.sleep(0.1); replies(1 << 16, 0.1)        # whatever the junk made the servos say
time.sleep(0.01)                              # the servos drop a half packet after 5 ms
os.write(fd, packet(4, PING)); assert replies(6, 1.0) == status(4), "no answer after junk"
' "requests in one write"
stops_within_a_second paced

# --- SIGTERM while idle, untimed ---------------------------------------------------------
start_sim idle --model ai-arm
stops_within_a_second idle
echo "sim-fidelity: ok"
