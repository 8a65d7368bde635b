#!/usr/bin/env bash
# arm-servo against arm-bus-sim over a pty (issue 14): `set status_return_level 0` succeeds,
# confirmed by what level 0 still answers (a PING, and no READ: e-manual, Status Return Level);
# after `factory-reset` the servo is pinged where it really is now, the model's initial id and
# rate as the reset kind leaves them (data/servos/MX-28.toml: id 1, baud_rate 34, which serves
# 57,600 bit/s within 3 %; XM430-W350.toml: id 1, baud_rate 1 = 57,600 bit/s), and the line names
# that id and rate. Each is checked by reaching the servo there, and not at the old place.
set -euo pipefail
source "$(dirname "$0")/sim_lib.sh"

start_sim level --servos 'MX-28:4@1000000,XM430-W350:5@115200'
S() { timeout 60 "$B/arm-servo" --port "$PTY" --latency-ms 100 "$@"; }

# Status return level 0 on the 2.0 servo: set succeeds and says how it was confirmed.
expect_rc 0 S -b 115200 -i 5 set status_return_level 0
[ "$(cat "$T/out")" = 'status_return_level = 0' ] || fail "set level 0: $(cat "$T/out")"
grep -q 'status_return_level = 0 confirmed by what still works: id 5 answers a PING and no longer a READ' "$T/err" ||
    fail "level 0 not confirmed: $(cat "$T/err")"
expect_rc 4 S -b 115200 -i 5 --retries 0 get led
# From level 0 back to 2: the level in force is found first (no READ answered: 0), so the WRITE,
# which level 0 does not answer, is not waited for; the new level reads back.
expect_rc 0 S -b 115200 -i 5 set status_return_level 2
expect_rc 0 S -b 115200 -i 5 get status_return_level
[ "$(cat "$T/out")" = 'status_return_level = 2' ] || fail "level back to 2: $(cat "$T/out")"
# Level 1 (READs answered, WRITEs not): a WRITE at that level is not waited for either.
expect_rc 0 S -b 115200 -i 5 set status_return_level 1
expect_rc 0 S -b 115200 -i 5 set status_return_level 0
grep -q 'confirmed by what still works' "$T/err" || fail "level 1 -> 0: $(cat "$T/err")"
expect_rc 0 S -b 115200 -i 5 set status_return_level 2

# The 1.0 MX: level 0 confirmed the same way; the note says arm-servo cannot reach it then (it
# reads a 1.0 servo's model number to know it), and it cannot.
expect_rc 0 S -b 1000000 -i 4 set status_return_level 0
grep -q 'id 4 answers a PING and no longer a READ' "$T/err" && grep -q 'cannot reach this one' "$T/err" ||
    fail "1.0 level 0: $(cat "$T/err")"
expect_rc 4 S -b 1000000 -i 4 --retries 0 info
grep -q 'answers PING but not a READ' "$T/err" || fail "1.0 at level 0: $(cat "$T/err")"
stop_sim() { kill "$SIM_PID" 2>/dev/null || true; wait "$SIM_PID" 2>/dev/null || true; }
stop_sim

# factory-reset of a 1.0 MX-28 at id 4, 1,000,000 bit/s: everything back, id 1 at 57,600 bit/s.
start_sim reset --servos 'MX-28:4@1000000,XM430-W350:5@115200'
expect_rc 0 S -b 1000000 -i 4 factory-reset
[ "$(cat "$T/out")" = 'id 4 factory reset (all): now at id 1, 57600 bit/s (PING there answers)' ] ||
    fail "1.0 factory-reset: $(cat "$T/out")"
expect_rc 0 S -b 57600 -i 1 info
grep -qx 'model MX-28 (model number 29)' "$T/out" && grep -qx 'baud 57600 bit/s (baud_rate = 34)' "$T/out" ||
    fail "after the 1.0 reset: $(cat "$T/out")"
expect_rc 4 S -b 1000000 -i 4 --retries 0 --protocol 1 info

# The 2.0 kinds: except-id-and-baud keeps both, except-id keeps the id (rate back to 57,600),
# all moves it to id 1 at 57,600 (the MX-28 at id 1 speaks 1.0: no clash on the 2.0 line).
expect_rc 0 S -b 115200 -i 5 factory-reset except-id-and-baud
[ "$(cat "$T/out")" = 'id 5 factory reset (except-id-and-baud): now at id 5, 115200 bit/s (PING there answers)' ] ||
    fail "except-id-and-baud: $(cat "$T/out")"
expect_rc 0 S -b 115200 -i 5 factory-reset except-id
[ "$(cat "$T/out")" = 'id 5 factory reset (except-id): now at id 5, 57600 bit/s (PING there answers)' ] ||
    fail "except-id: $(cat "$T/out")"
expect_rc 4 S -b 115200 -i 5 --retries 0 --protocol 2 info
expect_rc 0 S -b 57600 -i 5 factory-reset all
[ "$(cat "$T/out")" = 'id 5 factory reset (all): now at id 1, 57600 bit/s (PING there answers)' ] ||
    fail "all: $(cat "$T/out")"
expect_rc 0 S -b 57600 -i 1 --protocol 2 info
grep -qx 'model XM430-W350 (model number 1020)' "$T/out" || fail "after the 2.0 reset: $(cat "$T/out")"
echo "arm-servo: status_return_level 0 and factory-reset checked on the simulated bus"
