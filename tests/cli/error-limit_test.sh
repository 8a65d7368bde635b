#!/usr/bin/env bash
# Input a person gets wrong (issue 12): a binary file or a long run of bad lines fed to a tool
# that reads records. Each input stream shows its first 20 errors and then one line counting the
# rest ("... N more errors on STREAM not shown"), the exit status is still the bad-record one
# (docs/cli.md, 1), and no raw control byte reaches standard error. The counts are worked out
# here from how the input was made, not taken from a tool's output.
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
SHOWN=20  # error lines a stream shows (arm::records::kErrorsShown)

# make_input BAD GOOD GOOD_LINE: BAD bad lines, each with a control byte, an escape sequence and a
# malformed UTF-8 byte, every third followed by a good line (GOOD of them in all), then the rest.
make_input() {
    local bad=$1 good=$2 good_line=$3 i g=0
    for ((i = 1; i <= bad; i++)); do
        printf 'x\001\033[31m\377 line %d\n' "$i"
        if ((i % 3 == 0 && g < good)); then printf '%s\n' "$good_line"; g=$((g + 1)); fi
    done
    for ((; g < good; g++)); do printf '%s\n' "$good_line"; done
}

# no_raw_control FILE WHAT: FILE holds no byte below 0x20 but the line ends, and no DEL.
no_raw_control() {
    if LC_ALL=C tr -d '\n' < "$1" | LC_ALL=C grep -q '[[:cntrl:]]'; then
        fail "$2: raw control bytes on stderr: $(head -c 300 "$1" | od -c | head -5)"
    fi
}

# check_limit WHAT BAD STATUS STREAM: stderr ($tmp/err) holds SHOWN error lines and the summary of
# BAD - SHOWN more on STREAM, and the exit status was STATUS (1).
check_limit() {
    local what=$1 bad=$2 status=$3 stream=$4
    [ "$status" = 1 ] || fail "$what: exit $status, expected 1 (a bad record)"
    no_raw_control "$tmp/err" "$what"
    local lines; lines=$(grep -c ': line [0-9]*: ' "$tmp/err")
    [ "$lines" = "$SHOWN" ] || fail "$what: $lines error lines, expected $SHOWN: $(head -c 400 "$tmp/err")"
    grep -qxF -- "$what: ... $((bad - SHOWN)) more errors on $stream not shown" "$tmp/err" ||
        fail "$what: no summary of $((bad - SHOWN)) more on $stream: $(tail -3 "$tmp/err")"
    # At most one line more: a tool's verdict on the whole input (arm-plot: "no poses to draw").
    [ "$(wc -l < "$tmp/err")" -le $((SHOWN + 2)) ] || fail "$what: other lines on stderr: $(cat "$tmp/err")"
    # The errors shown are the first ones: lines 1.. of the input, in order.
    head -1 "$tmp/err" | grep -q "^$what: line 1: " || fail "$what: first error is not line 1: $(head -1 "$tmp/err")"
}

# 45 bad records (so 25 not shown) among 10 good ones, for each tool that reads records and goes
# on after a bad one (docs/cli.md section 5).
make_input 45 10 '0 0 0 0 0' > "$tmp/joints"
make_input 45 10 '300 0 300' > "$tmp/points"
make_input 45 10 'FF FF 01 02 01 FB' > "$tmp/hex"

"$BIN/arm-fk" < "$tmp/joints" > "$tmp/out" 2> "$tmp/err"; check_limit arm-fk 45 $? "standard input"
[ "$(wc -l < "$tmp/out")" = 10 ] || fail "arm-fk: the 10 good records were not all answered"
"$BIN/arm-ik" < "$tmp/points" > "$tmp/out" 2> "$tmp/err"; check_limit arm-ik 45 $? "standard input"
"$BIN/arm-plot" --output "$tmp/plot.svg" < "$tmp/joints" > /dev/null 2> "$tmp/err"
check_limit arm-plot 45 $? "standard input"
"$BIN/arm-packet-encode" --keep-going --format hex < "$tmp/joints" > "$tmp/out" 2> "$tmp/err"
check_limit arm-packet-encode 45 $? "standard input"
"$BIN/arm-packet-decode" --input hex < "$tmp/hex" > "$tmp/out" 2> "$tmp/err"
check_limit arm-packet-decode 45 $? "standard input"
# (every other ping reads as the reply to the one before it: the conversation rule)
[ "$(grep -c ' id=1 .*checksum=ok' "$tmp/out")" = 10 ] || fail "arm-packet-decode: the 10 pings were not all decoded"

# Each file is a stream of its own, named in its summary: 45 bad lines in one, 21 in the other
# (one not shown), and 20 exactly in a third (no summary line).
make_input 21 0 '' > "$tmp/hex21"
make_input 20 0 '' > "$tmp/hex20"
"$BIN/arm-packet-decode" --input hex "$tmp/hex" "$tmp/hex21" "$tmp/hex20" > /dev/null 2> "$tmp/err"
status=$?
[ "$status" = 1 ] || fail "arm-packet-decode on files: exit $status"
no_raw_control "$tmp/err" "arm-packet-decode on files"
[ "$(grep -c ': line [0-9]*: ' "$tmp/err")" = $((3 * SHOWN)) ] || fail "files: $(grep -c ': line' "$tmp/err") error lines"
grep -qxF "arm-packet-decode: ... 25 more errors on $tmp/hex not shown" "$tmp/err" || fail "files: summary of the first"
grep -qxF "arm-packet-decode: ... 1 more error on $tmp/hex21 not shown" "$tmp/err" || fail "files: summary of the second"
grep -q "more errors\? on $tmp/hex20 " "$tmp/err" && fail "files: a summary for a file of exactly $SHOWN errors"

# Exactly 20 errors: all shown, no summary; 21: one more.
make_input 20 0 '' > "$tmp/j20"
"$BIN/arm-fk" < "$tmp/j20" > /dev/null 2> "$tmp/err"
[ "$(wc -l < "$tmp/err")" = $SHOWN ] || fail "20 errors: $(wc -l < "$tmp/err") lines on stderr"

# A binary file: whatever its number of lines, at most 20 error lines and one summary, no raw
# control byte, exit 1. The summary's count is the bad records beyond 20: every line of the file
# that is not blank or a comment (no line of a binary is a record of these tools).
records=$(LC_ALL=C sed -e 's/#.*//' -e 's/\r$//' /bin/ls | LC_ALL=C grep -ac '[^[:space:]]')
[ "$records" -gt $SHOWN ] || fail "/bin/ls has only $records record lines"
for tool in arm-fk arm-ik arm-plot; do
    "$BIN/$tool" < /bin/ls > /dev/null 2> "$tmp/err"
    check_limit "$tool" "$records" $? "standard input"
done

echo "error-limit_test: passed"
