#!/usr/bin/env bash
# Hostile numbers and work without end (issue 17): every case of tests/cli/hostile_inputs.table
# is run with a timeout (a hang fails instead of blocking), its standard output cut at 1 MB (an
# unbounded writer dies of SIGPIPE instead of filling the disk), and checked for its exit
# status, a fragment of its message on standard error, and that no NaN or infinity is printed
# on standard output. ARM_BIN may be a sanitized build (tests/CMakeLists.txt registers it
# against one): a sanitizer report is a failure too, as any report changes the exit status.
#
# The table: one case a line, four fields separated by ' | ':
#   STATUS | MESSAGE FRAGMENT | STDIN | COMMAND
# STDIN is '-' for none, else printf %b text ('\n' ends a line); COMMAND is a tool and its
# arguments as shell words, where $T/NAME.toml is a model file made by a line
#   @model NAME BUILTIN SED-EXPRESSION
# from the built-in model BUILTIN (arm-fk --print-model) edited by SED-EXPRESSION, and $T/NAME
# a file made by a line
#   @file NAME CONTENT            (CONTENT as printf %b text)
set -uo pipefail
B=${ARM_BIN:?ARM_BIN not set}
SRC=${ARM_SRC:?ARM_SRC not set}
TABLE=${HOSTILE_TABLE:-$SRC/tests/cli/hostile_inputs.table}
CASE_TIMEOUT=${HOSTILE_TIMEOUT:-20}  # [s] the slowest case, under ASan on 2 busy cores, takes < 2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
PATH="$B:$PATH"

failed=0 cases=0
fail_case() { echo "FAIL line $1: $2" >&2; echo "    command: $3" >&2; failed=$((failed + 1)); }

run_case() {  # LINE STATUS FRAGMENT STDIN COMMAND
    local line=$1 want=$2 fragment=$3 input=$4 command=$5 status
    if [ "$input" = - ]; then input_file=/dev/null; else printf '%b' "$input" > "$T/stdin"; input_file=$T/stdin; fi
    # The command's words: $T expands and printf %b escapes ('\x01') are decoded in each word;
    # nothing else is evaluated.
    local -a words
    read -r -a words <<< "${command//\$T/$T}"
    local i
    for i in "${!words[@]}"; do words[i]=$(printf '%b' "${words[i]}"); done
    timeout -k 5 "$CASE_TIMEOUT" "${words[@]}" < "$input_file" 2> "$T/err" | head -c 1000000 > "$T/out"
    status=${PIPESTATUS[0]}
    cases=$((cases + 1))
    if [ "$status" = 124 ] || [ "$status" = 137 ]; then
        fail_case "$line" "did not end within ${CASE_TIMEOUT} s" "$command"; return
    fi
    if grep -qE 'runtime error:|ERROR: [A-Za-z]+Sanitizer' "$T/err"; then
        fail_case "$line" "sanitizer report: $(grep -m1 -E 'runtime error:|Sanitizer' "$T/err")" "$command"
        return
    fi
    if grep -qiwE -- '-?nan|-?inf(inity)?' "$T/out"; then
        fail_case "$line" "printed a NaN or an infinity: $(grep -iwE -m1 -- '-?nan|-?inf' "$T/out" | head -c 300)" "$command"
        return
    fi
    [ "$status" = "$want" ] ||
        { fail_case "$line" "exit $status, expected $want; stderr: $(head -c 600 "$T/err")" "$command"; return; }
    grep -qF -- "$fragment" "$T/err" ||
        fail_case "$line" "stderr lacks '$fragment': $(head -c 600 "$T/err")" "$command"
}

n=0
while IFS= read -r row || [ -n "$row" ]; do
    n=$((n + 1))
    case "$row" in ''|'#'*) continue ;; esac
    if [[ "$row" == '@file '* ]]; then
        read -r _ name content <<< "$row"
        printf '%b' "$content" > "$T/$name"
        continue
    fi
    if [[ "$row" == '@model '* ]]; then
        read -r _ name builtin expr <<< "$row"
        arm-fk --print-model "$builtin" | sed -e "$expr" > "$T/$name.toml"
        cmp -s <(arm-fk --print-model "$builtin") "$T/$name.toml" &&
            { echo "FAIL line $n: '$expr' changes nothing in $builtin" >&2; failed=$((failed + 1)); }
        continue
    fi
    # Split at ' | ': the fragment and stdin may hold '|' only inside them, never ' | '.
    rest=$row
    want=${rest%% | *}; rest=${rest#* | }
    fragment=${rest%% | *}; rest=${rest#* | }
    input=${rest%% | *}; command=${rest#* | }
    run_case "$n" "${want// /}" "$fragment" "$input" "$command"
done < "$TABLE"

[ "$cases" -ge 40 ] || { echo "FAIL: only $cases cases read from $TABLE" >&2; exit 1; }
[ "$failed" = 0 ] || { echo "FAIL: $failed of $cases hostile-input cases" >&2; exit 1; }
echo "hostile inputs: all $cases cases refused as expected"
