"""Protocol 2.0 packets worked out independently of armkit, for the CLI tests' scripts.

The CRC-16 is the e-manual's bit-by-bit rule (docs/en/dxl/protocol2.md, "CRC": polynomial
0x8005, initial value 0, not reflected), not the library's table. Imported by the tests' Python
(PYTHONPATH is this folder); run as a script, it prints the packets "ID INSTR P1 P2 ..." given
as arguments as hex lines (arm-send --input hex reads them).
"""
import sys


def crc16(data):
    crc = 0
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x8005) if crc & 0x8000 else (crc << 1)
            crc &= 0xFFFF
    return crc


def packet(ident, instr, params=()):
    """An instruction packet without byte stuffing (the tests' parameters need none)."""
    body = bytes([0xFF, 0xFF, 0xFD, 0x00, ident]) + (len(params) + 3).to_bytes(2, "little")
    body += bytes([instr]) + bytes(params)
    return body + crc16(body).to_bytes(2, "little")


if __name__ == "__main__":
    for spec in sys.argv[1:]:
        ident, instr, *params = [int(x, 0) for x in spec.split()]
        print(packet(ident, instr, params).hex(" "))
