#!/usr/bin/env python3
"""make noise-study: the FSA on noisy heightmaps (docs/results.md "Noisy maps").

    scripts/noise-study.py BUILD_DIR [--seeds N] [--class] [--scenes A,B]

Every noisy result is compared with the same binaries' noise-free result on
the same scene, pointwise along the path:
  raw          fsa-analyze on the noisy heights, as today (bicubic, no noise
               declared)
  conditioned  fsa-analyze --terrain-sigma S (the surface estimate and the
               interval box of --terrain-confidence 2 standard errors)
  declared class  (--class) the same with --terrain-curvature-rate 1.2 x
               the scene's own largest third derivative (max_third, from
               the noise-free grid): the class the scene satisfies
--scenes runs only the named scenes (and skips the governor and figure).
Scenes, 0.05 m cells, sigma = 2 cm Gaussian per cell (tools/noise.h seeds):
  hill-crater       fsa-scene hill-crater --res 0.05 (path step 0.1 m)
  hills             random smooth hills, 30 x 12 m (this script writes them)
  bump              fsa-scene road-bump --res 0.05 (0.1 x 0.5 m cosine bump;
                    no node on the crest: the grid's nodes miss the feature)
  bump-on-node      the same with --size-x 12.05 (a node on the crest)
  hill-crater-q5mm  hill-crater with the noisy heights quantised to 5 mm
                    (declared sigma^2 + q^2/12)
Per scene and seed: median of v_cap(noisy) / v_cap(noise-free) over the
points with a positive noise-free cap, the share within +-10 %, and the
ratios of the minima of v_cap (bump scenes: over the bump, |x| < 1.5 m),
v_const and DSM; and at the noise-free minima of DSM and v_const the noisy
value there over the noise-free one. Then the governor: the bundled drive's
log regenerated with fsa-scene-log --noise 0.02 and replayed (fsa-replay,
data/governor.ini): mean cap and STOP ticks, noise-free vs noisy tiles (the
governor does not condition its map yet: raw only).
Writes docs/figures/noise_study.png (gnuplot) and prints the tables.
"""
import csv
import math
import os
import random
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VEH = os.path.join(ROOT, "data", "vehicle.ini")


def run(cmd, **kw):
    subprocess.run(cmd, check=True, **kw)


def num(s):
    try:
        return float(s)
    except ValueError:
        return float("nan")


def load(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def write_asc(path, nx, ny, xll, yll, cell, z):
    with open(path, "w") as f:
        f.write("ncols %d\nnrows %d\nxllcorner %.9g\nyllcorner %.9g\ncellsize %.9g\nNODATA_value -9999\n"
                % (nx, ny, xll, yll, cell))
        for j in range(ny - 1, -1, -1):
            f.write(" ".join("%.6f" % z[j][i] for i in range(nx)) + "\n")


def read_asc(path):
    with open(path) as f:
        lines = f.read().split("\n")
    hdr, k = {}, 0
    while lines[k] and lines[k][0].isalpha():
        key, val = lines[k].split()
        hdr[key.lower()] = val
        k += 1
    rows = [list(map(float, l.split())) for l in lines[k:] if l.strip()]
    return hdr, rows


def quantise_asc(src, dst, q):
    hdr, rows = read_asc(src)
    with open(dst, "w") as f:
        for key in ("ncols", "nrows", "xllcorner", "yllcorner", "cellsize", "nodata_value"):
            f.write("%s %s\n" % (key, hdr[key]))
        for r in rows:
            f.write(" ".join("%.4f" % (round(v / q) * q) for v in r) + "\n")


def hills_scene(d, seed):
    """Random smooth hills (sum of Gaussians, sigma 1..4 m, up to 1 m high) on
    30 x 12 m at 0.05 m, a straight path along y = 6 (noise-free heights)."""
    rng = random.Random(1000 + seed)
    hs = [(rng.uniform(-0.8, 0.8), rng.uniform(3, 27), rng.uniform(2, 10), rng.uniform(1.0, 4.0))
          for _ in range(8)]
    cell, nx, ny = 0.05, 600, 240
    z = [[sum(a * math.exp(-((i * cell + 0.025 - x) ** 2 + (j * cell + 0.025 - y) ** 2) / (2 * s * s))
              for a, x, y, s in hs) for i in range(nx)] for j in range(ny)]
    asc = os.path.join(d, "hills%d.asc" % seed)
    write_asc(asc, nx, ny, 0.0, 0.0, cell, z)
    path = os.path.join(d, "hills.csv")
    with open(path, "w") as f:
        f.write("x,y\n")
        for k in range(49):
            f.write("%.3f,%.3f\n" % (3.0 + 0.5 * k, 6.0))
    return asc, path, z


def max_third(path):
    """The largest directional third derivative of a noise-free grid, 1/m^2:
    the four third partials by central differences at every interior cell,
    then max over 72 headings of |T(u,u,u)| = |zxxx c^3 + 3 zxxy c^2 s +
    3 zxyy c s^2 + zyyy s^3| (the trilinear form's norm is its largest
    directional value). Where z'' jumps (a cosine bump's toes) the grid's
    value is J / cell and grows as the cell shrinks: no finite class holds."""
    hdr, z = read_asc(path)
    h = float(hdr["cellsize"])
    ny, nx = len(z), len(z[0])
    cs = [(math.cos(a * math.pi / 72), math.sin(a * math.pi / 72)) for a in range(72)]
    best = 0.0
    for j in range(2, ny - 2):
        zm2, zm1, z0, zp1, zp2 = z[j - 2], z[j - 1], z[j], z[j + 1], z[j + 2]
        for i in range(2, nx - 2):
            a = (z0[i + 2] - 2 * z0[i + 1] + 2 * z0[i - 1] - z0[i - 2]) / (2 * h ** 3)
            d = (zp2[i] - 2 * zp1[i] + 2 * zm1[i] - zm2[i]) / (2 * h ** 3)
            b = ((zp1[i + 1] - 2 * zp1[i] + zp1[i - 1]) - (zm1[i + 1] - 2 * zm1[i] + zm1[i - 1])) / (2 * h ** 3)
            c = ((zp1[i + 1] - 2 * z0[i + 1] + zm1[i + 1]) -
             (zp1[i - 1] - 2 * z0[i - 1] + zm1[i - 1])) / (2 * h ** 3)
            if abs(a) + 3 * abs(b) + 3 * abs(c) + abs(d) <= best:
                continue
            for co, si in cs:
                v = abs(a * co ** 3 + 3 * b * co * co * si + 3 * c * co * si * si + d * si ** 3)
                best = v if v > best else best
    return best


def add_noise(src, dst, sigma, seed):
    """Gaussian noise per cell (a Python generator: the hills scene; the
    other scenes take fsa-scene's --noise)."""
    hdr, rows = read_asc(src)
    rng = random.Random(seed)
    with open(dst, "w") as f:
        for key in ("ncols", "nrows", "xllcorner", "yllcorner", "cellsize", "nodata_value"):
            f.write("%s %s\n" % (key, hdr[key]))
        for r in rows:
            f.write(" ".join("%.6f" % (v + rng.gauss(0.0, sigma)) for v in r) + "\n")


def analyze(B, asc, path, step, out, extra=()):
    with open(out, "w") as f:
        run([os.path.join(B, "fsa-analyze"), "--terrain", asc, "--path", path, "--vehicle", VEH,
             "--step", str(step), "--v-const"] + list(extra), stdout=f)
    return load(out)


def compare(ref, got, region=None):
    rat, within = [], 0
    for a, b in zip(ref, got):
        va, vb = num(a["v_cap"]), num(b["v_cap"])
        if not va > 0:
            continue
        q = vb / va if vb == vb else 0.0
        rat.append(q)
        within += abs(q - 1.0) <= 0.10

    def mn(rows, k):
        v = [num(r[k]) for r in rows if (region is None or region(r)) and num(r[k]) == num(r[k])]
        return min(v) if v else float("nan")

    def at_min(k):
        idx = min((i for i in range(len(ref)) if num(ref[i][k]) == num(ref[i][k])),
                  key=lambda i: num(ref[i][k]))
        g = num(got[idx][k])
        return (g if g == g else 0.0) / max(num(ref[idx][k]), 1e-9)

    return {
        "median": statistics.median(rat), "within": 100.0 * within / len(rat),
        "min_cap": mn(got, "v_cap") / max(mn(ref, "v_cap"), 1e-9) if region else float("nan"),
        "min_vc": mn(got, "v_const") / max(mn(ref, "v_const"), 1e-9),
        "min_dsm": mn(got, "dsm") / max(mn(ref, "dsm"), 1e-9),
        "at_min": max(at_min("dsm"), at_min("v_const")),
    }


def governor(B, d, noise, seed):
    log = os.path.join(d, "drive_%g_%d.lcmlog" % (noise, seed))
    cmd = [os.path.join(B, "fsa-scene-log"), "--terrain", os.path.join(ROOT, "data/hill-crater/terrain.asc"),
           "--path", os.path.join(ROOT, "data/hill-crater/path.csv"), "--vehicle", VEH, "--out", log]
    if noise > 0:
        cmd += ["--noise", str(noise), "--seed", str(seed)]
    run(cmd, stderr=subprocess.DEVNULL)
    st = os.path.join(d, "status_%g_%d.csv" % (noise, seed))
    run([os.path.join(B, "fsa-replay"), log, "--config", os.path.join(ROOT, "data/governor.ini"),
         "--status-csv", st], stderr=subprocess.DEVNULL)
    rows = load(st)
    caps = [num(r["cap"]) for r in rows]
    stops = sum(1 for r in rows if int(r["flags"]) & 1)
    return statistics.mean(caps), stops


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    B = os.path.abspath(sys.argv[1])
    seeds = int(sys.argv[sys.argv.index("--seeds") + 1]) if "--seeds" in sys.argv else 5
    klass = "--class" in sys.argv
    only = sys.argv[sys.argv.index("--scenes") + 1].split(",") if "--scenes" in sys.argv else None
    m3s = {}
    d = os.path.join(B, "noise-study")
    os.makedirs(d, exist_ok=True)
    scene = os.path.join(B, "fsa-scene")
    sigma = 0.02
    results = {}
    fig = {}
    bump_region = lambda r: abs(num(r["x"])) < 1.5
    specs = [("hill-crater", ["hill-crater", "--res", "0.05"], 0.1, None, None),
             ("hills", None, 0.1, None, None),
             ("bump", ["road-bump", "--res", "0.05"], 0.05, bump_region, None),
             ("bump-on-node", ["road-bump", "--res", "0.05", "--size-x", "12.05"], 0.05, bump_region, None),
             ("hill-crater-q5mm", ["hill-crater", "--res", "0.05"], 0.1, None, 0.005)]
    for name, sc, step, region, quant in specs:
        if only is not None and name not in only:
            continue
        for seed in range(1, seeds + 1):
            if sc is None:
                asc0, path, _ = hills_scene(d, seed)
                ascn = os.path.join(d, "%s_n%d.asc" % (name, seed))
                add_noise(asc0, ascn, sigma, seed)
            else:
                asc0 = os.path.join(d, "%s_0.asc" % name)
                path = os.path.join(d, "%s.csv" % name)
                if seed == 1:
                    run([scene] + sc + ["--asc", asc0, "--path", path])
                ascn = os.path.join(d, "%s_n%d.asc" % (name, seed))
                run([scene] + sc + ["--asc", ascn, "--path", path, "--noise", str(sigma), "--seed", str(seed)])
                if quant:
                    quantise_asc(ascn, ascn, quant)
            if sc is None or seed == 1:
                ref = analyze(B, asc0, path, step, os.path.join(d, "%s_ref%d.csv" % (name, seed)))
            s_decl = math.sqrt(sigma ** 2 + (quant or 0.0) ** 2 / 12.0)
            raw = analyze(B, ascn, path, step, os.path.join(d, "%s_raw%d.csv" % (name, seed)))
            cond = analyze(B, ascn, path, step, os.path.join(d, "%s_cond%d.csv" % (name, seed)),
                           ["--terrain-sigma", "%.6f" % s_decl])
            cmp = [compare(ref, raw, region), compare(ref, cond, region)]
            if klass:
                # the declared class: the scene's own largest third derivative
                # (noise-free grid) with a 20 % margin for what the grid misses
                if sc is None or seed == 1:
                    m3s[name] = max_third(asc0)
                cls = analyze(B, ascn, path, step, os.path.join(d, "%s_class%d.csv" % (name, seed)),
                              ["--terrain-sigma", "%.6f" % s_decl,
                               "--terrain-curvature-rate", "%.4f" % (1.2 * m3s[name])])
                cmp.append(compare(ref, cls, region))
                print("%-16s seed %d  scene max |d3z/dl3| %.3f 1/m^2, declared %.3f: class median %.3f "
                      "within10 %.1f%%  min v_cap %.3f v_const %.3f dsm %.3f at-min %.3f"
                      % (name, seed, m3s[name], 1.2 * m3s[name], cmp[2]["median"], cmp[2]["within"],
                         cmp[2]["min_cap"], cmp[2]["min_vc"], cmp[2]["min_dsm"], cmp[2]["at_min"]),
                      flush=True)
            results.setdefault(name, []).append(tuple(cmp))
            if seed == 1:
                fig[name] = (ref, raw, cond)
            print("%-16s seed %d  raw median %.3f  cond median %.3f within10 %.1f%%  min v_const %.3f dsm %.3f at-min %.3f"
                  % (name, seed, results[name][-1][0]["median"], results[name][-1][1]["median"],
                     results[name][-1][1]["within"], results[name][-1][1]["min_vc"],
                     results[name][-1][1]["min_dsm"], results[name][-1][1]["at_min"]), flush=True)

    print("\n| scene | route | median v_cap ratio (min over seeds) | points within +-10 % (min) | "
          "min v_cap ratio (max) | min v_const ratio (max) | min DSM ratio (max) | at noise-free minima (max) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for name, rs in results.items():
        for k, route in ((0, "raw"), (1, "conditioned"), (2, "declared class")):
            if k >= len(rs[0]):
                continue
            c = [r[k] for r in rs]
            med = statistics.median([x["median"] for x in c])

            def mx(key):
                v = [x[key] for x in c if x[key] == x[key]]
                return "%.3f" % max(v) if v else "-"
            print("| %s | %s | %.3f (%.3f) | %.1f %% (%.1f %%) | %s | %s | %s | %s |" % (
                name, route, med, min(x["median"] for x in c), statistics.median([x["within"] for x in c]),
                min(x["within"] for x in c), mx("min_cap"), mx("min_vc"), mx("min_dsm"), mx("at_min")))
    if only is not None:
        return
    gov = []
    m0, s0 = governor(B, d, 0.0, 0)
    for seed in range(1, min(seeds, 3) + 1):
        gov.append(governor(B, d, sigma, seed))
    print("\nGovernor, bundled drive (0.25 m tiles): noise-free mean cap %.3f m/s, %d STOP ticks" % (m0, s0))
    for seed, (m, s) in enumerate(gov, 1):
        print("  sigma 2 cm tiles, seed %d (raw: no conditioning in the governor): mean cap %.3f m/s "
              "(%.3f x), %d STOP ticks" % (seed, m, m / m0, s))
    # figure data: v_cap along s for hill-crater and bump, seed 1
    for name in ("hill-crater", "bump"):
        if name not in fig:
            continue
        ref, raw, cond = fig[name]
        with open(os.path.join(d, "fig_%s.dat" % name), "w") as f:
            for a, b, c in zip(ref, raw, cond):
                f.write("%s %s %s %s\n" % (a["s"], a["v_cap"] or "nan", b["v_cap"] or "nan", c["v_cap"] or "nan"))
    gp = os.path.join(d, "fig.gp")
    with open(gp, "w") as f:
        f.write("""set terminal pngcairo size 1100,700 font ',10' noenhanced
set output '%s'
set multiplot layout 2,1
set ylabel 'v_cap (m/s)'
set key top right
set title 'hill-crater, 0.05 m cells, sigma 2 cm (seed 1)'
plot '%s/fig_hill-crater.dat' u 1:2 w l lw 2 t 'noise-free', '' u 1:3 w l t 'noisy, raw', '' u 1:4 w l lw 2 t 'noisy, conditioned (2 SE box)'
set title '0.1 x 0.5 m cosine bump, 0.05 m cells, sigma 2 cm (seed 1)'
set xlabel 's (m)'
plot '%s/fig_bump.dat' u 1:2 w l lw 2 t 'noise-free', '' u 1:3 w l t 'noisy, raw', '' u 1:4 w l lw 2 t 'noisy, conditioned (2 SE box)'
unset multiplot
""" % (os.path.join(ROOT, "docs/figures/noise_study.png"), d, d))
    try:
        run(["gnuplot", gp])
    except (OSError, subprocess.CalledProcessError) as e:
        print("gnuplot failed (%s): no figure" % e)


if __name__ == "__main__":
    main()
