#!/usr/bin/env bash
# CLI test of arm-fk --print-model NAME --format urdf --ros2-control DEVICE: the URDF with the
# <ros2_control> block parses as XML (python's parser) and check_urdf accepts it; the block's
# hardware is the plugin on DEVICE at the model's baud rate and its joints are the URDF's joints
# with the ids of the model file (arm-fk --print-model's TOML, read by tomllib), commanded in
# position and reporting position and velocity; FK through the URDF is unchanged by the block;
# models it cannot name servos for (ur5, a URDF, ai-arm's tandem shoulder, dc-arm) and a wrong
# use of the option are refused with exit 2.
set -u
BIN=${ARM_BIN:?ARM_BIN not set}
FK="$BIN/arm-fk"
fail() { echo "FAIL: $*" >&2; exit 1; }
[ -x "$FK" ] || fail "$FK not built"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

M=openmanipulator-x
"$FK" --print-model $M --format urdf --ros2-control /dev/ttyUSB1 > "$tmp/block.urdf" || fail "--ros2-control: exit $?"
"$FK" --print-model $M --format urdf > "$tmp/plain.urdf" || fail "--format urdf: exit $?"
"$FK" --print-model $M > "$tmp/model.toml" || fail "--print-model $M: exit $?"
check_urdf "$tmp/block.urdf" > /dev/null || fail "check_urdf refuses the URDF with the block"
python3 - "$tmp/block.urdf" "$tmp/model.toml" <<'PY' || fail "the ros2_control block does not match the model"
import sys, tomllib, xml.etree.ElementTree as ET
robot = ET.parse(sys.argv[1]).getroot()          # well formed, or this raises
model = tomllib.load(open(sys.argv[2], "rb"))
blocks = robot.findall("ros2_control")
assert len(blocks) == 1, blocks
b = blocks[0]
assert b.get("name") == model["name"] and b.get("type") == "system", b.attrib
hw = b.find("hardware")
assert hw.findtext("plugin") == "dynamixel_hardware/DynamixelHardware", hw.findtext("plugin")
params = {p.get("name"): p.text for p in hw.findall("param")}
assert params == {"port_name": "/dev/ttyUSB1", "baud_rate": str(model["serial"]["baud"])}, params
# The URDF's moving joints, in order, are the block's joints, each with its servo's id.
urdf_joints = [j.get("name") for j in robot.findall("joint") if j.get("type") != "fixed"]
want = [(j["name"], j["actuator"]["devices"][0]["id"]) for j in model["joint"]]
got = [(j.get("name"), int(j.find("param[@name='id']").text)) for j in b.findall("joint")]
assert [n for n, _ in got] == urdf_joints, (got, urdf_joints)
assert got == want, (got, want)
for j in b.findall("joint"):
    assert [c.get("name") for c in j.findall("command_interface")] == ["position"], j.get("name")
    assert [s.get("name") for s in j.findall("state_interface")] == ["position", "velocity"], j.get("name")
# Apart from the block, the URDF is the plain one.
def bare(e):  # the element without the whitespace between elements
    for x in e.iter():
        x.text = (x.text or "").strip() or None
        x.tail = None
    return ET.tostring(e)
plain = ET.parse(sys.argv[1].replace("block", "plain")).getroot()
robot.remove(b)
assert bare(robot) == bare(plain)
PY
# The robot is the same to urdfdom: FK through either URDF is the model's.
printf '0 0 0 0\n10 -20 30 -40\n-90 45 -30 60\n' > "$tmp/q"
"$FK" --model $M --pose --precision 9 < "$tmp/q" > "$tmp/model.fk"
for u in block plain; do
  "$FK" --model "$tmp/$u.urdf" --tip tool --pose --precision 9 < "$tmp/q" > "$tmp/$u.fk" || fail "FK through $u.urdf: exit $?"
done
cmp -s "$tmp/block.fk" "$tmp/plain.fk" || fail "the block changes FK through the URDF"
python3 - "$tmp/model.fk" "$tmp/block.fk" <<'PY' || fail "FK through the URDF is not the model's"
import sys
a, b = ([[float(x) for x in l.split()] for l in open(p)] for p in sys.argv[1:3])
assert len(a) == len(b) == 3
assert max(abs(x - y) for u, v in zip(a, b) for x, y in zip(u, v)) < 1e-6
PY

# Refused: no Dynamixel servos, servos the plugin cannot drive, and the option misused.
refused() {  # refused WHAT ARGS...: exit 2 and the message WHAT on standard error, nothing on standard output
  local what=$1; shift
  "$FK" "$@" > "$tmp/out" 2> "$tmp/err"; local rc=$?
  [ $rc -eq 2 ] && [ ! -s "$tmp/out" ] && grep -q -- "$what" "$tmp/err" || fail "arm-fk $*: exit $rc: $(cat "$tmp/err")"
}
refused "arm-fk: --ros2-control: model ur5 has no Dynamixel servos (protocol none)" --print-model ur5 --format urdf --ros2-control /dev/ttyUSB0
refused "model dc-arm has no Dynamixel servos (protocol dc)" --print-model dc-arm --format urdf --ros2-control /dev/ttyUSB0
refused "joint 2 (shoulder) of model ai-arm is driven by 2 servos in tandem" --print-model ai-arm --format urdf --ros2-control /dev/ttyUSB0
refused "model plain has no Dynamixel servos (protocol none)" --print-model "$tmp/plain.urdf" --tip tool --format urdf --ros2-control /dev/ttyUSB0
refused "--ros2-control: the block goes into a URDF: give --format urdf" --print-model $M --ros2-control /dev/ttyUSB0
refused "--ros2-control: the serial device is empty" --print-model $M --format urdf --ros2-control ""
refused "--ros2-control requires --print-model" --ros2-control /dev/ttyUSB0 0 0 0 0
echo "ros2-control: all checks passed"
