#!/usr/bin/env bash
# arm-send: usage, safety (out-of-limit refused, tandem pairs, partial writes, --dry-run opens
# nothing), a READ without a reply is no reading, exit statuses,
# SIGTERM with --torque-off-on-exit, --rate, --echo, --keep-going, --list-ports.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/sim_lib.sh"

timeout 10 "$B/arm-send" --help > "$T/help" || fail "--help"
for o in --port --sequential --rate --unsafe --dry-run --torque-off-on-exit --retries --latency-ms --echo --list-ports --baud --json --quiet; do
    grep -q -- "$o" "$T/help" || fail "--help lacks $o"
    grep -q -- "$(echo "$o" | sed 's/-/\\\\-/g')" "$ARM_SRC/man/arm-send.1" || fail "man page lacks $o"
done
man -l "$ARM_SRC/man/arm-send.1" > /dev/null 2>&1 || fail "man/arm-send.1 does not render"
# A piece of C++ pasted into a help string (issue 12: "->capture_default_str();" in --latency-ms).
! grep -n -- '->\|();' "$T/help" || fail "--help shows source code"
grep -q "latency_timer" "$ARM_SRC/man/arm-send.1" || fail "man page lacks the USB latency-timer note"

expect_rc 2 timeout 10 "$B/arm-send" < /dev/null
grep -q -- "--port" "$T/err" || fail "no-port message does not mention --port"
expect_rc 2 timeout 10 "$B/arm-send" --port sim --bogus
expect_rc 2 timeout 10 "$B/arm-send" --port sim --model no-such-arm < /dev/null
expect_rc 3 timeout 10 "$B/arm-send" --port /dev/ttyUSB-armkit-missing < /dev/null
grep -q "/dev/ttyUSB-armkit-missing" "$T/err" || fail "open failure does not name the port"
expect_rc 0 timeout 10 "$B/arm-send" --list-ports

# Safety: a SYNC_WRITE that sends joint 1 (servo 1) to raw 1023 = 149.85 deg (limit 149).
hex "0xfe 0x83 30 2 1 0xff 0x03" > "$T/over.hex"
expect_rc 1 timeout 10 "$B/arm-send" --port sim --input hex < "$T/over.hex"
grep -q "joint 1 (base)" "$T/err" || fail "refusal does not name the joint: $(cat "$T/err")"
grep -q "packet 1" "$T/err" || fail "refusal does not name the packet"
expect_rc 0 timeout 10 "$B/arm-send" --port sim --input hex --unsafe < "$T/over.hex"
# Tandem pair (servos 2 and 3 on the shoulder, mirrored): the issue's packet sends servo 2 to
# raw 768 = 75.07 deg while servo 3 holds 0 deg; refused, both ids named. Both together in one
# SYNC_WRITE (servo 3 at 1024 - 768 = 256) are sent; after it servo 2 alone to the goal servo 3
# already has is fine, and --dry-run follows the packets the same way.
echo "ff ff 02 05 03 1e 00 03 d4" > "$T/tandem.hex"
expect_rc 1 timeout 10 "$B/arm-send" --port sim --input hex < "$T/tandem.hex"
grep -q "tandem servos 2 and 3 of joint 2 (shoulder)" "$T/err" || fail "tandem refusal does not name both ids: $(cat "$T/err")"
grep -q "refused; --unsafe sends it" "$T/err" || fail "tandem refusal does not say --unsafe"
{ hex "0xfe 0x83 30 2 2 0x00 0x03 3 0x00 0x01"; cat "$T/tandem.hex"; } > "$T/both.hex"
expect_rc 0 timeout 10 "$B/arm-send" --port sim --input hex --read-back < "$T/both.hex"
grep -Eq '^joints 0.000 75.073 0.000 0.000 0.000$' "$T/out" || fail "the tandem pair did not reach 75.073 deg: $(cat "$T/out")"
expect_rc 0 timeout 10 "$B/arm-send" --dry-run --input hex < "$T/both.hex"
# A write of the high byte of goal_position (address 31) alone: the value it leaves depends on a
# byte arm-send does not know, so it is refused; after a READ of goal_position it is checked on
# the value it leaves: 0x00 over servo 1's low byte 0x00 (goal 512) is raw 0 = -150 deg, outside.
hex "1 3 31 3" > "$T/high.hex"
expect_rc 1 timeout 10 "$B/arm-send" --port sim --input hex < "$T/high.hex"
grep -q "part of goal_position (address 30, 2 bytes) of id 1" "$T/err" || fail "high-byte write: $(cat "$T/err")"
expect_rc 1 timeout 10 "$B/arm-send" --port sim --input hex < <(hex "1 2 30 2" "1 3 31 0")
grep -q "goal_position 0 of id 1 is joint 1 (base) at -150.147 deg, outside its limits" "$T/err" \
    || fail "composed high-byte write not checked: $(cat "$T/err")"
expect_rc 0 timeout 10 "$B/arm-send" --port sim --input hex --read-back < <(hex "1 2 30 2" "1 3 31 1")
grep -Eq '^joints -75.073 ' "$T/out" || fail "high byte 1 over low byte 0 (256 = -75.073 deg) not reached: $(cat "$T/out")"
# A READ answered by no status is no reading: servo 1 told to answer nothing (status return
# level 0), --read-back fails naming it instead of printing -150.147 deg for a raw 0 never read.
expect_rc 4 timeout 10 "$B/arm-send" --port sim --input hex --read-back < <(hex "1 3 16 0")
grep -q "no reading from id 1" "$T/err" || fail "read-back without a status: $(cat "$T/err")"
grep -q "^joints" "$T/out" && fail "read-back printed joints it did not read"
# The refused packet is not sent, and nothing after it either: the simulator's log shows no byte.
start_sim safety --log "$T/safety.log"
{ hex "1 1"; cat "$T/over.hex"; hex "2 1"; } > "$T/mixed.hex"
expect_rc 1 timeout 10 "$B/arm-send" --port "$PTY" --input hex < "$T/mixed.hex"
grep -q "#1 < dxl status id=1" "$T/out" || fail "the packet before the refused one was not sent"
grep -q "id=2" "$T/out" && fail "a packet after the refused one was sent"
expect_rc 1 timeout 10 "$B/arm-send" --port "$PTY" --input hex --keep-going < "$T/mixed.hex"
grep -q "#3 < dxl status id=2" "$T/out" || fail "--keep-going did not go on after the refused packet"
# --dry-run opens nothing: not even a port that does not exist, and the pty sees no byte.
before=$(wc -c < "$T/safety.log")
expect_rc 0 timeout 10 "$B/arm-send" --dry-run --port /dev/ttyUSB-armkit-missing --input hex < <(hex "1 1")
grep -q "dry run" "$T/out" || fail "--dry-run does not say so"
expect_rc 0 timeout 10 "$B/arm-send" --dry-run --port "$PTY" --input hex < <(hex "1 1" "2 1")
sleep 0.2
[ "$(wc -c < "$T/safety.log")" = "$before" ] || fail "--dry-run sent bytes to the port"
expect_rc 1 timeout 10 "$B/arm-send" --dry-run --input hex < "$T/over.hex"
# Bytes that are not a packet.
expect_rc 1 timeout 10 "$B/arm-send" --port sim --input hex <<< "01 02 03"
grep -q "not a packet" "$T/err" || fail "junk input not reported"
expect_rc 1 timeout 10 "$B/arm-send" --port sim --input hex <<< "ff ff 0g"
kill "$SIM_PID"

# SIGTERM: stops after the current transaction; --torque-off-on-exit switches the torque off.
start_sim sig
mkfifo "$T/fifo"
timeout 30 "$B/arm-send" --port "$PTY" --torque-off-on-exit < "$T/fifo" > "$T/sig.out" 2> "$T/sig.err" &
SEND_PID=$!
PIDS+=("$SEND_PID")
exec 3> "$T/fifo"
echo "joint 4 30" | timeout 10 "$B/arm-packet-encode" --model ai-arm --format bin >&3
for _ in $(seq 100); do grep -q "#1 =" "$T/sig.out" 2>/dev/null && break; sleep 0.05; done
grep -q "#1 = " "$T/sig.out" || fail "the first packet was not sent"
kill -TERM "$SEND_PID"
set +e
wait "$SEND_PID"
rc=$?
set -e
exec 3>&-
[ $rc = 143 ] || fail "after SIGTERM exit $rc, expected 143 ($(cat "$T/sig.err"))"
grep -q "SIGTERM" "$T/sig.err" || fail "SIGTERM not reported"
grep -q "torque_enable=0" "$T/sig.out" || fail "no torque-off packet was sent on exit: $(cat "$T/sig.out")"
# Servo 5 (joint 4) really has its torque off now.
expect_rc 0 timeout 10 "$B/arm-send" --port "$PTY" --input hex < <(hex "5 2 24 1")
grep -q "torque_enable=0" "$T/out" || fail "servo 5 still has torque: $(cat "$T/out")"

# --rate: 6 packets at 20 Hz take at least the 5 periods between them (0.25 s).
hex "1 1" "2 1" "3 1" "4 1" "5 1" "6 1" > "$T/six.hex"
start=$(date +%s%N)
expect_rc 0 timeout 10 "$B/arm-send" --port "$PTY" --input hex --rate 20 < "$T/six.hex"
elapsed=$(( ($(date +%s%N) - start) / 1000000 ))
[ "$elapsed" -ge 250 ] || fail "--rate 20 sent 6 packets in $elapsed ms"
kill "$SIM_PID"

# --echo: an adapter that echoes; the echo is checked and skipped (and never taken for a reply
# even without --echo).
start_sim echo --echo
expect_rc 0 timeout 10 "$B/arm-send" --port "$PTY" --input hex --echo --json < <(hex "1 2 36 2")
grep -q '"present_position":512' "$T/out" || fail "--echo: no reply with the position: $(cat "$T/out")"
expect_rc 0 timeout 10 "$B/arm-send" --port "$PTY" --input hex < <(hex "1 2 36 2")
grep -q "present_position=512" "$T/out" || fail "echo taken for the reply without --echo"
kill "$SIM_PID"
# --clock monotonic on --port sim: the wait for a packet's CLOCK_MONOTONIC time is the simulated
# bus's time too, so its servos move meanwhile. Joint 1 to 40 deg (raw 512 + 1023 / 300 x 40 =
# 648.4: 648, model.cpp) at now + 300 ms; the RX-64 covers the 136 units at its 1309 units/s in
# 104 ms, so a READ of present_position (address 36) at now + 1100 ms finds it at 648. A wait on
# the steady clock alone leaves the simulated time where it was: 512.
goal=$(echo "40 0 0 0 0 t=0" | "$B/arm-packet-encode" --model ai-arm --format hex | sed 's/ t=0$//')
python3 - "$goal" "$(hex "1 2 36 2")" > "$T/mono.hex" <<'PY'
import sys, time
now = time.monotonic() * 1000  # CLOCK_MONOTONIC [ms], the clock arm-send --clock monotonic reads
print(f"{sys.argv[1]} t={now + 300:.3f}")
print(f"{sys.argv[2]} t={now + 1100:.3f}")
PY
expect_rc 0 timeout 30 "$B/arm-send" --input hex --port sim --clock monotonic < "$T/mono.hex"
grep -q "goal_position=648" "$T/out" || fail "--clock monotonic goal: $(cat "$T/out")"
grep -q "status id=1 .*present_position=648 " "$T/out" || fail "--clock monotonic on sim: the servo did not move while waiting: $(cat "$T/out")"
echo "arm-send: ok"
