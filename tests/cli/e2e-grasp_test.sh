#!/usr/bin/env bash
# End to end: arm-grasp | arm-packet-encode | arm-send --port sim --sequential on both DC arms.
# The thesis's bottle on the right arm, and the tray with both arms (records tagged arm=right /
# arm=left, routed to each arm's controller IDs by arm-packet-encode). The simulated arms'
# present positions, read back at the end, must be the plans' last configurations, and FK
# (arm-fk) of them the lift points. Fails (never skips) when a tool of the pipeline is missing.
set -u
B=${ARM_BIN:?ARM_BIN not set}
fail() { echo "FAIL: $*" >&2; exit 1; }
source "$(dirname "${BASH_SOURCE[0]}")/check_lib.sh"
for t in arm-grasp arm-packet-encode arm-send arm-fk; do
  [ -x "$B/$t" ] || fail "$B/$t is missing: the pipeline arm-grasp | arm-packet-encode | arm-send needs it"
done
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
# The last configuration of a plan, for one arm tag ("" for untagged records).
last_q() {
  awk -v tag="$2" 'BEGIN { for (j = 1; j <= 5; j++) q[j] = 0 }
    { t = ""; if ($NF ~ /^arm=/) { t = substr($NF, 5) } if (t != tag) next }
    $1 == "move" { for (j = 1; j <= 5; j++) q[j] = $(j + 1) }
    $1 == "joint" { q[$2] = $3 }
    END { print q[1], q[2], q[3], q[4], q[5] }' "$1"
}

# ---- The thesis's bottle on the right DC arm.
timeout 30 "$B/arm-grasp" --model dc-arm bottle 76.35 1.62 438.5 > "$T/bottle" || fail "arm-grasp bottle: exit $?"
timeout 30 "$B/arm-packet-encode" --model dc-arm < "$T/bottle" > "$T/bottle.bin" || fail "arm-packet-encode bottle: exit $?"
timeout 120 "$B/arm-send" --port sim --model dc-arm --sequential --read-back < "$T/bottle.bin" > "$T/bottle.out" 2> "$T/err" \
  || fail "arm-send --port sim --sequential (bottle): exit $? ($(tail -3 "$T/err"))"
got=$(sed -n 's/^joints //p' "$T/bottle.out")
[ -n "$got" ] || fail "bottle: arm-send printed no 'joints' read-back"
want=$(last_q "$T/bottle" "")
near "$got" "$want" 1.0 || fail "bottle: the simulated arm is at ($got), the plan ends at ($want)"
pos=$(echo "$got" | "$B/arm-fk" --model dc-arm)
near "$pos" "35.6 421.8 -108.3" 3 || fail "bottle: the simulated arm's tool is at ($pos), want the lift point 50 mm above Table 5.2's destination"

# ---- The tray with both arms.
timeout 30 "$B/arm-grasp" --model dc-arm tray 281.1 -62.2 533 -145.8 -62.2 533 > "$T/tray" || fail "arm-grasp tray: exit $?"
grep -q 'arm=left$' "$T/tray" && grep -q 'arm=right$' "$T/tray" || fail "tray: records are not tagged for both arms"
# Each arm's records on its own simulated arm.
for side in right left; do
  model=dc-arm; [ $side = left ] && model=dc-arm-left
  grep "arm=$side\$" "$T/tray" | timeout 30 "$B/arm-packet-encode" --model dc-arm > "$T/tray.$side.bin" \
    || fail "arm-packet-encode tray ($side): exit $?"
  timeout 180 "$B/arm-send" --port sim --model $model --sequential --read-back < "$T/tray.$side.bin" > "$T/tray.$side" 2> "$T/err" \
    || fail "arm-send --port sim --model $model --sequential (tray, $side arm): exit $? ($(tail -3 "$T/err"))"
  got=$(sed -n 's/^joints //p' "$T/tray.$side")
  want=$(last_q "$T/tray" $side)
  near "$got" "$want" 1.0 || fail "tray: the simulated $side arm is at ($got), its plan ends at ($want)"
done
pos=$(sed -n 's/^joints //p' "$T/tray.left" | "$B/arm-fk" --model dc-arm-left)
near "$pos" "186.55 516.3 -44.48" 3 || fail "tray: the left arm's tool is at ($pos), want 50 mm above its tray point"
# The whole tray plan through one bus, as on the robot (one link, controllers 1-12): the
# simulated dc-arm bus must answer both arms' IDs.
timeout 30 "$B/arm-packet-encode" --model dc-arm < "$T/tray" > "$T/tray.bin" || fail "arm-packet-encode tray: exit $?"
timeout 180 "$B/arm-send" --port sim --model dc-arm --sequential < "$T/tray.bin" > "$T/tray.both" 2> "$T/err" \
  || fail "the tray plan of both arms through one simulated bus (arm-send --port sim --model dc-arm --sequential): exit $? \
($(tail -1 "$T/err")); the DC simulator must hold both arms (ids 1-6 and 7-12) on one bus"
echo "e2e-grasp: ok"
