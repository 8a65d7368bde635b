#!/usr/bin/env bash
# ARMKIT_MODEL (docs/cli.md "Options every tool shares"), for every tool that takes --model
# (found from --help, so a new tool is covered or this test fails): without --model the variable
# names the model, so a run with ARMKIT_MODEL=M gives what the same run with --model M gives
# (and not what the default gives; arm-bus-sim prints nothing that shows its model); --model wins when both are set; an empty value is unset; a
# bad value is a usage error (exit 2) whose message names the variable, its bytes escaped.
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
SRC=${ARM_SRC:?ARM_SRC not set}
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
unset ARMKIT_MODEL

# For each tool: a model other than its default, the arguments of a run that loads the model and
# whose output depends on it, and its standard input.
declare -A other args input
other[arm-fk]=dc-arm;            args[arm-fk]='0 0 0 0 0'
other[arm-ik]=dc-arm;            args[arm-ik]='300 100 200'
other[arm-traj]=dc-arm;          args[arm-traj]=''; input[arm-traj]='joint 1 90'
other[arm-grasp]=dc-arm;         args[arm-grasp]='bottle 76.35 1.62 438.5'
other[arm-plot]=dc-arm;          args[arm-plot]='0 0 0 0 0'
other[arm-packet-encode]=dc-arm; args[arm-packet-encode]='--format hex joint 1 10'
other[arm-packet-decode]=dc-arm; args[arm-packet-decode]='--input hex'; input[arm-packet-decode]='ff ff 01 04 02 24 02 d2'
other[arm-calib]=dc-arm;         args[arm-calib]='offsets';     input[arm-calib]='0 0 0 0 0 1 2 3 4 5'
other[arm-encoder-sim]=ai-arm;   args[arm-encoder-sim]='--rpm 10 --duration 0.01 --counts-only'
other[arm-send]=dc-arm;          args[arm-send]='--port sim --input hex'; input[arm-send]='ff ff 01 02 01 fb'
other[arm-bus-sim]=dc-arm;       args[arm-bus-sim]=''
# arm-record reads Dynamixel arms: dc-arm is refused (exit 2), which the default's records are not.
other[arm-record]=dc-arm;        args[arm-record]='--port sim -n 1 -q'

# run NAME TOOL [ARGS...]: the tool's output, messages and status in $tmp/NAME.{out,err,rc}, with
# the standard input of its case. arm-bus-sim serves until stopped: 2 s are enough to start.
run() {
    local name=$1 tool=$2; shift 2
    local limit=()
    [ "$tool" = arm-bus-sim ] && limit=(timeout -s INT 2)
    printf '%s\n' "${input[$tool]:-}" | "${limit[@]}" "$BIN/$tool" "$@" > "$tmp/$name.out" 2> "$tmp/$name.err"
    echo $? > "$tmp/$name.rc"
}
same() { cmp -s "$tmp/$1.out" "$tmp/$2.out" && cmp -s "$tmp/$1.err" "$tmp/$2.err" && cmp -s "$tmp/$1.rc" "$tmp/$2.rc"; }

tools=0
for dir in "$SRC"/tools/arm-*/; do
    t=$(basename "$dir")
    "$BIN/$t" --help > "$tmp/help" 2>&1 || fail "$t --help: exit $?"
    grep -qE -- '(^|[ ,])--model\b' "$tmp/help" || continue
    [ -n "${other[$t]:-}" ] || fail "$t takes --model but has no case in this test"
    tools=$((tools + 1))
    read -ra a <<< "${args[$t]}"
    m=${other[$t]}
    # The variable names the model.
    run opt "$t" --model "$m" "${a[@]}"
    ARMKIT_MODEL=$m run env "$t" "${a[@]}"
    run default "$t" "${a[@]}"
    if [ "$t" = arm-bus-sim ]; then
        # It prints only its pty's name (new on every run) and traffic, the same for every model:
        # the run with the variable must start as the run with --model does; that the variable is
        # read shows below (a bad value stops it).
        sed -i 's|/dev/pts/[0-9]*|PTY|g' "$tmp/opt.out" "$tmp/opt.err" "$tmp/env.out" "$tmp/env.err"
        same opt env || fail "$t: ARMKIT_MODEL=$m differs from --model $m: $(cat "$tmp/env.err")"
    else
        same opt env || fail "$t: ARMKIT_MODEL=$m differs from --model $m: $(cat "$tmp/env.err")"
        same default env && fail "$t: ARMKIT_MODEL=$m gives what the default model gives"
    fi
    # An empty value is unset.
    if [ "$t" != arm-bus-sim ]; then
        ARMKIT_MODEL= run empty "$t" "${a[@]}"
        same default empty || fail "$t: an empty ARMKIT_MODEL is not the default: $(cat "$tmp/empty.err")"
    fi
    # --model wins: its bad value is reported, the variable is not named.
    ARMKIT_MODEL=no-such-env-model run both "$t" --model no-such-option-model "${a[@]}"
    [ "$(cat "$tmp/both.rc")" = 2 ] || fail "$t: a bad --model with ARMKIT_MODEL set: exit $(cat "$tmp/both.rc")"
    grep -q "'no-such-option-model'" "$tmp/both.err" && ! grep -q 'ARMKIT_MODEL\|no-such-env' "$tmp/both.err" ||
        fail "$t: --model does not win over ARMKIT_MODEL: $(cat "$tmp/both.err")"
    ARMKIT_MODEL=no-such-env-model run good "$t" --model "$m" "${a[@]}"
    if [ "$t" = arm-bus-sim ]; then
        ! grep -q 'ARMKIT_MODEL' "$tmp/good.err" || fail "$t: ARMKIT_MODEL read despite --model: $(cat "$tmp/good.err")"
    else
        same opt good || fail "$t: a bad ARMKIT_MODEL changes a run with --model $m: $(cat "$tmp/good.err")"
    fi
    # A bad value: exit 2, the variable named, a control byte escaped.
    ARMKIT_MODEL=$'no-such\x01model' run bad "$t" "${a[@]}"
    [ "$(cat "$tmp/bad.rc")" = 2 ] || fail "$t: a bad ARMKIT_MODEL: exit $(cat "$tmp/bad.rc"), not 2"
    grep -qF "$t: ARMKIT_MODEL: 'no-such\\x01model' is neither a built-in model" "$tmp/bad.err" ||
        fail "$t: the message of a bad ARMKIT_MODEL: $(cat -v "$tmp/bad.err")"
done
[ "$tools" -ge 11 ] || fail "only $tools tools take --model"
echo "ARMKIT_MODEL: all $tools tools that take --model checked"
