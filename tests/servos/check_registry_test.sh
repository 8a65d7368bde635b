#!/usr/bin/env bash
# Shows that tests/servos/check_registry.py catches each kind of fault: copies XM430-W350.toml
# (and, where the fault needs a second model, XH430-W350.toml) to a temporary directory, plants one
# fault, and expects the validator to exit 1 with a message naming the file, the register and the
# problem. Also expects the untouched copies, and the whole registry, to pass.
set -u
here=$(cd "$(dirname "$0")" && pwd)
src=${ARM_SRC:-$(cd "$here/../.." && pwd)}
data=$src/data/servos
check=$here/check_registry.py
tmp=$(mktemp -d) || exit 2
trap 'rm -rf "$tmp"' EXIT
d=$tmp/servos
xm=$d/XM430-W350.toml
xh=$d/XH430-W350.toml
fail=0

fresh_of() {   # fresh_of MODEL: a directory with MODEL.toml and units.toml alone
    rm -rf "$d" && mkdir "$d" && cp "$data/$1.toml" "$data/units.toml" "$d/"
}

fresh() {   # fresh [xh]: a directory with XM430-W350.toml (and XH430-W350.toml)
    fresh_of XM430-W350
    [ "${1:-}" = xh ] && cp "$data/XH430-W350.toml" "$d/"
    return 0
}

expect_ok() {   # expect_ok NAME DIR
    local out rc
    out=$(python3 "$check" "$2" 2>&1); rc=$?
    if [ $rc -ne 0 ]; then
        echo "FAIL $1: expected exit 0, got $rc:"; echo "$out"; fail=1
    else
        echo "ok   $1: $out"
    fi
}

expect_fault() {   # expect_fault NAME REGEX: the validator must exit 1 and print a line matching REGEX
    local out rc
    out=$(python3 "$check" "$d" 2>&1); rc=$?
    if [ $rc -ne 1 ]; then
        echo "FAIL $1: expected exit 1, got $rc:"; echo "$out"; fail=1
    elif ! grep -qE -- "$2" <<<"$out"; then
        echo "FAIL $1: no line matches '$2' in:"; echo "$out"; fail=1
    else
        echo "ok   $1 caught: $(grep -E -- "$2" <<<"$out" | head -n 1)"
    fi
}

plant() {   # plant FILE SED-EXPRESSION: the edit must change the file
    cp "$1" "$tmp/before"
    sed -i -E "$2" "$1"
    if cmp -s "$1" "$tmp/before"; then
        echo "FAIL: the edit '$2' did not change $(basename "$1")"; fail=1
    fi
}

expect_ok "whole registry" "$data"
fresh xh
expect_ok "untouched copies" "$d"

fresh; plant "$xm" 's/(name = "registered_instruction", address = 69, size = )1,/\12,/'
expect_fault "overlap" '^XM430-W350\.toml: hardware_error_status: overlaps registered_instruction \(addresses 70\.\.70 and 69\.\.70\)'

fresh; plant "$xm" 's/(name = "torque_enable", .*default = )0,/\12,/'
expect_fault "default out of range" '^XM430-W350\.toml: torque_enable: default 2 is outside \[0, 1\]'

fresh xh
plant "$xh" 's/^model_number = 1000$/model_number = 1020/'
plant "$xh" 's/(name = "model_number", .*default = )1000,/\11020,/'
expect_fault "duplicate model number" '^XM430-W350\.toml: model_number 1020 is also the model number of XH430-W350\.toml'

fresh; plant "$xm" 's/(name = "present_temperature", .*unit = )"temperature"/\1"kelvin"/'
expect_fault "unknown unit" "^XM430-W350\.toml: present_temperature: unknown unit 'kelvin'"

fresh xh; plant "$xm" 's/(name = "present_temperature", .*unit = )"temperature"/\1"voltage"/'
expect_fault "same name, other unit" "^XM430-W350\.toml: present_temperature: unit 'voltage' differs from 'temperature' in XH430-W350\.toml"

fresh; plant "$xm" '/name = "led",/d'
expect_fault "required register missing" '^XM430-W350\.toml: led: missing: every model must carry it'

fresh; plant "$xm" 's/name = "profile_velocity"/name = "ProfileVelocity"/'
expect_fault "name not snake_case" '^XM430-W350\.toml: ProfileVelocity: name is not snake_case'

fresh; plant "$xm" 's/name = "moving_status"/name = "moving"/'
expect_fault "duplicate name" '^XM430-W350\.toml: moving: name is not unique in the file'

fresh; plant "$xm" 's/(name = "goal_pwm", .*access = )"RW"/\1"W"/'
expect_fault "unknown access" "^XM430-W350\.toml: goal_pwm: unknown access 'W'"

fresh; plant "$xm" 's/(name = "goal_position", .*size = )4,/\13,/'
expect_fault "bad size" '^XM430-W350\.toml: goal_position: size 3 is not one of'

fresh; plant "$xm" 's/(name = "moving_threshold", .*min = )0,/\15000,/'
expect_fault "min > max" '^XM430-W350\.toml: moving_threshold: min 5000 > max 1023'

fresh; plant "$xm" 's/(name = "id", .*max = )252,/\1300,/'
expect_fault "range wider than the size" '^XM430-W350\.toml: id: range 0 ~ 300 does not fit 1 byte'

fresh; plant "$xm" 's/(name = "id", .*), access = "RW"/\1/'
expect_fault "required key missing" "^XM430-W350\.toml: id: missing required key 'access'"

fresh; plant "$xm" 's/^protocol = 2$/protocol = 3/'
expect_fault "bad protocol" '^XM430-W350\.toml: protocol 3 is not 1 or 2'

fresh; plant "$xm" '/^conversion\.current_ma_per_unit/d'
expect_fault "conversion factor missing" "^XM430-W350\.toml: current_limit: unit 'current' needs conversion\.current_ma_per_unit"

fresh; plant "$xm" 's/(name = "goal_position", address = )116,/\1148,/'
expect_fault "spot check (e-manual address)" '^XM430-W350\.toml: goal_position: at 148 size 4, the e-manual says 116 size 4'

fresh; plant "$xm" 's/limit = "velocity_limit"/limit = "speed_limit"/'
expect_fault "limit names no register" "^XM430-W350\.toml: goal_velocity: limit 'speed_limit' is not another register of the model"

fresh; plant "$xm" 's/, limit_max = "max_position_limit"//'
expect_fault "limit_min without limit_max" '^XM430-W350\.toml: goal_position: limit_min and limit_max go together'

fresh; plant "$xm" 's/7 = 4500000/8 = 4500000/'
expect_fault "baud value outside the register" "^XM430-W350\.toml: baud_rates: value 8 is outside baud_rate's range \[0, 7\]"

fresh; plant "$xm" 's/1 = 57600, //'
expect_fault "default baud not in the table" '^XM430-W350\.toml: baud_rate: default 1 is not in baud_rates'

fresh; plant "$xm" 's/^(baud_rates = .*)$/\1\nbaud_clock = 2000000/'
expect_fault "baud_clock on a 2.0 model" '^XM430-W350\.toml: baud_clock is for Protocol 1\.0 models'

fresh; plant "$xm" 's/3 = 1000000/3 = 100000/'
expect_fault "spot check (e-manual baud rate)" '^XM430-W350\.toml: baud_rate 3: 100000 bit/s, the e-manual says 1000000'

fresh; plant "$xm" 's/goal = "goal_pwm"/goal = "goal_voltage"/'
expect_fault "mode's goal names no register" "^XM430-W350\.toml: operating_modes\[5\]: goal 'goal_voltage' is not a register of the model"

fresh; plant "$xm" 's/value = 16,/value = 17,/'
expect_fault "mode value outside the register" "^XM430-W350\.toml: operating_modes\[5\]: value 17 is outside operating_mode's range \[0, 16\]"

fresh; plant "$xm" '/value = 3, name = "position"/d'
expect_fault "default mode not listed" '^XM430-W350\.toml: operating_mode: default 3 is not a listed operating mode'

fresh; plant "$xm" 's/(value = 3, name = "position", goal = )"goal_position"/\1"goal_velocity"/'
expect_fault "position limits on a goal without them" '^XM430-W350\.toml: operating_modes\[2\]: position_limits, but goal_velocity has no limit_min/limit_max'

fresh; plant "$xm" '/^operating_modes = \[/,/^\]/d'
expect_fault "operating_modes missing" '^XM430-W350\.toml: operating_modes: missing: the model has operating_mode'

fresh; plant "$xm" 's/(name = "hardware_error_status", .*unit = "none"), flags = \{[^}]*\}/\1/'
expect_fault "flags missing" '^XM430-W350\.toml: hardware_error_status: missing: a register of bit flags names its bits'

fresh; plant "$xm" 's/(name = "shutdown", .*)3 = "motor_encoder"/\13 = "overload"/'
expect_fault "one name for two bits" "^XM430-W350\.toml: shutdown: flags: 'overload' names more than one bit"

fresh; plant "$xm" 's/(name = "shutdown", .*)2 = "overheating", /\1/'
expect_fault "default sets an unnamed bit" '^XM430-W350\.toml: shutdown: default 52 sets bit 2, which flags does not name'

# Protocol 1.0 faults, on a copy of the RX-64's file.
rx=$d/RX-64.toml
fresh_of RX-64; plant "$rx" 's/^baud_clock = 2000000$/baud_clock = 1000000/'
expect_fault "1.0 clock against the e-manual's standard rates" "^RX-64\.toml: baud_rate 1: 500000 bit/s, the e-manual's 1000000 is not within 3 % of it"

fresh_of RX-64; plant "$rx" '/^baud_clock = /d'
expect_fault "1.0 model without baud_clock" '^RX-64\.toml: a Protocol 1\.0 model needs baud_clock'

fresh_of RX-64; plant "$rx" '/^no_load_speed = /d'
expect_fault "1.0 model without its no-load speed" '^RX-64\.toml: no_load_speed: missing: a Protocol 1\.0 model needs no_load_speed'

fresh_of RX-64; plant "$rx" 's/^no_load_speed = \{ rpm = 64,/no_load_speed = { rpm = 0,/'
expect_fault "no-load speed not positive" '^RX-64\.toml: no_load_speed\.rpm must be a positive number'

# The MX series' Protocol 1.0 facts: BULK_READ and the multi-turn mode (MX-28's file), on no AX/RX.
mx=$d/MX-28.toml
fresh_of MX-28; plant "$mx" '/^bulk_read = true$/d'
expect_fault "MX 1.0 without bulk_read" '^MX-28\.toml: bulk_read: bulk_read = true belongs on every Protocol 1\.0 MX file'

fresh_of RX-64; plant "$rx" 's/^(baud_clock = 2000000)$/\1\nbulk_read = true/'
expect_fault "bulk_read on an RX" '^RX-64\.toml: bulk_read: bulk_read = true belongs on every Protocol 1\.0 MX file and no other'

fresh_of MX-28; plant "$mx" 's/^multi_turn = \{ angle_limits = 4095,/multi_turn = { angle_limits = 4096,/'
expect_fault "multi-turn angle limits outside their range" "^MX-28\.toml: multi_turn: angle_limits 4096 is outside cw_angle_limit's range"

fresh_of MX-28; plant "$mx" 's/goal_max = 28672 \}/goal_max = 28673 }/'
expect_fault "multi-turn goal range wider than goal_position's" "^MX-28\.toml: multi_turn: goal range -28672\.\.28673 is not within goal_position's"

if [ $fail -ne 0 ]; then
    echo "check_registry_test: FAILED" >&2
    exit 1
fi
echo "check_registry_test: ok"
