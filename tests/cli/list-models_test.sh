#!/usr/bin/env bash
# CLI test of --list-models: every tool that takes --model prints the same list, and each line's
# columns (name, joints + gripper, protocol, IK, description) say what the model itself says, as
# arm-fk --print-model writes it: the [[joint]] tables counted, [gripper] present or not, the
# protocol and description keys, and the IK kind worked out here from the DH table by the
# thesis's structure (docs/kinematics.md: five revolute joints, standard DH, alpha = -90, 90,
# -90, 90, 0, every a = 0, d1 = d2 = d4 = 0, d3 > 0, d5 > 0, no tool offset: "closed form").
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
FK="$BIN/arm-fk"
fail() { echo "FAIL: $*" >&2; exit 1; }
[ -x "$FK" ] || fail "$FK not built"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$FK" --list-models > "$tmp/list" || fail "arm-fk --list-models: exit $?"
[ "$(wc -l < "$tmp/list")" -ge 5 ] || fail "--list-models lists $(wc -l < "$tmp/list") models, want the five built-ins"
# arm-calib lists them without a subcommand as with one.
for t in arm-ik arm-traj arm-plot arm-packet-encode arm-packet-decode arm-send arm-bus-sim arm-calib "arm-calib fit" arm-grasp arm-encoder-sim; do
  set -- $t
  [ -x "$BIN/$1" ] || fail "$1 not built"
  "$BIN/$1" "${@:2}" --list-models > "$tmp/list.$1" || fail "$t --list-models: exit $?"
  cmp -s "$tmp/list" "$tmp/list.$1" || fail "$t --list-models differs from arm-fk's"
done

while IFS= read -r line; do
  name=${line%% *}
  "$FK" --print-model "$name" > "$tmp/$name.toml" || fail "--print-model $name: exit $?"
  python3 - "$tmp/$name.toml" "$line" <<'PY' || exit 1
import sys, tomllib
path, line = sys.argv[1], sys.argv[2]
m = tomllib.load(open(path, "rb"))
def fail(what):
    print(f"FAIL: {m['name']}: {what}: line '{line}'", file=sys.stderr)
    sys.exit(1)
# Columns of 18, 18, 11 and 12 characters, one space between, then the description.
cols = [line[0:18], line[19:37], line[38:49], line[50:62]]
if any(line[i] != " " for i in (18, 37, 49, 62)):
    fail("columns not at 18, 37, 49, 62")
name, dof, protocol, ik = (c.rstrip() for c in cols)
description = line[63:]
joints = m["joint"]
want_dof = f"{len(joints)} joints" + (" + gripper" if "gripper" in m else "")
if name != m["name"]: fail(f"name {name!r}, file {m['name']!r}")
if dof != want_dof: fail(f"joints {dof!r}, file {want_dof!r}")
if protocol != m["protocol"]: fail(f"protocol {protocol!r}, file {m['protocol']!r}")
if description != m["description"]: fail("description differs from the file's")
tool = m.get("tool", {})
thesis = (len(joints) == 5 and m.get("dh_convention", "standard") == "standard"
          and all(v == 0 for v in tool.get("xyz_mm", [0, 0, 0]) + tool.get("rpy_deg", [0, 0, 0])))
for i, j in enumerate(joints if thesis else []):
    dh = j["dh"]
    thesis = thesis and j.get("type", "revolute") == "revolute"
    thesis = thesis and abs(dh["alpha_deg"] - (-90, 90, -90, 90, 0)[i]) < 1e-9 and dh.get("a_mm", 0) == 0
    thesis = thesis and (dh["d_mm"] == 0 if i in (0, 1, 3) else dh["d_mm"] > 0)
want_ik = "closed form" if thesis else "numeric"
if ik != want_ik: fail(f"IK {ik!r}, the DH table says {want_ik!r}")
print(f"{name}: {dof}, {protocol}, {ik}")
PY
done < "$tmp/list"
# Each kind appears: a closed-form model, a numeric one, one with no gripper.
grep -q " closed form " "$tmp/list" && grep -q " numeric " "$tmp/list" || fail "not both IK kinds listed"
grep -Eq "^[^ ]+ +[0-9] joints +none " "$tmp/list" || fail "no kinematics-only model without a gripper listed"
echo "list-models: all checks passed"
