#!/usr/bin/env python3
"""Print flash and RAM use of a gplink map file: `fw_size.py FILE.map NAME`.

Flash = sum of code/romdata sections below the config words (0x300000); RAM = sum of udata/
idata sections (file registers 0x000-0x5FF on the PIC18F4520). Limits: 32,768 and 1,536 bytes."""
import re
import sys

FLASH, RAM = 32768, 1536
path, name = sys.argv[1], sys.argv[2]
flash = ram = 0
in_table = False
for line in open(path, errors="replace"):
    # gplink's section table: "Name  Type  Address  Location  Size(Bytes)"
    m = re.match(r"^\s*(\S+)\s+(code|romdata|udata|idata|absdata)\s+0x([0-9a-fA-F]+)\s+(program|data)\s+0x([0-9a-fA-F]+)", line)
    if not m:
        continue
    sec, kind, addr, loc, size = m.group(1), m.group(2), int(m.group(3), 16), m.group(4), int(m.group(5), 16)
    if loc == "program" and addr < 0x300000:
        flash += size
    elif loc == "data" and addr < 0x600:
        ram += size
if flash == 0:
    sys.exit(f"fw_size.py: no program sections found in {path}")
print(f"{name}: flash {flash} of {FLASH} bytes ({100.0 * flash / FLASH:.1f} %), "
      f"RAM {ram} of {RAM} bytes ({100.0 * ram / RAM:.1f} %)")
if flash > FLASH or ram > RAM:
    sys.exit(f"fw_size.py: {name} does not fit the PIC18F4520")
