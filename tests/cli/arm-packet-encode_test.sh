#!/usr/bin/env bash
# CLI test of arm-packet-encode: expected bytes are hand-worked (see tests/unit/motion_test.cpp)
# or from docs/dc-protocol.md's worked example.
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
SRC=${ARM_SRC:?ARM_SRC not set}
ENC="$BIN/arm-packet-encode"
fail() { echo "FAIL: $*" >&2; exit 1; }
[ -x "$ENC" ] || fail "$ENC not built"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# docs/dc-protocol.md worked example: joint 3, enabled, speed 64 (126.6142 of 251.25 deg/s),
# +90 deg.
out=$(echo "joint 3 90 speed=126.6142" | "$ENC" --model dc-arm --format hex) || fail "worked example exit $?"
[ "$out" = "FF FF 03 06 00 01 40 1C 02 97" ] || fail "worked example: got '$out'"

# Binary to a pipe by default: ai-arm q2 = 30 deg -> SYNC_WRITE (hand-worked bytes).
"$ENC" --model ai-arm 0 30 0 0 0 | od -An -tx1 | tr -s ' \n' ' ' > "$tmp/od" || fail "pipe"
want=" ff ff fe 16 83 1e 02 01 00 02 02 66 02 03 9a 01 04 00 02 05 00 02 06 00 02 28 "
[ "$(cat "$tmp/od")" = "$want" ] || fail "binary SYNC_WRITE: got '$(cat "$tmp/od")'"

# Several quoted records as arguments are one record each (issue 12: they were joined and 'ping'
# was said to get 4 arguments): the same packets as the two lines on standard input.
"$ENC" --format hex 'ping 1' 'read 1 present_position 2' > "$tmp/args" 2> "$tmp/err" \
    || fail "two quoted records: exit $?: $(cat "$tmp/err")"
printf 'ping 1\nread 1 present_position 2\n' | "$ENC" --format hex > "$tmp/lines" || fail "two lines"
[ "$(wc -l < "$tmp/args")" -eq 2 ] && cmp -s "$tmp/args" "$tmp/lines" \
    || fail "two quoted records: got '$(cat "$tmp/args")', lines give '$(cat "$tmp/lines")'"

# A bad record: exit 1, message naming the line, nothing emitted for it, and the tool stops.
printf 'ping 1\n0 0 0 170 0\nping 2\n' | "$ENC" --format hex > "$tmp/out" 2> "$tmp/err"
rc=$?
[ $rc -eq 1 ] || fail "bad record: exit $rc, expected 1"
grep -q "arm-packet-encode: line 2: joint 4 (elbow) = 170.000 deg is outside its limits" "$tmp/err" \
    || fail "bad record message: $(cat "$tmp/err")"
[ "$(cat "$tmp/out")" = "FF FF 01 02 01 FB" ] || fail "stop at first bad record: $(cat "$tmp/out")"
printf 'ping 1\n0 0 0 170 0\nping 2\n' | "$ENC" --format hex --keep-going > "$tmp/out" 2>/dev/null
[ $? -eq 1 ] || fail "--keep-going exit status"
[ "$(wc -l < "$tmp/out")" -eq 2 ] || fail "--keep-going should emit ping 1 and ping 2: $(cat "$tmp/out")"

# Register range and read-only registers.
"$ENC" --format hex write 1 goal_position 1024 > /dev/null 2> "$tmp/err" && fail "1024 accepted"
grep -q "outside 0..1023" "$tmp/err" || fail "range message: $(cat "$tmp/err")"
"$ENC" --format hex write 1 present_position 3 > /dev/null 2> "$tmp/err" && fail "read-only accepted"
grep -q "read-only" "$tmp/err" || fail "read-only message"

# arm= on the one-armed ai-arm is refused; on dc-arm it selects the arm.
"$ENC" --format hex 'gripper open arm=left' > /dev/null 2> "$tmp/err" && fail "arm= on ai-arm accepted"
grep -q "one arm" "$tmp/err" || fail "arm= message: $(cat "$tmp/err")"
out=$("$ENC" --model dc-arm --format hex joint 1 0 arm=left) || fail "arm=left"
[ "$out" = "FF FF 07 06 00 01 20 68 01 68" ] || fail "arm=left joint 1: $out"
# t= leaves the packet as it is and follows it on its hex line (a timed packet line, docs/cli.md
# "Timed packets"); raw bytes cannot carry it, so a timed record is rejected with --format bin.
a=$("$ENC" --model dc-arm --format hex joint 1 0 t=250)
b=$("$ENC" --model dc-arm --format hex joint 1 0)
[ "$a" = "$b t=250" ] || fail "t= changed the packet, or is not after it: '$a' vs '$b'"
"$ENC" --model dc-arm --format bin joint 1 0 t=250 > "$tmp/out" 2> "$tmp/err" && fail "a timed record written as raw bytes"
grep -q "t=MS cannot be carried by raw packets" "$tmp/err" || fail "timed record to bin: $(cat "$tmp/err")"

# --explain decodes each packet on stderr, stdout unchanged.
"$ENC" --format hex --explain 0 30 0 0 0 > "$tmp/out" 2> "$tmp/err" || fail "--explain exit"
grep -q "dxl sync_write id=254" "$tmp/err" || fail "--explain: $(cat "$tmp/err")"
grep -q "targets: q1=0.000 q2=29.912" "$tmp/err" || fail "--explain targets: $(cat "$tmp/err")"
[ "$(wc -l < "$tmp/out")" -eq 1 ] || fail "--explain changed stdout"

# --rad.
a=$("$ENC" --format hex --rad joint 2 0.5235987755982988)
b=$("$ENC" --format hex joint 2 30)
[ "$a" = "$b" ] || fail "--rad: '$a' vs '$b'"

# Protocol 1.0 BULK_READ, the e-manual's example (docs/en/dxl/protocol1.md, Bulk Read): ID 1's
# Goal Position (30 = 0x1E), ID 2's Present Position (36 = 0x24), 2 bytes each; LEN = 3 x 2 + 3 = 9;
# CKS = ~(FE+09+92+00+02+01+1E+02+02+24) = ~0x1E2 -> 0x1D. The MX series answers it; the RX-64 does
# not (its registry file has no bulk_read): refused, exit 1.
out=$(echo 'bulk-read 1:goal_position 2:present_position' | "$ENC" --protocol dxl1 --servo MX-28 --format hex) ||
    fail "1.0 bulk-read exit $?"
[ "$out" = "FF FF FE 09 92 00 02 01 1E 02 02 24 1D" ] || fail "1.0 bulk-read bytes: $out"
echo 'bulk-read 1:goal_position 2:present_position' | "$ENC" --protocol dxl1 --servo RX-64 --format hex > "$tmp/out" 2> "$tmp/err"
rc=$?
[ $rc -eq 1 ] && [ ! -s "$tmp/out" ] && grep -q "the RX-64 does not answer Protocol 1.0's BULK_READ" "$tmp/err" ||
    fail "RX-64 bulk-read: exit $rc, $(cat "$tmp/err")"
dec=$(echo "$out" | "$BIN/arm-packet-decode" --protocol dxl1 --servo MX-28 --input hex) || fail "decode exit $?"
[ "$dec" = "@0 > dxl bulk_read id=254 [id=1 address=30 length=2] [id=2 address=36 length=2] checksum=ok" ] ||
    fail "1.0 bulk-read decoded for the MX-28: $dec"

# Usage errors exit 2.
"$ENC" --format xml ping 1 > /dev/null 2>&1; [ $? -eq 2 ] || fail "bad --format should exit 2"
"$ENC" --model no-such-arm ping 1 > /dev/null 2>&1; [ $? -eq 2 ] || fail "bad --model should exit 2"

# Help and man page agree on the options.
"$ENC" --help > "$tmp/help" || fail "--help"
for o in --model --rad --format --keep-going --explain --list-models; do
    grep -q -- "$o" "$tmp/help" || fail "--help lacks $o"
    grep -q -- "${o//-/\\\\-}" "$SRC/man/arm-packet-encode.1" || fail "man page lacks $o"
done
man -l "$SRC/man/arm-packet-encode.1" > /dev/null 2>&1 || MANWIDTH=80 groff -man -Tutf8 "$SRC/man/arm-packet-encode.1" > /dev/null \
    || fail "man page does not render"
echo "arm-packet-encode: all checks passed"

# A live pipeline (arm-record | arm-packet-encode | arm-send): each record's packet comes out
# while standard input is still open, a pipe and not a terminal, not when 64 KiB have gathered or
# the input ends; the same for a record-loop tool (arm-fk). The second record checks that the
# reader keeps going after the pause.
python3 - "$ENC" "$BIN/arm-fk" <<'PY' || fail "a record in a live pipe was held back"
import select, subprocess, sys
for tool, args, record in ((sys.argv[1], ["--model", "ai-arm", "--format", "hex"], b"ping 1\n"),
                           (sys.argv[2], ["--model", "ai-arm"], b"0 0 0 0 0\n")):
    p = subprocess.Popen([tool] + args, stdin=subprocess.PIPE, stdout=subprocess.PIPE)
    for _ in range(2):
        p.stdin.write(record)
        p.stdin.flush()
        ready, _, _ = select.select([p.stdout], [], [], 20)
        assert ready, f"{tool}: no answer within 20 s while its input stays open"
        assert p.stdout.readline().strip(), tool
    p.stdin.close()
    assert p.wait(20) == 0, tool
PY
