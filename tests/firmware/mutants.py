#!/usr/bin/env python3
"""Every gpsim test must fail on the firmware fault it names: build each fault into a copy of
firmware/ (a mutant), run the one gpsim scenario that names it, and expect that scenario to fail.

Usage: mutants.py --toolchain DIR --gpsim PATH --work DIR --vectors FILE [--jobs N] [NAME ...]

A mutant is one exact text replacement in one source file; the old text must occur exactly once,
so a mutant that no longer applies (the source moved on) fails loudly instead of testing the
unchanged firmware. A mutant that does not build fails too. Runs --jobs mutants at a time (default
2: the build machines have two cores).
"""
import argparse
import concurrent.futures
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.dirname(os.path.dirname(HERE))

# (name, scenario that must fail, file under firmware/, old text, new text). Each runs with only
# the controllers of MUTANT_IDS (gpsim_test.py --ids), so the whole set stays within minutes.
MUTANTS = [
    ("broadcast-write-ignored", "uart-write-reply", "core/fw_joint.c",
     "            if (err == 0u) {\n                fw_exec_write(j, b[5], b[6],",
     "            if (err == 0u && !broadcast) {\n                fw_exec_write(j, b[5], b[6],"),
    ("arm-slots-ignored", "burst-arm", "core/fw_joint.c",
     "if (a->running && a->active && a->cur == a->mine) {",
     "if (a->running && a->active) {"),
    ("arm-slot-never-waits", "arm-packet", "core/fw_joint.c",
     "if ((int16_t)(j->now - j->arm.deadline) >= 0) {",
     "if (1) {"),
    ("de-never-raised", "de-pin", "port/pic18f4520/hal_pic18f4520.c",
     "            LATC |= DE_PIN; /* before",
     "            /* mutant: no DE */ /* before"),
    ("de-dropped-at-txif", "de-pin", "port/pic18f4520/hal_pic18f4520.c",
     "            PIE1 &= (uint8_t)~PIE1_TXIE;",
     "            PIE1 &= (uint8_t)~PIE1_TXIE;\n            LATC &= (uint8_t)~DE_PIN; /* mutant: last byte still shifting */"),
    ("oerr-recovery-removed", "rx-overrun", "port/pic18f4520/hal_pic18f4520.c",
     "        } else if (RCSTA & RCSTA_OERR) {",
     "        } else if (0) {"),
    ("tick-lost", "burst-joint", "port/pic18f4520/hal_pic18f4520.c",
     "        tick_next = (uint16_t)(tick_next + TICK_T3_COUNTS);",
     "        tick_next = (uint16_t)(t3 + TICK_T3_COUNTS); /* mutant: the next tick counted from now, as a flag */"),
    ("replies-dropped-when-tx-full", "burst-joint", "core/fw_app.c",
     " && fw_uart_tx_room(j) >= FW_REPLIES_PER_FRAME_MAX &&",
     " &&"),
    ("parser-twice-as-slow", "line-budget", "port/pic18f4520/hal_pic18f4520.c",
     "            rx_seen = 1;\n",
     "            rx_seen = 1;\n            for (k = 0; k < 24u; ++k) { /* mutant: the step's cost again */\n"
     "                __asm nop __endasm;\n            }\n"),
    ("others-dropped-during-slots", "burst-arm", "port/pic18f4520/hal_pic18f4520.c",
     "                        if (rx_listen || fq_arms_in != fq_arms_out ||",
     "                        if (fq_arms_in != fq_arms_out || /* mutant: rx_listen ignored */"),
    ("others-frames-queued", "line-mix", "port/pic18f4520/hal_pic18f4520.c",
     "                        if (rx_listen || fq_arms_in != fq_arms_out ||",
     "                        if (1 || rx_listen || fq_arms_in != fq_arms_out || /* mutant */"),
    ("frame-completion-by-calls", "line-mix", "port/pic18f4520/hal_pic18f4520.c",
     "                    if (r == DC_DONE && fq_mirror && (rx_parser.buf[0]",
     "                    if (0 && r == DC_DONE && fq_mirror && (rx_parser.buf[0]"),
    ("isr-slow", "isr-timing", "port/pic18f4520/hal_pic18f4520.c",
     "            rx_seen = 1;\n",
     "            rx_seen = 1;\n            for (k = 0; k < 60u; ++k) { /* mutant */\n"
     "                __asm nop __endasm;\n            }\n"),
    ("ccw-counter-dead", "counter-ccw", "port/pic18f4520/hal_pic18f4520.c",
     "    return (uint16_t)(((uint16_t)hi << 8) | lo);",
     "    return (uint16_t)(hi & 0u & lo); /* mutant: dead CCW counter */"),
    ("ccw-carry-lost", "counter-ccw", "port/pic18f4520/hal_pic18f4520.c",
     "        ccw_high++;",
     "        /* mutant: carry lost */"),
    ("cw-counter-8-bit", "counter-read", "port/pic18f4520/hal_pic18f4520.c",
     "    return (uint16_t)(((uint16_t)TMR1H << 8) | lo);",
     "    return lo; /* mutant: TMR1H dropped */"),
    ("cw-counter-15-bit", "counter-wrap", "port/pic18f4520/hal_pic18f4520.c",
     "    return (uint16_t)(((uint16_t)TMR1H << 8) | lo);",
     "    return (uint16_t)(((uint16_t)(TMR1H & 0x7Fu) << 8) | lo); /* mutant: wraps at 32768 */"),
    ("read-without-position", "uart-read", "core/dc_proto.c",
     "    out[3] = with_pos ? 4u : 2u;",
     "    out[3] = 2u; /* mutant */"),
    ("checksum-ignored", "bad-checksum", "core/dc_step_body.h",
     "DC_P->cks_ok = (uint8_t)((uint8_t)(DC_P->sum + v) == 0xFFu);",
     "DC_P->cks_ok = 1; /* mutant */"),
    ("bridge-halves-swapped", "write-drive", "port/pic18f4520/hal_pic18f4520.c",
     "    LATD = (uint8_t)((LATD & 0xF0u) | (pins & 0x0Fu));",
     "    LATD = (uint8_t)((LATD & 0xF0u) | (uint8_t)(((pins << 2) | (pins >> 2)) & 0x0Fu)); /* mutant */"),
    ("no-stop-at-goal", "write-goal-stop", "core/fw_joint.c",
     "    if (sp == goal_q8 && ae <= j->deadband) {",
     "    if (0) { /* mutant */"),
    ("watchdog-off", "watchdog", "port/pic18f4520/main.c",
     "#pragma config WDT = ON, WDTPS = 8",
     "#pragma config WDT = OFF, WDTPS = 8 /* mutant */"),
    ("pwm-9-bit", "pwm-frequency", "port/pic18f4520/hal_pic18f4520.c",
     "    PR2 = 255;",
     "    PR2 = 127; /* mutant */"),
]


MUTANT_IDS = "1 3 4 11"  # the fixed controllers of the scenarios, and the arm-packet vectors' 4 and 11


def run_mutant(m, a):
    name, scenario, rel, old, new = m
    root = os.path.join(a.work, name)
    src = os.path.join(root, "firmware")
    out = os.path.join(root, "out")
    shutil.rmtree(root, ignore_errors=True)
    shutil.copytree(os.path.join(TOP, "firmware"), src)
    path = os.path.join(src, rel)
    text = open(path).read()
    n = text.count(old)
    if n != 1:
        return name, False, f"the text to mutate occurs {n} times in firmware/{rel} (must be once)"
    open(path, "w").write(text.replace(old, new))
    b = subprocess.run([os.path.join(TOP, "scripts", "build-firmware"), "--toolchain", a.toolchain, "--src", src,
                        "--out", out, "--ids", MUTANT_IDS], stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    if b.returncode != 0:
        return name, False, "does not build:\n" + b.stdout.decode(errors="replace")[-2000:]
    t = subprocess.run([sys.executable, os.path.join(HERE, "gpsim_test.py"), "--gpsim", a.gpsim, "--firmware", out,
                        "--work", os.path.join(root, "gpsim"), "--vectors", a.vectors, "--ids", MUTANT_IDS, scenario],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=900)
    log = t.stdout.decode(errors="replace")
    first = next((l for l in log.splitlines() if l.startswith("FAIL")), "")
    if t.returncode == 0:
        return name, False, f"NOT caught: {scenario} passes with it"
    return name, True, f"caught by {scenario}: {first[:160]}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--toolchain", required=True)
    ap.add_argument("--gpsim", default="gpsim")
    ap.add_argument("--work", required=True)
    ap.add_argument("--vectors", required=True)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("names", nargs="*")
    a = ap.parse_args()
    a.work = os.path.abspath(a.work)
    chosen = [m for m in MUTANTS if not a.names or m[0] in a.names]
    if a.names and len(chosen) != len(a.names):
        raise SystemExit(f"unknown mutant in {a.names}; known: {[m[0] for m in MUTANTS]}")
    bad = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        for name, ok, msg in ex.map(lambda m: run_mutant(m, a), chosen):
            print(f"{'ok:  ' if ok else 'FAIL:'} mutant {name}: {msg}", flush=True)
            bad += not ok
    print(f"{len(chosen) - bad} of {len(chosen)} mutants caught")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
