#!/usr/bin/python3
"""make demo's picture data: the replayed cap along the drive.

    demo_track.py LCMPY DRIVE_LOG STATUS_CSV TRACK_OUT VARS_OUT

Reads the drive's poses with the Python LCM types (lcm-gen --python into
LCMPY; decoding needs only struct) and fsa-replay's status CSV; writes
TRACK_OUT: "x y cap t_s reason" per control tick (the position of the
newest pose at the tick), and VARS_OUT: gnuplot assignments naming the
reasons that occur (names from governor_status_t's constants).
"""
import csv
import struct
import sys


def log_events(path):
    with open(path, "rb") as f:
        blob = f.read()
    i = 0
    while i + 28 <= len(blob):
        _sync, _num, _ts, clen, dlen = struct.unpack_from(">IqqII", blob, i)
        i += 28
        if i + clen + dlen > len(blob):
            break
        yield blob[i:i + clen].decode(), blob[i + clen:i + clen + dlen]
        i += clen + dlen


def main(argv):
    sys.path.insert(0, argv[1])
    from fsa_lcm import governor_status_t, pose_t  # generated
    names = {getattr(governor_status_t, n): n[len("REASON_"):].lower()
             for n in dir(governor_status_t) if n.startswith("REASON_")}
    poses = []
    for ch, data in log_events(argv[2]):
        if ch == "FSA_POSE":
            p = pose_t.decode(data)
            poses.append((p.utime, p.position[0], p.position[1]))
    poses.sort()
    seen = []
    with open(argv[3]) as f, open(argv[4], "w") as out:
        rows = list(csv.DictReader(f))
        t0 = int(rows[0]["t_us"])
        k = -1
        for r in rows:
            t = int(r["t_us"])
            while k + 1 < len(poses) and poses[k + 1][0] <= t:
                k += 1
            if k < 0:
                continue
            reason = int(r["reason"])
            if reason not in seen:
                seen.append(reason)
            out.write("%.3f %.3f %s %.3f %d\n" % (poses[k][1], poses[k][2], r["cap"],
                                                  (t - t0) * 1e-6, reason))
    seen.sort()
    with open(argv[5], "w") as v:
        v.write('reasons = "%s"\n' % " ".join(str(r) for r in seen))
        for r in seen:
            v.write('name%d = "%s"\n' % (r, names.get(r, "?")))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
