#!/usr/bin/python3
"""ports/can/fsa_cap.dbc against the C codec, with canmatrix.

    check_dbc.py BUILD_DIR     (scripts/check-dbc.sh runs it with Debian's
                                python3 and python3-canmatrix)

Frames come from the C encoder (BUILD_DIR/hil/fsa-cap-sender --emit, a
varying sequence and edge messages: range limits, saturation, STOP frames,
every flag); the C decoder's view comes from fsa-can-monitor --log --out.
The DBC itself: the frame's ID, size, cycle time and signal set, and its
signals covering the 64 payload bits exactly once. For every frame:
canmatrix's decoding through the DBC must give the same counter, cap,
accelerations, flags and reason as the C decoder (exactly: the C side's
printed decimals against canmatrix's Decimal scaling); the DBC's CRC
signal must be AUTOSAR E2E Profile 1's CRC (CRC-8 poly 0x1D, start and
XOR 0x00) over the data ID and bytes 1..7; each
physical value must lie in its signal's DBC range and convert back to the
same raw value (phys2raw); and canmatrix's encoding of those raw values
must give the same 8 bytes back. The last line is
"dbc: N passed, N failed".
"""
import csv
import decimal
import logging
import os
import subprocess
import sys
import tempfile

# canmatrix warns on import about the formats whose optional modules
# (ldf, xls, xlsx) Debian does not pull in; only the DBC reader is used.
logging.getLogger("canmatrix").setLevel(logging.ERROR)
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402

FLAGS = ["Stop", "Overspeed", "Truncated", "UnknownAhead", "StaleTerrain",
         "EmptyAhead", "StalePose", "Plan"]
DATA_ID = 0x0FA5  # the E2E data ID the sender uses (FSA_CAPFRAME_DEFAULT_DATA_ID)

passed = 0
failed = 0


def check(ok, what):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        print("dbc: FAIL:", what)


def crc8_p01(data):
    """AUTOSAR E2E Profile 1's CRC as the DBC comment states it: CRC-8
    SAE J1850 polynomial 0x1D, MSB first, start value 0x00 and final XOR
    0x00 (SWS_E2E_00083); written from the definition, not from
    src/e2e.c, so that it checks the C code."""
    crc = 0x00
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


def bit_owners(frame):
    """For each of the frame's payload bits, the signals that cover it
    (through canmatrix's own packing: each signal alone set to all ones)."""
    owners = [[] for _ in range(8 * frame.size)]
    for s in frame.signals:
        ones = -1 if s.is_signed else (1 << s.size) - 1
        word = int.from_bytes(bytes(frame.encode({s.name: ones})), "little")
        for k in range(8 * frame.size):
            if word >> k & 1:
                owners[k].append(s.name)
    return owners


def main():
    build = sys.argv[1]
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    db = canmatrix.formats.loadp_flat(os.path.join(root, "ports/can/fsa_cap.dbc"))
    msg = db.frame_by_name("FSA_CAP")
    check(msg is not None and len(db.frames) == 1, "one frame, FSA_CAP")
    if msg is None:
        print("dbc: %d passed, %d failed" % (passed, failed))
        return 1
    check(msg.arbitration_id.id == 0x3A0 and msg.size == 8 and not msg.arbitration_id.extended,
          "FSA_CAP: ID 0x3A0, 8 bytes, standard")
    check(msg.cycle_time == 20, "cycle time 20 ms (GenMsgCycleTime)")
    check(sorted(s.name for s in msg.signals) ==
          sorted(["CRC", "AliveCounter", "Reason", "Cap", "SddMin", "SddMax"] + FLAGS),
          "signal set")
    owners = bit_owners(msg)
    check(all(len(o) == 1 for o in owners),
          "every payload bit in exactly one signal: %s" %
          [(k, o) for k, o in enumerate(owners) if len(o) != 1])
    check(crc8_p01(b"123456789") == 0x37, "CRC-8 poly 0x1D, start 0, XOR 0: check value 0x37")
    dbc_text = open(os.path.join(root, "ports/can/fsa_cap.dbc")).read()
    check("AUTOSAR E2E Profile 1" in dbc_text and "start value 0x00 and final XOR 0x00" in dbc_text,
          "the DBC names the profile and its CRC settings")
    sender = os.path.join(build, "hil", "fsa-cap-sender")
    monitor = os.path.join(build, "fsa-can-monitor")
    frames = subprocess.run([sender, "--emit", "120"], check=True, capture_output=True,
                            text=True).stdout.split()
    edges = ["65.535,-20.48,20.47,0,0", "1000,-1000,1000,255,14", "0,0,0,1,8",
             "3.2,-25,-21,2,7", "nan,0,0,0,0", "1,2,1,0,0", "0.0005,-0.005,0.005,64,10",
             "12.3456,-7.891,-0.001,6,1", "4,-1,1,1,3"]
    for i, e in enumerate(edges):
        frames += subprocess.run([sender, "--emit", "1", "--first", str(i), "--msg", e],
                                 check=True, capture_output=True, text=True).stdout.split()
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "a.log")
        out = os.path.join(tmp, "a.csv")
        with open(log, "w") as f:
            for i, fr in enumerate(frames):
                f.write("(%010d.%06d) vcan0 %s\n" % (1700000000 + i // 50, (i % 50) * 20000, fr))
        # the monitor flags the edge frames' counter jumps: only its CSV is used
        subprocess.run([monitor, "--log", log, "--out", out, "-q"], capture_output=True)
        with open(out) as f:
            rows = list(csv.DictReader(f))
    check(len(rows) == len(frames), "monitor decoded every frame")
    for fr, row in zip(frames, rows):
        can_id, data_hex = fr.split("#")
        data = bytes.fromhex(data_hex)
        check(int(can_id, 16) == msg.arbitration_id.id and len(data) == msg.size,
              "%s: the DBC's ID and size" % fr)
        check(row["counter"] != "", "%s: C decoder accepted it" % fr)
        if row["counter"] == "" or len(data) != msg.size:
            continue
        d = msg.decode(data)
        raw = {n: v.raw_value for n, v in d.items()}
        phys = {n: v.phys_value for n, v in d.items()}
        c = {"AliveCounter": decimal.Decimal(row["counter"]),
             "Cap": decimal.Decimal(row["cap_mps"]),
             "SddMin": decimal.Decimal(row["sdd_min_mps2"]),
             "SddMax": decimal.Decimal(row["sdd_max_mps2"]),
             "Reason": decimal.Decimal(row["reason"])}
        for k, n in enumerate(FLAGS):
            c[n] = decimal.Decimal(int(row["flags"]) >> k & 1)
        c["CRC"] = decimal.Decimal(crc8_p01(bytes([DATA_ID & 0xFF, DATA_ID >> 8]) + data[1:]))
        differ = ["%s: DBC %s, C %s" % (n, phys.get(n), c[n])
                  for n in sorted(c) if phys.get(n) != c[n]]
        check(sorted(phys) == sorted(c) and not differ,
              "%s: canmatrix vs C decoder (CRC: vs E2E P01): %s" % (fr, differ))
        bad = ["%s = %s not in [%s, %s] or raw %s -> %s" %
               (s.name, phys[s.name], s.min, s.max, raw[s.name], s.phys2raw(phys[s.name]))
               for s in msg.signals
               if not (s.min <= phys[s.name] <= s.max) or s.phys2raw(phys[s.name]) != raw[s.name]]
        check(not bad, "%s: in the DBC ranges, phys2raw gives the raw values back: %s" % (fr, bad))
        again = bytes(msg.encode({s.name: s.phys2raw(phys[s.name]) for s in msg.signals}))
        check(again == data, "%s: canmatrix re-encodes the same bytes (%s)" % (fr, again.hex()))
    print("dbc: %d frames (%d edge messages) compared, canmatrix %s" %
          (len(frames), len(edges), os.environ.get("CANMATRIX_VERSION", canmatrix.__version__)))
    print("dbc: %d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
