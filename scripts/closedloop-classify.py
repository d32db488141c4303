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

The first lift-off (the first tick, after every wheel carried 5 % of its
load, with a wheel at zero load: what the violations after it follow
from) is classified too, by the ticks up to it (each tick's sdd is the
mean over the tick before, under the frame obeyed then):

  STEP  the plant had not yet realised a new frame: in the 3 ticks before,
        the obeyed interval stepped and the plant's sdd was outside it by
        more than the check's 0.3 m/s^2 while its command was changing
        (the actuator's transient: 3 - 4 ticks through the bare 30 ms lag,
        the tick of the step with the lag compensated; needs a_cmd_mps2).
  PLANT as STEP, but under a command steady for two ticks: the plant does
        not follow a steady force (a bump's impact, a tipping body).
  OVER  the governor's overspeed braking (O above) in the 0.3 s before.
  GOV   the frame beyond the truth (G above) at the lift or the 3 ticks
        before.
  EDGE  the plant inside its frame, at the true FSA's boundary (its sdd
        within 0.3 m/s^2 of the true slice's bound, or the slice empty):
        riding the edge, where a quasi-static FSA's bound is a zero
        normal force.
  IN    inside the frame and the truth, away from the edge: the plant is
        not the model (its dynamics, the side slip).

with the path tracker's lateral error and the plant's curvature against
the path's there (fsa-drive's lat_err_m, kappa_plant_1pm, kappa_path_1pm,
when the CSV has them), and the violation ticks before the lift.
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


def first_lift(rows, settled):
    """(index, class) of the first lift-off after settled, or None."""
    k = next((j for j in range(settled, len(rows)) if num(rows[j], "n_min") <= 1e-3), None)
    if k is None:
        return None
    tol = 0.3
    for j in range(max(1, k - 2), k + 1):  # the frame stepped, the plant did not follow
        p, q = rows[j - 1], rows[max(0, j - 2)]
        stepped = (abs(num(p, "sdd_min_mps2") - num(q, "sdd_min_mps2")) > tol or
                   abs(num(p, "sdd_max_mps2") - num(q, "sdd_max_mps2")) > tol)
        lo, hi = num(p, "sdd_min_mps2"), num(p, "sdd_max_mps2")
        if (int(p["flags"]) & 2) and num(p, "speed_mps") > num(p, "frame_cap_mps"):
            hi = lo  # obeyed at its sdd_min
        sdd = num(rows[j], "sdd_mps2")
        if stepped and p["mode"] == "track" and (sdd < lo - tol or sdd > hi + tol):
            if "a_cmd_mps2" not in p:
                return k, "STEP"
            steady = (abs(num(p, "a_cmd_mps2") - num(q, "a_cmd_mps2")) <= tol and
                      abs(num(q, "a_cmd_mps2") - num(rows[max(0, j - 3)], "a_cmd_mps2")) <= tol)
            return k, "PLANT" if steady else "STEP"
    for j in range(max(1, k - 3), k + 1):
        if rows[j]["viol_exact"] == "1" or j == k:
            c = classify(rows, j)
            if c == "O":
                return k, "OVER"
            if c in ("G", "Gs") and (rows[j]["viol_exact"] == "1"):
                return k, "GOV"
    r = rows[k]
    lo, hi, sdd = num(r, "exact_lo_mps2"), num(r, "exact_hi_mps2"), num(r, "sdd_mps2")
    if math.isnan(lo) or sdd < lo + tol or sdd > hi - tol:
        return k, "EDGE"
    return k, "IN"


def main(paths):
    lifts = collections.Counter()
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
        fl = first_lift(rows, settled)
        if fl is not None:
            k, c = fl
            r = rows[k]
            lifts[c] += 1
            track = (", lateral error %s m, curvature plant %s / path %s 1/m" % (
                r["lat_err_m"], r["kappa_plant_1pm"], r["kappa_path_1pm"]) if "lat_err_m" in r else "")
            before = sum(1 for q in rows[:k] if q["viol_exact"] == "1")
            print("  first lift-off: %s (t %s s, sdd %s, frame [%s, %s], truth [%s, %s]%s); "
                  "violation ticks before it %d" % (
                      c, r["t_s"], r["sdd_mps2"], rows[k - 1]["sdd_min_mps2"],
                      rows[k - 1]["sdd_max_mps2"], r["exact_lo_mps2"], r["exact_hi_mps2"], track,
                      before))
    print("total ticks by class: " + " ".join("%s %d" % (k, total[k]) for k in CLASSES if total[k]))
    print("first lift-offs by class: " + (" ".join("%s %d" % (k, lifts[k]) for k in
                                                   ("STEP", "PLANT", "OVER", "GOV", "EDGE", "IN") if lifts[k]) or "none"))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
