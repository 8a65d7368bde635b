#!/usr/bin/env bash
# Every tool (tools/arm-*/) has a man page that renders, whose OPTIONS section lists exactly the
# options --help lists (with those of each subcommand), whose EXIT STATUS lists exactly the
# statuses --help lists, with ARMKIT_MODEL in --help and under ENVIRONMENT when the tool takes
# --model, and whose synopsis is --help's usage line.
set -euo pipefail
B=${ARM_BIN:?ARM_BIN not set}
SRC=${ARM_SRC:?ARM_SRC not set}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# The long options named in the entry headers of a listing: the text before the first run of two
# spaces of each line that starts (after its indent) with '-'; descriptions are not read.
options_of() {
    grep -E '^ +-' "$1" | sed -E 's/^ +//; s/  .*//' | grep -oE -- '--[a-z][a-z-]*' | sort -u || true
}

tools=0
for dir in "$SRC"/tools/arm-*/; do
    t=$(basename "$dir")
    [ -x "$B/$t" ] || fail "$t is not built"
    tools=$((tools + 1))
    "$B/$t" --help > "$T/help" || fail "$t --help: exit $?"
    # Subcommands (arm-calib): their options belong to the same page.
    for sub in $(sed -n '/^Subcommands:/,/^$/p' "$T/help" | awk 'NR > 1 && NF { print $1 }'); do
        "$B/$t" "$sub" --help >> "$T/help" || fail "$t $sub --help: exit $?"
    done
    LC_ALL=C MANWIDTH=250 man -l "$SRC/man/$t.1" 2> "$T/man.err" | col -b > "$T/man" ||
        fail "man -l man/$t.1 does not render: $(cat "$T/man.err")"
    sed -n '/^OPTIONS/,/^[A-Z]/p' "$T/man" > "$T/man-options"
    options_of "$T/help" > "$T/help.opts"
    options_of "$T/man-options" > "$T/man.opts"
    [ "$(wc -l < "$T/help.opts")" -ge 3 ] || fail "$t: could not read the options from --help"
    cmp -s "$T/help.opts" "$T/man.opts" ||
        fail "$t: man page and --help list different options: $(diff "$T/help.opts" "$T/man.opts" | grep '^[<>]' | tr '\n' ' ')"
    # Every range --help states (docs/cli.md "Numbers": "--OPT TYPE:in RANGE") is in the man page's
    # entry of that option as "Range: RANGE."
    python3 - "$T/help" "$T/man-options" "$t" <<'PY' || fail "$t: a range of --help is not in the man page"
import re, sys
help_text, man, tool = open(sys.argv[1]).read(), open(sys.argv[2]).read(), sys.argv[3]
ranges = re.findall(r'^\s+(?:-\w, )?(--[a-z][a-z-]*)\b[^:\n]*:in ([\[(][^\])]*[\])](?: [^ \n=]+)?)', help_text, re.M)
entries = re.split(r'\n(?= {7}-)', man)
bad = [f"{opt} {rng}" for opt, rng in ranges
       if not any(re.match(r' {7}' + re.escape(opt) + r'\b', e) and f"Range: {rng}." in " ".join(e.split())
                  for e in entries)]
if bad:
    sys.exit(f"{tool}: the man page lacks 'Range: ...' for: {'; '.join(bad)}")
PY
    # The exit statuses (tools/common/exit_codes.cpp, one row per tool): --help's footer
    # "Exit status: 0 ...; 1 ...; ..." (items split at ";" or ",") and the man page's EXIT STATUS entries (.TP, tagged with the
    # status or several, comma-separated) list the same ones. Only arm-send talks to devices
    # (docs/cli.md "Exit statuses"), so only it may list 4 (no reply) and 5 (a device error).
    help_exits=$(sed -n 's/^Exit status: //p' "$T/help" | head -1 | tr ';,' '\n\n' | awk 'NF { print $1 }' | sort -n | xargs)
    man_exits=$(awk '/^\.SH/ { on = ($0 == ".SH EXIT STATUS"); next } on && tag { print; tag = 0 } on && /^\.TP/ { tag = 1 }' \
        "$SRC/man/$t.1" | tr ',' '\n' | awk 'NF { print $1 }' | sort -n | xargs)
    [ -n "$help_exits" ] || fail "$t --help: no 'Exit status: ...' footer"
    [ "$help_exits" = "$man_exits" ] ||
        fail "$t: --help lists the exit statuses '$help_exits', the man page '$man_exits'"
    # arm-send, arm-scan, arm-servo, arm-monitor and arm-record talk to devices; the others never do, so none of them can
    # hear no reply (4) or an error status (5).
    if [ "$t" != arm-send ] && [ "$t" != arm-scan ] && [ "$t" != arm-servo ] && [ "$t" != arm-monitor ] && [ "$t" != arm-record ] && grep -qwE '4|5' <<< "$help_exits"; then
        fail "$t never talks to a device but lists exit status 4 or 5: '$help_exits'"
    fi
    # ARMKIT_MODEL (docs/cli.md "Options every tool shares"): every tool that takes --model names
    # the variable in --help and in its man page's ENVIRONMENT section.
    if grep -qx -- '--model' "$T/help.opts"; then
        grep -q 'ARMKIT_MODEL' "$T/help" || fail "$t --help takes --model but does not name ARMKIT_MODEL"
        sed -n '/^ENVIRONMENT/,/^[A-Z]/p' "$T/man" | grep -q 'ARMKIT_MODEL' ||
            fail "$t: the man page has no ENVIRONMENT section naming ARMKIT_MODEL"
    fi
    usage=$(grep -m1 '^Usage: ' "$T/help" | sed -E 's/^Usage: //; s/ +$//')
    [[ "$usage" == "$t "* || "$usage" == "$t" ]] || fail "$t --help: usage line names '$usage', not $t"
    grep -qF "$usage" "$T/man" || fail "$t: man synopsis is not --help's usage '$usage'"
done
[ "$tools" -ge 11 ] || fail "found only $tools tools under tools/"
echo "man pages: all $tools tools checked"
