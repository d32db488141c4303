# Compare a program's host run with its target run (scripts/target-test.sh).
# Usage: awk -v tol=1e-9 -v name=NAME -f scripts/target-compare.awk HOST.out TARGET.out
#   VAL lines ("VAL <expression> <%.17g>"): the same expressions in the same
#     order, and |host - target| <= tol * max(1, |host|) (non-finite values
#     must be equal as text);
#   FRAME, INT, the test verdicts ("[ RUN ...", "[       OK ] ...",
#     "[  FAILED  ] ...") and the summary lines ("...: N passed, N failed",
#     "control_loop: ..."): equal as text;
#   everything else (tables printed with fewer digits, INSN lines that only
#   the target prints) is not compared.
# Prints one line "compare NAME: ..." and exits 1 on any difference.
function exact_kind(l) {
  return l ~ /^(FRAME|INT) / || l ~ /^\[ / || l ~ /: [0-9]+ passed, [0-9]+ failed$/ || l ~ /^control_loop: /
}
function absv(x) { return x < 0 ? -x : x }
FNR == 1 { file++ }
{
  if ($1 == "VAL") {
    nv[file]++
    vname[file, nv[file]] = $2
    vval[file, nv[file]] = $3
  } else if (exact_kind($0)) {
    nl[file]++
    line[file, nl[file]] = $0
  }
}
END {
  bad = 0; same = 0; maxabs = 0; maxrel = 0; first = ""
  if (nv[1] != nv[2]) { bad++; first = sprintf("%d values on the host, %d on the target", nv[1], nv[2]) }
  n = nv[1] < nv[2] ? nv[1] : nv[2]
  for (i = 1; i <= n; ++i) {
    a = vval[1, i]; b = vval[2, i]
    if (vname[1, i] != vname[2, i]) {
      bad++; if (first == "") first = sprintf("value %d: %s on the host, %s on the target", i, vname[1, i], vname[2, i])
      continue
    }
    if (a == b) { same++; continue }
    if (a !~ /^[-+]?[0-9.]+(e[-+]?[0-9]+)?$/ || b !~ /^[-+]?[0-9.]+(e[-+]?[0-9]+)?$/) {
      bad++; if (first == "") first = sprintf("value %d (%s): %s vs %s", i, vname[1, i], a, b)
      continue
    }
    d = absv(a - b); s = absv(a) > 1 ? absv(a) : 1
    if (d > maxabs) maxabs = d
    if (d / s > maxrel) maxrel = d / s
    if (d > tol * s) {
      bad++; if (first == "") first = sprintf("value %d (%s): %s vs %s", i, vname[1, i], a, b)
    }
  }
  if (nl[1] != nl[2]) { bad++; if (first == "") first = sprintf("%d checked lines on the host, %d on the target", nl[1], nl[2]) }
  m = nl[1] < nl[2] ? nl[1] : nl[2]
  for (i = 1; i <= m; ++i) {
    if (line[1, i] != line[2, i]) {
      bad++; if (first == "") first = sprintf("line %d: \"%s\" vs \"%s\"", i, line[1, i], line[2, i])
    }
  }
  printf "compare %s: %d values (%d bit-identical), max |diff| %.3g, max rel diff %.3g (tolerance %g); %d lines (frames, integers, verdicts) %s: %s\n",
         name, n, same, maxabs, maxrel, tol, m, bad == 0 ? "identical" : "compared", bad == 0 ? "AGREE" : "DIFFER (" bad ": " first ")"
  exit bad == 0 ? 0 : 1
}
