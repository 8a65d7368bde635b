#!/usr/bin/env python3
"""Check the servo registry: every data/servos/*.toml file against the format of
data/servos/README.md, the files against each other, and a few facts worked out by hand from the
ROBOTIS e-manual (not read from the files) against the files that hold them.

    check_registry.py DIR

Prints one line per problem, FILE: REGISTER: PROBLEM (or FILE: PROBLEM), and exits 1 if there is
any, 2 on bad usage, 0 with a summary line otherwise.
"""
import os
import re
import sys
import tomllib

# Every unit a register may carry, and the conversion key that holds its per-model factor
# (None: a fixed factor): data/servos/units.toml, the table the C++ registry reads too.
def load_units(directory):
    with open(os.path.join(directory, "units.toml"), "rb") as f:
        return {name: entry.get("conversion") for name, entry in tomllib.load(f).items()}


POSITION_KEYS = ("position_deg_per_tick", "position_span_deg", "position_span_ticks", "position_center")
ENCODINGS = ("unsigned", "signed", "sign_bit10", "offset_2048")
ACCESS = ("R", "RW")
AREAS = ("eeprom", "ram")
LOCKS = ("torque_enable", "lock")
SIZES = (1, 2, 4, 6)
TOP_KEYS = {"name": str, "model_number": int, "protocol": int, "source": str, "source_commit": str,
            "eeprom_lock": str, "conversion": dict, "registers": list, "baud_rates": dict}
OPTIONAL_TOP_KEYS = {"baud_clock": int, "operating_modes": list, "no_load_speed": dict, "bulk_read": bool,
                     "multi_turn": dict, "joint_control_mode": int}
# The MX series answers Protocol 1.0's BULK_READ and has the multi-turn mode (data/servos/MX-28.toml
# cites the pages); the AX and RX do neither.
MX_1_0_NAME = re.compile(r"MX-[0-9]+")
REG_KEYS = {"name": str, "address": int, "size": int, "access": str, "area": str, "min": int, "max": int,
            "unit": str}
OPTIONAL_REG_KEYS = {"default": int, "encoding": str, "description": str, "limit": str, "limit_min": str,
                     "limit_max": str, "flags": dict}
# Registers of bit flags: each must name its bits (flags = { BIT = "name" }), as its page lists them.
FLAG_REGISTERS = ("shutdown", "hardware_error_status", "alarm_led")
MODE_KEYS = {"value": int, "name": str, "goal": str}
OPTIONAL_MODE_KEYS = {"position_limits": bool}
MODE_NAMES = ("current", "velocity", "position", "extended_position", "current_based_position", "pwm")
# e-manual, the baud-rate includes: a margin of error under 3 % does not affect UART communication.
BAUD_MARGIN = 0.03
# The registers a tool needs on every servo.
REQUIRED_REGISTERS = ("id", "baud_rate", "torque_enable", "goal_position", "present_position", "model_number",
                      "firmware_version", "return_delay_time", "status_return_level", "led")
SNAKE = re.compile(r"^[a-z][a-z0-9]*(_[a-z0-9]+)*$")

# Facts read from the e-manual pages by hand (the control table rows), checked against the file
# of that model when it is in DIR: model number, and (register, address, size) triples.
SPOT = {
    "XM430-W350": (1020, [("goal_position", 116, 4), ("present_position", 132, 4), ("torque_enable", 64, 1),
                          ("present_current", 126, 2), ("goal_current", 102, 2), ("id", 7, 1)]),
    "XH430-W350": (1000, [("current_limit", 38, 2), ("goal_position", 116, 4)]),
    "XL430-W250": (1060, [("present_load", 126, 2), ("profile_velocity", 112, 4)]),
    "XC430-W150": (1070, [("velocity_limit", 44, 4)]),
    "XM540-W270": (1120, [("external_port_data_1", 152, 2), ("goal_position", 116, 4)]),
    "XL330-M288": (1200, [("pwm_slope", 62, 1), ("indirect_data_1", 208, 1)]),
    "XL-320": (350, [("goal_position", 30, 2), ("present_position", 37, 2), ("torque_limit", 35, 2),
                     ("led", 25, 1)]),
    "RX-64": (64, [("goal_position", 30, 2), ("present_position", 36, 2), ("moving_speed", 32, 2),
                   ("lock", 47, 1)]),
    "RX-28": (28, [("goal_position", 30, 2)]),
    "RX-24F": (24, [("goal_position", 30, 2)]),
    "AX-12A": (12, [("goal_position", 30, 2), ("punch", 48, 2)]),
    "AX-18A": (18, [("max_torque", 14, 2)]),
    "MX-28": (29, [("goal_position", 30, 2), ("goal_acceleration", 73, 1), ("p_gain", 28, 1)]),
    "MX-64": (310, [("goal_torque", 71, 2), ("current", 68, 2)]),
    "MX-106": (320, [("drive_mode", 10, 1)]),
    "MX-28(2.0)": (30, [("goal_position", 116, 4), ("present_load", 126, 2)]),
    "MX-64(2.0)": (311, [("goal_current", 102, 2)]),
    "MX-106(2.0)": (321, [("current_limit", 38, 2)]),
}
# baud_rate value -> bit/s as the e-manual's baud-rate tables list them (None: the model has no such
# value), worked out by hand from the pages and their includes.
SPOT_BAUDS = {
    ("XM430-W350", 3): 1000000, ("XM430-W350", 7): 4500000, ("XL330-M288", 6): 4000000,
    ("XL330-M288", 7): None, ("XL-320", 0): 9600, ("XL-320", 3): 1000000, ("MX-28", 252): 3000000,
    ("MX-64(2.0)", 1): 57600,
}
# The Protocol 1.0 include (control_table_baudrate.md) names the standard rate each of these values
# serves; the file's rate for it (list or baud_clock) must be within the margin of it.
STANDARD_1_0 = {1: 1000000, 3: 500000, 4: 400000, 7: 250000, 9: 200000, 16: 115200, 34: 57600, 103: 19200,
                207: 9600}
# The operating_mode values each page's include lists.
SPOT_MODES = {"XM430-W350": [0, 1, 3, 4, 5, 16], "XL430-W250": [1, 3, 4, 16], "XC430-W150": [1, 3, 4, 16],
              "MX-28(2.0)": [1, 3, 4, 16], "MX-106(2.0)": [0, 1, 3, 4, 5, 16]}
SPOT_DEFAULTS = {  # (model, register): initial value from the page
    ("XM430-W350", "current_limit"): 1193,
    ("XM430-W350", "position_p_gain"): 800,
    ("RX-64", "baud_rate"): 34,
    ("XL-320", "baud_rate"): 3,
    ("AX-18A", "max_torque"): 983,
}


def representable(size, encoding):
    """The raw range a register of this size and encoding can hold."""
    bits = 8 * size
    if encoding == "signed":
        return -(1 << (bits - 1)), (1 << (bits - 1)) - 1
    if encoding == "sign_bit10":
        return 0, 2047
    return 0, (1 << bits) - 1


class Checker:
    def __init__(self, units):
        self.units = units
        self.errors = []

    def err(self, fname, what, reg=None):
        self.errors.append(f"{fname}: {reg}: {what}" if reg else f"{fname}: {what}")

    def check_file(self, path):
        fname = os.path.basename(path)
        try:
            with open(path, "rb") as f:
                doc = tomllib.load(f)
        except (OSError, tomllib.TOMLDecodeError) as e:
            self.err(fname, f"cannot be read as TOML: {e}")
            return None
        ok = True
        for key, typ in TOP_KEYS.items():
            if key not in doc:
                self.err(fname, f"missing required key '{key}'")
                ok = False
            elif not isinstance(doc[key], typ) or (typ is int and isinstance(doc[key], bool)):
                self.err(fname, f"key '{key}' must be a {typ.__name__}")
                ok = False
        for key, typ in OPTIONAL_TOP_KEYS.items():
            if key in doc and (not isinstance(doc[key], typ) or (typ is not bool and isinstance(doc[key], bool))):
                self.err(fname, f"key '{key}' must be a {typ.__name__}")
                ok = False
        for key in doc:
            if key not in TOP_KEYS and key not in OPTIONAL_TOP_KEYS:
                self.err(fname, f"unknown key '{key}'")
        if not ok:
            return None
        name = doc["name"]
        stem = fname[:-len(".toml")]
        if stem != name.replace("(2.0)", "-2.0"):
            self.err(fname, f"file name does not follow its name '{name}' (expected "
                            f"{name.replace('(2.0)', '-2.0')}.toml)")
        if doc["protocol"] not in (1, 2):
            self.err(fname, f"protocol {doc['protocol']} is not 1 or 2")
        if not doc["source"].startswith("ROBOTIS-GIT/emanual:docs/") or not doc["source"].endswith(".md"):
            self.err(fname, f"source '{doc['source']}' is not 'ROBOTIS-GIT/emanual:' and the path of a page (.md) under docs")
        if not re.fullmatch(r"[0-9a-f]{40}", doc["source_commit"]):
            self.err(fname, "source_commit is not a 40-hex-digit commit")
        if doc["eeprom_lock"] not in LOCKS:
            self.err(fname, f"eeprom_lock '{doc['eeprom_lock']}' is not one of {', '.join(LOCKS)}")
        conv = doc["conversion"]
        for key, value in conv.items():
            if key not in set(self.units.values()) | set(POSITION_KEYS):
                self.err(fname, f"unknown conversion key '{key}'")
            elif not isinstance(value, (int, float)) or isinstance(value, bool) or value <= 0:
                self.err(fname, f"conversion.{key} must be a positive number")

        regs = {}
        spans = []
        for i, reg in enumerate(doc["registers"]):
            if not isinstance(reg, dict):
                self.err(fname, f"registers[{i}] is not a table")
                continue
            rname = reg.get("name") if isinstance(reg.get("name"), str) else f"registers[{i}]"
            good = True
            for key, typ in REG_KEYS.items():
                if key not in reg:
                    self.err(fname, f"missing required key '{key}'", rname)
                    good = False
                elif not isinstance(reg[key], typ) or (typ is int and isinstance(reg[key], bool)):
                    self.err(fname, f"key '{key}' must be a {typ.__name__}", rname)
                    good = False
            for key, typ in OPTIONAL_REG_KEYS.items():
                if key in reg and (not isinstance(reg[key], typ) or (typ is int and isinstance(reg[key], bool))):
                    self.err(fname, f"key '{key}' must be a {typ.__name__}", rname)
                    good = False
            for key in reg:
                if key not in REG_KEYS and key not in OPTIONAL_REG_KEYS:
                    self.err(fname, f"unknown key '{key}'", rname)
            if not good:
                continue
            if not SNAKE.match(rname):
                self.err(fname, "name is not snake_case", rname)
            if rname in regs:
                self.err(fname, "name is not unique in the file", rname)
            regs[rname] = reg
            if reg["access"] not in ACCESS:
                self.err(fname, f"unknown access '{reg['access']}' (R or RW)", rname)
            if reg["area"] not in AREAS:
                self.err(fname, f"unknown area '{reg['area']}' (eeprom or ram)", rname)
            if reg["size"] not in SIZES:
                self.err(fname, f"size {reg['size']} is not one of 1, 2, 4, 6", rname)
            if reg["address"] < 0:
                self.err(fname, f"negative address {reg['address']}", rname)
            unit = reg["unit"]
            if unit not in self.units:
                self.err(fname, f"unknown unit '{unit}'", rname)
            elif self.units[unit] and self.units[unit] not in conv:
                self.err(fname, f"unit '{unit}' needs conversion.{self.units[unit]}, which the file lacks", rname)
            elif unit == "position":
                for key in POSITION_KEYS:
                    if key not in conv:
                        self.err(fname, f"unit 'position' needs conversion.{key}, which the file lacks", rname)
            enc = reg.get("encoding", "unsigned")
            if enc not in ENCODINGS:
                self.err(fname, f"unknown encoding '{enc}'", rname)
                enc = "unsigned"
            lo, hi = reg["min"], reg["max"]
            if lo > hi:
                self.err(fname, f"min {lo} > max {hi}", rname)
            if reg["size"] in SIZES:
                rlo, rhi = representable(reg["size"], enc)
                if lo < rlo or hi > rhi:
                    self.err(fname, f"range {lo} ~ {hi} does not fit {reg['size']} byte(s) {enc} ({rlo} ~ {rhi})", rname)
            if "default" in reg and not lo <= reg["default"] <= hi:
                self.err(fname, f"default {reg['default']} is outside [{lo}, {hi}]", rname)
            spans.append((reg["address"], reg["address"] + reg["size"] - 1, rname))

        spans.sort()
        for (a0, a1, n0), (b0, b1, n1) in zip(spans, spans[1:]):
            if b0 <= a1:
                self.err(fname, f"overlaps {n0} (addresses {b0}..{b1} and {a0}..{a1})", n1)
        # The EEPROM area comes before the RAM area.
        eeprom_end = max((r["address"] for r in regs.values() if r.get("area") == "eeprom"), default=-1)
        for rname, reg in regs.items():
            if reg.get("area") == "ram" and reg["address"] < eeprom_end:
                self.err(fname, f"ram register at {reg['address']} below eeprom register at {eeprom_end}", rname)
        for rname in REQUIRED_REGISTERS:
            if rname not in regs:
                self.err(fname, "missing: every model must carry it", rname)
        if doc["eeprom_lock"] == "lock" and "lock" not in regs:
            self.err(fname, "eeprom_lock is 'lock' but the file has no register 'lock'", "lock")
        self.check_limits(fname, regs)
        self.check_flags(fname, regs)
        self.check_bauds(fname, doc, regs)
        self.check_modes(fname, doc, regs)
        self.check_no_load_speed(fname, doc)
        self.check_mx_1_0(fname, doc, regs)
        self.check_control_mode(fname, doc, regs)
        mn = regs.get("model_number")
        if mn is not None and mn.get("default") != doc["model_number"]:
            self.err(fname, f"default {mn.get('default')} differs from model_number {doc['model_number']}",
                     "model_number")
        self.spot_check(fname, doc, regs)
        return doc, regs

    def check_limits(self, fname, regs):
        """A limit key names another register of the same model; limit_min and limit_max go together."""
        for rname, reg in regs.items():
            for key in ("limit", "limit_min", "limit_max"):
                target = reg.get(key)
                if isinstance(target, str) and (target == rname or target not in regs):
                    self.err(fname, f"{key} '{target}' is not another register of the model", rname)
            if ("limit_min" in reg) != ("limit_max" in reg):
                self.err(fname, "limit_min and limit_max go together", rname)
            if "limit" in reg and "limit_min" in reg:
                self.err(fname, "limit and limit_min/limit_max exclude each other", rname)

    def baud_of(self, doc, regs, value):
        """The line rate of a baud_rate value, as the C++ registry's ServoModel::baud_of reads it."""
        table = {int(k): v for k, v in doc["baud_rates"].items() if re.fullmatch(r"-?[0-9]+", k)}
        if value in table:
            return table[value]
        reg, clock = regs.get("baud_rate"), doc.get("baud_clock")
        if clock and reg and reg["min"] <= value <= reg["max"]:
            return clock // (value + 1)
        return None

    def check_bauds(self, fname, doc, regs):
        reg = regs.get("baud_rate")
        if reg is None:
            return
        for key, rate in doc["baud_rates"].items():
            if not re.fullmatch(r"-?[0-9]+", key):
                self.err(fname, f"baud_rates: key '{key}' is not a baud_rate value (an integer)")
                continue
            if not reg["min"] <= int(key) <= reg["max"]:
                self.err(fname, f"baud_rates: value {key} is outside baud_rate's range [{reg['min']}, {reg['max']}]")
            if not isinstance(rate, int) or isinstance(rate, bool) or rate <= 0:
                self.err(fname, f"baud_rates: the rate of {key} must be a positive integer (bit/s)")
        clock = doc.get("baud_clock")
        if doc["protocol"] == 1 and not clock:
            self.err(fname, "a Protocol 1.0 model needs baud_clock (bit/s = baud_clock / (value + 1))")
        if doc["protocol"] == 2 and clock is not None:
            self.err(fname, "baud_clock is for Protocol 1.0 models (the 2.0 pages list every value)")
        if clock is not None and clock <= 0:
            self.err(fname, "baud_clock must be a positive integer (bit/s)")
        if "default" in reg and self.baud_of(doc, regs, reg["default"]) is None:
            self.err(fname, f"default {reg['default']} is not in baud_rates (nor given by baud_clock)", "baud_rate")
        if doc["protocol"] == 1:
            for value, standard in STANDARD_1_0.items():
                rate = self.baud_of(doc, regs, value)
                if rate is None or abs(standard - rate) > BAUD_MARGIN * rate:
                    self.err(fname, f"baud_rate {value}: {rate} bit/s, the e-manual's {standard} is not within 3 % of it")

    def check_flags(self, fname, regs):
        """Bit names: bits the register holds, snake_case, each once; the flag registers carry them,
        and every bit set in a default is named."""
        for rname, reg in regs.items():
            flags = reg.get("flags")
            if flags is None:
                if rname in FLAG_REGISTERS:
                    self.err(fname, "missing: a register of bit flags names its bits (flags = { BIT = \"name\" })", rname)
                continue
            names = list(flags.values())
            for key, name in flags.items():
                if not key.isdigit() or int(key) >= 8 * reg.get("size", 1):
                    self.err(fname, f"flags: '{key}' is not a bit of a {reg.get('size')}-byte register", rname)
                if not isinstance(name, str) or not SNAKE.match(name):
                    self.err(fname, f"flags.{key}: the name must be snake_case text", rname)
                elif names.count(name) > 1:
                    self.err(fname, f"flags: '{name}' names more than one bit", rname)
            default = reg.get("default")
            if isinstance(default, int):
                unnamed = [b for b in range(8 * reg.get("size", 1)) if default >> b & 1 and str(b) not in flags]
                if unnamed:
                    self.err(fname, f"default {default} sets bit {unnamed[0]}, which flags does not name", rname)

    def check_no_load_speed(self, fname, doc):
        speed = doc.get("no_load_speed")
        if speed is None:
            if doc["protocol"] == 1:
                self.err(fname, "missing: a Protocol 1.0 model needs no_load_speed = { rpm = R, volts = V } "
                                "(moving_speed 0 turns at it)", "no_load_speed")
            return
        if set(speed) != {"rpm", "volts"}:
            self.err(fname, f"no_load_speed has keys {sorted(speed)}; it takes exactly rpm and volts")
        for key in ("rpm", "volts"):
            v = speed.get(key)
            if not isinstance(v, (int, float)) or isinstance(v, bool) or v <= 0:
                self.err(fname, f"no_load_speed.{key} must be a positive number")

    def check_mx_1_0(self, fname, doc, regs):
        """bulk_read and multi_turn: Protocol 1.0 facts of the MX series, on every MX 1.0 file and no
        other; multi_turn's angle_limits a value both angle limits hold, its goal range within
        goal_position's, and the registers the mode uses present."""
        mx = doc["protocol"] == 1 and MX_1_0_NAME.fullmatch(doc["name"]) is not None
        if doc.get("bulk_read", False) != mx:
            self.err(fname, "bulk_read = true belongs on every Protocol 1.0 MX file and no other", "bulk_read")
        turn = doc.get("multi_turn")
        if (turn is not None) != mx:
            self.err(fname, "multi_turn belongs on every Protocol 1.0 MX file and no other", "multi_turn")
        if turn is None:
            return
        if set(turn) != {"angle_limits", "goal_min", "goal_max"}:
            self.err(fname, f"multi_turn has keys {sorted(turn)}; it takes angle_limits, goal_min, goal_max", "multi_turn")
            return
        for rname in ("cw_angle_limit", "ccw_angle_limit", "goal_position", "present_position",
                      "multi_turn_offset", "resolution_divider"):
            if rname not in regs:
                self.err(fname, f"multi_turn but no register {rname}", "multi_turn")
                return
        for rname in ("cw_angle_limit", "ccw_angle_limit"):
            if not regs[rname]["min"] <= turn["angle_limits"] <= regs[rname]["max"]:
                self.err(fname, f"angle_limits {turn['angle_limits']} is outside {rname}'s range", "multi_turn")
        goal = regs["goal_position"]
        if not goal["min"] <= turn["goal_min"] <= turn["goal_max"] <= goal["max"]:
            self.err(fname, f"goal range {turn['goal_min']}..{turn['goal_max']} is not within goal_position's", "multi_turn")

    def check_control_mode(self, fname, doc, regs):
        """joint_control_mode: on every file with a control_mode register (the XL-320's wheel or
        joint mode) and no other, a value within that register's range."""
        value, reg = doc.get("joint_control_mode"), regs.get("control_mode")
        if (value is None) != (reg is None):
            self.err(fname, "joint_control_mode belongs on every file with a control_mode register and no other",
                     "joint_control_mode")
            return
        if value is not None and not reg["min"] <= value <= reg["max"]:
            self.err(fname, f"joint_control_mode {value} is outside control_mode's range", "joint_control_mode")

    def check_modes(self, fname, doc, regs):
        reg = regs.get("operating_mode")
        modes = doc.get("operating_modes")
        if reg is None:
            if modes is not None:
                self.err(fname, "operating_modes but no register operating_mode")
            return
        if modes is None:
            self.err(fname, "missing: the model has operating_mode, so operating_modes lists its values", "operating_modes")
            return
        seen = set()
        for i, mode in enumerate(modes):
            label = f"operating_modes[{i}]"
            if not isinstance(mode, dict):
                self.err(fname, f"{label} is not a table")
                continue
            bad = [k for k, typ in MODE_KEYS.items()
                   if not isinstance(mode.get(k), typ) or (typ is int and isinstance(mode.get(k), bool))]
            bad += [k for k, typ in OPTIONAL_MODE_KEYS.items() if k in mode and not isinstance(mode[k], typ)]
            bad += [k for k in mode if k not in MODE_KEYS and k not in OPTIONAL_MODE_KEYS]
            if bad:
                self.err(fname, f"{label}: missing, mistyped or unknown key(s) {', '.join(bad)}")
                continue
            value = mode["value"]
            if not reg["min"] <= value <= reg["max"]:
                self.err(fname, f"{label}: value {value} is outside operating_mode's range [{reg['min']}, {reg['max']}]")
            if value in seen:
                self.err(fname, f"{label}: value {value} is listed twice")
            seen.add(value)
            if mode["name"] not in MODE_NAMES:
                self.err(fname, f"{label}: unknown mode name '{mode['name']}'")
            goal = regs.get(mode["goal"])
            if goal is None:
                self.err(fname, f"{label}: goal '{mode['goal']}' is not a register of the model")
            elif mode.get("position_limits") and "limit_min" not in goal:
                self.err(fname, f"{label}: position_limits, but {mode['goal']} has no limit_min/limit_max")
        if "default" in reg and reg["default"] not in seen:
            self.err(fname, f"default {reg['default']} is not a listed operating mode", "operating_mode")

    def spot_check(self, fname, doc, regs):
        name = doc["name"]
        if name in SPOT:
            number, facts = SPOT[name]
            if doc["model_number"] != number:
                self.err(fname, f"model_number {doc['model_number']}, the e-manual says {number}")
            for rname, addr, size in facts:
                reg = regs.get(rname)
                if reg is None:
                    self.err(fname, f"missing; the e-manual has it at {addr} size {size}", rname)
                elif (reg["address"], reg["size"]) != (addr, size):
                    self.err(fname, f"at {reg['address']} size {reg['size']}, the e-manual says {addr} size {size}",
                             rname)
        for (model, value), rate in SPOT_BAUDS.items():
            if model == name and self.baud_of(doc, regs, value) != rate:
                self.err(fname, f"baud_rate {value}: {self.baud_of(doc, regs, value)} bit/s, the e-manual says {rate}")
        if name in SPOT_MODES and isinstance(doc.get("operating_modes"), list):
            values = sorted(m.get("value") for m in doc["operating_modes"] if isinstance(m, dict))
            if values != SPOT_MODES[name]:
                self.err(fname, f"operating modes {values}, the e-manual lists {SPOT_MODES[name]}")
        for (model, rname), value in SPOT_DEFAULTS.items():
            if model == name and rname in regs and regs[rname].get("default") != value:
                self.err(fname, f"default {regs[rname].get('default')}, the e-manual says {value}", rname)


def main(argv):
    if len(argv) != 2 or not os.path.isdir(argv[1]):
        print("usage: check_registry.py DIR (the directory of servo files, data/servos)", file=sys.stderr)
        return 2
    directory = argv[1]
    files = sorted(f for f in os.listdir(directory) if f.endswith(".toml") and f != "units.toml")
    c = Checker(load_units(directory))
    if not files:
        c.err(directory, "no .toml files")
    numbers = {}
    units = {}  # register name -> (unit, file that first used it)
    nregs = 0
    for fname in files:
        result = c.check_file(os.path.join(directory, fname))
        if result is None:
            continue
        doc, regs = result
        nregs += len(regs)
        mn = doc["model_number"]
        if mn in numbers:
            c.err(fname, f"model_number {mn} is also the model number of {numbers[mn]}")
        else:
            numbers[mn] = fname
        for rname, reg in regs.items():
            unit = reg.get("unit")
            if rname in units and units[rname][0] != unit:
                c.err(fname, f"unit '{unit}' differs from '{units[rname][0]}' in {units[rname][1]}", rname)
            else:
                units.setdefault(rname, (unit, fname))
    for e in c.errors:
        print(e)
    if c.errors:
        print(f"check_registry: FAILED, {len(c.errors)} problem(s) in {directory}", file=sys.stderr)
        return 1
    print(f"check_registry: ok ({len(files)} models, {nregs} registers)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
