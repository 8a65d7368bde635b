#!/usr/bin/env bash
# CLI test of model files: --list-models, --print-model round trips (a printed built-in read
# back is the same arm: same FK, same IK, prints identically), and bad model files rejected with
# exit 2 and a message naming the file, the line and the field.
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
FK="$BIN/arm-fk"
IK="$BIN/arm-ik"
fail() { echo "FAIL: $*" >&2; exit 1; }
[ -x "$FK" ] || fail "$FK not built"
[ -x "$IK" ] || fail "$IK not built"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# --list-models: the five built-ins, in order, on both tools (tests/cli/list-models_test.sh
# checks each line's columns against the model).
for tool in "$FK" "$IK"; do
  names=$("$tool" --list-models | awk '{print $1}' | tr '\n' ' ')
  [ "$names" = "ai-arm dc-arm dc-arm-left openmanipulator-x ur5 " ] || fail "$tool --list-models gave '$names'"
done

# --print-model round trip for every built-in: FK of three records of the model's own joint
# count; IK for the closed-form models (the thesis's structure: "closed form" in --list-models).
models=$("$FK" --list-models | awk '{print $1}')
for m in $models; do
  "$FK" --print-model $m > "$tmp/$m.toml" || fail "--print-model $m: exit $?"
  "$FK" --print-model "$tmp/$m.toml" > "$tmp/$m.again.toml" || fail "--print-model FILE ($m): exit $?"
  cmp -s "$tmp/$m.toml" "$tmp/$m.again.toml" || fail "$m: printing the printed file differs"
  n=$(grep -c '^\[\[joint\]\]' "$tmp/$m.toml")
  printf '0 0 0 0 0 0\n40 80 -110 -110 -30 20\n-30 20 45 -60 90 -10\n' | cut -d' ' -f1-"$n" > "$tmp/q"
  a=$("$FK" --model $m --pose --precision 9 < "$tmp/q") || fail "$m: FK exit $?"
  b=$("$FK" --model "$tmp/$m.toml" --pose --precision 9 < "$tmp/q")
  [ "$(printf '%s\n' "$a" | wc -l)" -eq 3 ] || fail "$m: FK gave '$a'"
  [ "$a" = "$b" ] || fail "$m: FK from the model file differs from the built-in"
  "$FK" --list-models | grep "^$m " | grep -q "closed form" || continue
  a=$("$IK" --model $m 300 200 100); b=$("$IK" --model "$tmp/$m.toml" 300 200 100)
  [ "$a" = "$b" ] || fail "$m: IK from the model file differs from the built-in"
done
# Editing a printed file changes the arm: a longer forearm moves the zero pose.
sed '0,/d_mm = 410.0/s//d_mm = 500.0/' "$tmp/ai-arm.toml" > "$tmp/long.toml"
out=$("$FK" --model "$tmp/long.toml" 0 0 0 0 0)
[ "$out" = "0.000 0.000 820.000" ] || fail "edited d5: zero pose '$out', want (0, 0, 820)"
# A theta offset is honoured by FK and IK alike (q = 0 with a 90-degree offset on joint 4).
awk 'BEGIN{j=0} /^\[\[joint\]\]/{j++} {if (j==4) sub(/theta_offset_deg = 0.0/, "theta_offset_deg = 90.0"); print}' \
  "$tmp/ai-arm.toml" > "$tmp/offset.toml"
out=$("$FK" --model "$tmp/offset.toml" 0 0 0 0 0)
[ "$out" = "410.000 0.000 320.000" ] || fail "theta offset: FK(0) '$out', want (410, 0, 320)"
out=$("$IK" --model "$tmp/offset.toml" --precision 6 410 0 320 | "$FK" --model "$tmp/offset.toml")
[ "$out" = "410.000 0.000 320.000" ] || fail "theta offset: IK then FK gave '$out'"

# bad FILE LINE FIELD: a model file rejected with exit 2, naming file, line and field.
bad() {
  local file=$1 line=$2 field=$3
  "$FK" --model "$file" 0 0 0 0 0 > /dev/null 2> "$tmp/err"; local rc=$?
  [ $rc -eq 2 ] || fail "$file: exit $rc, want 2 ($(cat "$tmp/err"))"
  grep -q -- "$file:$line:" "$tmp/err" || fail "$file: message does not name file and line $line: $(cat "$tmp/err")"
  [ -z "$field" ] || grep -q -- "$field" "$tmp/err" || fail "$file: message does not name $field: $(cat "$tmp/err")"
  "$IK" --model "$file" 300 200 100 > /dev/null 2>&1; rc=$?
  [ $rc -eq 2 ] || fail "$file: arm-ik exit $rc, want 2"
}
lineof() { grep -n -- "$2" "$1" | head -1 | cut -d: -f1; }
# Not TOML at all.
printf 'name = "x"\n[[joint]\n' > "$tmp/syntax.toml"
bad "$tmp/syntax.toml" 2 ""
# A wrong type: the forearm length as text.
sed '0,/d_mm = 410.0/s//d_mm = "long"/' "$tmp/ai-arm.toml" > "$tmp/type.toml"
bad "$tmp/type.toml" "$(lineof "$tmp/type.toml" 'd_mm = "long"')" "joint\[5\].dh.d_mm"
# An unknown key (a typo).
sed '0,/max_speed_deg_s/s//max_sped_deg_s/' "$tmp/ai-arm.toml" > "$tmp/key.toml"
bad "$tmp/key.toml" "$(lineof "$tmp/key.toml" 'max_sped_deg_s')" "max_sped_deg_s"
# A twist the closed-form IK is not derived for: any chain is a model (arm-fk answers), arm-ik
# solves it numerically (FK of the answer is the point), and --solver closed refuses it, naming
# the field.
sed '0,/alpha_deg = 90.0/s//alpha_deg = 45.0/' "$tmp/ai-arm.toml" > "$tmp/alpha.toml"
"$FK" --model "$tmp/alpha.toml" 0 0 0 0 0 > /dev/null 2> "$tmp/err" || fail "arm-fk refused a 45-degree twist: $(cat "$tmp/err")"
point=$("$FK" --model "$tmp/alpha.toml" 20 30 40 50 60)
out=$("$IK" --model "$tmp/alpha.toml" --restarts 50 --precision 6 $point | "$FK" --model "$tmp/alpha.toml") ||
  fail "arm-ik on a 45-degree twist: exit $?"
[ "$out" = "$point" ] || fail "arm-ik on a 45-degree twist: FK of the answer '$out', want '$point'"
"$IK" --model "$tmp/alpha.toml" --solver closed 0 0 730 > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "joint\[2\].dh.alpha_deg" "$tmp/err" || fail "arm-ik --solver closed on a 45-degree twist: exit $rc: $(cat "$tmp/err")"
# Values that parse but are invalid: limits out of order.
sed '0,/limits_deg = \[-149.0, 149.0\]/s//limits_deg = [149.0, -149.0]/' "$tmp/ai-arm.toml" > "$tmp/limits.toml"
bad "$tmp/limits.toml" "$(lineof "$tmp/limits.toml" 'limits_deg = \[149.0, -149.0\]')" "joint\[1\].limits_deg"
# Unreadable or missing file.
"$FK" --model "$tmp/none.toml" 0 0 0 0 0 > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "none.toml" "$tmp/err" || fail "missing model file: exit $rc: $(cat "$tmp/err")"
echo "model files: all checks passed"
