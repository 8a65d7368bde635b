#!/usr/bin/env bash
# arm-servo against arm-bus-sim --servos over a pty: info, dump, get, set, set-id, set-baud,
# reboot and factory-reset on Protocol 2.0 XM430-W350s and a Protocol 1.0 RX-64, each checked by
# reading the servo back with arm-servo itself and against the registry file (the e-manual's
# facts: data/servos/XM430-W350.toml); refusals (EEPROM with torque on, a taken id, a rate the
# model lacks, out-of-range values) send nothing and exit 1; exit statuses as docs/cli.md says.
set -euo pipefail
source "$(dirname "$0")/sim_lib.sh"

man -l "${ARM_SRC:?}/man/arm-servo.1" > /dev/null 2>&1 || fail "man/arm-servo.1 does not render"
start_sim servo --servos 'XM430-W350:1-2@57600,RX-64:7@1000000'
# A generous latency margin: on a loaded machine (2 cores, many builds) the simulator's process can
# be kept waiting for tens of ms, and a run of three 25 ms timeouts then reads as no reply (seen
# once in 17 runs at load 10 with the default 20 ms).
S() { timeout 60 "$B/arm-servo" --port "$PTY" --latency-ms 100 "$@"; }

# info: what the registry says of model number 1020, at the rate it answers.
expect_rc 0 S -b 57600 -i 1 info
grep -qx 'model XM430-W350 (model number 1020)' "$T/out" || fail "info: $(cat "$T/out")"
grep -qx 'protocol 2.0' "$T/out" && grep -qx 'baud 57600 bit/s (baud_rate = 1)' "$T/out" || fail "info: $(cat "$T/out")"
expect_rc 0 S -b 1000000 -i 7 info
grep -qx 'model RX-64 (model number 64)' "$T/out" && grep -qx 'protocol 1.0' "$T/out" || fail "1.0 info: $(cat "$T/out")"
# factory-reset all would move id 2 to the factory id 1, where another servo answers: refused,
# and id 2 is still there.
expect_rc 1 S -b 57600 -i 2 factory-reset all
grep -q 'id 1 already answers' "$T/err" || fail "reset onto a taken id: $(cat "$T/err")"
expect_rc 0 S -b 57600 -i 2 info

# get: Present Position rests at 2048 (the middle of the span); 2048 x 0.088 deg = 180.224 deg.
expect_rc 0 S -b 57600 -i 1 get present_position
[ "$(cat "$T/out")" = 'present_position = 2048 (180.224 deg)' ] || fail "get: $(cat "$T/out")"
expect_rc 0 S -b 57600 -i 1 get 'Present Input Voltage'
grep -q '^present_input_voltage = [0-9]* ([0-9.]* V)$' "$T/out" || fail "get by the e-manual's name: $(cat "$T/out")"

# set: a RAM register, read back; out of range and unknown names refused before anything is sent.
expect_rc 0 S -b 57600 -i 1 set led 1
expect_rc 0 S -b 57600 -i 1 get led
[ "$(cat "$T/out")" = 'led = 1' ] || fail "set led: $(cat "$T/out")"
expect_rc 1 S -b 57600 -i 1 set goal_position 99999999
grep -q 'outside the range of goal_position (-1048575 to 1048575' "$T/err" || fail "out of range: $(cat "$T/err")"
expect_rc 0 S -b 57600 -i 1 get goal_position
[ "$(cat "$T/out")" = 'goal_position = 2048 (180.224 deg)' ] || fail "a refused set wrote: $(cat "$T/out")"
expect_rc 2 S -b 57600 -i 1 set no_such_register 1
grep -q "no register named 'no_such_register' in the XM430-W350" "$T/err" || fail "unknown register: $(cat "$T/err")"
expect_rc 2 S -b 57600 -i 1 set led $'1\x01'
grep -q "is not a whole number" "$T/err" && ! grep -q $'\x01' "$T/err" || fail "junk value: $(cat -v "$T/err")"
expect_rc 1 S -b 57600 -i 1 set model_number 5
grep -q 'model_number is read-only' "$T/err" || fail "read-only: $(cat "$T/err")"

# EEPROM while the torque is on: refused, saying how; --torque-off switches it off first.
expect_rc 0 S -b 57600 -i 1 set torque_enable 1
expect_rc 1 S -b 57600 -i 1 set operating_mode 1
grep -q 'torque is on' "$T/err" && grep -q -- '--torque-off' "$T/err" || fail "EEPROM with torque on: $(cat "$T/err")"
expect_rc 0 S -b 57600 -i 1 get operating_mode
[ "$(cat "$T/out")" = 'operating_mode = 3' ] || fail "a refused EEPROM write wrote: $(cat "$T/out")"
expect_rc 0 S -b 57600 -i 1 --torque-off set operating_mode 1
expect_rc 0 S -b 57600 -i 1 get torque_enable
[ "$(cat "$T/out")" = 'torque_enable = 0' ] || fail "--torque-off: $(cat "$T/out")"
expect_rc 0 S -b 57600 -i 1 set operating_mode 3

# dump: every register of the registry file, in address order, with its raw value and access.
expect_rc 0 S -b 57600 -i 2 dump
python3 - "$T/out" "$ARM_SRC/data/servos/XM430-W350.toml" <<'PY' || fail "dump does not list the registry's table"
import sys, tomllib
lines = open(sys.argv[1]).read().splitlines()
regs = tomllib.load(open(sys.argv[2], "rb"))["registers"]
rows = [l.split() for l in lines[1:]]
if [(int(r[0]), r[1]) for r in rows] != [(g["address"], g["name"]) for g in regs]:
    sys.exit(f"names/addresses differ: {rows[:3]} ...")
by = {r[1]: r for r in rows}
assert by["model_number"][2] == "1020", by["model_number"]
assert by["present_position"][2] == "2048" and "180.224" in " ".join(by["present_position"]), by["present_position"]
assert by["id"][2] == "2" and by["id"][-2:] == ["RW", "EEPROM"], by["id"]
assert by["present_position"][-2:] == ["R", "RAM"], by["present_position"]
PY

# set-id: refused when the new id answers; else moved, and the old id is free.
expect_rc 1 S -b 57600 -i 1 set-id 2
grep -q 'id 2 already answers' "$T/err" || fail "taken id: $(cat "$T/err")"
expect_rc 0 S -b 57600 -i 1 set-id 3
[ "$(cat "$T/out")" = 'id 1 -> 3 (PING at id 3 answers)' ] || fail "set-id: $(cat "$T/out")"
expect_rc 0 S -b 57600 -i 3 get id
expect_rc 4 S -b 57600 -i 1 info
grep -q 'no servo answers a PING at id 1' "$T/err" || fail "old id: $(cat "$T/err")"

# set-baud: only a rate the model lists; success once it answers there.
expect_rc 1 S -b 57600 -i 3 set-baud 12345
grep -q '12345 bit/s is not a rate of the XM430-W350 (its rates: 9600, 57600, 115200, 1000000' "$T/err" ||
    fail "bad rate: $(cat "$T/err")"
expect_rc 0 S -b 57600 -i 3 set-baud 115200
[ "$(cat "$T/out")" = 'baud 57600 -> 115200 bit/s (PING at 115200 bit/s answers)' ] || fail "set-baud: $(cat "$T/out")"
expect_rc 0 S -b 115200 -i 3 info
grep -qx 'baud 115200 bit/s (baud_rate = 2)' "$T/out" || fail "after set-baud: $(cat "$T/out")"
expect_rc 4 S -b 57600 -i 3 --retries 0 info

# reboot: the RAM back to its initial values (LED off).
expect_rc 0 S -b 57600 -i 2 set led 1
expect_rc 0 S -b 57600 -i 2 reboot
expect_rc 0 S -b 57600 -i 2 get led
[ "$(cat "$T/out")" = 'led = 0' ] || fail "after reboot: $(cat "$T/out")"

# factory-reset except-id: the rate goes back to the initial 57600 bit/s (baud_rate 1), the id stays.
expect_rc 0 S -b 115200 -i 3 factory-reset except-id
[ "$(cat "$T/out")" = 'id 3 factory reset (except-id): now at id 3, 57600 bit/s (PING there answers)' ] || fail "factory-reset: $(cat "$T/out")"
expect_rc 0 S -b 57600 -i 3 info
# Registers that would lose the servo or freeze its EEPROM are not set (e-manual: Protocol Type(13)
# switches the protocol it answers; Lock 1 holds until a power cycle); 253 is no 2.0 id.
expect_rc 1 S -b 57600 -i 3 set protocol_type 1
grep -q 'protocol_type is not set by arm-servo' "$T/err" || fail "protocol_type: $(cat "$T/err")"
expect_rc 1 S -b 1000000 -i 7 set lock 1
expect_rc 2 S -b 57600 -i 253 --protocol 2 info

# Protocol 1.0: no REBOOT, and RESET is all or nothing.
expect_rc 1 S -b 1000000 -i 7 reboot
grep -q 'Protocol 1.0 has no REBOOT' "$T/err" || fail "1.0 reboot: $(cat "$T/err")"
expect_rc 1 S -b 1000000 -i 7 factory-reset except-id
expect_rc 0 S -b 1000000 -i 7 --protocol 1 get present_position

# Exit statuses: a bad option 2, a missing port 3, nobody at the id 4.
expect_rc 2 S -b 57600 -i 1 frobnicate
expect_rc 2 S -b 57600 info
expect_rc 3 timeout 10 "$B/arm-servo" --port "$T/no-such-port" -b 57600 -i 1 info
expect_rc 4 S -b 57600 -i 9 --retries 0 info
# Status return level 0: the servo answers PING only, so a read gets no reply (exit 4).
expect_rc 0 S -b 57600 -i 2 set status_return_level 0
expect_rc 4 S -b 57600 -i 2 --retries 0 get led
echo "arm-servo: info, dump, get, set, set-id, set-baud, reboot, factory-reset checked on the simulated bus"
