#!/usr/bin/env bash
# CLI test of Protocol 2.0 in arm-packet-encode and arm-packet-decode: the bytes are
# DynamixelSDK's (tests/vectors/dxl2-sdk-instructions.txt, looked up by the SDK call) or the
# e-manual's (docs/en/dxl/protocol2.md); the wiring of --protocol and --servo, the messages and
# the exit statuses of docs/cli.md.
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
SRC=${ARM_SRC:?ARM_SRC not set}
ENC="$BIN/arm-packet-encode"
DEC="$BIN/arm-packet-decode"
fail() { echo "FAIL: $*" >&2; exit 1; }
[ -x "$ENC" ] && [ -x "$DEC" ] || fail "tools not built"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export PYTHONPATH="$SRC/tests/cli${PYTHONPATH:+:$PYTHONPATH}"  # dxl2_reference.py
sdk() { grep -F "$1 | " "$SRC/tests/vectors/dxl2-sdk-instructions.txt" | sed 's/.* | //'; }

# Records from stdin, one packet a hex line each, against the SDK's bytes.
printf 'ping all\nread 1 present_position\nsync-read present_position 1 2 3\nbulk-write 1:goal_position=100 2:goal_position=200\n' |
    "$ENC" --servo XM430-W350 --format hex > "$tmp/out" || fail "encode exit $?"
printf '%s\n' "$(sdk broadcastPing)" "$(sdk 'readTx(id 1, addr 132, len 4)')" \
    "$(sdk 'GroupSyncRead(addr 132, len 4, ids 1 2 3).txPacket')" \
    "$(sdk 'GroupBulkWrite(1:116=100, 2:116=200).txPacket')" > "$tmp/want"
cmp -s "$tmp/out" "$tmp/want" || fail "SDK bytes: $(diff "$tmp/out" "$tmp/want")"
# --protocol dxl2 says the same as the servo's own protocol.
[ "$("$ENC" --protocol dxl2 --servo XM430-W350 --format hex 'reboot 1')" = "$(sdk 'reboot(id 1)')" ] || fail "reboot"

# A command the protocol lacks: a bad record naming the line (exit 1), nothing written for it.
out=$(printf 'ping 1\nfast-sync-read present_position 1 2\n' | "$ENC" --protocol dxl1 --servo AX-12A --format hex 2> "$tmp/err")
[ $? = 1 ] || fail "fast-sync-read on 1.0: exit not 1"
grep -q "^arm-packet-encode: line 2: 'fast-sync-read' is a Protocol 2.0 instruction" "$tmp/err" || fail "1.0 message: $(cat "$tmp/err")"
[ "$out" = "FF FF 01 02 01 FB" ] || fail "the good line before it: '$out'"

# Usage errors (exit 2): no servo for a Dynamixel protocol, an unknown servo, a servo of the other
# protocol, --servo with --model.
expect_usage() {
    "$ENC" "$@" 'ping 1' > /dev/null 2> "$tmp/err"
    [ $? = 2 ] || fail "$*: exit not 2"
}
expect_usage --protocol dxl2
grep -q "give --servo MODEL" "$tmp/err" || fail "no servo: $(cat "$tmp/err")"
expect_usage --servo XM999
grep -q "no such servo (known: AX-12A" "$tmp/err" || fail "unknown servo: $(cat "$tmp/err")"
expect_usage --protocol dxl2 --servo MX-28
grep -q "MX-28(2.0)" "$tmp/err" || fail "other protocol: $(cat "$tmp/err")"
expect_usage --model ai-arm --servo XM430-W350
grep -q "without an arm" "$tmp/err" || fail "--model and --servo: $(cat "$tmp/err")"

# Encoded then decoded: instruction names and registers.
"$ENC" --servo XM430-W350 'fast-sync-read present_position 3 7 4' | "$DEC" --servo XM430-W350 > "$tmp/out" || fail "decode exit $?"
[ "$(cat "$tmp/out")" = "@0 > dxl2 fast_sync_read id=254 3:present_position/4 7:present_position/4 4:present_position/4 checksum=ok" ] ||
    fail "decoded: $(cat "$tmp/out")"

# A mixed bus in one capture, no options: 2.0 READ and its reply (2048 = 180.224 deg), a 1.0
# PING (FF FF 01 02 01 FB), the DC worked example, the e-manual's fast sync read reply.
{
    "$ENC" --servo XM430-W350 'read 1 present_position'
    printf '\xff\xff\xfd\x00\x01\x08\x00\x55\x00\x00\x08\x00\x00'  # status, CRC below
    printf '\xff\xff\x01\x02\x01\xfb'
    printf '\xff\xff\x03\x06\x00\x01\x40\x1c\x02\x97'
} > "$tmp/mixed.bin"
python3 - "$tmp/mixed.bin" <<'PY'
import sys
from dxl2_reference import crc16 as crc  # the e-manual's bit-by-bit CRC, not the library's
p = sys.argv[1]
b = bytearray(open(p, 'rb').read())
status = b[14:27]
b[27:27] = bytes([crc(status) & 0xFF, crc(status) >> 8])
open(p, 'wb').write(b)
PY
"$DEC" --input bin "$tmp/mixed.bin" > "$tmp/out" 2> "$tmp/err" || fail "mixed exit $?"
grep -q "^@0 > dxl2 read id=1 132/4 checksum=ok$" "$tmp/out" || fail "2.0 read: $(cat "$tmp/out")"
grep -q "^@14 < dxl2 status id=1 error=none byte132=0x00 byte133=0x08 byte134=0x00 byte135=0x00 checksum=ok$" "$tmp/out" || fail "2.0 status: $(cat "$tmp/out")"
grep -q "^@29 > dxl ping id=1 checksum=ok$" "$tmp/out" || fail "1.0 ping: $(cat "$tmp/out")"
grep -q "^@35 > dc joint_write id=3" "$tmp/out" || fail "dc: $(cat "$tmp/out")"
[ ! -s "$tmp/err" ] || fail "auto warns: $(cat "$tmp/err")"
# With the servo, the reply's register and unit; JSON parsed back.
"$DEC" --input bin --protocol auto --servo XM430-W350 --json "$tmp/mixed.bin" > "$tmp/json" 2> /dev/null || fail "json exit $?"
python3 - "$tmp/json" <<'PY' || fail "json: $(cat "$tmp/json")"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
st = [r for r in rows if r.get("protocol") == "dxl2" and r.get("type") == "status"][0]
f = st["fields"][0]
assert f["name"] == "present_position" and f["value"] == 2048 and abs(f["physical"] - 180.224) < 1e-3, f
assert st["error_text"] == "none" and st["alert"] is False
PY
# Decoded as 1.0 alone, the 2.0 packets are junk and the warning names dxl2.
"$DEC" --input bin --protocol dxl1 "$tmp/mixed.bin" > /dev/null 2> "$tmp/err"
grep -q "read as Dynamixel 2.0, not as Dynamixel 1.0 (--protocol dxl1); decode them with --protocol dxl2$" "$tmp/err" ||
    fail "warning: $(cat "$tmp/err")"
# The old name still works.
"$DEC" --input bin --protocol dxl "$tmp/mixed.bin" > "$tmp/out" 2> /dev/null || fail "--protocol dxl"
grep -q "dxl ping id=1" "$tmp/out" || fail "--protocol dxl: $(cat "$tmp/out")"
echo "arm-packet-dxl2: ok"
