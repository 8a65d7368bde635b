#!/usr/bin/env bash
# arm-send --protocol dxl2: Protocol 2.0 packets from arm-packet-encode to registry servos, over a
# pty against `arm-bus-sim --servos` and in-process with --port sim: every reply shape (PING,
# broadcast PING in id order, READ, WRITE, SYNC_READ, FAST_SYNC_READ, BULK_READ, BULK_WRITE,
# REG_WRITE + ACTION, REBOOT), a missing servo (exit 4, the retries counted), status return
# level 1 (a READ answered, a WRITE not waited for), error statuses (exit 5), every refusal of
# the 2.0 checks (exit 1, the packet named, nothing sent) and the usage errors (exit 2).
# Expected values are worked by hand from the ROBOTIS e-manual (ROBOTIS-GIT/emanual,
# docs/en/dxl/x/xm430-w350.md and xl330-m288.md, docs/en/dxl/protocol2.md).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/sim_lib.sh"

timeout 10 "$B/arm-send" --help > "$T/help" || fail "--help"
for o in --protocol --servo --servos; do
    grep -q -- "$o" "$T/help" || fail "--help lacks $o"
    grep -q -- "$(echo "$o" | sed 's/-/\\\\-/g')" "$ARM_SRC/man/arm-send.1" || fail "man page lacks $o"
done

enc() { "$B/arm-packet-encode" --protocol dxl2 --servo XM430-W350; }
# hex2 "ID INSTR P1 P2 ...": a 2.0 instruction packet with its CRC-16 computed here, by the
# e-manual's bit-by-bit rule (polynomial 0x8005, initial 0), not by the library's table.
hex2() { python3 "$ARM_SRC/tests/cli/dxl2_reference.py" "$@"; }

# ---- usage: exit 2, nothing opened -------------------------------------------------------------
usage() {
    local want=$1; shift
    expect_rc 2 timeout 10 "$B/arm-send" --port /dev/ttyUSB-armkit-missing "$@" < /dev/null
    grep -q -- "$want" "$T/err" || fail "arm-send $*: message lacks '$want': $(cat "$T/err")"
}
usage "give --servo MODEL or --servos" --protocol dxl2
usage "Protocol 2.0 only" --protocol dxl1 --servo XM430-W350
usage "give one or the other" --protocol dxl2 --servo XM430-W350 --model ai-arm
usage "speaks Protocol 1.0" --servo AX-12A
usage "speaks Protocol 1.0" --servos AX-12A:1
usage "no such servo" --servo XM999
usage "need an arm model" --servo XM430-W350 --sequential
usage "need an arm model" --servo XM430-W350 --rate 10
usage "no servo model named" --servos XM999:1

X=(--servo XM430-W350)

# ---- in-process: --port sim, one XM430-W350 at id 1 at its initial rate -----------------------------
# PING: model number 1020 (XM430-W350 page, Model Number(0)). The round trip at the initial
# 57600 bit/s (Baud Rate(8) = 1): the 10-byte PING and the 14-byte status, 10 bits a byte, are
# 240 / 57600 s = 4.1667 ms, plus the Return Delay Time(9) default 250 x 2 us = 0.5 ms: 4.667 ms.
echo "ping 1" | enc > "$T/ping.bin"
expect_rc 0 timeout 10 "$B/arm-send" --protocol dxl2 --servo XM430-W350 --port sim < "$T/ping.bin"
grep -q "^#1 > dxl2 ping id=1 " "$T/out" || fail "ping request: $(cat "$T/out")"
grep -q "^#1 < dxl2 status id=1 error=none model_number=1020 (XM430-W350)" "$T/out" || fail "ping reply: $(cat "$T/out")"
grep -q "^#1 = rtt 4.667 ms, 1 attempt$" "$T/out" || fail "ping round trip: $(cat "$T/out")"

# WRITE then read back: torque on, goal 1024; --read-back waits until it stops and reads
# present_position 1024 x 0.088 deg (Present Position(132): 0.088 deg/pulse) = 90.112 deg.
printf 'write 1 torque_enable 1\nwrite 1 goal_position 1024\n' | enc > "$T/move.bin"
expect_rc 0 timeout 10 "$B/arm-send" --protocol dxl2 --servo XM430-W350 --port sim --read-back < "$T/move.bin"
grep -q "^#2 > dxl2 write id=1 goal_position=1024 (90.1 deg)" "$T/out" || fail "write request: $(cat "$T/out")"
grep -q "^id 1 present_position 1024 = 90.112 deg$" "$T/out" || fail "read-back: $(cat "$T/out")"
expect_rc 0 timeout 10 "$B/arm-send" --protocol dxl2 --servo XM430-W350 --port sim --read-back --json < "$T/move.bin"
python3 - "$T/out" <<'PY' || fail "JSON: $(cat "$T/out")"
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
assert [l["status"] for l in lines[:2]] == ["ok", "ok"], lines
assert lines[1]["request"]["fields"][0]["name"] == "goal_position" and lines[1]["request"]["fields"][0]["value"] == 1024
assert lines[1]["replies"][0]["error_text"] == "none"
assert lines[2]["present_position"] == [{"id": 1, "raw": 1024, "deg": 90.112}], lines[2]
PY

# An error status: goal 4096 is past Max Position Limit(48)'s 4095, which the servo answers with
# the error number 6, Data Limit Error (protocol2.md, Status Packet); --unsafe sends it: exit 5.
echo "write 1 goal_position 4096" | enc > "$T/over.bin"
expect_rc 5 timeout 10 "$B/arm-send" --protocol dxl2 --servo XM430-W350 --port sim --unsafe < "$T/over.bin"
grep -q "^#1 < dxl2 status id=1 error=data_limit" "$T/out" || fail "error status: $(cat "$T/out")"
grep -q "id 1 replied with error 06 (data_limit)" "$T/err" || fail "error message: $(cat "$T/err")"
# --keep-going goes on past it, says what became of each packet, and exits with its status.
{ cat "$T/over.bin"; echo "ping 1" | enc; } > "$T/over-ping.bin"
expect_rc 5 timeout 10 "$B/arm-send" --protocol dxl2 --servo XM430-W350 --port sim --unsafe --keep-going < "$T/over-ping.bin"
grep -q "^#2 < dxl2 status id=1 error=none model_number=1020" "$T/out" || fail "--keep-going stopped: $(cat "$T/out")"
grep -q "2 sent, 0 no reply, 0 refused, 1 replied with error bits" "$T/err" || fail "--keep-going summary: $(cat "$T/err")"

# docs/cli.md's pipeline: broadcast PING of the simulated bus in-process, every servo in id order.
echo "ping all" | enc > "$T/all.bin"
expect_rc 0 timeout 10 "$B/arm-send" --protocol dxl2 --servos 'XM430-W350:1-4,XL330-M288:5' --port sim < "$T/all.bin"
[ "$(grep -c '^#1 < dxl2 status id=' "$T/out")" = 5 ] || fail "ping all in-process: $(cat "$T/out")"
grep -q "^#1 < dxl2 status id=5 error=none model_number=1200 (XL330-M288)" "$T/out" || fail "ping all: the XL330-M288"

# The alert bit (bit 7 of the error byte: a hardware error, protocol2.md Status Packet) alone is a
# failure too, by name: a scripted servo on a pty of its own answers the PING with error 0x80
# (--latency-ms 5000: a Python script on a loaded machine answers late, never wrongly).
cat > "$T/alert.py" <<'PY'
import os, sys, time
from dxl2_reference import crc16
master, slave = os.openpty()
open(sys.argv[1] + ".tmp", "w").write(os.ttyname(slave) + "\n")
os.rename(sys.argv[1] + ".tmp", sys.argv[1])
got, end = b"", time.time() + 20
while len(got) < 10 and time.time() < end:
    got += os.read(master, 64)
# Status of id 1: LEN 7 = INST, ERR, model number 1020 (FC 03), firmware 0, CRC(2).
body = bytes([0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x55, 0x80, 0xFC, 0x03, 0x00])
os.write(master, body + crc16(body).to_bytes(2, "little"))
time.sleep(1)
PY
timeout 30 python3 "$T/alert.py" "$T/alert.pty" &
PIDS+=($!)
for _ in $(seq 100); do [ -s "$T/alert.pty" ] && break; sleep 0.05; done
expect_rc 5 timeout 10 "$B/arm-send" --protocol dxl2 "${X[@]}" --port "$(cat "$T/alert.pty")" --baud 1000000 --retries 0 --latency-ms 5000 < "$T/ping.bin"
grep -q "^#1 < dxl2 status id=1 error=alert " "$T/out" || fail "alert status: $(cat "$T/out")"
grep -q "^#1 = error alert from id 1, rtt" "$T/out" || fail "alert line: $(cat "$T/out")"
grep -q "id 1 replied with error 80 (alert)" "$T/err" || fail "alert message: $(cat "$T/err")"

# ---- refusals: exit 1, the packet named, the servo's table checked ------------------------------
refused() {  # refused WHAT ARM-SEND-OPTIONS... < packets
    local want=$1; shift
    expect_rc 1 timeout 10 "$B/arm-send" --protocol dxl2 --port sim --input hex "$@"
    grep -q "packet 1: dxl2 " "$T/err" || fail "refusal does not name the packet: $(cat "$T/err")"
    grep -q -- "$want" "$T/err" || fail "refusal lacks '$want': $(cat "$T/err")"
    grep -q "(refused; --unsafe sends it)" "$T/err" || fail "refusal does not say --unsafe: $(cat "$T/err")"
    [ ! -s "$T/out" ] || fail "a refused packet was sent: $(cat "$T/out")"
}
# goal_position (116, 4 bytes) 4096 and -1: outside Min/Max Position Limit(52, 48) defaults 0..4095.
refused "goal_position 4096 is outside 0..4095" "${X[@]}" < <(hex2 "1 3 116 0 0x00 0x10 0 0")
refused "goal_position -1 is outside 0..4095" "${X[@]}" < <(hex2 "1 3 116 0 0xff 0xff 0xff 0xff")
# The same limit in a SYNC_WRITE entry (id 2: 5000 = 0x1388) and in a REG_WRITE.
refused "id 2: goal_position 5000 is outside" "${X[@]}" < <(hex2 "0xfe 0x83 116 0 4 0 1 100 0 0 0 2 0x88 0x13 0 0")
refused "goal_position 9999 is outside" "${X[@]}" < <(hex2 "1 4 116 0 0x0f 0x27 0 0")
# goal_velocity (104) 500: outside +-Velocity Limit(44) default 350.
refused "goal_velocity 500 is outside -350..350" "${X[@]}" < <(hex2 "1 3 104 0 0xf4 0x01 0 0")
# LED(65) 2: its range is 0..1.
refused "led 2 is outside its range 0..1" "${X[@]}" < <(hex2 "1 3 65 0 2")
# Present Position(132) is read-only; 2 bytes at 116 are part of the 4-byte Goal Position;
# address 14 is no register (the table goes from Protocol Type(13) to Homing Offset(20)).
refused "present_position (address 132) is read-only" "${X[@]}" < <(hex2 "1 3 132 0 0 8 0 0")
refused "a write of part of goal_position (address 116, 4 bytes)" "${X[@]}" < <(hex2 "1 3 116 0 0 4")
refused "address 14 is no register" "${X[@]}" < <(hex2 "1 3 14 0 0")
# The servo would leave the bus: ID(7), Baud Rate(8), Protocol Type(13), FACTORY_RESET (0x06).
refused "a write of id takes the servo off this bus" "${X[@]}" < <(hex2 "1 3 7 0 3")
refused "a write of baud_rate takes the servo off this bus" "${X[@]}" < <(hex2 "1 3 8 0 3")
refused "a write of protocol_type takes the servo off this bus" "${X[@]}" < <(hex2 "1 3 13 0 1")
refused "FACTORY_RESET takes the servo off this bus" "${X[@]}" < <(hex2 "1 6 0x01")
# EEPROM: Operating Mode(11), and Max Position Limit(48) as a BULK_WRITE's second entry.
refused "operating_mode (address 11) is in the EEPROM area" "${X[@]}" < <(hex2 "1 3 11 0 4")
refused "id 2: max_position_limit (address 48) is in the EEPROM area" "${X[@]}" \
    < <(hex2 "0xfe 0x93 1 65 0 1 0 1 2 48 0 4 0 100 0 0 0")
# A broadcast write is checked on every model named: Goal Current(102) 1500 (0x05DC) is inside
# the XL330-M288's range (Current Limit(38) 1750) but not the XM430-W350's (1193); an id of no
# model named is refused.
refused "id 5: goal_current 1500 is outside its range -1193..1193 (XM430-W350)" --servos XL330-M288:1,XM430-W350:5 \
    < <(hex2 "0xfe 3 102 0 0xdc 0x05")
refused "id 4: no servo model for this id" --servos XM430-W350:1-3 < <(hex2 "4 3 65 0 1")
refused "sync_write: its entries are not ID and DATA" "${X[@]}" < <(hex2 "0xfe 0x83 116 0 4 0 1 100 0")
# The e-manual's PING of id 1 ends in CRC 19 4E (0x4E19, little-endian); with 4F in its place it
# is no packet: refused, both CRCs named, nothing sent.
expect_rc 1 timeout 10 "$B/arm-send" --protocol dxl2 "${X[@]}" --port sim --input hex <<< "ff ff fd 00 01 03 00 01 19 4f"
grep -q "packet 1: the dynamixel2 packet at offset 0 has a bad CRC: CRC 4F19, expected 4E19" "$T/err" \
    || fail "bad CRC: $(cat "$T/err")"
[ ! -s "$T/out" ] || fail "a packet with a bad CRC was sent"
# What the checks pass, they send: the broadcast LED write and a goal inside the limits.
expect_rc 0 timeout 10 "$B/arm-send" --protocol dxl2 "${X[@]}" --port sim --input hex < <(hex2 "0xfe 3 65 0 1" "1 3 116 0 0 8 0 0")
grep -q "^#1 = rtt 0.000 ms, 1 attempt, no reply expected$" "$T/out" || fail "broadcast write: $(cat "$T/out")"
grep -q "^#2 < dxl2 status id=1 error=none" "$T/out" || fail "goal 2048: $(cat "$T/out")"

# ---- over a pty: four XM430-W350 and an XL330-M288 behind arm-bus-sim at 1 Mbps -----------------
start_sim bus --servos 'XM430-W350:1-4,XL330-M288:5' --log "$T/bus.log"
SEND=("$B/arm-send" --protocol dxl2 --servos 'XM430-W350:1-4,XL330-M288:5' --port "$PTY" --baud 1000000)
{
    echo "ping all"
    echo "read 1 present_position"
    echo "sync-read present_position 1 2 3"
    echo "fast-sync-read present_position 1 2"
    echo "bulk-read 1:present_position 5:present_current"
    echo "bulk-write 2:led=1 3:led=1"
    echo "sync-read led 2 3 4"
    echo "write 4 torque_enable 1"
    echo "reg-write 4 goal_position 3072"
    echo "action"
    echo "reboot 3"
    echo "read 3 led"
} | enc > "$T/shapes.bin"
expect_rc 0 timeout 30 "${SEND[@]}" --read-back < "$T/shapes.bin"
o() { grep -q -- "$1" "$T/out" || fail "$2: $(cat "$T/out")"; }
# Broadcast PING: every servo, in id order; the XL330-M288's model number is 1200.
[ "$(grep -c '^#1 < ' "$T/out")" = 5 ] || fail "broadcast ping: not 5 replies: $(cat "$T/out")"
grep '^#1 < ' "$T/out" | grep -o 'status id=[0-9]* error=none model_number=[0-9]*' > "$T/pings"
printf 'status id=%s error=none model_number=%s\n' 1 1020 2 1020 3 1020 4 1020 5 1200 | diff - "$T/pings" \
    || fail "broadcast ping: not every servo in id order"
# Each servo rests in the middle of its span: 4096 / 2 = 2048 ticks x 0.088 deg = 180.224 deg.
o "^#2 < dxl2 status id=1 error=none present_position=2048 (180.2 deg)" "read"
[ "$(grep -c '^#3 < dxl2 status id=[123] error=none present_position=2048' "$T/out")" = 3 ] || fail "sync-read: $(cat "$T/out")"
# FAST_SYNC_READ: one combined reply from the broadcast id holding both servos.
[ "$(grep -c '^#4 < ' "$T/out")" = 1 ] || fail "fast-sync-read: not one reply"
o "^#4 < dxl2 fast_read_reply id=254 \[1 error=none present_position=2048 (180.2 deg)\] \[2 error=none present_position=2048" "fast-sync-read"
o "^#5 < dxl2 status id=5 error=none present_current=0 (0.0 mA)" "bulk-read"
o "^#6 = rtt [0-9.]* ms, 1 attempt, no reply expected$" "bulk-write"
o "^#7 < dxl2 status id=2 error=none led=1" "bulk-write took (id 2)"
o "^#7 < dxl2 status id=4 error=none led=0" "bulk-write left id 4"
o "^#10 = rtt [0-9.]* ms, 1 attempt, no reply expected$" "action (broadcast)"
# REBOOT resets RAM: LED(65) back to its initial 0.
o "^#12 < dxl2 status id=3 error=none led=0" "reboot"
# REG_WRITE + ACTION moved id 4 to 3072 x 0.088 = 270.336 deg; the others stayed at 180.224.
o "^id 4 present_position 3072 = 270.336 deg$" "read-back after action"
o "^id 5 present_position 2048 = 180.224 deg$" "read-back of the XL330-M288"

# A missing servo: id 6 never answers; 1 + --retries 2 = 3 attempts; exit 4. With --keep-going
# the run goes on and counts it.
echo "ping 6" | enc > "$T/ping6.bin"
expect_rc 4 timeout 30 "${SEND[@]}" < "$T/ping6.bin"
o "^#1 = no reply from id 6 after 3 attempts$" "missing servo"
o "^summary transactions=1 attempts=3 failed=1" "retries counted"
grep -q "no reply from id 6" "$T/err" || fail "missing servo message: $(cat "$T/err")"
{ cat "$T/ping6.bin"; echo "ping 1" | enc; } > "$T/ping61.bin"
expect_rc 4 timeout 30 "${SEND[@]}" --keep-going --retries 1 < "$T/ping61.bin"
o "^#1 = no reply from id 6 after 2 attempts$" "--retries 1"
o "^#2 < dxl2 status id=1 " "--keep-going past the missing servo"
grep -q "2 sent, 1 no reply, 0 refused, 0 replied with error bits" "$T/err" || fail "--keep-going: $(cat "$T/err")"

# Status Return Level(68) 1 on id 2: a READ is still answered, a WRITE is not (and not waited for);
# the read after it shows the WRITE took.
printf 'write 2 status_return_level 1\nread 2 present_position\nwrite 2 led 1\nread 2 led\n' | enc > "$T/level.bin"
expect_rc 0 timeout 30 "${SEND[@]}" < "$T/level.bin"
o "^#2 < dxl2 status id=2 error=none present_position=2048" "level 1: READ"
o "^#3 = rtt [0-9.]* ms, 1 attempt, no reply expected$" "level 1: WRITE"
[ "$(grep -c '^#3 < ' "$T/out")" = 0 ] || fail "level 1: a WRITE answered"
o "^#4 < dxl2 status id=2 error=none led=1" "level 1: the WRITE took"

# --torque-off-on-exit: torque on, then off again at the end of input; the next run reads it 0.
echo "write 3 torque_enable 1" | enc > "$T/torque.bin"
expect_rc 0 timeout 30 "${SEND[@]}" --torque-off-on-exit < "$T/torque.bin"
o "^#1 > dxl2 write id=3 torque_enable=0 checksum=ok" "torque off on exit"
echo "read 3 torque_enable" | enc > "$T/torque-read.bin"
expect_rc 0 timeout 30 "${SEND[@]}" < "$T/torque-read.bin"
o "^#1 < dxl2 status id=3 error=none torque_enable=0" "torque still on after --torque-off-on-exit"

# A refused packet is never sent, nor anything after it: the simulator's log gains no byte.
before=$(wc -c < "$T/bus.log")
hex2 "1 3 116 0 0x00 0x10 0 0" "1 1" > "$T/refused.hex"
expect_rc 1 timeout 30 "${SEND[@]}" --input hex < "$T/refused.hex"
[ "$(wc -c < "$T/bus.log")" = "$before" ] || fail "a refused packet reached the bus"
# --dry-run opens nothing and sends nothing, and refuses the same.
expect_rc 0 timeout 10 "$B/arm-send" --protocol dxl2 "${X[@]}" --dry-run --port /dev/ttyUSB-armkit-missing < "$T/ping.bin"
o "^#1 = dry run (not sent)$" "--dry-run"
expect_rc 1 timeout 10 "$B/arm-send" --protocol dxl2 "${X[@]}" --dry-run < "$T/over.bin"
echo "ok"
