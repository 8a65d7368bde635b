#!/usr/bin/env bash
# arm-packet-decode on input a person gets wrong (issue 12):
#  - captures of the other protocol than --model's (Dynamixel traffic with --model dc-arm, DC
#    traffic with --model ai-arm): one warning per input on stderr, with the count and the
#    --protocol to use;
#  - socat and interceptty logs given without --input: the default, auto, reads them.
# The packets are made by arm-packet-encode, or written by hand with their checksums worked out;
# the counts come from how the input was made.
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
ENC="$BIN/arm-packet-encode"
DEC="$BIN/arm-packet-decode"
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# ---- traffic of the other protocol
# Five pose records are five Dynamixel SYNC_WRITEs (LEN 0x16: no DC packet is that long) and
# 'ping 1' is FF FF 01 02 01 FB, which is also the DC READ of controller 1: 5 of 6 packets read
# only as Dynamixel 1.0.
printf '0 0 0 0 0\n10 20 30 40 50\n-10 0 10 0 -10\n5 5 5 5 5\n0 45 -45 0 0\nping 1\n' |
    "$ENC" --model ai-arm --format bin > "$tmp/dxl.bin" || fail "encode dxl"
"$DEC" --model dc-arm < "$tmp/dxl.bin" > "$tmp/out" 2> "$tmp/err"; status=$?
[ "$status" = 0 ] || fail "dxl as dc: exit $status (a warning is not a bad record)"
[ "$(cat "$tmp/err")" = "arm-packet-decode: warning: 5 of 6 packets on standard input read as Dynamixel 1.0, not as the DC protocol (model dc-arm); decode them with --protocol dxl1" ] ||
    fail "dxl as dc: stderr '$(cat "$tmp/err")'"
# The advice is right: with it, the six packets decode and nothing is warned of.
"$DEC" --model dc-arm --protocol dxl < "$tmp/dxl.bin" > "$tmp/out" 2> "$tmp/err" || fail "dxl with --protocol dxl"
[ ! -s "$tmp/err" ] || fail "dxl with --protocol dxl warns: $(cat "$tmp/err")"
[ "$(grep -c 'checksum=ok' "$tmp/out")" = 6 ] || fail "dxl with --protocol dxl: $(cat "$tmp/out")"
"$DEC" --model ai-arm < "$tmp/dxl.bin" > /dev/null 2> "$tmp/err" || fail "dxl as dxl"
[ ! -s "$tmp/err" ] || fail "dxl as dxl warns: $(cat "$tmp/err")"

# Three pose records for dc-arm are three DC arm packets (start code 05, no Dynamixel header):
# 3 of 3 read only as the DC protocol. --protocol names what chose, when it chose.
printf '0 0 0 0 0\n10 20 30 40 50\n-10 0 10 0 -10\n' |
    "$ENC" --model dc-arm --format bin > "$tmp/dc.bin" || fail "encode dc"
"$DEC" --model ai-arm < "$tmp/dc.bin" > /dev/null 2> "$tmp/err" || fail "dc as dxl: exit"
[ "$(cat "$tmp/err")" = "arm-packet-decode: warning: 3 of 3 packets on standard input read as the DC protocol, not as Dynamixel 1.0 (model ai-arm); decode them with --protocol dc" ] ||
    fail "dc as dxl: stderr '$(cat "$tmp/err")'"
"$DEC" --protocol dxl < "$tmp/dc.bin" > /dev/null 2> "$tmp/err"
grep -q "(--protocol dxl); decode them with --protocol dc$" "$tmp/err" || fail "--protocol dxl: $(cat "$tmp/err")"
"$DEC" --model dc-arm < "$tmp/dc.bin" > /dev/null 2> "$tmp/err" || fail "dc as dc"
[ ! -s "$tmp/err" ] || fail "dc as dc warns: $(cat "$tmp/err")"
# Without --model or --protocol both protocols are read: nothing to warn of.
"$DEC" < "$tmp/dc.bin" > /dev/null 2> "$tmp/err"; [ ! -s "$tmp/err" ] || fail "no model warns: $(cat "$tmp/err")"

# A DC joint WRITE sent to the device (socat '>') can only be a request: a DC one, not the
# Dynamixel status with error byte 00 its bytes also spell. docs/dc-protocol.md's worked example.
printf '> 2026/12/17 10:00:00.000000  length=10 from=0 to=9\n ff ff 03 06 00 01 40 1c 02 97\n--\n' > "$tmp/dcw.log"
"$DEC" --input socat --model ai-arm < "$tmp/dcw.log" > /dev/null 2> "$tmp/err"
grep -qF "warning: 1 of 1 packets on standard input read as the DC protocol" "$tmp/err" || fail "dc write to the device: $(cat "$tmp/err")"

# Once per input, named: two files, two warnings.
"$DEC" --model dc-arm "$tmp/dxl.bin" "$tmp/dxl.bin" > /dev/null 2> "$tmp/err"
[ "$(grep -c "^arm-packet-decode: warning: 5 of 6 packets on $tmp/dxl.bin read as Dynamixel 1.0" "$tmp/err")" = 2 ] &&
    [ "$(wc -l < "$tmp/err")" = 2 ] || fail "two files: $(cat "$tmp/err")"

# ---- socat and interceptty logs, without --input
# ping 1 to the device and its reply, FF FF 01 02 00 FC (01+02+00 = 03, ~03 = FC).
ping=$("$ENC" --model ai-arm --format hex 'ping 1') || fail "encode ping"
[ "$ping" = "FF FF 01 02 01 FB" ] || fail "ping is '$ping'"
want_req="@0 > dxl ping id=1 checksum=ok"
want_reply="@0 < dxl status id=1 error=none checksum=ok"

# socat -x: the header of each block, then its bytes in lower-case hex.
lower=$(echo "$ping" | tr 'A-F' 'a-f')
printf '> 2026/12/17 10:00:00.000000  length=6 from=0 to=5\n %s\n--\n< 2026/12/17 10:00:00.002000  length=6 from=0 to=5\n ff ff 01 02 00 fc\n--\n' "$lower" > "$tmp/socat.log"
out=$("$DEC" < "$tmp/socat.log") || fail "socat: exit"
[ "$out" = "2026/12/17 10:00:00.000000 $want_req
2026/12/17 10:00:00.002000 $want_reply" ] || fail "socat without --input: $out"

# socat -d -d -x -v run here: its own messages share the log with the dump and are not data.
if command -v socat > /dev/null; then
    "$ENC" --model ai-arm --format bin 'ping 1' > "$tmp/ping.bin"
    socat -d -d -x -v -u "OPEN:$tmp/ping.bin" STDOUT 2> "$tmp/socat-d.log" > /dev/null || fail "socat run"
    grep -q ' socat\[[0-9]*\] N ' "$tmp/socat-d.log" || fail "socat -d wrote no messages: $(cat "$tmp/socat-d.log")"
    out=$("$DEC" < "$tmp/socat-d.log") || fail "socat -d: exit"
    echo "$out" | grep -Eq "^[0-9/]{10} [0-9:.]+ $want_req\$" && [ "$(echo "$out" | wc -l)" = 1 ] ||
        fail "socat -d log: $out"
else
    fail "socat is not installed (scripts/setup installs it)"
fi

# interceptty_log FORM: the ping to the device and the reply from it in one of interceptty's
# forms (interceptty.c's dumpbuff(): '<' program to device, '>' then a tab device to program).
reply="ff ff 01 02 00 fc"
interceptty_log() {
    local b
    case $1 in
    per-byte)  # 0.6: "(c)" only for 33..126
        for b in $lower; do printf '< 0x%s\n' "$b"; done
        for b in $reply; do printf '> \t0x%s\n' "$b"; done ;;
    names)  # later: every byte has "(c)", a control's name, a byte above 127 as itself
        printf '< 0xff (\377)\n< 0xff (\377)\n< 0x01 ([SOH])\n< 0x02 ([STX])\n< 0x01 ([SOH])\n< 0xfb (\373)\n'
        printf '> \t0xff (\377)\n> \t0xff (\377)\n> \t0x01 ([SOH])\n> \t0x02 ([STX])\n> \t0x00 ([NUL])\n> \t0xfc (\374)\n' ;;
    timestamps)  # -T: the read's first line stamped, its others indented as far
        printf '[65432100:000100]   < 0xff\n                    < 0xff\n                    < 0x01\n'
        printf '                    < 0x02\n                    < 0x01\n                    < 0xfb\n'
        printf '[65432100:002100]   > \t0xff\n                    > \t0xff\n                    > \t0x01\n'
        printf '                    > \t0x02\n                    > \t0x00\n                    > \t0xfc\n' ;;
    eol)  # -e 0xfb: a line per run ending in the byte 0xfb
        printf "# Using '%s' as end of line char\n" $'\373'
        printf '< ff(\377):ff(\377):01([SOH]):02([STX]):01([SOH]):fb(\373)\n'
        printf '> \tff(\377):ff(\377):01([SOH]):02([STX]):00([NUL]):fc(\374)\n' ;;
    nicedump)  # interceptty-nicedump: printf "%-s %-30s | %-10s\n"
        printf '%-s %-30s | %-10s\n' '<' " $lower" '' '>' " $reply" '' ;;
    esac
}
for form in per-byte names timestamps eol nicedump; do
    interceptty_log "$form" > "$tmp/icept.$form"
    out=$("$DEC" < "$tmp/icept.$form" 2> "$tmp/err") || fail "interceptty $form: exit $?: $(cat "$tmp/err")"
    [ "$out" = "$want_req
$want_reply" ] || fail "interceptty $form without --input: '$out' $(cat "$tmp/err")"
    [ "$("$DEC" --input interceptty < "$tmp/icept.$form")" = "$out" ] || fail "interceptty $form: --input interceptty differs"
done

# Raw bytes still decode as before under the default (auto sees they are not text).
[ "$("$DEC" < "$tmp/ping.bin")" = "$want_req" ] || fail "raw bytes: $("$DEC" < "$tmp/ping.bin")"

echo "arm-packet-decode-input_test: passed"
