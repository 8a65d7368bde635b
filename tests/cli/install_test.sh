#!/usr/bin/env bash
# `cmake --install` puts every tool, its man page, the protocols' page and the model and
# calibration files under the prefix: the tools run from there, `man` finds their pages through
# the prefix's manpath, and an installed model file is the built-in model it was written from.
set -euo pipefail
B=${ARM_BIN:?ARM_BIN not set}
SRC=${ARM_SRC:?ARM_SRC not set}
BUILD=$(cd "$B/.." && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$BUILD" --prefix "$T/p" > "$T/install.log" || fail "cmake --install: $(tail -5 "$T/install.log")"
P=$T/p
for dir in "$SRC"/tools/arm-*/; do
    t=$(basename "$dir")
    [ -x "$P/bin/$t" ] || fail "$t not installed in bin/"
    "$P/bin/$t" --version > /dev/null || fail "installed $t --version failed"
    page=$(MANPATH="$P/share/man" man -w "$t" 2> /dev/null) || fail "man -w $t finds no page under $P/share/man"
    [ "$page" = "$P/share/man/man1/$t.1" ] || [ "$page" = "$P/share/man/man1/$t.1.gz" ] ||
        fail "man -w $t gives $page"
    MANPATH="$P/share/man" LC_ALL=C MANWIDTH=100 man "$t" 2> /dev/null | grep -q "$t" || fail "man $t does not render"
done
MANPATH="$P/share/man" man -w 7 armkit-protocols > /dev/null 2>&1 || fail "armkit-protocols(7) not installed"
# Every built-in model as a file, and the same arm: one pose each way.
models=$("$B/arm-fk" --list-models | awk '{ print $1 }')
[ -n "$models" ] || fail "arm-fk --list-models lists nothing"
for m in $models; do
    f=$P/share/armkit/models/$m.toml
    [ -f "$f" ] || fail "model file $m.toml not installed"
    q=$(echo 10 20 -30 40 50 60 | cut -d' ' -f1-"$(grep -c '^\[\[joint\]\]' "$f")")  # one value a joint
    want=$("$B/arm-fk" --model "$m" --pose $q)
    got=$("$P/bin/arm-fk" --model "$f" --pose $q)
    [ "$want" = "$got" ] || fail "$f: pose $got, built-in $want"
done
for c in "$SRC"/data/calibration/*.toml; do
    [ -f "$P/share/armkit/calibration/$(basename "$c")" ] || fail "$(basename "$c") not installed"
done

# The README's way to the man pages is true: its install lines, run as written (with HOME in
# the scratch directory, and this test's build directory for build/), make `man arm-fk` render;
# every `man -l FILE` it names renders; and it names a bare `man NAME` only beside "install"
# (after scripts/demo or scripts/test alone, man finds no page).
readme=$SRC/README.md
awk '/install_test.sh. runs these lines/ { want = 1; next }
     want && /^```/ { if (inside) exit; inside = 1; next }
     inside { print }' "$readme" > "$T/readme-install.sh"
grep -q '^cmake --install build ' "$T/readme-install.sh" || fail "README: no install block found after 'install_test.sh runs these lines'"
sed -i "s#^cmake --install build #cmake --install '$BUILD' #" "$T/readme-install.sh"
mkdir -p "$T/home"
(cd "$SRC" && HOME="$T/home" MANPAGER=cat LC_ALL=C MANWIDTH=100 bash -e "$T/readme-install.sh") > "$T/readme-man.out" 2>&1 ||
    fail "README's install lines fail: $(tail -5 "$T/readme-man.out")"
grep -q "^ARM-FK(1)" "$T/readme-man.out" || fail "README's 'man arm-fk' does not show the page: $(tail -5 "$T/readme-man.out")"
[ -x "$T/home/.local/bin/arm-fk" ] || fail "README's install lines put no arm-fk in ~/.local/bin"
for f in $(grep -oE '`man -l [^`]+`' "$readme" | sed -E 's/`man -l ([^`]+)`/\1/' | sort -u); do
    (cd "$SRC" && LC_ALL=C man -l "$f" > /dev/null 2>&1) || fail "README's 'man -l $f' does not render"
done
if grep -nE '`man [a-z]' "$readme" | grep -v install > "$T/bare-man"; then
    fail "README names 'man NAME' where man finds no page (no install beside it): $(cat "$T/bare-man")"
fi
echo "install_test: passed ($(echo "$models" | wc -w) models)"
