#!/usr/bin/python3
"""An AUTOSAR E2E Profile 1 checker for candump logs, independent of the C
code (src/e2e.c, src/capframe.c): written from the profile's definition.

    check_e2e_p01.py LOG [--id 0x3A0] [--data-id 0x0FA5]

Profile 1 with data ID mode BOTH, CRC offset 0, counter offset 8, data
length 64 bits (AUTOSAR SWS E2E Library / PRS E2E protocol):
  CRC   CRC-8, polynomial x^8 + x^4 + x^3 + x^2 + 1 (0x1D), start value
        0x00, final XOR 0x00 (SWS_E2E_00083), over the data ID's low byte,
        its high byte, then bytes 1..7; compared with byte 0.
  count the low nibble of byte 1, 0..14 (15: refused); the receiver's
        E2E_P01Check called once per received frame with
        MaxDeltaCounterInit 1: each call first widens MaxDeltaCounter by 1
        (up to 14); after a good CRC the first frame is INITIAL; then the
        step from the last valid counter (mod 15) is 0: REPEATED, 1: OK,
        up to MaxDeltaCounter: OKSOMELOST (frames lost), beyond:
        WRONGSEQUENCE (resynchronising on it, as with SyncCounterInit 1).
Rejected: WRONGCRC, counter 15, REPEATED, WRONGSEQUENCE, a DLC other than 8.
The CRC here is table-driven, the table built by polynomial long division
(C uses a bitwise shift register). Prints each rejection (at most 20) and
the line "p01: N frames, R rejected (crc C, counter15 F, repeated P,
sequence S, dlc D), L OKSOMELOST"; exit 0 if R == 0, L == 0 and N > 0.
"""
import re
import sys

POLY = 0x11D  # x^8 + x^4 + x^3 + x^2 + 1


def remainder_of_byte(b):
    """(b * x^8) mod POLY by long division."""
    v = b << 8
    for bit in range(15, 7, -1):
        if v >> bit & 1:
            v ^= POLY << (bit - 8)
    return v


TABLE = [remainder_of_byte(b) for b in range(256)]


def p01_crc(data_id, payload):
    crc = 0x00  # start value
    for b in bytes([data_id & 0xFF, data_id >> 8]) + payload:
        crc = TABLE[crc ^ b]
    return crc ^ 0x00  # final XOR


LINE = re.compile(r"^\((\d+)\.(\d+)\)\s+(\S+)\s+([0-9A-Fa-f]+)#([0-9A-Fa-f]*)\s*$")


def main(argv):
    path = argv[1]
    can_id, data_id = 0x3A0, 0x0FA5
    for i, a in enumerate(argv):
        if a == "--id":
            can_id = int(argv[i + 1], 0)
        elif a == "--data-id":
            data_id = int(argv[i + 1], 0)
    assert p01_crc(0, b"") == 0 and TABLE[1] == 0x1D
    n = 0
    bad = {"crc": 0, "counter15": 0, "repeated": 0, "sequence": 0, "dlc": 0}
    last = None      # LastValidCounter, None while waiting for first data
    max_delta = 0    # MaxDeltaCounter
    lost = 0
    shown = 0
    with open(path) as f:
        for ln, line in enumerate(f, 1):
            m = LINE.match(line)
            if not m or int(m.group(4), 16) != can_id:
                continue
            data = bytes.fromhex(m.group(5))
            n += 1
            why = None
            if len(data) != 8:
                why = "dlc"
            else:
                max_delta = min(max_delta + 1, 14)
                c = data[1] & 0x0F
                if c == 15:
                    why = "counter15"
                elif p01_crc(data_id, data[1:]) != data[0]:
                    why = "crc"
                elif last is None:
                    last, max_delta = c, 1          # INITIAL
                else:
                    step = (c - last) % 15
                    if step == 0:
                        why = "repeated"
                    elif step <= max_delta:
                        lost += step > 1            # OK or OKSOMELOST
                        last, max_delta = c, 1
                    else:
                        why = "sequence"
                        last, max_delta = c, 1
            if why:
                bad[why] += 1
                if shown < 20:
                    print("p01: %s:%d: %s: %s" % (path, ln, why, line.strip()))
                shown += 1
    r = sum(bad.values())
    print("p01: %d frames, %d rejected (crc %d, counter15 %d, repeated %d, sequence %d, dlc %d), "
          "%d OKSOMELOST" % (n, r, bad["crc"], bad["counter15"], bad["repeated"], bad["sequence"],
                             bad["dlc"], lost))
    return 0 if r == 0 and lost == 0 and n > 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
