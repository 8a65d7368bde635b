#!/usr/bin/env python3
"""gpsim tests of the real PIC18F4520 images (docs/firmware.md).

Usage: gpsim_test.py --gpsim PATH --firmware DIR --work DIR --vectors FILE SCENARIO

Each scenario writes a gpsim script, runs it headless under a timeout and checks its output.
gpsim exits 0 even on script errors, so the harness fails on every failure mode the toolchain
notes list: a timeout, '***ERROR', 'No such file', 'invalid file register', a missing end marker,
and a missing expected line. Expected values are computed here from docs/dc-protocol.md and
Table 2.3, independently of the firmware source.

gpsim 0.31's PIC18 Timer0 counts Fosc/4 in 16-bit mode whatever T0CS says (measured,
docs/firmware.md), so the firmware runs Timer0 in 8-bit mode with a carry interrupt: both
counters (CW on RC0/T13CKI, CCW on RA4/T0CKI) are driven from their pins here.

Every scenario names the firmware fault it catches; tests/firmware/mutants.py builds each such
fault into an image and expects its scenario to fail.
"""
import argparse
import functools
import zlib
import os
import re
import subprocess
import sys

FOSC = 20_000_000
CYCLES_PER_S = FOSC // 4          # instruction cycles per second (5 MIPS)
BAUD = 115200
BYTE_CYCLES = CYCLES_PER_S * 10 // BAUD  # 434 cycles per 8N1 byte
BIT_CYCLES = CYCLES_PER_S / BAUD          # 43.40 cycles per bit
# Bits on the wire stimulus: 43 cycles (116,279 baud, the PIC's own rate, +0.9 %), bytes 434.03
# cycles apart (115200 baud). gpsim 0.31's EUSART misreads back-to-back bytes of 43.40-cycle
# bits (FF FF 03 arrives as FF FF 06, measured); with 43-cycle bits and 4 idle cycles a byte it reads them.
WIRE_BIT = 43
BOOT = 20_000                     # cycles before the first byte: start-up done
FAILS = ("***ERROR", "No such file", "invalid file register", "Segmentation", "unknown command")
END = "__ARMKIT_END__"

# Table 2.3 by controller index: gear ratio, encoder CPR.
DRIVE = [(415, 500), (246, 500), (160, 500), (160, 500), (246, 512), (246, 512)]


def counts_per_rev(jid):
    g, c = DRIVE[(jid - 1) % 6]
    return g * c * 4


def units_to_counts(jid, pos):
    # (pos - 360) 0.5-degree units through gear and x4 encoder, rounded half away from zero
    num = (pos - 360) * counts_per_rev(jid)
    q, r = divmod(abs(num), 720)
    q += 1 if 2 * r >= 720 else 0
    return q if num >= 0 else -q


def counts_to_units(jid, counts):
    # rounded half up: floor((counts * 720 + cpr / 2) / cpr)
    cpr = counts_per_rev(jid)
    u = 360 + (2 * counts * 720 + cpr) // (2 * cpr)
    return max(0, min(720, u))


def status(jid, err, pos=None):
    b = [0xFF, 0xFF, jid, 2 if pos is None else 4, err]
    if pos is not None:
        b += [pos & 0xFF, pos >> 8]
    b.append(~sum(b[2:]) & 0xFF)
    return b


def joint_packet(jid, instr, params):
    b = [0xFF, 0xFF, jid, len(params) + 2, instr] + list(params)
    b.append(~sum(b[2:]) & 0xFF)
    return b


def write_packet(jid, en, speed, pos):
    return joint_packet(jid, 0, [en, speed, pos & 0xFF, pos >> 8])


def read_vectors(path):
    out = []
    for n, line in enumerate(open(path), 1):
        if not line.strip() or line.startswith("#"):
            continue
        desc = ""
        if " # " in line:
            line, desc = line.split(" # ", 1)
        toks = line.split()
        kind, data, fields = toks[0], [], {}
        for t in toks[1:]:
            if "=" in t:
                k, v = t.split("=", 1)
                fields[k] = fields[k] + ";" + v if k in fields else v
            else:
                data.append(int(t, 16))
        out.append({"kind": kind, "bytes": data, "fields": fields, "line": n, "desc": desc.strip()})
    return out


class Gpsim:
    def __init__(self, args, name, jid):
        self.args = args
        self.name = name
        self.cod = os.path.join(os.path.abspath(args.firmware), f"joint{jid}.cod")
        self.lines = []
        self.stimuli = []
        self.recorders = []
        self.wire_bytes = []  # (start cycle, byte) driven on RC7 by send_wire
        self.cycle = 0

    def header(self):
        h = [f"load {self.cod}", f"frequency {FOSC}", "module library libgpsim_modules",
             "module load usart U1", f"U1.txbaud = {BAUD}", f"U1.rxbaud = {BAUD}",
             "U1.console = true", "U1.hex = true", "node pic_tx", "node pic_rx",
             "attach pic_tx portc6 U1.RXPIN"]
        if self.wire_bytes:
            h += self.wire_stimulus()
        else:
            h.append("attach pic_rx portc7 U1.TXPIN")
        h += self.stimuli
        for pin, name in self.recorders:
            h += [f"module load FileRecorder {name}", f"{name}.digital = true", f'{name}.file = "{self.rec_file(name)}.txt"']
            if pin in ("portc6", "portc7"):  # already on a node to the usart module: a pin takes one node
                h.append(f"attach {'pic_tx' if pin == 'portc6' else 'pic_rx'} {name}.pin")
            else:
                h += [f"node {name}node", f"attach {name}node {pin} {name}.pin"]
        # hal_init has started Timer3 (the tick's time base) a few cycles before fw_init.
        h += [f"break e {symbol(self.cod, '_fw_init'):#x}", "run", "echo __T_INIT__", "cycles", "clear 0",
              f"break c {BOOT}", "run", "clear 0"]
        return h

    def rec_file(self, name):
        """A recording's file name: short, because gpsim 0.31 cuts a FileRecorder's name at 19 characters."""
        return f"{zlib.crc32(self.name.encode()) % 1_000_000:06d}{name}"

    def record(self, pin, name):
        """Record the level of `pin` (e.g. portc5) to a file, read back by Result.edges(name)."""
        self.recorders.append((pin, name))

    def pulses(self, start_cycle, count, half_period=10, pin="portc0", name="cw"):
        """A train of `count` rising edges on `pin` from start_cycle, `half_period` cycles high and low."""
        return self.pulse_trains([(start_cycle, count)], half_period, pin, name)

    def pulse_trains(self, trains, half_period=10, pin="portc0", name="cw"):
        """Trains of rising edges on `pin`, one stimulus: [(start cycle, count)] in time order, each
        edge `half_period` cycles high and low. Returns the cycle at which the last one ends."""
        pts = []
        t0 = trains[0][0]
        end = t0
        for start, count in trains:
            for k in range(count):
                pts.append(f"{start - t0 + k * 2 * half_period + half_period},1")
                pts.append(f"{start - t0 + (k + 1) * 2 * half_period},0")
            end = start + count * 2 * half_period
        self.stimuli += ["stimulus asynchronous_stimulus", "initial_state 0", f"start_cycle {t0}",
                         "{ " + ", ".join(pts) + " }", f"name {name}stim", "end",
                         f"node {name}node", f"attach {name}node {pin} {name}stim"]
        return end

    def send_wire(self, data, at):
        """Drive bytes on RC7 at exactly 115200 baud 8N1 from cycle `at`, back to back (the usart
        module's own sender leaves about one bit idle between bytes: 473 cycles a byte, not 434).
        Returns the cycle at which the last stop bit ends. Not mixable with send(); calls in time
        order, each after the bytes of the one before (a scenario that overlaps them fails)."""
        if self.wire_bytes and at < self.wire_bytes[-1][0] + BIT_CYCLES * 10 - 0.5:
            fail(f"{self.name}: bytes at cycle {at:.0f} overlap the ones before them")
        for k, b in enumerate(data):
            self.wire_bytes.append((at + k * BIT_CYCLES * 10, b))
        return at + len(data) * BIT_CYCLES * 10

    def wire_stimulus(self):
        pts = []
        level = 1
        t0 = 0  # the line idles high from reset: a receiver that saw it float low waits for a break to end
        for start, b in self.wire_bytes:
            bits = [0] + [(b >> i) & 1 for i in range(8)] + [1]
            for i, bit in enumerate(bits):
                if bit != level:
                    pts.append(f"{round(start - t0) + i * WIRE_BIT},{bit}")
                    level = bit
        return ["stimulus asynchronous_stimulus", "initial_state 1", f"start_cycle {round(t0)}",
                "{ " + ", ".join(pts) + " }", "name wire", "end", "attach pic_rx portc7 wire"]

    def send(self, data, at):
        """Queue bytes into the PIC's RX at cycle `at` (after start-up)."""
        self.run_to(at)
        self.lines += [f"U1.tx = 0x{b:02X}" for b in data]
        self.cycle = at

    def run_to(self, cycle):
        cycle = int(round(cycle))
        self.lines += [f"break c {cycle}", "run", "clear 0"]
        self.cycle = cycle

    def regs(self, *names):
        self.lines += list(names)

    def execute(self):
        os.makedirs(self.args.work, exist_ok=True)
        path = os.path.abspath(os.path.join(self.args.work, f"{self.name}.stc"))
        with open(path, "w") as f:
            # A FileRecorder writes its file only when the file name is set again.
            flush = [f'{name}.file = "{self.rec_file(name)}.done"' for _, name in self.recorders]
            f.write("\n".join(self.header() + self.lines + flush + [f"echo {END}", "quit"]) + "\n")
        try:
            # Generous: the build machines are shared, and a loaded one runs gpsim several times slower.
            p = subprocess.run(["timeout", "240", self.args.gpsim, "-i", "-c", path], stdin=subprocess.DEVNULL,
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=300)
        except subprocess.TimeoutExpired:
            fail(f"{self.name}: gpsim did not finish ({path})")
        out = p.stdout.decode(errors="replace")
        with open(path[:-4] + ".out", "w") as f:
            f.write(out)
        if p.returncode == 124:
            fail(f"{self.name}: gpsim timed out ({path})")
        for bad in FAILS:
            if bad in out:
                fail(f"{self.name}: gpsim reported '{bad}' (see {path[:-4]}.out)")
        if END not in out:
            fail(f"{self.name}: gpsim output lacks the end marker (see {path[:-4]}.out)")
        return Result(out, path[:-4] + ".out", {n: os.path.join(self.args.work, f"{self.rec_file(n)}.txt")
                                                  for _, n in self.recorders})


class Result:
    def __init__(self, out, path, recordings=None):
        self.out = out
        self.path = path
        self.recordings = recordings or {}
        self.uart = [int(x, 16) for x in re.findall(r"<([0-9A-Fa-f]{2})>", out)]
        self.reg = {}
        for m in re.finditer(r"(?<![\w])_?([A-Za-z][A-Za-z0-9_]*) = 0x([0-9a-fA-F]+)", out):
            self.reg[m.group(1).lower()] = int(m.group(2), 16)

    def edges(self, name):
        """[(cycle, level)] of a recorded pin: each change once (the recorder also writes voltages)."""
        out = []
        for line in open(self.recordings[name]):
            f = line.split()
            if len(f) == 2 and f[1] in ("0", "1") and int(f[0]) >= BOOT:  # before: start-up, pins float
                lv = int(f[1])
                if not out or out[-1][1] != lv:
                    out.append((int(f[0]), lv))
        return out

    def cycles_after(self, marker):
        m = re.search(re.escape(marker) + r".*?(\d+) = 0x[0-9A-Fa-f]+", self.out, re.S)
        if not m:
            fail(f"no cycle count after {marker} ({self.path})")
        return int(m.group(1))

    def r(self, name):
        if name not in self.reg:
            fail(f"register {name} missing from gpsim output ({self.path})")
        return self.reg[name]


failures = []
ONLY = set(range(1, 13))  # --ids: the controllers a scenario may use (tests/firmware/mutants.py)


def allowed(jid):
    return jid in ONLY


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        failures.append(msg)
        print("FAIL: " + msg)
    else:
        print("ok:   " + msg)


def hexs(b):
    return " ".join(f"{x:02X}" for x in b)


def wait_for_reply(n_req, n_rep):
    # request bytes + reply bytes + 3 ms for processing and ticks, in instruction cycles
    return (n_req + n_rep) * BYTE_CYCLES + 40_000


# --- scenarios ------------------------------------------------------------------------------

def sc_uart_read(args, vecs):
    reads = [v for v in vecs if v["kind"] == "joint-read" and allowed(int(v["fields"]["id"]))]
    for v in reads:
        jid = int(v["fields"]["id"])
        g = Gpsim(args, f"uart-read-{jid}", jid)
        g.send(v["bytes"], BOOT + 1000)
        g.run_to(g.cycle + wait_for_reply(len(v["bytes"]), 8))
        res = g.execute()
        exp = status(jid, 0x20, 360)  # fresh: disabled (20), at the joint zero (360)
        check(res.uart == exp, f"line {v['line']}: READ {jid} -> {hexs(res.uart)} (expected {hexs(exp)})")


def sc_uart_write_reply(args, vecs):
    """Every WRITE vector acknowledged with its state bits; a broadcast executed, never answered.
    Catches: a broadcast WRITE ignored, wrong state bits in the acknowledgement."""
    for v in vecs:
        if v["kind"] != "joint-write":
            continue
        jid = int(v["fields"]["id"])
        target = 3 if jid == 254 else jid
        if not allowed(target):
            continue
        g = Gpsim(args, f"uart-write-{v['line']}", target)
        g.send(v["bytes"], BOOT + 1000)
        g.run_to(g.cycle + wait_for_reply(len(v["bytes"]), 6))
        if jid == 254:
            # ... and executed: a READ afterwards shows the state it set (ERR 20 gone if EN 1).
            rd = joint_packet(target, 1, [])
            g.send(rd, g.cycle + 1000)
            g.run_to(g.cycle + wait_for_reply(len(rd), 8))
        res = g.execute()
        if jid == 254:
            exp = status(target, 0x00 if int(v["fields"]["en"]) == 1 else 0x20, 360)
            check(res.uart == exp, f"line {v['line']}: broadcast WRITE executed and not answered: "
                                   f"only the READ after it is, with its state ({hexs(res.uart)}, expected {hexs(exp)})")
        else:
            exp = status(jid, 0x00 if int(v["fields"]["en"]) == 1 else 0x20)
            check(res.uart == exp, f"line {v['line']}: WRITE {jid} -> {hexs(res.uart)} (expected {hexs(exp)})")


def sc_bad_checksum(args, vecs):
    # Rejected requests, grouped by controller: one gpsim session per ID, the requests 10 ms
    # apart, the replies expected in order; afterwards the bridge must still be stopped.
    by_id = {}
    for v in vecs:
        if v["kind"] == "joint-reject" and int(v["fields"]["id"]) != 254 and allowed(int(v["fields"]["id"])):
            by_id.setdefault(int(v["fields"]["id"]), []).append(v)
    for jid, vs in sorted(by_id.items()):
        g = Gpsim(args, f"reject-{jid}", jid)
        t = BOOT + 1000
        exp = []
        for v in vs:
            g.send(v["bytes"], t)
            exp += status(jid, int(v["fields"]["err"], 16) | 0x20)
            t += 50_000
        g.run_to(t + 20 * 5000)
        g.regs("latd", "ccpr1l")
        res = g.execute()
        check(res.uart == exp, f"ID {jid}: {len(vs)} rejected requests (lines {', '.join(str(v['line']) for v in vs)}) "
                               f"-> {hexs(res.uart)} (expected {hexs(exp)})")
        check(res.r("latd") & 0x0F == 0x0A and res.r("ccpr1l") == 0,
              f"ID {jid}: nothing executed: bridge stop (latd {res.r('latd'):#x}), duty 0")
    # Junk: one session each (a truncated packet would swallow the next one's bytes).
    for v in vecs:
        if v["kind"] == "bad" and allowed(3):
            g = Gpsim(args, f"bad-{v['line']}", 3)
            g.send(v["bytes"], BOOT + 1000)
            g.run_to(g.cycle + wait_for_reply(len(v["bytes"]), 8))
            res = g.execute()
            check(res.uart == [], f"line {v['line']}: {v['desc']}: no reply (got {hexs(res.uart)})")


def sc_arm_packet(args, vecs):
    for v in vecs:
        if v["kind"] != "arm":
            continue
        first = v["fields"]["j"].split(";")[0].split("/")
        jid, instr, en = int(first[0]), int(first[1]), int(first[2])
        if allowed(jid):
            g = Gpsim(args, f"arm-{v['line']}", jid)
            g.send(v["bytes"], BOOT + 1000)
            g.run_to(g.cycle + wait_for_reply(len(v["bytes"]), 8))
            res = g.execute()
            exp = status(jid, 0x00 if (instr == 0 and en == 1) else 0x20, 360)
            check(res.uart == exp, f"line {v['line']}: first named ({jid}) replies at once -> {hexs(res.uart)} "
                                   f"(expected {hexs(exp)})")
        # The second named controller waits for the first one's reply: silent while alone on the bus
        # until its slot times out (2 ms = 10,000 cycles), then replies.
        entries = v["fields"]["j"].split(";")
        if len(entries) > 1 and allowed(int(entries[1].split("/")[0])):
            sec = entries[1].split("/")
            jid2, instr2, en2 = int(sec[0]), int(sec[1]), int(sec[2])
            g = Gpsim(args, f"arm2-{v['line']}", jid2)
            g.send(v["bytes"], BOOT + 1000)
            t_end = g.cycle + len(v["bytes"]) * BYTE_CYCLES
            # Less than the 2 ms slot after the packet (the usart module sends 473 cycles a byte, not
            # 434: its last byte ends 860 cycles after t_end), but more than a tick and a reply
            # byte after it: a controller that did not wait would have a byte out by now.
            g.run_to(t_end + 9500)
            g.regs("txsta")
            g.lines.append(f"echo __MARK__")
            g.run_to(t_end + 60_000)  # processing latency (docs/firmware.md) + one slot + the reply
            res = g.execute()
            before = res.out.split("__MARK__")[0]
            n_before = len(re.findall(r"<[0-9A-Fa-f]{2}>", before))
            exp2 = status(jid2, 0x00 if (instr2 == 0 and en2 == 1) else 0x20, 360)
            check(n_before == 0, f"line {v['line']}: second named ({jid2}) silent inside the first slot")
            check(res.uart == exp2, f"line {v['line']}: second named ({jid2}) replies after the slot -> "
                                    f"{hexs(res.uart)} (expected {hexs(exp2)})")


def read_after_pulses(args, name, jid, count):
    g = Gpsim(args, name, jid)
    start = BOOT + 2000
    end = g.pulses(start, count)
    rd = joint_packet(jid, 1, [])
    g.send(rd, end + 3 * 5000)  # a few ticks after the last pulse
    g.run_to(g.cycle + wait_for_reply(len(rd), 8))
    g.regs("tmr1l", "tmr1h")
    return g.execute()


def sc_counter_read(args, vecs):
    jid = 1
    for count in (1153, 11528):  # about 0.5 and 5 degrees of shoulder pitch
        res = read_after_pulses(args, f"counter-{count}", jid, count)
        pos = counts_to_units(jid, count)
        exp = status(jid, 0x20, pos)
        check(res.uart == exp, f"{count} CW pulses -> READ {hexs(res.uart)} (expected position {pos}: {hexs(exp)})")


def sc_counter_wrap(args, vecs):
    jid = 1
    count = 70_000  # past the 16-bit counter's wrap at 65,536
    res = read_after_pulses(args, "counter-wrap", jid, count)
    tmr1 = res.r("tmr1h") << 8 | res.r("tmr1l")
    check(tmr1 == count % 65536, f"Timer1 wrapped: {tmr1} = {count} mod 65536")
    pos = counts_to_units(jid, count)
    exp = status(jid, 0x20, pos)
    check(res.uart == exp, f"{count} CW pulses (past a wrap) -> READ {hexs(res.uart)} (expected position {pos})")


def sc_write_drive(args, vecs):
    for jid, pos, bridge in ((1, 720, 0x03), (4, 0, 0x0C)):
        g = Gpsim(args, f"write-drive-{jid}", jid)
        w = write_packet(jid, 1, 127, pos)
        g.send(w, BOOT + 1000)
        g.run_to(g.cycle + wait_for_reply(len(w), 6) + 5 * 5000)  # 5 ticks after the reply
        g.regs("portd", "latd", "ccpr1l", "ccp1con")
        res = g.execute()
        check(res.uart == status(jid, 0), f"WRITE {jid} to {pos} acknowledged ({hexs(res.uart)})")
        duty = res.r("ccpr1l") << 2 | (res.r("ccp1con") >> 4 & 3)
        check(res.r("latd") & 0x0F == bridge,
              f"WRITE {jid} to {pos}: bridge {res.r('latd') & 0x0F:#04x} (expected {bridge:#04x}: "
              f"{'CW A=B=1' if bridge == 3 else 'CCW C=D=1'})")
        check(duty > 0, f"WRITE {jid} to {pos}: non-zero duty ({duty}/1024)")


def sc_write_goal_stop(args, vecs):
    jid = 1
    pos = 362  # +1 degree
    goal = units_to_counts(jid, pos)  # 2,306 counts
    g = Gpsim(args, "write-goal-stop", jid)
    w = write_packet(jid, 1, 127, pos)
    t_write = BOOT + 1000
    t_pulses = t_write + (len(w) + 20) * BYTE_CYCLES
    # The joint follows at about 25 % of full speed: one count per 80 cycles (62,500 counts/s).
    end = g.pulses(t_pulses, goal, half_period=40)
    g.send(w, t_write)
    g.run_to(t_pulses + (end - t_pulses) // 2)
    g.regs("latd")
    g.lines.append("echo __MID__")
    # The setpoint lands on the goal with a 16 ms exponential approach: give it 250 ticks.
    g.run_to(end + 250 * 5000)
    g.regs("latd", "ccpr1l", "ccp1con")
    res = g.execute()
    mid = res.out.split("__MID__")[0]
    m = re.findall(r"_?LATD = 0x([0-9a-fA-F]+)", mid)
    check(bool(m) and int(m[-1], 16) & 0x0F == 0x03, f"on the way to the goal the bridge drives CW (latd {m[-1] if m else '?'})")
    check(res.r("latd") & 0x0F == 0x0A, f"at the goal the bridge is in its stop state A=0 B=1 C=0 D=1 "
                                         f"(latd {res.r('latd'):#x})")
    check(res.r("ccpr1l") == 0 and (res.r("ccp1con") >> 4 & 3) == 0, "at the goal the duty is 0")
    rd = joint_packet(jid, 1, [])
    # and a READ there reports the goal, enabled, no following error
    g2 = Gpsim(args, "write-goal-read", jid)
    end = g2.pulses(t_pulses, goal, half_period=40)
    g2.send(w, t_write)
    g2.send(rd, end + 250 * 5000)
    g2.run_to(g2.cycle + wait_for_reply(len(rd), 8))
    res2 = g2.execute()
    exp = status(jid, 0) + status(jid, 0, pos)
    check(res2.uart == exp, f"READ at the goal -> {hexs(res2.uart)} (expected {hexs(exp)})")


def sc_pwm_frequency(args, vecs):
    g = Gpsim(args, "pwm", 1)
    g.run_to(BOOT + 1000)
    g.regs("pr2", "t2con", "ccp1con")
    res = g.execute()
    pr2 = res.r("pr2")
    pre = {0: 1, 1: 4, 2: 16, 3: 16}[res.r("t2con") & 3]
    f = FOSC / (4 * (pr2 + 1) * pre)
    bits = (4 * (pr2 + 1)).bit_length() - 1
    check(res.r("t2con") & 0x04 != 0, "Timer2 runs")
    check(res.r("ccp1con") & 0x0F == 0x0C, "CCP1 in PWM mode")
    check(18_000 <= f <= 22_000, f"PWM frequency {f:.0f} Hz is near 20 kHz")
    check(bits == 10, f"PWM resolution {bits} bits (eq. 4.2)")


def lst_addresses(cod):
    """Addresses of high_isr's RETFIE and of the instruction after fw_app_poll's tick call."""
    lst = cod[:-4] + ".lst"
    isr_end = None
    in_isr = False
    for line in open(lst, errors="replace"):
        m = re.match(r"^([0-9a-fA-F]{6})\s+[0-9a-fA-F]{4}\s+(?:[0-9a-fA-F]{4}\s+)?(\w+)", line)
        if "_high_isr:" in line or re.search(r"^_high_isr\b", line.strip()):
            in_isr = True
        if in_isr and m and m.group(2).lower() == "retfie":
            isr_end = int(m.group(1), 16)
            break
    return isr_end


def lst_label(cod, name):
    """Address of a code label in the .lst (static functions are not in gpvc's symbol list)."""
    seen = False
    for line in open(cod[:-4] + ".lst", errors="replace"):
        if re.match(rf"^\s+{re.escape(name)}:", line):
            seen = True
            continue
        m = re.match(r"^([0-9a-fA-F]{6})\s+[0-9a-fA-F]{4}\s+[a-z]", line)
        if seen and m:
            return int(m.group(1), 16)
    fail(f"label {name} not in the listing of {cod}")


@functools.lru_cache(maxsize=None)
def symbol(cod, name):
    out = subprocess.run(["gpvc", "-s", cod], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL).stdout.decode()
    m = re.search(rf"^{re.escape(name)} = ([0-9a-fA-F]+)", out, re.M)
    if not m:
        fail(f"symbol {name} not in {cod}")
    return int(m.group(1), 16)


def call_return(cod, caller, callee):
    """Address of the instruction after `call callee` inside the function `caller` (.lst)."""
    lst = cod[:-4] + ".lst"
    inside = False
    want = False
    for line in open(lst, errors="replace"):
        if re.match(rf"^\s+{re.escape(caller)}:", line):
            inside = True
            continue
        if not inside:
            continue
        m = re.match(r"^([0-9a-fA-F]{6})\s+[0-9a-fA-F]{4}\s+[a-z]", line)  # not a 2nd instruction word
        if not m:
            continue
        if want:
            return int(m.group(1), 16)
        if re.search(rf"\bCALL\s+{re.escape(callee)}\b", line):
            want = True
    fail(f"no call of {callee} in {caller} ({lst})")


def spans(g, start, end, count):
    """Run g's session and return (entry cycle, cycles to the next hit of `end`) for the first
    `count` hits of address `start`."""
    for k in range(count):
        g.lines += [f"break e {start:#x}", "run", f"echo __IN{k}__", "cycles", "clear 0",
                    f"break e {end:#x}", "run", f"echo __OUT{k}__", "cycles", "clear 0"]
    res = g.execute()
    return [(res.cycles_after(f"__IN{k}__"), res.cycles_after(f"__OUT{k}__") - res.cycles_after(f"__IN{k}__"))
            for k in range(count)]


def measure_spans(args, jid, data, name, start, end, count):
    """spans() while `data` streams in back to back from BOOT + 1000."""
    g = Gpsim(args, name, jid)
    g.send_wire(data, BOOT + 1000)
    return spans(g, start, end, count)


def spaced(args, name, frames, gap):
    """A session with each frame `gap` cycles after the end of the one before: no byte arrives
    while a frame is worked off, so a span of that work holds no interrupt. Returns the session
    and the cycle each frame's last stop bit ends."""
    g = Gpsim(args, name, JID)
    t = BOOT + 1000
    ends = []
    for x in frames:
        t = g.send_wire(x, t)
        ends.append(t)
        t += gap
    return g, ends


def sc_line_budget(args, vecs):
    """The cycle budget of docs/firmware.md, measured for controller JID with its motor moving:
    the receive interrupt per byte of the 20-packet joint burst streaming in back to back (median,
    average, worst), the interrupt that completes a frame (queued, or another controller's
    dropped), the main loop's work per frame (an own request; an arm packet; another controller's
    reply while an arm schedule runs: the only time such a frame reaches the main loop), the
    control tick. Checks that the line is kept up with byte by byte (median ISR + the tick's share
    of a byte time), that the worst ISR fits the EUSART's FIFO, and prints the load of the worst
    half-duplex traffic for other controllers (a READ, the turnaround, its reply). Catches: a
    parser twice as slow."""
    packets, _ = joint_burst()
    data = [b for x in packets for b in x]
    cod = os.path.join(os.path.abspath(args.firmware), f"joint{JID}.cod")
    isr_end = lst_addresses(cod)
    t_end = BOOT + 1000 + len(data) * BYTE_CYCLES
    isr = [d for c, d in measure_spans(args, JID, data, "line-budget-isr", 0x8, isr_end, len(data)) if c < t_end]
    # Frame completions and the frame work, each frame alone (10 ms apart: no interrupt inside).
    g, ends = spaced(args, "line-budget-spaced", packets, 50_000)
    for k, e in enumerate(ends):
        g.run_to(e - 2 * BIT_CYCLES)  # RCIF rises in the stop bit: the next ISR is the frame's last byte
        g.lines += ["break e 0x8", "run", f"echo __IN{k}__", "cycles", "clear 0",
                    f"break e {isr_end:#x}", "run", f"echo __OUT{k}__", "cycles", "clear 0"]
    res = g.execute()
    done = [res.cycles_after(f"__OUT{k}__") - res.cycles_after(f"__IN{k}__") for k in range(len(ends))]
    queued = [d for d, x in zip(done, packets) if x[2] in (JID, 0xFE)]
    dropped = [d for d, x in zip(done, packets) if x[2] not in (JID, 0xFE)]
    frame = symbol(cod, "_fw_uart_rx_frame")
    ret = call_return(cod, "_fw_app_poll", "_fw_uart_rx_frame")
    g, _ = spaced(args, "line-budget-own", packets, 50_000)
    own = [d for c, d in spans(g, frame, ret, len(queued))]
    # An arm packet naming JID last, then the other five replies, 3,000 cycles apart (a turnaround).
    entries_arm = [(jid, 1, 0, 0, 0) for jid in (4, 1, 6, 5, 2, JID)]
    arm = [arm_packet(1, entries_arm)] + [status(e[0], 0x20, 360) for e in entries_arm[:-1]]
    g, _ = spaced(args, "line-budget-arm", arm, 3000)
    sched = [d for c, d in spans(g, frame, ret, len(arm))]
    tick = tick_cycles(args, JID)
    tick_share = tick * BYTE_CYCLES / 5000
    med = sorted(isr)[len(isr) // 2]
    print(f"measured: RX ISR per byte over the back-to-back burst ({len(isr)} entries): median {med}, "
          f"average {sum(isr) / len(isr):.0f}, worst {max(isr)} cycles")
    print(f"measured: frame completion in the ISR: queued (own, broadcast) average {sum(queued) / len(queued):.0f}, "
          f"worst {max(queued)}; another controller's, dropped: average {sum(dropped) / len(dropped):.0f}, worst {max(dropped)}")
    print(f"measured: frame work in the main loop: own request (executed, reply queued) average "
          f"{sum(own) / len(own):.0f}, worst {max(own)}; arm packet {sched[0]}; another controller's reply "
          f"during an arm schedule average {sum(sched[1:]) / len(sched[1:]):.0f}, worst {max(sched[1:])}; another "
          f"controller's frame outside one: 0 (dropped in the ISR)")
    print(f"measured: control tick (enabled, moving, counting) {tick} cycles = {tick_share:.0f} cycles per byte time")
    worst = med + tick_share
    print(f"measured: byte budget {worst:.0f} of {BYTE_CYCLES} cycles (median ISR + tick share), margin {BYTE_CYCLES - worst:.0f}")
    gap = turnaround(args)
    pair = 14 * BYTE_CYCLES + gap  # READ (6 bytes), the turnaround, its reply (8 bytes)
    used = 12 * med + 2 * sum(dropped) / len(dropped) + tick * pair / 5000
    print(f"measured: a READ and its reply for another controller, {pair:.0f} cycles of line (turnaround {gap}): "
          f"{used:.0f} cycles of CPU, load {100 * used / pair:.0f} %; back to back without the turnaround "
          f"{100 * (used - tick * gap / 5000) / (14 * BYTE_CYCLES):.0f} %")
    # Bytes that arrive during a long ISR wait in the EUSART's 2-byte FIFO: it overruns when the
    # third is complete before the ISR has taken the first, 3 byte times after it arrived.
    fifo = 3 * BYTE_CYCLES - min(isr)
    check(max(isr) < fifo, f"worst ISR {max(isr)} < {fifo} cycles (the EUSART's 2-byte FIFO)")
    check(worst < BYTE_CYCLES, f"median ISR + tick share {worst:.0f} < {BYTE_CYCLES} cycles per byte")


def isr_cycles(args, jid):
    cod = os.path.join(os.path.abspath(args.firmware), f"joint{jid}.cod")
    isr_end = lst_addresses(cod)
    if isr_end is None:
        fail("RETFIE of high_isr not found in the listing")
    g = Gpsim(args, "isr-cycles", jid)
    g.send(joint_packet(jid, 1, []), BOOT + 1000)
    g.lines += ["break e 0x8", "run", "echo __ISR_IN__", "cycles", "clear 0",
                f"break e {isr_end:#x}", "run", "echo __ISR_OUT__", "cycles", "clear 0"]
    res = g.execute()
    return res.cycles_after("__ISR_OUT__") - res.cycles_after("__ISR_IN__")


def tick_cycles(args, jid):
    """One control tick with the motor enabled and moving: the setpoint running to 720 at SPEED
    127 and the encoder counting (CW pulses every 22 cycles, 227 a tick, the fastest motor's
    rate), so every part of the tick works."""
    cod = os.path.join(os.path.abspath(args.firmware), f"joint{jid}.cod")
    tick = symbol(cod, "_fw_control_tick")
    ret = call_return(cod, "_fw_app_poll", "_fw_control_tick")
    g = Gpsim(args, "tick-cycles", jid)
    w = write_packet(jid, 1, 127, 720)
    g.pulses(BOOT + 1000, 20 * 227, half_period=11)  # past the measured tick
    g.send(w, BOOT + 1000)
    g.run_to(g.cycle + wait_for_reply(len(w), 6) + 3 * 5000)
    g.lines += [f"break e {tick:#x}", "run", "echo __TICK_IN__", "cycles", "clear 0",
                f"break e {ret:#x}", "run", "echo __TICK_OUT__", "cycles", "clear 0"]
    res = g.execute()
    return res.cycles_after("__TICK_OUT__") - res.cycles_after("__TICK_IN__")


def sc_isr_timing(args, vecs):
    jid = 1
    cod = os.path.join(os.path.abspath(args.firmware), f"joint{jid}.cod")
    isr = 0x0008
    isr_end = lst_addresses(cod)
    if isr_end is None:
        fail("RETFIE of high_isr not found in the listing")
    tick = symbol(cod, "_fw_control_tick")
    pwm = symbol(cod, "_hal_pwm_set")
    g = Gpsim(args, "isr-timing", jid)
    w = write_packet(jid, 1, 127, 720)
    g.send(w, BOOT + 1000)
    # ISR: from the vector to RETFIE, for the first received byte.
    g.lines += [f"break e {isr:#x}", "run", "echo __ISR_IN__", "cycles", "clear 0",
                f"break e {isr_end:#x}", "run", "echo __ISR_OUT__", "cycles", "clear 0"]
    # Control tick with the motor enabled (the longest path): entry to the PWM update after it.
    g.run_to(g.cycle + wait_for_reply(len(w), 6) + 3 * 5000)
    g.lines += [f"break e {tick:#x}", "run", "echo __TICK_IN__", "cycles", "clear 0",
                f"break e {pwm:#x}", "run", "echo __TICK_OUT__", "cycles", "clear 0"]
    res = g.execute()

    def cyc(marker):
        m = re.search(re.escape(marker) + r".*?(\d+) = 0x[0-9A-Fa-f]+", res.out, re.S)
        if not m:
            fail(f"no cycle count after {marker} ({res.path})")
        return int(m.group(1))

    isr_cycles = cyc("__ISR_OUT__") - cyc("__ISR_IN__")
    tick_cycles = cyc("__TICK_OUT__") - cyc("__TICK_IN__")
    print(f"measured: RX ISR {isr_cycles} cycles ({isr_cycles / 5:.1f} us); control tick {tick_cycles} cycles "
          f"({tick_cycles / 5:.0f} us of the 1000 us period)")
    check(0 < isr_cycles < BYTE_CYCLES // 2, f"RX ISR {isr_cycles} cycles < half a byte time ({BYTE_CYCLES // 2})")
    check(0 < tick_cycles < 5000 // 2, f"control tick {tick_cycles} cycles < half the 5,000-cycle period")


# --- line rate ------------------------------------------------------------------------------

def arm_packet(arm, entries):
    """05 ARM N {JID INSTR EN SPEED POS_L POS_H} x N CKS; entries are (jid, instr, en, speed, pos)."""
    b = [0x05, arm, len(entries)]
    for jid, instr, en, speed, pos in entries:
        b += [jid, instr, en, speed, pos & 0xFF, pos >> 8]
    b.append(~sum(b[1:]) & 0xFF)
    return b


def ticks_check(g, res, what):
    """The firmware's count of control ticks run (fw_ticks_run, low byte) against the time since
    Timer3 started (at fw_init, within a few cycles): equal, or one behind (the tick that fell due
    in the last loop pass)."""
    elapsed = (g.cycle - res.cycles_after("__T_INIT__")) // 5000
    got = res.r("fw_ticks_run")
    ok = got == elapsed % 256 or got == (elapsed - 1) % 256
    check(ok, f"{what}: ticks run {got} (mod 256) = ticks elapsed {elapsed} (mod 256: {elapsed % 256})")


def no_loss_check(res, what):
    check(res.r("hal_rx_overruns") == 0, f"{what}: EUSART overruns {res.r('hal_rx_overruns')} = 0")
    check(res.r("hal_rx_frames_lost") == 0, f"{what}: frames lost to a full frame queue {res.r('hal_rx_frames_lost')} = 0")


JID = 3  # the controller under test in the joint-packet burst


def joint_burst():
    """20 joint packets for mixed controllers, 10 of them for JID, with their expected replies.
    The enabling WRITE moves the goal at SPEED 1, so every tick runs the whole position loop (the
    longest tick) yet the setpoint stays inside the following limit for seconds."""
    p, exp = [], []

    def rd(jid, bits):
        p.append(joint_packet(jid, 1, []))
        if jid == JID:
            exp.extend(status(JID, bits, 360))

    def wr(jid, en, speed, pos, err=0):
        p.append(write_packet(jid, en, speed, pos))
        if jid == JID:
            exp.extend(status(JID, err | (0 if en == 1 and err == 0 else 0x20)))
    rd(JID, 0x20)
    wr(1, 1, 10, 400)
    wr(JID, 1, 1, 720)
    rd(5, 0)
    rd(JID, 0)
    wr(2, 0, 0, 0)
    p.append(write_packet(0xFE, 1, 0, 360))  # broadcast: executed (SPEED 0 holds), never answered
    rd(JID, 0)
    rd(4, 0)
    wr(JID, 1, 200, 360, err=0x02)  # SPEED above 127: ERR 02, not executed (still enabled: bits 0)
    exp[-6:] = status(JID, 0x02)
    rd(6, 0)
    rd(JID, 0)
    rd(1, 0)
    wr(JID, 1, 1, 800, err=0x01)  # position above 720: ERR 01
    exp[-6:] = status(JID, 0x01)
    rd(JID, 0)
    rd(2, 0)
    wr(JID, 0, 0, 0)
    rd(JID, 0x20)
    rd(5, 0)
    rd(6, 0)
    return p, exp


def sc_burst_joint(args, vecs):
    """Catches: a parser or frame path too slow for the line (ring overruns, spliced packets),
    lost ticks, a broadcast WRITE not executed (the READs after it report it enabled), replies
    dropped when the TX ring is full (24 READs back to back)."""
    packets, exp = joint_burst()
    assert len(packets) == 20 and sum(1 for x in packets if x[2] == JID) == 10
    n = sum(len(x) for x in packets)
    outs = {}
    for mode in ("back-to-back", "gaps"):
        g = Gpsim(args, f"burst-joint-{mode}", JID)
        t = BOOT + 1000
        if mode == "back-to-back":
            g.send_wire([b for x in packets for b in x], t)
            g.run_to(t + (n + len(exp)) * BYTE_CYCLES + 80_000)  # the replies take their own line time
        else:
            for x in packets:
                g.send_wire(x, t)
                t += 15 * 5000
            g.run_to(t + 20_000)
        g.regs("_hal_rx_overruns", "_hal_rx_frames_lost", "_fw_ticks_run")
        res = g.execute()
        outs[mode] = res.uart
        check(res.uart == exp, f"{mode}: {n} bytes, 20 packets -> {len(res.uart)} reply bytes "
                               f"{'as expected' if res.uart == exp else hexs(res.uart) + ' (expected ' + hexs(exp) + ')'}")
        no_loss_check(res, mode)
        ticks_check(g, res, mode)
    check(outs["back-to-back"] == outs["gaps"], "back to back and with idle gaps: the same replies")
    # A master that does not wait: 24 READs for JID back to back (144 bytes, 192 with their queue
    # headers, within the 256-byte queue). Their replies take longer than they do, so the TX ring
    # (4 replies) fills: the frames wait in the queue until it has room, and no reply is lost.
    g = Gpsim(args, "burst-joint-reads", JID)
    reads = [joint_packet(JID, 1, [])] * 24
    g.send_wire([b for x in reads for b in x], BOOT + 1000)
    g.run_to(BOOT + 1000 + 24 * (6 + 8) * BYTE_CYCLES + 80_000)
    g.regs("_hal_rx_overruns", "_hal_rx_frames_lost", "_fw_ticks_run")
    res = g.execute()
    exp = status(JID, 0x20, 360) * 24
    check(res.uart == exp, f"24 READs back to back -> {len(res.uart)} reply bytes (expected {len(exp)}, every reply)")
    no_loss_check(res, "24 READs back to back")


ARM_A = [(4, 1, 0, 0, 0), (1, 0, 1, 0, 0), (6, 1, 0, 0, 0), (3, 1, 0, 0, 0), (5, 0, 0, 0, 0), (2, 1, 0, 0, 0)]
ARM_B = [(2, 1, 0, 0, 0), (5, 1, 0, 0, 0), (3, 0, 1, 0, 0), (6, 1, 0, 0, 0), (1, 1, 0, 0, 0), (4, 1, 0, 0, 0)]
# Cycles the controller under test gets to start its reply after its predecessor's reply ended:
# 1.5 ms. The others' 2 ms slot timers, counted in 1 ms ticks, expire no earlier than 2 ms after
# the last byte on the line; 0.5 ms is left for the controller named next to see the reply.
REPLY_GAP = 7500


def arm_bits(entries, jid, enabled):
    """State bits of jid's reply to a packet: ERR 20 unless enabled (by it or before)."""
    for e in entries:
        if e[0] == jid and e[1] == 0:
            enabled = e[2] == 1
    return (0 if enabled else 0x20), enabled


def sc_burst_arm(args, vecs):
    """Two 6-joint arm packets, each followed by the other five controllers' replies as the shared
    line carries them, back to back and with an idle gap between the two. The controller under
    test must send its reply in its slot: after the reply of the one named before it has ended and
    within REPLY_GAP cycles, so the one named after it (which starts once it has heard it) finds
    the line free. Catches: slots ignored (reply at once or never), a reply cancelled by the next
    packet, a parser too slow for the line, lost ticks."""
    for jid in [j for j in (4, 3, 2) if allowed(j)]:  # first, fourth, last in ARM_A
        outs = {}
        for mode in ("back-to-back", "gaps"):
            g = Gpsim(args, f"burst-arm-{jid}-{mode}", jid)
            g.record("portc6", "TX")
            t = BOOT + 1000
            slots = []
            enabled = False
            exp = []
            for entries in (ARM_A, ARM_B):
                t = g.send_wire(arm_packet(1, entries), t)
                for e in entries:
                    if e[0] == jid:
                        bits, enabled = arm_bits(entries, jid, enabled)
                        mine = status(jid, bits, 360)
                        exp += mine
                        end = t + REPLY_GAP + len(mine) * 10 * BIT_CYCLES
                        slots.append((t, end))
                        t = end
                    else:
                        t = g.send_wire(status(e[0], 0, 360), t)
                if mode == "gaps":
                    t += 30 * 5000
            g.run_to(t + 20_000)
            g.regs("_hal_rx_overruns", "_hal_rx_frames_lost", "_fw_ticks_run")
            res = g.execute()
            outs[mode] = res.uart
            check(res.uart == exp, f"{jid} {mode}: replies {hexs(res.uart)} (expected {hexs(exp)})")
            starts = start_bits(res.edges("TX"))
            for k, (lo, hi) in enumerate(slots):
                mine = starts[k * 8:(k + 1) * 8]
                ok = len(mine) == 8 and mine[0] >= lo and mine[-1] + BYTE_CYCLES <= hi
                late = f"starts {mine[0] - lo:.0f} cycles after its predecessor's reply" if mine else "missing"
                check(ok, f"{jid} {mode}: reply {k + 1} in its slot, within {REPLY_GAP} cycles ({late})")
            no_loss_check(res, f"{jid} {mode}")
            ticks_check(g, res, f"{jid} {mode}")
        check(outs["back-to-back"] == outs["gaps"], f"{jid}: back to back and with an idle gap: the same replies")


# The sustained mix (line-mix): one 50 ms cycle of line time after another, each a stretch of
# other controllers' traffic back to back, then one request to MIX_JID that the master waits for.
MIX_JID = 3
MIX_CYCLE = 250_000                 # cycles: 50 ms, 576 byte times
MIX_CYCLES = 21                     # 1.05 s of line time
MIX_OWN = 200_000                   # cycles into a cycle: the request to MIX_JID (an arm packet, its
                                    # slot and the other five replies take 45,700 more)
MIX_OTHERS = (1, 2, 4, 5, 6)        # the other controllers of arm 1
ARM_2 = [(jid, 1, 0, 0, 0) for jid in range(7, 13)]  # an arm-2 packet: six READs, 7..12
# CW pulses per cycle: the setpoint of an enabling WRITE at SPEED 1 moves 1.758 counts a tick for
# controller 3 (full speed 6,700 rpm x 500 x 4 / 60,000 = 223.3 counts a tick, / 127), 87.9 a
# cycle; one burst at the start of each cycle keeps the joint with it, and the position settled
# long before each READ (1 unit = 444 counts).
MIX_PULSES = 88


def turnaround(args):
    """The fastest reply of this firmware: cycles from the end of a request to the start bit of the
    reply, over READs and WRITEs to an idle controller (motor disabled: its tick is the shortest).
    On a half-duplex bus of these controllers every reply comes at least this late."""
    jid = MIX_OTHERS[0]
    g = Gpsim(args, "line-budget-turnaround", jid)
    g.record("portc6", "TX")
    t = BOOT + 1000
    ends = []
    for k in range(8):
        t = g.send_wire(joint_packet(jid, 1, []) if k % 2 else write_packet(jid, 0, 0, 360), t)
        ends.append(t)
        t += 13 * 5000 + k * 777  # requests at different phases of the tick
    g.run_to(t)
    res = g.execute()
    starts = start_bits(res.edges("TX"))
    firsts = [min((c for c in starts if c > e), default=None) for e in ends]
    if None in firsts:
        fail(f"turnaround: a request was not answered ({res.path})")
    return int(min(f - e for f, e in zip(firsts, ends)))


def mix_background(g, t, stop, k0):
    """Other controllers' traffic from cycle t until stop, back to back: each request, at once its
    reply (no turnaround: harder than a bus of these controllers can be, line-budget measures
    theirs), and at once the next request. Mostly READs with their 8-byte replies (the shortest
    request-and-reply pair: 7 bytes a frame), some WRITEs with their 6-byte acknowledgements, and
    arm packets with the replies of every named controller. Returns the cycle the last byte
    ends, the frames and the next pattern index."""
    k = k0
    frames = 0
    while True:
        other = MIX_OTHERS[k % len(MIX_OTHERS)]
        if k % 16 == 15:
            block = [arm_packet(2, ARM_2)] + [status(e[0], 0x20, 360) for e in ARM_2]
        elif k % 16 == 7:
            entries = [(jid, 1, 0, 0, 0) for jid in MIX_OTHERS]
            block = [arm_packet(1, entries)] + [status(e[0], 0x20, 360) for e in entries]
        elif k % 4 == 3:
            block = [write_packet(other, 1, 50, 400), status(other, 0)]
        else:
            block = [joint_packet(other, 1, []), status(other, 0, 360 + k % 7)]
        n = sum(len(x) for x in block)
        if t + n * BYTE_CYCLES > stop:
            return t, frames, k
        for x in block:
            t = g.send_wire(x, t)
        frames += len(block)
        k += 1


def mix_own(g, c, t, pulses):
    """The request to MIX_JID of cycle c at cycle t (a READ, a WRITE that keeps the motion going, or
    an arm-1 packet naming it first), its expected reply, the slot the reply must fall in (it
    starts after the request and ends within REPLY_GAP plus its own bytes), and the replies of the
    other named controllers after it. Returns (the cycle after all that, expected reply, slot)."""
    pos = counts_to_units(MIX_JID, pulses)
    kind = c % 3
    if kind == 0:
        req, rep = joint_packet(MIX_JID, 1, []), status(MIX_JID, 0, pos)
    elif kind == 1:
        req, rep = write_packet(MIX_JID, 1, 1, 720), status(MIX_JID, 0)
    else:
        entries = [(MIX_JID, 1, 0, 0, 0)] + [(jid, 1, 0, 0, 0) for jid in MIX_OTHERS]
        req, rep = arm_packet(1, entries), status(MIX_JID, 0, pos)
    t = g.send_wire(req, t)
    slot = (t, t + REPLY_GAP + len(rep) * 10 * BIT_CYCLES, len(rep))
    t = slot[1]
    if kind == 2:
        for jid in MIX_OTHERS:
            t = g.send_wire(status(jid, 0x20, 360), t)
    return t, rep, slot


def mix_run(args, busy):
    """One gpsim session of the mix (busy) or of its requests to MIX_JID alone (the idle-gap run):
    the same requests and pulses at the same cycles."""
    g = Gpsim(args, f"line-mix-{'busy' if busy else 'idle'}", MIX_JID)
    g.record("portc6", "TX")
    t = BOOT + 1000
    enable = write_packet(MIX_JID, 1, 1, 720)  # the setpoint moves from here on: every tick runs the whole loop
    t = g.send_wire(enable, t)
    exp = status(MIX_JID, 0)
    slots = [(t, t + REPLY_GAP + len(exp) * 10 * BIT_CYCLES, len(exp))]
    t0 = slots[0][1]
    trains, frames, k = [], 0, 0
    for c in range(MIX_CYCLES):
        start = t0 + c * MIX_CYCLE
        trains.append((start + 1000, MIX_PULSES))
        if busy:
            _, n, k = mix_background(g, start, start + MIX_OWN, k)
            frames += n
        _, rep, slot = mix_own(g, c, start + MIX_OWN, MIX_PULSES * (c + 1))
        exp += rep
        slots.append(slot)
        if c == MIX_CYCLES // 2:
            g.run_to(start + MIX_CYCLE)  # half way: the queue's high-water mark so far, then afresh
            g.regs("_hal_fq_high")
            g.lines += ["echo __HALF__", "_hal_fq_high = 0"]
    g.pulse_trains(trains, half_period=40)
    g.run_to(t0 + MIX_CYCLES * MIX_CYCLE + 5 * 5000)  # then 5 idle ticks: every due tick has run
    g.regs("_hal_rx_overruns", "_hal_rx_frames_lost", "_fw_ticks_run", "_hal_fq_high")
    return g, g.execute(), exp, slots, frames


def sc_line_mix(args, vecs):
    """More than a half-duplex bus can carry, with this controller's motor moving: for 1.05 s,
    other controllers' READs with their replies (7 bytes a frame), WRITEs with theirs and arm
    packets with every named controller's reply, all back to back (no turnaround), and one
    request to MIX_JID every 50 ms that the master waits for; CW pulses keep the joint with its moving setpoint. No byte
    and no frame lost, the frame queue's high-water mark as high in the second half as in the
    first (bounded, not growing), every reply of MIX_JID correct, in its slot and the same as with
    the other traffic left out, ticks run = ticks elapsed. Catches: a tick or a frame path too slow
    for the line (the queue grows until frames are lost or replies are late)."""
    if not allowed(MIX_JID):
        return
    outs = {}
    for busy in (True, False):
        g, res, exp, slots, frames = mix_run(args, busy)
        mode = "busy" if busy else "idle gaps"
        outs[busy] = res.uart
        check(res.uart == exp, f"{mode}: {len(slots)} replies of {MIX_JID} "
                               f"{'as expected' if res.uart == exp else hexs(res.uart) + ' (expected ' + hexs(exp) + ')'}")
        if not busy:
            continue
        n_bytes = len(g.wire_bytes)
        print(f"measured: {n_bytes} bytes over {MIX_CYCLES * MIX_CYCLE / CYCLES_PER_S:.2f} s of line time "
              f"({n_bytes * BYTE_CYCLES / CYCLES_PER_S:.2f} s of bytes, the rest the waits for {MIX_JID}'s replies), "
              f"{frames} frames of other controllers' traffic")
        starts = start_bits(res.edges("TX"))
        pos = 0
        worst = 0
        in_slot = True
        for lo, hi, n in slots:
            mine = starts[pos:pos + n]
            pos += n
            in_slot &= len(mine) == n and mine[0] >= lo and mine[-1] + BYTE_CYCLES <= hi
            worst = max(worst, mine[0] - lo if mine else REPLY_GAP)
        check(in_slot and pos == len(starts), f"every reply in its slot: starts at most {worst:.0f} cycles after the "
                                              f"request (of {REPLY_GAP})")
        half = re.findall(r"_hal_fq_high = 0x([0-9a-fA-F]+)", res.out.split("__HALF__")[0])
        high1 = int(half[-1], 16) if half else -1
        high2 = res.r("hal_fq_high")
        print(f"measured: frame queue high-water mark {high1} bytes in the first half, {high2} in the second (of 256)")
        # Bounded: never more than two of the largest frames (an arm packet of 6, 40 bytes and its
        # 2-byte header) waiting; not growing: the second half's mark above the first's by less
        # than one such frame (the first half need not hold the worst alignment of the traffic).
        big = 40 + 2
        check(0 < high1 <= 2 * big and high2 <= 2 * big and high2 < high1 + big,
              f"frame queue bounded and not growing: {high1} then {high2} bytes (at most {2 * big}, "
              f"the second under {high1 + big})")
        no_loss_check(res, mode)
        ticks_check(g, res, mode)
    check(outs[True] == outs[False], "busy and with idle gaps: the same replies")


def start_bits(edges):
    """Cycles of the start bits in a recorded TX line (idle high, 8N1 at the firmware's 116,279 baud)."""
    bit = CYCLES_PER_S / 116_279
    out = []
    busy_until = -1
    for c, lv in edges:
        if lv == 0 and c >= busy_until:
            out.append(c)
            busy_until = c + 9.5 * bit  # the start bit and 8 data bits; the stop bit is high
    return out


def sc_de_pin(args, vecs):
    """The driver enable (RC5) is high exactly while reply bytes are on the wire: it rises at most
    two bit times before the first start bit of a run of back-to-back bytes and drops after the
    last stop bit of the run, within 700 cycles (TRMT seen on two Timer2 periods of 256 in a row,
    plus an ISR: gpsim, like the chip, sets TRMT during the stop bit); it is never high without
    bytes. Three READs, the first two back to back. Catches: DE never
    raised, DE dropped before the stop bit (at TXIF instead of TRMT)."""
    jid = 3
    g = Gpsim(args, "de-pin", jid)
    g.record("portc5", "DE")
    g.record("portc6", "TX")
    rd = joint_packet(jid, 1, [])
    g.send(rd + rd, BOOT + 1000)
    g.send(rd, BOOT + 40_000)
    g.run_to(BOOT + 80_000)
    res = g.execute()
    check(res.uart == status(jid, 0x20, 360) * 3, f"three READs answered ({len(res.uart)} bytes)")
    bit = CYCLES_PER_S / 116_279
    runs = []
    for c in start_bits(res.edges("TX")):
        if runs and c - runs[-1][1] < 10 * bit + 4:
            runs[-1][1] = c
        else:
            runs.append([c, c])
    de = res.edges("DE")
    highs = []
    for k, (c, lv) in enumerate(de):
        if lv == 1:
            highs.append((c, de[k + 1][0] if k + 1 < len(de) else None))
    check(len(highs) == len(runs) and len(runs) >= 2,
          f"DE high {len(highs)} times for {len(runs)} runs of reply bytes (DE {highs}, runs {runs})")
    for (first, last), (up, down) in zip(runs, highs):
        end = last + 10 * bit
        check(first - 2 * bit <= up <= first, f"DE rises {first - up} cycles before the start bit at {first} (0..{2 * bit:.0f})")
        check(down is not None and end <= down <= end + 700,
              f"DE drops {down - end if down else '?':.0f} cycles after the stop bit ending at {end:.0f} (0..700)")


def sc_rx_overrun(args, vecs):
    """The EUSART overruns (interrupts held off for 5 bytes); the ISR recovers (CREN cleared and set
    again), counts it, and the next request is answered. Catches: the OERR recovery removed."""
    jid = 3
    g = Gpsim(args, "rx-overrun", jid)
    rd = joint_packet(jid, 1, [])
    g.run_to(BOOT + 1000)
    g.lines.append("intcon = 0x60")  # GIE off: bytes pile up in the 2-byte FIFO, the third overruns
    g.send([0x55] * 5, g.cycle + 10)
    g.run_to(g.cycle + 6 * BYTE_CYCLES)
    g.regs("rcsta")
    g.lines.append("intcon = 0xE0")
    g.send(rd, g.cycle + 2000)
    g.run_to(g.cycle + wait_for_reply(len(rd), 8))
    g.regs("_hal_rx_overruns")
    res = g.execute()
    check(res.r("rcsta") & 0x02 != 0, "the EUSART reported the overrun (OERR)")
    check(res.r("hal_rx_overruns") == 1, f"one overrun counted ({res.r('hal_rx_overruns')})")
    check(res.uart == status(jid, 0x20, 360), f"the READ after it is answered ({hexs(res.uart)})")


def sc_watchdog(args, vecs):
    """A hung main loop resets the chip with the bridge stopped: after a WRITE drives the bridge,
    an interrupt storm (Timer1's overflow flag set and enabled, which the ISR does not clear)
    starves the main loop, so nothing kicks the watchdog. The chip must reset, come up with the
    bridge in its stop state and duty 0, and run again. gpsim 0.31 times the PIC18 watchdog from an 18 ms base (the 18F4520's is 4 ms), so
    at 1:8 it expires after about 144 ms, not 32 ms (measured: between 120 and 150 ms after the
    hang); gpsim stops a run at the reset. gpsim leaves RCON.TO set, so the reset is seen in the
    state: at once RD0..3 are inputs (TRISD resets to 1s), then hal_init drives the stop state.
    Catches: the watchdog off, kicked from the ISR."""
    jid = 1
    g = Gpsim(args, "watchdog", jid)
    w = write_packet(jid, 1, 127, 720)
    g.send(w, BOOT + 1000)
    g.run_to(g.cycle + wait_for_reply(len(w), 6) + 5 * 5000)
    g.regs("latd")
    g.lines += ["echo __HANG__", "pie1 = 0x21", "pir1 = 0x01"]  # TMR1IE + RCIE, TMR1IF: a storm
    g.run_to(g.cycle + 250 * 5000)  # gpsim stops the run at the watchdog's reset
    g.lines.append("echo __RESET__")
    g.regs("trisd")
    g.run_to(g.cycle + 5000)  # from the reset on: past this cycle the firmware has started again
    g.regs("latd", "ccpr1l")
    res = g.execute()
    before = re.findall(r"_LATD = 0x([0-9a-fA-F]+)", res.out.split("__HANG__")[0])
    check(bool(before) and int(before[-1], 16) & 0x0F == 0x03, f"the WRITE drives the bridge CW before the hang "
                                                             f"(latd {before[-1] if before else '?'})")
    check("WDT expired" in res.out, "gpsim reports the watchdog's reset")
    at_reset = re.findall(r"_TRISD = 0x([0-9a-fA-F]+)", res.out.split("__RESET__")[-1])
    check(bool(at_reset) and int(at_reset[0], 16) & 0x0F == 0x0F,
          f"at the reset RD0..3 are inputs: the bridge is no longer driven (trisd {at_reset[0] if at_reset else '?'})")
    check(res.r("latd") & 0x0F == 0x0A and res.r("ccpr1l") == 0,
          f"after the reset the firmware ran hal_init again (a reset leaves LATD as it was): bridge stop, "
          f"duty 0 (latd {res.r('latd'):#x}, ccpr1l {res.r('ccpr1l')})")
    check(res.uart == status(jid, 0), f"the WRITE acknowledged ({hexs(res.uart)})")


def sc_counter_ccw(args, vecs):
    """CCW pulses on RA4 (Timer0, 8-bit with its carry): 1,153 and 11,528 pulses (several carries)
    give positions below zero. Catches: a dead CCW counter, a lost carry."""
    jid = 1
    for count in (1153, 11528):
        g = Gpsim(args, f"counter-ccw-{count}", jid)
        start = BOOT + 2000
        end = g.pulses(start, count, pin="porta4", name="ccw")
        rd = joint_packet(jid, 1, [])
        g.send(rd, end + 3 * 5000)
        g.run_to(g.cycle + wait_for_reply(len(rd), 8))
        res = g.execute()
        pos = counts_to_units(jid, -count)
        exp = status(jid, 0x20, pos)
        check(res.uart == exp, f"{count} CCW pulses -> READ {hexs(res.uart)} (expected position {pos}: {hexs(exp)})")


SCENARIOS = {
    "uart-read": sc_uart_read, "uart-write-reply": sc_uart_write_reply, "bad-checksum": sc_bad_checksum,
    "arm-packet": sc_arm_packet, "counter-read": sc_counter_read, "counter-wrap": sc_counter_wrap,
    "write-drive": sc_write_drive, "write-goal-stop": sc_write_goal_stop, "pwm-frequency": sc_pwm_frequency,
    "isr-timing": sc_isr_timing, "burst-joint": sc_burst_joint, "burst-arm": sc_burst_arm,
    "de-pin": sc_de_pin, "line-budget": sc_line_budget, "line-mix": sc_line_mix, "watchdog": sc_watchdog, "rx-overrun": sc_rx_overrun, "counter-ccw": sc_counter_ccw,
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--gpsim", default="gpsim")
    ap.add_argument("--firmware", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--vectors", required=True)
    ap.add_argument("--ids", help="controllers to use, e.g. '1 3' (default all 12): a quicker subset")
    ap.add_argument("scenario", choices=sorted(SCENARIOS))
    a = ap.parse_args()
    if a.ids:
        ONLY.clear()
        ONLY.update(int(x) for x in a.ids.split())
    for jid in sorted(ONLY):
        cod = os.path.join(a.firmware, f"joint{jid}.cod")
        if not os.path.exists(cod):
            fail(f"{cod} missing: the firmware was not built (scripts/pic-toolchain, scripts/build-firmware)")
    SCENARIOS[a.scenario](a, read_vectors(a.vectors))
    if failures:
        print(f"{len(failures)} check(s) failed")
        sys.exit(1)
    print("all checks passed")


if __name__ == "__main__":
    main()
