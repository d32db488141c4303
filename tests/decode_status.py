#!/usr/bin/python3
"""Decode fsa-governor's status messages from an LCM log with the Python
types lcm-gen --python generates (package fsa_lcm), as a Python user would:
no LCM Python module, no C header, only the .lcm files' constants.

    decode_status.py PYDIR LOG [CHANNEL]   (PYDIR: lcm-gen --ppath output;
                                            CHANNEL default FSA_STATUS)

Checks that governor_status_t names every value of its enumerated fields
(each decoded reason, plane, model and CAN state is one of its constants,
each flag bit one of its FLAG_*, each nonzero rejection index a REJ_*), and
prints one line per status message:
    utime cap sdd_min sdd_max REASON_x PLANE_x MODEL_x CAN_x FLAG_a|FLAG_b rej:REJ_a=n,...
(numbers %.17g, "-" for no flag or no rejection), then
"status-py: N messages, M failed". Exit 0 if N > 0 and M == 0.
"""
import struct
import sys


def log_events(path):
    """(channel, data) of every event of an LCM log file (the log format:
    sync word 0xEDA1DA01, event number, timestamp, channel and data
    lengths, big endian; then the channel name and the data)."""
    with open(path, "rb") as f:
        blob = f.read()
    i = 0
    while i + 28 <= len(blob):
        sync, _num, _ts, clen, dlen = struct.unpack_from(">IqqII", blob, i)
        if sync != 0xEDA1DA01:
            raise ValueError("%s: bad sync word at byte %d" % (path, i))
        i += 28
        if i + clen + dlen > len(blob):
            break  # a truncated last event
        channel = blob[i:i + clen].decode()
        yield channel, blob[i + clen:i + clen + dlen]
        i += clen + dlen


def constants(cls, prefix):
    return {getattr(cls, n): n for n in dir(cls) if n.startswith(prefix)}


def main(argv):
    sys.path.insert(0, argv[1])
    from fsa_lcm import governor_status_t as S  # noqa: E402 (generated)
    channel = argv[3] if len(argv) > 3 else "FSA_STATUS"
    reasons, planes = constants(S, "REASON_"), constants(S, "PLANE_")
    models, cans = constants(S, "MODEL_"), constants(S, "CAN_")
    flags = constants(S, "FLAG_")
    rejs = {v: k for v, k in constants(S, "REJ_").items() if k != "REJ_COUNT"}
    n = failed = 0
    for ch, data in log_events(argv[2]):
        if ch != channel:
            continue
        m = S.decode(data)
        n += 1
        bad = []
        if m.reason not in reasons:
            bad.append("reason %d has no constant" % m.reason)
        if m.binding_plane not in planes:
            bad.append("binding_plane %d has no constant" % m.binding_plane)
        if m.model not in models:
            bad.append("model %d has no constant" % m.model)
        if m.can_state not in cans:
            bad.append("can_state %d has no constant" % m.can_state)
        known = 0
        for v in flags:
            known |= v
        if m.flags & ~known:
            bad.append("flag bits 0x%x have no constant" % (m.flags & ~known))
        for k, c in enumerate(m.rejected):
            if c and k not in rejs:
                bad.append("rejected[%d] has no constant" % k)
        if bad:
            failed += 1
            print("status-py: FAIL:", "; ".join(bad))
        fl = "|".join(flags[v] for v in sorted(flags) if m.flags & v) or "-"
        rj = ",".join("%s=%d" % (rejs.get(k, "?"), c) for k, c in enumerate(m.rejected) if c) or "-"
        print("%d %.17g %.17g %.17g %s %s %s %s %s rej:%s" % (
            m.utime, m.cap, m.sdd_min, m.sdd_max, reasons.get(m.reason, "?"),
            planes.get(m.binding_plane, "?"), models.get(m.model, "?"), cans.get(m.can_state, "?"),
            fl, rj))
    print("status-py: %d messages, %d failed" % (n, failed))
    return 0 if n > 0 and failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
