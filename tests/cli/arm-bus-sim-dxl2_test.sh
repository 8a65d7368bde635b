#!/usr/bin/env bash
# arm-bus-sim --servos: Protocol 2.0 servos of the registry behind the pty, held to the ROBOTIS
# e-manual (docs/en/dxl/protocol2.md) by an independent client: its own CRC-16 (polynomial
# 0x8005, bit by bit, as the e-manual's CRC page describes it), the manual's worked packets
# byte for byte, broadcast PING in ID order, FAST_SYNC_READ's combined reply, a mixed bus where
# the 1.0 servos (RX-64, AX-12A, MX-28) answer Protocol 1.0 only, and --servos' errors (exit 2, the CLI contract's usage code).
set -euo pipefail
source "$(dirname "$0")/sim_lib.sh"

man -l "${ARM_SRC:?}/man/arm-bus-sim.1" 2>/dev/null | grep -q -- "--servos" || fail "man page does not describe --servos"
timeout 10 "$B/arm-bus-sim" --help | grep -q -- "--servos" || fail "--help does not list --servos"

# Bad lists: each refused before any pty is made, naming what is wrong.
bad() {
    local want=$1; shift
    set +e
    timeout 10 "$B/arm-bus-sim" -q --servos "$@" > "$T/bad.out" 2> "$T/bad.err"
    local rc=$?
    set -e
    [ "$rc" = 2 ] || fail "--servos $*: exit $rc, want 2"
    grep -q -- "$want" "$T/bad.err" || fail "--servos $*: message lacks '$want': $(cat "$T/bad.err")"
    [ ! -s "$T/bad.out" ] || fail "--servos $*: printed a pty path"
}
bad "no servo model named 'XM999'" 'XM999:1'
bad "not an id" 'XM430-W350:1-300'
bad "not an id" 'XM430-W350:4-2'
bad "given twice" 'XM430-W350:1-3,XL330-M288:3'
bad "names no model" '5,XM430-W350:1'

start_sim mixed --servos 'XM430-W350:1-3,XL330-M288:5,RX-64:7,AX-12A:9,MX-28:10'
cat > "$T/client.py" <<'PY'
import os, sys, termios, time

fd = os.open(sys.argv[1], os.O_RDWR | os.O_NOCTTY)
a = termios.tcgetattr(fd)
a[0] = a[1] = a[3] = 0
a[2] = termios.CS8 | termios.CREAD | termios.CLOCAL
a[4] = a[5] = termios.B1000000  # --servos' default rate: the servos answer no other
a[6][termios.VMIN], a[6][termios.VTIME] = 0, 3
termios.tcsetattr(fd, termios.TCSANOW, a)

def read_for(seconds):
    out, end = b"", time.time() + seconds
    while time.time() < end:
        c = os.read(fd, 4096)
        if c: out += c
    return out

from dxl2_reference import crc16, packet

def check(cond, what):
    if not cond:
        print("FAIL:", what); sys.exit(1)

# The e-manual's ping packet of ID 1 (its CRC 19 4E), checking the client's CRC too.
check(packet(1, 0x01) == bytes.fromhex("fffffd0001030001194e"), "the client's CRC differs from the e-manual's ping")

# Broadcast PING: every 2.0 servo, in ID order; the RX-64 stays silent.
os.write(fd, packet(0xFE, 0x01))
got = read_for(0.5)
check(len(got) == 4 * 14, f"broadcast ping: {len(got)} bytes, want 4 statuses of 14")
seen = []
for at in range(0, len(got), 14):
    p = got[at:at + 14]
    check(crc16(p[:-2]) == int.from_bytes(p[-2:], "little"), f"status {at // 14}: bad CRC")
    seen.append((p[4], int.from_bytes(p[9:11], "little")))
check(seen == [(1, 1020), (2, 1020), (3, 1020), (5, 1200)], f"broadcast ping answered {seen}")

# The e-manual's SYNC_READ of Present Position (132, 4 bytes) from IDs 1 and 2: one status each.
os.write(fd, bytes.fromhex("fffffd00fe090082840004000102cefa"))
got = read_for(0.3)
check(len(got) == 30 and got[4] == 1 and got[15 + 4] == 2, f"sync read: {got.hex()}")
for p in (got[:15], got[15:]):
    check(crc16(p[:-2]) == int.from_bytes(p[-2:], "little"), "sync read status CRC")
    check(int.from_bytes(p[9:13], "little") == 2048, "servos rest at 2048 (180 deg, the middle of the span)")

# FAST_SYNC_READ (0x8A) of 3, 1, 5: one packet from the broadcast id, slots in the request's order.
os.write(fd, packet(0xFE, 0x8A, [132, 0, 4, 0, 3, 1, 5]))
got = read_for(0.3)
check(len(got) == 8 + 3 * (4 + 4), f"fast sync read: {len(got)} bytes")
check(got[4] == 0xFE and got[7] == 0x55, "fast sync read: not a status from the broadcast id")
check(int.from_bytes(got[5:7], "little") == len(got) - 7, "fast sync read: LEN")
for k, ident in enumerate([3, 1, 5]):
    slot = 8 + 8 * k
    check(got[slot] == 0 and got[slot + 1] == ident, f"slot {k}: {got[slot:slot + 2].hex()}")
    check(crc16(got[:slot + 6]) == int.from_bytes(got[slot + 6:slot + 8], "little"), f"slot {k}: running CRC")

# WRITE of an EEPROM register with the torque on: the access error (7).
os.write(fd, packet(2, 0x03, [64, 0, 1]))  # Torque Enable = 1
check(read_for(0.2)[8] == 0, "torque enable refused")
os.write(fd, packet(2, 0x03, [11, 0, 1]))  # Operating Mode
check(read_for(0.2)[8] == 7, "EEPROM write with torque on was not the access error")

# Protocol 1.0: the RX-64 answers at its id; a 1.0 PING of id 1 finds nobody (the XM430 there
# speaks 2.0 only).
def packet1(ident, instr, params=()):
    body = [ident, len(params) + 2, instr] + list(params)
    return bytes([0xFF, 0xFF] + body + [(~sum(body)) & 0xFF])
os.write(fd, packet1(7, 0x01))
got = read_for(0.3)
check(got == bytes([0xFF, 0xFF, 7, 2, 0, (~(7 + 2)) & 0xFF]), f"1.0 ping of the RX-64: {got.hex()}")
os.write(fd, packet1(1, 0x01))
check(read_for(0.3) == b"", "a 2.0 servo answered a 1.0 ping")
# The other 1.0 models: READ of Model Number (0, 2 bytes) gives their pages' numbers, AX-12A 12
# and MX-28 29, in a status of 8 bytes (header 2, id, LEN 4, error, 2 data, checksum).
for ident, number in ((9, 12), (10, 29)):
    os.write(fd, packet1(ident, 0x02, [0, 2]))
    got = read_for(0.3)
    check(len(got) == 8 and got[2] == ident and got[5] | (got[6] << 8) == number,
          f"1.0 READ of model number at id {ident}: {got.hex()}")
print("all checks passed")
PY
PY=python3
timeout 30 "$PY" "$T/client.py" "$PTY" > "$T/client.out" 2>&1 || { cat "$T/client.out" >&2; fail "independent Protocol 2.0 client"; }
grep -q "all checks passed" "$T/client.out" || fail "client did not finish"
kill -TERM "$SIM_PID"
wait "$SIM_PID" || fail "arm-bus-sim exited $? on SIGTERM"
echo "arm-bus-sim --servos: e-manual packets, ID order, fast reply, mixed bus and errors as expected"
