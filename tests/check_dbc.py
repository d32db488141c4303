#!/usr/bin/env python3
"""ports/can/fsa_cap.dbc against the C codec, with cantools.

    check_dbc.py BUILD_DIR     (scripts/check-dbc.sh runs it in a venv)

Frames come from the C encoder (BUILD_DIR/hil/fsa-cap-sender --emit, a
varying sequence and edge messages: range limits, saturation, STOP frames,
every flag); the C decoder's view comes from fsa-can-monitor --log --out.
For every frame, cantools' decoding through the DBC must give the same
counter, cap, accelerations, flags and reason, and cantools' encoding of
those values must give the same 8 bytes back. The last line is
"dbc: N passed, N failed".
"""
import csv
import os
import subprocess
import sys
import tempfile

import cantools

FLAGS = ["Stop", "Overspeed", "Truncated", "UnknownAhead", "StaleTerrain",
         "EmptyAhead", "StalePose", "Plan"]

passed = 0
failed = 0


def check(ok, what):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        print("dbc: FAIL:", what)


def main():
    build = sys.argv[1]
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    db = cantools.database.load_file(os.path.join(root, "ports/can/fsa_cap.dbc"), strict=True)
    msg = db.get_message_by_name("FSA_CAP")
    check(msg.frame_id == 0x3A0 and msg.length == 8 and not msg.is_extended_frame,
          "FSA_CAP: ID 0x3A0, 8 bytes, standard")
    check(msg.cycle_time == 20, "cycle time 20 ms")
    check(sorted(s.name for s in msg.signals) ==
          sorted(["CRC", "AliveCounter", "Reason", "Cap", "SddMin", "SddMax"] + FLAGS),
          "signal set")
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
        data = bytes.fromhex(fr.split("#")[1])
        d = msg.decode(data, decode_choices=False)
        check(row["counter"] != "", "%s: C decoder accepted it" % fr)
        if row["counter"] == "":
            continue
        flags = sum(int(d[n]) << k for k, n in enumerate(FLAGS))
        same = (d["AliveCounter"] == int(row["counter"]) and
                abs(d["Cap"] - float(row["cap_mps"])) < 1e-9 and
                abs(d["SddMin"] - float(row["sdd_min_mps2"])) < 1e-9 and
                abs(d["SddMax"] - float(row["sdd_max_mps2"])) < 1e-9 and
                flags == int(row["flags"]) and d["Reason"] == int(row["reason"]))
        check(same, "%s: cantools %s vs C %s" % (fr, d, row))
        try:
            again = msg.encode(d, strict=True)
        except cantools.database.errors.EncodeError as e:
            again = str(e)
        check(again == data, "%s: cantools re-encodes the same bytes (%s)" % (fr, again))
    print("dbc: %d frames (%d edge messages) compared, cantools %s" %
          (len(frames), len(edges), cantools.__version__))
    print("dbc: %d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
