#!/usr/bin/env python3
"""Classify fsa-drive's FSA violations (issue 16; docs/results.md section 9).

    scripts/closedloop-classify.py RUN.csv [RUN.csv ...]

Reads fsa-drive's per-tick CSVs (--csv). A violation *episode* is a run of
exact-model violation ticks (viol_exact) less than 0.1 s apart; each is
classified by its first tick, against the frame being obeyed then
(frame_cap_mps, sdd_min_mps2, sdd_max_mps2, flags) and the true terrain's
FSA at the vehicle's state (exact_lo_mps2 / exact_hi_mps2: the slice the
check used, NaN above the FSA's top; exact_vtop_mps: the top speed):

  G  the frame promised what the truth here does not allow: its cap above
     the true top speed, or its interval past the true slice on the side
     the vehicle left it (by more than 0.05 m/s^2 or 0.05 m/s). Split by
     size: Gs within the check's tolerance (0.3 m/s^2; 5 % of the top
     speed), G beyond it.
  O  overspeed braking: in the 0.3 s before, the vehicle was over its
     frame's cap and an OVERSPEED frame asked for at least 1 m/s^2 less
     braking than the true FSA allowed where the vehicle was.
  T  the vehicle over its frame's cap, the frames' braking not short of
     the truth's: the cap fell faster than the vehicle could follow.
  W  a wheel was unloaded (n_min <= 1e-3) the tick before: a rigid-body
     transient after a lift-off, not a quasi-static state.
  P  the plant outside a frame that was inside the truth, wheels loaded.

Prints one line per CSV (ticks, episodes, per class episodes/ticks, and
where a wheel first reached zero load), then the totals.
"""
import collections
import csv
import math
import sys

CLASSES = ("G", "Gs", "O", "T", "W", "P")


def num(row, key):
    return float(row[key])


def classify(rows, i):
    r = rows[i]
    v, sdd, cap = num(r, "speed_mps"), num(r, "sdd_mps2"), num(r, "frame_cap_mps")
    smin, smax = num(r, "sdd_min_mps2"), num(r, "sdd_max_mps2")
    lo, hi, vtop = num(r, "exact_lo_mps2"), num(r, "exact_hi_mps2"), num(r, "exact_vtop_mps")
    if math.isnan(lo):
        if cap > vtop + 0.05:
            return "G" if cap > 1.05 * vtop else "Gs"
    else:
        gap = smax - hi if sdd > hi else lo - smin
        if gap > 0.05:
            return "G" if gap > 0.3 else "Gs"
    for j in range(max(1, i - 15), i + 1):
        q = rows[j]
        qlo = num(q, "exact_lo_mps2")
        if (int(q["flags"]) & 2 and num(q, "speed_mps") > num(q, "frame_cap_mps") and
                not math.isnan(qlo) and num(q, "sdd_min_mps2") > qlo + 1.0):
            return "O"
    if v > cap + 0.05:
        return "T"
    if num(rows[i - 1], "n_min") <= 1e-3:
        return "W"
    return "P"


def main(paths):
    total = collections.Counter()
    for path in paths:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        episodes, last = [], -9.0
        for i, r in enumerate(rows):
            if r["viol_exact"] == "1":
                t = num(r, "t_s")
                if t - last > 0.1:
                    episodes.append([i, 1])
                else:
                    episodes[-1][1] += 1
                last = t
        eps, ticks = collections.Counter(), collections.Counter()
        for i, n in episodes:
            k = classify(rows, i)
            eps[k] += 1
            ticks[k] += n
            total[k] += n
        # after every wheel first carried 5 % of its load (the plant is placed
        # above its contacts and drops at the start, as fsa-drive's observer)
        settled = next((k for k, r in enumerate(rows) if num(r, "n_min") >= 0.05), len(rows))
        first = next((r for r in rows[settled:] if num(r, "n_min") <= 1e-3), None)
        where = ("t %s s, s %s m, %s m/s" % (first["t_s"], first["s_h_m"], first["speed_mps"])
                 if first else "none")
        print("%s: %d ticks, %d episodes; %s; first wheel at zero load: %s" % (
            path, sum(n for _, n in episodes), len(episodes),
            " ".join("%s %d/%d" % (k, eps[k], ticks[k]) for k in CLASSES if eps[k]) or "-", where))
    print("total ticks by class: " + " ".join("%s %d" % (k, total[k]) for k in CLASSES if total[k]))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
