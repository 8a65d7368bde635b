#!/usr/bin/env bash
# arm-bus-sim against an independent Dynamixel Protocol 1.0 client written here from the
# protocol spec (pyserial when python3-serial is installed, else raw os/termios): ping, read,
# write, REG_WRITE + ACTION, SYNC_WRITE, RESET, error bits; --link, --log (read back by
# arm-packet-decode --input socat), SIGTERM.
set -euo pipefail
B=${ARM_BIN:?ARM_BIN not set}
T=$(mktemp -d)
SIM_PID=""
cleanup() { [ -n "$SIM_PID" ] && kill "$SIM_PID" 2>/dev/null; wait 2>/dev/null; rm -rf "$T"; }
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; [ -f "$T/sim.err" ] && sed 's/^/  sim: /' "$T/sim.err" >&2; exit 1; }

# Starts arm-bus-sim with the given options (pinned to CPU $SIM_CPU if set); sets PTY and SIM_PID.
start_sim() {
    : > "$T/sim.out"
    timeout 120 ${SIM_CPU:+taskset -c "$SIM_CPU"} "$B/arm-bus-sim" "$@" > "$T/sim.out" 2> "$T/sim.err" &
    SIM_PID=$!
    for _ in $(seq 100); do [ -s "$T/sim.out" ] && break; sleep 0.05; done
    PTY=$(head -1 "$T/sim.out")
    [ -n "$PTY" ] || fail "arm-bus-sim printed no pty path"
}
stop_sim() { kill -TERM "$SIM_PID"; wait "$SIM_PID" || fail "arm-bus-sim exited $? on SIGTERM"; SIM_PID=""; }

timeout 10 "$B/arm-bus-sim" --help | grep -q -- "--pace" || fail "--help does not list --pace"
timeout 10 "$B/arm-bus-sim" --help | grep -q -- "--pace-latency-credit" || fail "--help does not list --pace-latency-credit"
man -l "${ARM_SRC:?}/man/arm-bus-sim.1" >/dev/null 2>&1 || fail "man/arm-bus-sim.1 does not render"

start_sim --model ai-arm --link "$T/arm0" --log "$T/traffic.log"
[[ "$PTY" == /dev/pts/* ]] || fail "first line is not a pty path: $PTY"
[ "$(readlink "$T/arm0")" = "$PTY" ] || fail "--link does not point at $PTY"

cat > "$T/client.py" <<'PY'
# An independent Protocol 1.0 client: packets and checksums computed here from the spec
# (FF FF ID LEN INSTR P.. CKS, CKS = ~(ID+LEN+INSTR+sum P) & 0xFF).
import os, sys, time, termios
port = sys.argv[1]
try:
    import serial  # python3-serial (pyserial)
    s = serial.Serial(port, 1000000, timeout=0.5)
    write, read_some = s.write, lambda n: s.read(n)
    print("client: pyserial", serial.VERSION)
except ImportError:
    fd = os.open(port, os.O_RDWR | os.O_NOCTTY)
    a = termios.tcgetattr(fd)
    a[0] = a[1] = a[3] = 0
    a[2] = termios.CS8 | termios.CREAD | termios.CLOCAL
    a[4] = a[5] = termios.B1000000  # the servos' rate: they answer no other
    a[6][termios.VMIN], a[6][termios.VTIME] = 0, 5
    termios.tcsetattr(fd, termios.TCSANOW, a)
    write = lambda b: os.write(fd, b)
    def read_some(n):
        out = b""
        while len(out) < n:
            c = os.read(fd, n - len(out))
            if not c: break
            out += c
        return out
    print("client: os/termios")

def packet(ident, instr, params=()):
    body = [ident, len(params) + 2, instr] + list(params)
    return bytes([0xFF, 0xFF] + body + [(~sum(body)) & 0xFF])

def transact(ident, instr, params=(), nparams=0, expect=True):
    write(packet(ident, instr, params))
    if not expect:
        time.sleep(0.02)
        return None
    r = read_some(6 + nparams)
    assert len(r) == 6 + nparams, f"id {ident} instr {instr:#x}: got {r.hex()}"
    assert r[0] == 0xFF and r[1] == 0xFF and r[2] == ident and r[3] == nparams + 2, r.hex()
    assert r[-1] == (~sum(r[2:-1])) & 0xFF, f"bad checksum in {r.hex()}"
    return r[4], r[5:-1]

def u16(p): return p[0] | p[1] << 8

for ident in range(1, 8):  # ai-arm: seven RX-64s
    err, _ = transact(ident, 0x01)
    assert err == 0
    err, p = transact(ident, 0x02, (0, 3), 3)
    assert u16(p) == 64 and p[2] >= 0, f"model number of id {ident}: {p.hex()}"
write(packet(9, 0x01)); assert read_some(6) == b"", "id 9 does not exist"

err, p = transact(5, 0x02, (36, 2), 2)
assert u16(p) == 512, "servos rest at the joint zero"
transact(5, 0x03, (32, 0x00, 0x01))           # moving speed 256 (28.4 rpm)
err, _ = transact(5, 0x03, (30, 0x58, 0x02))  # goal 600
assert err == 0
time.sleep(0.05)
err, p = transact(5, 0x02, (36, 11), 11)
assert 512 < u16(p) < 600 and p[10] == 1, f"moving towards 600: {p.hex()}"
time.sleep(0.6)  # 88 units at 28.4 rpm (581 units/s) take 0.15 s
err, p = transact(5, 0x02, (36, 11), 11)
assert u16(p) == 600 and p[10] == 0, f"arrived at 600 and stopped: {p.hex()}"

# REG_WRITE holds the goal until ACTION.
transact(6, 0x04, (30, 0x00, 0x02))
err, p = transact(6, 0x02, (44, 1), 1); assert p[0] == 1, "registered"
err, p = transact(6, 0x02, (30, 2), 2); assert u16(p) == 512
transact(0xFE, 0x05, expect=False)
err, p = transact(6, 0x02, (30, 2), 2); assert u16(p) == 0x200, "ACTION applied the goal"
err, _ = transact(6, 0x05); assert err == 0x40, "ACTION without REG_WRITE: instruction error"

# SYNC_WRITE goal positions of 1 and 4, no reply.
transact(0xFE, 0x83, (30, 2, 1, 0x20, 0x02, 4, 0xE0, 0x01), expect=False)
err, p = transact(1, 0x02, (30, 2), 2); assert u16(p) == 0x220
err, p = transact(4, 0x02, (30, 2), 2); assert u16(p) == 0x1E0

# Error bits: angle limit, range, checksum, instruction.
transact(2, 0x03, (8, 0x58, 0x02))                      # CCW limit 600
err, _ = transact(2, 0x03, (30, 0xBC, 0x02)); assert err == 0x02, f"angle limit: {err:#x}"
err, _ = transact(2, 0x03, (24, 5)); assert err == 0x08, f"range: {err:#x}"
bad = bytearray(packet(2, 0x01)); bad[-1] ^= 0xFF
write(bytes(bad)); r = read_some(6); assert r[4] == 0x10, f"checksum: {r.hex()}"
err, _ = transact(2, 0x20); assert err == 0x40, f"instruction: {err:#x}"

# Status return level 1: READ answered, WRITE not.
transact(3, 0x03, (16, 1))
transact(3, 0x03, (25, 1), expect=False)
write(packet(3, 0x03, (25, 0))); assert read_some(6) == b"", "level 1 answers no WRITE"
err, p = transact(3, 0x02, (25, 1), 1); assert p[0] == 0

# RESET: factory table, id 1 (answered with the old id).
err, _ = transact(7, 0x06); assert err == 0
write(packet(7, 0x01)); assert read_some(6) == b"", "id 7 is now id 1"
print("client: all checks passed")
PY
# The Debian python3 has pyserial (python3-serial); another python3 first on PATH may not.
PY=python3
/usr/bin/python3 -c "import serial" 2>/dev/null && PY=/usr/bin/python3
timeout 30 "$PY" "$T/client.py" "$PTY" > "$T/client.out" 2>&1 || { cat "$T/client.out" >&2; fail "independent client"; }
grep -q "all checks passed" "$T/client.out" || fail "client did not finish"
head -1 "$T/client.out"

# The link works as a port name for arm-send (termios backend through the symlink).
printf 'ff ff 02 02 01 fa\n' | timeout 10 "$B/arm-send" --port "$T/arm0" --input hex > "$T/send.out" \
    || fail "arm-send through --link failed"
grep -q "status id=2" "$T/send.out" || fail "no status from id 2 through the link"

stop_sim
[ ! -e "$T/arm0" ] || fail "--link not removed on exit"

# The log is socat -x format: arm-packet-decode reads every packet back, directions right.
timeout 10 "$B/arm-packet-decode" --input socat < "$T/traffic.log" > "$T/decoded.txt" || fail "arm-packet-decode --input socat"
grep -q "> dxl ping id=1" "$T/decoded.txt" || fail "log lacks the ping request"
grep -q "< dxl status id=1 error=none" "$T/decoded.txt" || fail "log lacks the ping reply"
grep -q "< dxl status id=2 error=angle_limit" "$T/decoded.txt" || fail "log lacks the angle-limit reply"
head -1 "$T/traffic.log" | grep -Eq '^> [0-9]{4}/[0-9]{2}/[0-9]{2} [0-9:]{8}\.[0-9]{9}  length=6 from=0 to=5$' \
    || fail "first log line is not socat -x format: $(head -1 "$T/traffic.log")"

# --pace at 115200 baud: a PING round trip takes at least its 12 bytes on the wire (1.04 ms)
# plus the 500 µs return delay. At this baud the latency credit is not held back by a byte time
# (87 µs), so the bound tests it whole on both hops: once placed by the scheduler, and once with
# simulator and client sharing one core, where replies come fastest (there a credit of the whole
# shortest hop of the self-test once handed PINGs over up to 4 µs early: pacing.hpp).
cat > "$T/ping115.py" <<'PY'
import os, sys, time, termios
fd = os.open(sys.argv[1], os.O_RDWR | os.O_NOCTTY)
a = termios.tcgetattr(fd); a[0] = a[1] = a[3] = 0; a[6][termios.VMIN], a[6][termios.VTIME] = 1, 0
a[4] = a[5] = termios.B115200
termios.tcsetattr(fd, termios.TCSANOW, a)
best = 1.0
for _ in range(40):
    t = time.perf_counter(); os.write(fd, bytes([0xFF, 0xFF, 1, 2, 1, 0xFB]))
    r = b""
    while len(r) < 6: r += os.read(fd, 6 - len(r))
    best = min(best, time.perf_counter() - t)
assert best >= 12 * 10 / 115200 + 500e-6, f"too fast for the wire: {best*1e6:.0f} us"
print(f"paced ping {best*1e6:.0f} us ({sys.argv[2]})")
PY
start_sim --pace --baud 115200
timeout 20 python3 "$T/ping115.py" "$PTY" "placed by the scheduler" || fail "--pace timing"
stop_sim
if command -v taskset >/dev/null; then
    one_core=$(taskset -pc $$ | sed 's/.*: *//; s/[-,].*//')
    SIM_CPU=$one_core start_sim --pace --baud 115200
    timeout 20 taskset -c "$one_core" python3 "$T/ping115.py" "$PTY" "one core" || fail "--pace timing, one core"
    stop_sim
fi

# --pace at 1 Mbit/s, the bus_bench pattern: no reply byte before a real line could carry it.
# Lower bounds only (the host's clock starts before its write, so an honest simulator can only
# be later): with return delay 0, a READ of 2 bytes takes 8 + 8 bytes = 160 µs, and a READ
# written right behind a 26-byte SYNC_WRITE queues behind it on the half-duplex line: 420 µs.
# The simulator hands replies over in one or two writes (it learns which is faster): both ways
# are among the 100 measured, and the minimum must hold for each. The pty latency credit is on
# (the default): the simulator starts each request h before it saw it and writes each reply h
# before it is due, h half the shortest pty hop it measured at startup. These are lower bounds seen
# by a client whose own write-to-read overhead is tens of µs: they catch a gross over-credit
# (an 18 µs h on a loaded core once failed here), not one smaller than that overhead.
start_sim --model ai-arm --pace --baud 1000000
CREDIT=$(sed -n 's/.*pty latency credit \([0-9.]*\) us.*/\1/p' "$T/sim.err")
[ -n "$CREDIT" ] && awk -v h="$CREDIT" 'BEGIN { exit !(h > 0 && h <= 50) }' \
    || fail "--pace reports no latency credit in 0-50 us: $(cat "$T/sim.err")"
echo "pty latency credit $CREDIT us"
timeout 30 python3 - "$PTY" <<'PY' || fail "--pace at 1 Mbit/s delivered early"
import os, select, sys, time, termios
fd = os.open(sys.argv[1], os.O_RDWR | os.O_NOCTTY)
a = termios.tcgetattr(fd); a[0] = a[1] = a[3] = 0; a[6][termios.VMIN], a[6][termios.VTIME] = 1, 0
a[4] = a[5] = termios.B1000000
termios.tcsetattr(fd, termios.TCSANOW, a)
def packet(ident, instr, params=()):
    body = [ident, len(params) + 2, instr] + list(params)
    return bytes([0xFF, 0xFF] + body + [(~sum(body)) & 0xFF])
def reply(n):
    r = b""
    while len(r) < n:
        assert select.select([fd], [], [], 2.0)[0], f"no reply after {r.hex()}"
        r += os.read(fd, n - len(r))
    return r
os.write(fd, packet(0xFE, 0x03, (5, 0)))  # return delay 0 on every servo (broadcast: no reply)
time.sleep(0.01)
sync = packet(0xFE, 0x83, [30, 2] + [b for i in range(1, 7) for b in (i, 0x00, 0x02)])
assert len(sync) == 26
read1 = packet(1, 0x02, (36, 2))
best_read = best_pair = 1.0
for _ in range(50):
    t = time.perf_counter(); os.write(fd, read1); r = reply(8)
    best_read = min(best_read, time.perf_counter() - t)
    assert r[:5] == bytes([0xFF, 0xFF, 1, 4, 0]) and r[-1] == (~sum(r[2:-1])) & 0xFF, r.hex()
    t = time.perf_counter(); os.write(fd, sync); os.write(fd, read1); reply(8)
    best_pair = min(best_pair, time.perf_counter() - t)
assert best_read >= 160e-6, f"READ in {best_read*1e6:.0f} us, its 16 bytes take 160 us on the wire"
assert best_pair >= 420e-6, f"SYNC_WRITE + READ in {best_pair*1e6:.0f} us, their 42 bytes take 420 us"
print(f"paced 1 Mbit/s: READ {best_read*1e6:.0f} us (>= 160), SYNC_WRITE + READ {best_pair*1e6:.0f} us (>= 420)")
PY
stop_sim

# --pace-latency-credit 0 turns the credit off, and says so.
start_sim --model ai-arm --pace --pace-latency-credit 0
grep -q "no pty latency credit" "$T/sim.err" || fail "--pace-latency-credit 0: $(cat "$T/sim.err")"
stop_sim
echo "arm-bus-sim: ok"
