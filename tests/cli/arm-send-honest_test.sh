#!/usr/bin/env bash
# arm-send says ok only when it is (issue 12): a status with error bits is named, in text and
# JSON; --sequential says whether each move settled and a move at DC speed 0 (hold) is refused
# up front; trajectory timing survives arm-traj | arm-packet-encode | arm-send (timed packet
# lines, t=MS); --keep-going goes on past missing replies and ends with a summary; a packet with
# a bad checksum is called that.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/sim_lib.sh"
# ms_since NS: milliseconds since the date +%s%N reading NS.
ms_since() { echo $(( ($(date +%s%N) - $1) / 1000000 )); }

# 1. Error bits. Servo 1's CW angle limit set to 600 (WRITE at address 6), then a goal of 512:
# below the limit, so the RX-64 answers with the angle-limit bit (bit 1, 0x02, e-manual) and
# keeps its goal. The transaction is not "ok", and the status names the bit.
hex "1 3 6 0x58 0x02" "1 3 30 0x00 0x02" > "$T/limit.hex"
expect_rc 5 timeout 10 "$B/arm-send" --port sim --input hex --unsafe --json < "$T/limit.hex"
[ "$(sed -n 1p "$T/out" | grep -o '"status":"[^"]*"')" = '"status":"ok"' ] || fail "the limit write: $(sed -n 1p "$T/out")"
[ "$(sed -n 2p "$T/out" | grep -o '"status":"[^"]*"')" = '"status":"error:angle_limit"' ] \
    || fail "a status with the angle-limit bit is not named in JSON: $(sed -n 2p "$T/out")"
expect_rc 5 timeout 10 "$B/arm-send" --port sim --input hex --unsafe < "$T/limit.hex"
grep -q '^#2 = error angle_limit from id 1, rtt ' "$T/out" || fail "text status of the error reply: $(cat "$T/out")"
grep -q '^#1 = rtt ' "$T/out" || fail "the clean write is no longer plain: $(cat "$T/out")"

# 2. --sequential. DC SPEED 0 is hold (docs/dc-protocol.md): a move at speed 0 never reaches its
# goal, so the encoder refuses it rather than let arm-send wait for it or report nothing.
expect_rc 1 timeout 10 "$B/arm-packet-encode" --model dc-arm --format hex 'joint 2 30 speed=0'
grep -q "line 1: speed=0 cannot move a DC joint" "$T/err" || fail "speed=0 move: $(cat "$T/err")"
expect_rc 1 timeout 10 "$B/arm-packet-encode" --model dc-arm --format hex 'move 10 10 10 10 10 speed=0'
grep -q "speed=0 cannot move a DC joint" "$T/err" || fail "speed=0 arm move: $(cat "$T/err")"
# Each move of --sequential --json says whether it settled. Joint 2 to 30 deg at SPEED 10 of 127
# (below 30 deg/s: the dc-arm's joints are no faster than 260 deg/s) takes over a second, so
# within a 0.05 s settle timeout it cannot settle: exit 3, "settled":false.
timeout 10 "$B/arm-packet-encode" --model dc-arm --format hex 'joint 2 30 speed=10' > "$T/dc.hex"
expect_rc 0 timeout 30 "$B/arm-send" --port sim:dc-arm --input hex --sequential --json < "$T/dc.hex"
grep -q '"settled":true}$' "$T/out" || fail "a settled move does not say so: $(cat "$T/out")"
expect_rc 3 timeout 30 "$B/arm-send" --port sim:dc-arm --input hex --sequential --json --settle-timeout 0.05 < "$T/dc.hex"
grep -q '"settled":false}$' "$T/out" || fail "a move that did not settle does not say so: $(cat "$T/out")"
grep -q "did not settle within 0.05 s" "$T/err" || fail "no settle-timeout message: $(cat "$T/err")"

# 3. Timing. Joint 1 by 30 deg at 30 deg/s and 60 deg/s²: 0.5 s to speed up (7.5 deg), 0.5 s to
# slow down (7.5 deg), 15 deg at 30 deg/s between (0.5 s): 1.5 s, sampled at 50 Hz from t=20.
echo "joint 1 30" | timeout 10 "$B/arm-traj" --model dc-arm --rate 50 --max-speed 30 --max-accel 60 > "$T/traj"
[ "$(tail -1 "$T/traj" | grep -o 't=.*')" = "t=1500" ] || fail "the move does not end at 1.5 s: $(tail -1 "$T/traj")"
timeout 10 "$B/arm-packet-encode" --model dc-arm --format hex < "$T/traj" > "$T/timed.hex"
[ "$(wc -l < "$T/timed.hex")" = "$(wc -l < "$T/traj")" ] || fail "not one packet per sample"
[ "$(grep -c ' t=[0-9.]*$' "$T/timed.hex")" = "$(wc -l < "$T/traj")" ] || fail "packet lines lack t=MS: $(head -2 "$T/timed.hex")"
diff <(grep -o 't=.*' "$T/traj") <(grep -o 't=.*' "$T/timed.hex") > /dev/null || fail "the packets' times are not the samples'"
# Raw bytes cannot carry a time: refused, not dropped.
expect_rc 1 timeout 10 "$B/arm-packet-encode" --model dc-arm --format bin < "$T/traj"
grep -q "line 1: t=MS cannot be carried by raw packets" "$T/err" || fail "timed record to bin: $(cat "$T/err")"
[ ! -s "$T/out" ] || fail "timed record to bin wrote bytes"
# Sent at their times: the last packet 1480 ms after the first; allow for nothing faster than
# 90% of the move's 1.5 s (no upper bound: the machine may be loaded).
start=$(date +%s%N)
expect_rc 0 timeout 30 "$B/arm-send" --port sim:dc-arm --input hex --read-back < "$T/timed.hex"
elapsed=$(ms_since "$start")
[ "$elapsed" -ge 1350 ] || fail "a 1.5 s trajectory was sent in $elapsed ms"
grep -q '^joints 30.000 ' "$T/out" || fail "the timed move did not reach joint 1 = 30: $(grep joints "$T/out")"
grep -q '^#75 > .* t=1500$' "$T/out" || fail "arm-send does not echo the times: $(grep '^#75 >' "$T/out")"
# --dry-run keeps the times, in text and JSON.
expect_rc 0 timeout 10 "$B/arm-send" --dry-run --model dc-arm --input hex < "$T/timed.hex"
grep -q '^#1 > .* t=20$' "$T/out" || fail "--dry-run drops the time: $(head -1 "$T/out")"
expect_rc 0 timeout 10 "$B/arm-send" --dry-run --model dc-arm --input hex --json < "$T/timed.hex"
grep -q '^{"packet":75,"port":"","t_ms":1500,' "$T/out" || fail "--dry-run --json drops the time: $(tail -1 "$T/out")"
# arm-packet-decode reads the timed lines and prints each packet's time.
expect_rc 0 timeout 10 "$B/arm-packet-decode" --model dc-arm --input hex < "$T/timed.hex"
grep -q '^t=1500 @' "$T/out" || fail "arm-packet-decode drops the time: $(tail -1 "$T/out")"
# A stream that mixes timed and untimed joint packets, or whose times go backwards: refused
# (exit 1) before the bad packet is sent; --rate on a timed stream is a usage error (exit 2).
{ sed -n 1p "$T/timed.hex"; sed -n 2p "$T/timed.hex" | sed 's/ t=.*//'; } > "$T/mixed.hex"
expect_rc 1 timeout 10 "$B/arm-send" --port sim:dc-arm --input hex < "$T/mixed.hex"
grep -q "packet 2: .*a joint packet without t=MS in a timed stream" "$T/err" || fail "mixed stream: $(cat "$T/err")"
grep -q '^#2 ' "$T/out" && fail "the untimed packet of a timed stream was sent"
{ sed -n 1p "$T/timed.hex" | sed 's/ t=.*//'; sed -n 2p "$T/timed.hex"; } > "$T/mixed2.hex"
expect_rc 1 timeout 10 "$B/arm-send" --port sim:dc-arm --input hex < "$T/mixed2.hex"
grep -q "packet 2: .*a joint packet with t=40 after joint packets without one" "$T/err" || fail "untimed then timed: $(cat "$T/err")"
{ sed -n 3p "$T/timed.hex"; sed -n 2p "$T/timed.hex"; } > "$T/back.hex"
expect_rc 1 timeout 10 "$B/arm-send" --port sim:dc-arm --input hex < "$T/back.hex"
grep -q "packet 2: .*t=40 is before the previous packet's t=60" "$T/err" || fail "backwards times: $(cat "$T/err")"
expect_rc 2 timeout 10 "$B/arm-send" --port sim:dc-arm --input hex --rate 50 < "$T/timed.hex"
grep -q "packet 1: t=20 with --rate" "$T/err" || fail "--rate on a timed stream: $(cat "$T/err")"
expect_rc 1 timeout 10 "$B/arm-send" --port sim:dc-arm --input hex <<< "ff ff 01 02 00 fc t=abc"
grep -q "line 1: t: 'abc' is not a number in \[0, 1e+12\] ms" "$T/err" || fail "bad time: $(cat "$T/err")"
# Untimed packets are sent as they come, as before.
expect_rc 0 timeout 10 "$B/arm-send" --port sim --input hex < <(hex "1 1" "2 1")

# 4. --keep-going goes on past a packet nobody answers (id 42 is not on the ai-arm's bus) and a
# refused one (joint 1 to raw 1023 = 149.85 deg, beyond its 149), and ends with what happened:
# 3 of the 4 packets sent, 1 of them unanswered, 1 refused; the exit status is the first
# failure's (4, no reply).
hex "1 1" "42 1" "0xfe 0x83 30 2 1 0xff 0x03" "2 1" > "$T/keep.hex"
expect_rc 4 timeout 10 "$B/arm-send" --port sim --input hex --retries 0 --keep-going < "$T/keep.hex"
grep -q "#4 < dxl status id=2" "$T/out" || fail "--keep-going stopped before the last packet: $(cat "$T/out")"
grep -q "^arm-send: 3 sent, 1 no reply, 1 refused, 0 replied with error bits$" "$T/err" || fail "no summary: $(cat "$T/err")"
expect_rc 4 timeout 10 "$B/arm-send" --port sim --input hex --retries 0 < "$T/keep.hex"
grep -q "id=2" "$T/out" && fail "without --keep-going the run went on past the missing reply"
# A refused packet first: its status (1) is the run's.
hex "0xfe 0x83 30 2 1 0xff 0x03" "42 1" > "$T/keep2.hex"
expect_rc 1 timeout 10 "$B/arm-send" --port sim --input hex --retries 0 --keep-going < "$T/keep2.hex"
grep -q "^arm-send: 1 sent, 1 no reply, 1 refused, 0 replied with error bits$" "$T/err" || fail "summary: $(cat "$T/err")"
# An error reply does not stop --keep-going either.
{ cat "$T/limit.hex"; hex "2 1"; } > "$T/keep3.hex"
expect_rc 5 timeout 10 "$B/arm-send" --port sim --input hex --unsafe --keep-going < "$T/keep3.hex"
grep -q "#3 < dxl status id=2" "$T/out" || fail "--keep-going stopped at the error reply: $(cat "$T/out")"
grep -q "^arm-send: 3 sent, 0 no reply, 0 refused, 1 replied with error bits$" "$T/err" || fail "summary: $(cat "$T/err")"

# 5. A PING of id 1 whose checksum byte is FA: the bytes add up to ~(01+02+01) = FB.
expect_rc 1 timeout 10 "$B/arm-send" --port sim --input hex <<< "ff ff 01 02 01 fa"
grep -q "packet 1: the dynamixel1 packet at offset 0 has a bad checksum: checksum FA, expected FB" "$T/err" \
    || fail "bad checksum: $(cat "$T/err")"
grep -q "not a packet" "$T/err" && fail "a bad checksum is called 'not a packet'"
echo "arm-send-honest: ok"
