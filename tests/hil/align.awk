# Align an observed sequence of cap frames (with receive times) with a
# reference sequence, frame by frame, allowing deviations only where the
# observed timing shows a stall. Used by tests/hil/hil-tests.sh.
#
#   awk -v thr_ms=30 -f tests/hil/align.awk REF OBS
#
# REF and OBS are each a monitor CSV (fsa-can-monitor --out: t_s,counter,
# cap,sdd_min,sdd_max,flags,reason,status; compared: cap..reason) or a
# candump log ("(t) if ID#DATA"; compared: DATA from byte 2 on, i.e. without
# CRC and counter). Only OBS's times are used.
#
# A stall is an observed frame k whose period (t[k] - t[k-1]) exceeds
# thr_ms, or is shorter than short_ms (a burst: the loop catching up after
# it fell behind, which may show no long period at all). Around a stall the observed frames may deviate from the
# reference in two ways, as a real-time loop that fell behind does:
#   skip   reference frames missing (ticks the late loop skipped, or frames
#          dropped while the link was down): at most
#          round(gap / period_ms) - 1 + slack of them per stall
#   stale  a frame with an earlier verdict: the previous observed frame's
#          values, or those of one of the stale_max reference frames before
#          the one due (a tick computed before messages that arrived late),
#          if subst=1; any other value is a failure
# The window of a stall k runs from frame k - before to k + after, and on
# through any run of identical observed values (a skip inside such a run
# shows only where the run ends), and one frame past it. Everywhere else
# the frames must be equal, in order.
#
# Variables (-v): thr_ms (30), short_ms (period_ms / 2; 0: none),
# period_ms (20), before (3), after (3),
# slack (2), subst (1), stale_max (10), max_obs (0 = all: compare only the
# first max_obs observed frames), map (file: "obs_index ref_index" per
# observed frame).
# Prints one line:
#   obs=N ref=N matched=N skipped=N stale=N trailing_ref=N trailing_obs=N
#   stalls=N fail=I events=...
# fail is the first observed frame that could not be aligned (0: none);
# trailing_ref counts reference frames after the last aligned one,
# trailing_obs observed frames beyond the reference's end.
BEGIN {
    FS = ","
    if (thr_ms == "") thr_ms = 30
    if (period_ms == "") period_ms = 20
    if (short_ms == "") short_ms = period_ms / 2
    if (before == "") before = 3
    if (after == "") after = 3
    if (slack == "") slack = 2
    if (subst == "") subst = 1
    if (max_obs == "") max_obs = 0
    if (stale_max == "") stale_max = 10
}
function value(line, kind,    p, d) {
    if (substr(line, 1, 1) == "(") { # candump line
        p = index(line, "#")
        return substr(line, p + 5)
    }
    split(line, f, ",")
    return f[3] "," f[4] "," f[5] "," f[6] "," f[7]
}
function stamp(line,    p) {
    if (substr(line, 1, 1) == "(") {
        p = index(line, ")")
        return substr(line, 2, p - 2) + 0
    }
    return substr(line, 1, index(line, ",") - 1) + 0
}
FNR == 1 { file++ }
FNR == 1 && substr($0, 1, 4) == "t_s," { next } # CSV header
file == 1 { nr++; r[nr] = value($0); next }
file == 2 {
    if (max_obs > 0 && no >= max_obs) next
    no++; o[no] = value($0); t[no] = stamp($0)
}
function allow(i,    k, a, best) { # skips allowed at observed frame i (0: not in a window)
    best = 0
    for (k = 1; k <= ns; k++) {
        if (i >= sk[k] - before && i <= se[k]) {
            a = int(sg[k] / period_ms + 0.5) - 1 + slack
            if (a < 1) a = 1
            if (a > best) best = a
        }
    }
    return best
}
function note(s) {
    nev++
    if (nev <= 12) ev = ev (ev == "" ? "" : ",") s
    else if (nev == 13) ev = ev ",..."
}
END {
    # stalls and their windows
    for (k = 2; k <= no; k++) {
        g = (t[k] - t[k - 1]) * 1000
        if (g > thr_ms || g < short_ms) {
            ns++; sk[ns] = k; sg[ns] = g
            e = k + after
            while (e + 1 <= no && o[e + 1] == o[e]) e++
            se[ns] = e + 1
        }
    }
    i = 1; j = 1; fail = 0
    while (i <= no) {
        if (j > nr) break
        if (o[i] == r[j]) { mp[i] = j; matched++; i++; j++; continue }
        a = allow(i)
        if (a == 0) { fail = i; break }
        d = 0
        for (c = 1; c <= a && j + c <= nr; c++) if (o[i] == r[j + c]) { d = c; break }
        if (d > 0) {
            note("skip@" i ":" d); skipped += d; j += d
            mp[i] = j; matched++; i++; j++; continue
        }
        st = subst && i > 1 && o[i] == o[i - 1]
        for (c = 1; subst && !st && c <= stale_max && j - c >= 1; c++) if (o[i] == r[j - c]) st = 1
        if (st) { note("stale@" i); nsub++; mp[i] = j; i++; j++; continue }
        fail = i; break
    }
    tobs = fail ? 0 : no - i + 1
    tref = nr - j + 1
    if (fail) note("FAIL@" i ":obs=" o[i] ":ref" j "=" r[j])
    if (map != "") for (k = 1; k < i; k++) print k, mp[k] > map
    printf "obs=%d ref=%d matched=%d skipped=%d stale=%d trailing_ref=%d trailing_obs=%d stalls=%d fail=%d events=%s\n",
        no, nr, matched, skipped, nsub, tref, tobs, ns, fail, (ev == "" ? "-" : ev)
}
