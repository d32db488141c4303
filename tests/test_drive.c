/* fsa-drive end to end (the closed loop, issue 16), run as a subprocess on
 * scenes written by fsa-scene: on level straight ground the vehicle obeying
 * the cap stays inside its FSA (both models), never lifts a wheel or
 * slides, and its lap is within 1.15 of the offline optimum, which itself
 * matches the bang-bang closed form; ignoring the cap over the road bump
 * lifts wheels and leaves the FSA; over a crest the actuation latency
 * binds: violations without the governor's compensation, none with it
 * but the one tick where the crest's FSA steps; with 2 cm of sensor noise
 * declared in the tiles the governor conditions them and the vehicle stays
 * inside its FSA on level ground (read raw, the false caps halve its speed,
 * and the lagged controller leaves the FSA or slides); without frames the vehicle
 * never moves; the controller's disturbance observer recovers a known
 * resistance added to the plant, and on the level circle the vehicle
 * brakes to the plan's end inside its FSA where the open-loop force does not
 * (it rolls over, which ends its run, as ignoring the cap there does), its
 * steering continuous within a tick (a step every tick lifts a wheel at any
 * load reserve), pure pursuit's CG runs sqrt(rho^2 + b^2) - rho outside it
 * while the course tracker's stays on it, its course curving within the
 * feedback's band of the path's; the plant starts on its three contacts; a silent sensor's
 * stale terrain stops the vehicle and its tiles, once they come again, let
 * it finish; a run is a function of its seed. Through the real daemon (--daemon
 * fsa-governor: LCM udpm on loopback, ttl=0, a private port per run;
 * frames back over its candump FIFO) the loop is the in-process loop with
 * the daemon's one-period pose pickup, figure for figure, with every frame
 * received, no message lost, no timeout; and it is lock-step: two daemon
 * runs give the same per-tick CSV, byte for byte. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "support.h"
#include "scratch.h"

#define G0 9.80665

static char dir[64];
static char home[1024];
static char drive[1100], scene[1100], governor[1100];

static int setup(void **state)
{
    size_t n;
    char cmd[6144];
    (void)state;
    strcpy(dir, "/tmp/fsa_test_drive_XXXXXX");
    if (enter_scratch("fsa-drive", drive, sizeof drive, home, sizeof home, dir) != 0) {
        return -1;
    }
    n = strlen(drive) - strlen("fsa-drive");
    snprintf(scene, sizeof scene, "%.*sfsa-scene", (int)n, drive);
    snprintf(governor, sizeof governor, "%.*sfsa-governor", (int)n, drive);
    snprintf(cmd, sizeof cmd, "'%s' flat-straight --asc flat.asc --path flat.csv && "
                              "'%s' road-bump --asc bump.asc --path bump.csv && "
                              "'%s' crest --radius 8 --angle 12 --asc crest.asc --path crest.csv && "
                              "'%s' flat-circle --asc circle.asc --path circle.csv",
             scene, scene, scene, scene);
    return system(cmd) == 0 ? 0 : -1;
}

static int teardown(void **state)
{
    static const char *const names[] = {"flat.asc", "flat.csv", "bump.asc", "bump.csv",
                                        "crest.asc", "crest.csv", "circle.asc", "circle.csv",
                                        "a.csv", "b.csv", "c.csv",
                                        "d1.csv", "d2.csv", "daemon.log"};
    (void)state;
    return leave_scratch(names, sizeof names / sizeof names[0], home, dir);
}

/* The summary line of fsa-drive ARGS. */
static void run(const char *args, char *line, size_t size)
{
    char cmd[4096];
    FILE *p;
    snprintf(cmd, sizeof cmd, "'%s' %s 2>/dev/null", drive, args);
    p = popen(cmd, "r");
    assert_non_null(p);
    assert_non_null(fgets(line, (int)size, p));
    assert_int_equal(pclose(p), 0);
}

/* The value of key=... in a summary line. */
static double field(const char *line, const char *key)
{
    char pat[64];
    const char *at;
    snprintf(pat, sizeof pat, " %s=", key);
    at = strstr(line, pat);
    assert_non_null(at);
    return strtod(at + strlen(pat), NULL);
}

static void test_flat_obeys(void **state)
{
    char line[2048];
    /* From rest to rest over S = 24 m at |sdd| <= mu_x g0 = A, v <= V =
     * 10 m/s; the lap ends 1 m before the end: V/A to reach V, cruise to
     * S - V^2/2A, then brake down to sqrt(2 A 1 m). */
    const double A = 0.8 * G0, V = 10.0, S = 24.0;
    const double t_opt = V / A + (S - V * V / A) / V + (V - sqrt(2.0 * A * 1.0)) / A;
    (void)state;
    run("--asc flat.asc --path flat.csv --name flat", line, sizeof line);
    printf("%s", line);
    assert_close_rel(field(line, "opt_s"), t_opt, 1e-2, 1.0);
    assert_true(field(line, "viol_model") == 0 && field(line, "viol_exact") == 0);
    assert_true(field(line, "unchecked") == 0);
    assert_true(field(line, "lifted_wheels") == 0 && field(line, "slid") == 0);
    assert_true(field(line, "ratio") >= 1.0 && field(line, "ratio") <= 1.15);
    assert_true(field(line, "bad_frames") == 0 && field(line, "timeouts") == 0);
}

static void test_bump_ignored(void **state)
{
    char line[2048];
    (void)state;
    run("--asc bump.asc --path bump.csv --name bump --ignore-cap", line, sizeof line);
    printf("%s", line);
    assert_true(field(line, "viol_exact") > 0);
    assert_true(field(line, "lifted_wheels") > 0);
}

/* The actuation latency (issue 16 item 3) with the ODE plant: a 12 deg
 * ramp up to a crest of radius R = 8 m, where the vertical curvature lets
 * the CG stay on the ground only below sqrt(g0 R cos 12 deg) = 8.77 m/s,
 * after 9 m of climbing at the traction limit (the vehicle gets to about
 * 9.2 m/s: the crest binds). The plant obeys each frame 100 ms after it
 * was sent through a 30 ms actuator: with the governor's latency at 150 ms
 * (frame delay + period + actuator) the vehicle does not leave its FSA (the
 * exact model on the true terrain, at its own state) but for at most one
 * tick: where the 12 deg ramp meets the cylinder the vertical curvature
 * steps from 0 to 1/8 m^-1, and the true FSA's slice with it, from
 * [-4.8, 2.0] to [-1.65, -0.45] m/s^2 within one tick (18 cm); the frame
 * steps in the same tick, the actuator reaches it by the tick's end, and
 * the check compares that tick's mean deceleration (-2.05, half-way) with
 * the FSA at its end (docs/results.md section 9.3); and, since the
 * plant's actuator is discretised exactly (section 9.7), a second one at
 * 2.32 s on the crest's top, where the CG is at its limit and the wheels
 * carry next to nothing: both after the front wheel has left the ground
 * where it crosses the tangent line at 9.8 m/s (1.97 s: a pitch
 * acceleration no admissible braking supplies there, at the governor's
 * 0.25 m lattice not seen; section 9.7), none before it. Without the
 * compensation it brakes 150 ms late and reaches the crest outside it, on
 * many ticks. */
static void test_latency_binds(void **state)
{
    char with[2048], without[2048];
    (void)state;
    run("--asc crest.asc --path crest.csv --name crest", with, sizeof with);
    run("--asc crest.asc --path crest.csv --name crest --gov-latency-ms 0", without,
        sizeof without);
    printf("%s%s", with, without);
    assert_true(field(with, "gov_latency_ms") == 150.0 && field(without, "gov_latency_ms") == 0.0);
    assert_true(field(with, "viol_exact") <= 2 && field(with, "viol_model") <= 2);
    assert_true(field(with, "viol_pre_lift") == 0);
    assert_true(field(with, "unchecked") == 0);
    assert_true(field(without, "viol_exact") >= 5);
}

/* Hold-robust FSAs (--hold-ms, docs/model.md §Hold-robust FSA) on the road
 * bump, the governor's map at 0.05 m (its 0.5 m cosine resolved): without
 * the hold the vehicle follows the offline optimum's braking into the
 * bump's concave foot, where the true FSA allows -17 ... -19.6 m/s^2 over
 * about 0.1 m, and leaves the true FSA at the crest (violations before and
 * at the first lift-off, at 0.90 s); with the hold at 150 ms (the frame
 * delay + period + actuator of the plant) its intervals, held, stay inside
 * every FSA they reach: no violation of the true FSA on the whole lap, at
 * 1.3 - 1.4 x the optimum. The wheels still lift (inside the true FSA: the
 * rigid body's pitch on the bump's back side, which the quasi-static FSA
 * does not model; docs/results.md 9.12), so that is not asserted. */
static void test_bump_hold_robust(void **state)
{
    char off[2048], on[2048];
    (void)state;
    run("--asc bump.asc --path bump.csv --name bump --cell 0.05", off, sizeof off);
    run("--asc bump.asc --path bump.csv --name bump --cell 0.05 --hold-ms 150", on, sizeof on);
    printf("%s%s", off, on);
    assert_true(field(off, "viol_exact") >= 5);
    assert_true(field(on, "viol_exact") == 0 && field(on, "viol_model") == 0);
    assert_true(field(on, "unchecked") == 0);
    assert_true(field(on, "first_lift_s") > field(off, "first_lift_s") + 0.2);
    assert_true(field(on, "ratio") > 1.0 && field(on, "ratio") < 1.6);
}

/* Sensor noise on level ground (sigma = 2 cm, seeded): nothing binds on a
 * flat straight, so the noise must not make the governor take the vehicle
 * out of its FSA. With the tiles' variance declared the governor conditions
 * them (fsa/condition.h: the local quadratic fit); read raw, the noise's
 * false curvature gives it braking intervals and caps the true flat ground
 * does not have, and a controller that realises the intervals late
 * (--no-lead: the force through the 30 ms actuator lag, open loop) leaves
 * its FSA over them. Declared, the exact model holds for the fit's whole
 * interval box (fsa_x3_eval_boxed): no violation at all, at a price in lap
 * time (2.8 x the optimum against raw's 2.2 x: docs/results.md 9.2). The
 * fused sensor (a fresh deviate per scan, the mean of n
 * scans declared as sigma^2 / n: a cell 10 m ahead has been seen about ten
 * times at 10 m/s) keeps the vehicle inside its FSA with no wheel lifted. */
static void test_flat_noise(void **state)
{
    char raw[2048], raw_lag[2048], map[2048], fused[2048];
    (void)state;
    run("--asc flat.asc --path flat.csv --noise 0.02 --seed 1 --noise-model undeclared", raw,
        sizeof raw);
    run("--asc flat.asc --path flat.csv --noise 0.02 --seed 1 --noise-model undeclared --no-lead "
        "--dob-hz 0", raw_lag, sizeof raw_lag);
    run("--asc flat.asc --path flat.csv --noise 0.02 --seed 1", map, sizeof map);
    run("--asc flat.asc --path flat.csv --noise 0.02 --seed 1 --noise-model fused", fused,
        sizeof fused);
    printf("%s%s%s%s", raw, raw_lag, map, fused);
    /* The lagged controller loses the plant: out of its FSA with wheels
     * lifted, or sliding (seed 1 since the actuator's exact discretisation,
     * docs/results.md 9.7: traction at 1.02 mu_x N at 2.79 s; seeds 2 and 3
     * 7 and 8 violations, 3 wheels). */
    assert_true((field(raw_lag, "viol_exact") > 0 && field(raw_lag, "lifted_wheels") > 0) ||
                (field(raw_lag, "slid") == 1 && field(raw_lag, "friction_use") > 0.8));
    assert_true(field(map, "viol_exact") == 0 && field(map, "viol_model") == 0);
    assert_true(field(map, "lifted_wheels") == 0);
    assert_true(field(fused, "viol_exact") == 0 && field(fused, "viol_model") == 0);
    assert_true(field(fused, "lifted_wheels") == 0 && field(fused, "unchecked") == 0);
    /* the lap ends: the noise does not stop the vehicle */
    assert_true(isfinite(field(fused, "lap_s")) && isfinite(field(map, "lap_s")));
}

static void test_no_frames_no_motion(void **state)
{
    char line[2048];
    (void)state;
    run("--asc flat.asc --path flat.csv --drop 1 --t-max 3", line, sizeof line);
    printf("%s", line);
    assert_true(field(line, "frames_lost") == field(line, "ticks"));
    assert_true(field(line, "dist_m") < 0.05);
    assert_true(isinf(field(line, "lap_s")));
}

static void test_seeded(void **state)
{
    char a[2048], b[2048], c[2048];
    (void)state;
    run("--asc flat.asc --path flat.csv --drop 0.3 --seed 7 --csv a.csv", a, sizeof a);
    run("--asc flat.asc --path flat.csv --drop 0.3 --seed 7 --csv b.csv", b, sizeof b);
    run("--asc flat.asc --path flat.csv --drop 0.3 --seed 8 --csv c.csv", c, sizeof c);
    printf("%s%s", a, c);
    assert_string_equal(a, b);
    assert_int_equal(system("cmp -s a.csv b.csv"), 0);
    assert_true(field(a, "frames_lost") > 0);
    assert_true(field(a, "frames_lost") != field(c, "frames_lost") ||
                system("cmp -s a.csv c.csv") != 0);
}

/* The longitudinal controller's disturbance observer: a constant 150 N
 * against the motion added to the plant (--resist-n, at the wheels: 0.5
 * m/s^2 for 300 kg, above the check's 0.3) on level straight ground, where
 * the rigid wheels themselves resist nothing measurable (the estimate
 * without it stays within 5 N). The observer's estimate converges to the
 * injected force within 5 % (1 Hz bandwidth: 0.16 s time constant, the
 * run lasts over 3 s), and with it the vehicle brakes at the frames' -7.84
 * m/s^2 = mu_x g0 exactly: no violation, no slide. Open loop (--dob-hz 0)
 * the resistance adds to the brakes: -8.3 m/s^2, beyond the FSA and the
 * friction. */
static void test_observer_resistance(void **state)
{
    char none[2048], dob[2048], open[2048];
    (void)state;
    run("--asc flat.asc --path flat.csv --name flat", none, sizeof none);
    run("--asc flat.asc --path flat.csv --name flat --resist-n 150", dob, sizeof dob);
    run("--asc flat.asc --path flat.csv --name flat --resist-n 150 --dob-hz 0", open, sizeof open);
    printf("%s%s%s", none, dob, open);
    assert_true(fabs(field(none, "dob_n")) <= 5.0);
    assert_close_rel(field(dob, "dob_n"), 150.0, 0.05, 1.0);
    assert_true(field(dob, "viol_exact") == 0 && field(dob, "slid") == 0);
    assert_true(field(open, "dob_n") == 0.0);
    assert_true(field(open, "viol_exact") > 0 && field(open, "slid") == 1);
}

/* Round the level circle to the plan's end inside the FSA: where the caps
 * fall towards the stop ahead, the predicted state (the top of the turn's
 * FSA, whose slice is accelerations only) must not turn an overspeed into
 * a hold while the vehicle's own point allows braking (governor.c,
 * accel_at's overspeed rule): held at 6 m/s over caps falling to 2.8 m/s, the vehicle
 * was left only braking harder than the FSA allows, left it on one tick
 * and lifted a wheel (docs/results.md section 9.3). Now the lap completes
 * and no tick leaves the exact model's FSA; the open-loop force through
 * the actuator lag (--no-lead --dob-hz 0) does not realise those braking
 * frames: it lifts a wheel and rolls over, which ends its run (the 60
 * violation ticks this test used to count in that run were all the rolled
 * plant's, from 3.3 s, after it tipped at 2.98 s: docs/results.md 9.8). */
static void test_circle_brakes_to_plan_end(void **state)
{
    char on[2048], off[2048];
    (void)state;
    run("--asc circle.asc --path circle.csv --name circle", on, sizeof on);
    run("--asc circle.asc --path circle.csv --name circle --no-lead --dob-hz 0", off, sizeof off);
    printf("%s%s", on, off);
    assert_true(isfinite(field(on, "lap_s")));
    assert_true(field(on, "viol_exact") == 0 && field(on, "viol_model") == 0);
    assert_true(field(on, "rolled") == 0);
    assert_true(field(off, "rolled") == 1 && field(off, "lifted_wheels") > 0);
}

/* A rollover ends the run (docs/results.md 9.8): the tricycle's static
 * tip angle about its front-rear wheel line is atan(d / h), d = 0.48 /
 * hypot(1.6, 0.6) = 0.281 m from the CG to that line, h = 0.6 m
 * (data/vehicle.ini), so on the rho = 8 m circle it tips above v =
 * sqrt(g0 rho d / h) = 6.06 m/s. Ignoring the cap it accelerates from rest
 * at 0.5 mu_x g0 = 3.92 m/s^2 towards 10 m/s: it rolls over, not before
 * it reaches 6.06 m/s (1.55 s), and the run ends there (its ticks stop at
 * the rollover, the lap is not finished). Obeying the cap it does not. */
static void test_circle_rollover_ends_run(void **state)
{
    char line[2048];
    const double rho = 8.0, d = 0.48 / hypot(1.6, 0.6), h = 0.6;
    const double t_tip = sqrt(G0 * rho * d / h) / (0.5 * 0.8 * G0);
    (void)state;
    run("--asc circle.asc --path circle.csv --name circle --ignore-cap", line, sizeof line);
    printf("%s", line);
    assert_true(field(line, "rolled") == 1);
    assert_true(field(line, "rolled_t_s") > t_tip);
    assert_true(isinf(field(line, "lap_s")));
    assert_true(fabs(field(line, "ticks") * 0.02 - field(line, "rolled_t_s")) < 0.03);
    run("--asc circle.asc --path circle.csv --name circle", line, sizeof line);
    printf("%s", line);
    assert_true(field(line, "rolled") == 0);
    assert_true(isfinite(field(line, "lap_s")));
}

/* Stale terrain stops the vehicle; a sensor that publishes again lets it
 * go on (docs/results.md 9.8). The sensor falls silent at 0.5 s on level
 * ground: its last tile (0.4 s) becomes older than terrain_max_age (2 s),
 * and the governor STOPs for stale terrain (reason 5, at 2.52 s); the vehicle
 * brakes to rest short of the lap's end. Tiles again from 5 s: it drives
 * on and finishes, after 5 s, inside its FSA; never again: it stays. */
static void test_stale_terrain_stops_and_restarts(void **state)
{
    char line[2048];
    (void)state;
    run("--asc flat.asc --path flat.csv --name flat --sensor-gap 0.5,5", line, sizeof line);
    printf("%s", line);
    assert_true(field(line, "stop_reasons") == 5 && field(line, "stops") == 1);
    assert_true(isfinite(field(line, "lap_s")) && field(line, "lap_s") > 5.0);
    assert_true(field(line, "viol_exact") == 0 && field(line, "lifted_wheels") == 0);
    run("--asc flat.asc --path flat.csv --name flat --sensor-gap 0.5,1000", line, sizeof line);
    printf("%s", line);
    assert_true(field(line, "stop_reasons") == 5);
    assert_true(isinf(field(line, "lap_s")) && field(line, "dist_m") < 22.0);
}

/* The largest swing (max - min) of any wheel's load / static within one
 * 20 ms control tick, over the rows of a --step-csv file. */
static double worst_tick_swing(const char *path)
{
    char row[4096];
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    double worst = 0.0;
    long tick = -1, rows = 0;
    int w;
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    assert_non_null(fgets(row, sizeof row, f)); /* header */
    while (fgets(row, sizeof row, f) != NULL) {
        double t, fc, fo, st, v, n[3];
        long k;
        assert_int_equal(sscanf(row, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &t, &fc, &fo, &st, &v, &n[0],
                                &n[1], &n[2]),
                         8);
        k = (long)floor((t - 1e-7) / 0.02); /* the tick this step belongs to */
        if (k != tick) {
            for (w = 0; w < 3 && tick >= 0; ++w) {
                worst = fmax(worst, hi[w] - lo[w]);
            }
            for (w = 0; w < 3; ++w) {
                lo[w] = INFINITY;
                hi[w] = -INFINITY;
            }
            tick = k;
        }
        for (w = 0; w < 3; ++w) {
            lo[w] = fmin(lo[w], n[w]);
            hi[w] = fmax(hi[w], n[w]);
        }
        ++rows;
    }
    fclose(f);
    assert_true(rows > 1000);
    return worst;
}

/* The front wheel's steering moves to each tick's command over the tick,
 * as a steering servo does. Held as a step every 20 ms instead, the rigid
 * wheel's lateral row must turn the vehicle's yaw rate within one ODE
 * step: an impulse that took the inner rear wheel on the steady circle
 * from 0.5 to 0.1 - 0.2 of its static load in the first milliseconds of
 * every tick, and lifted it at any load reserve (docs/results.md 9.7).
 * Steady turning between 1 and 7 s: no wheel's load swings by 0.1 of
 * static within a tick (measured 0.04; held: 0.39); with the governor's
 * reserve of 5 % no wheel lifts and the least load stays above 1 % of
 * static (measured 2.0 %; held: 1 wheel lifted, 0). */
static void test_circle_steering_continuous(void **state)
{
    char on[2048], off[2048];
    (void)state;
    run("--asc circle.asc --path circle.csv --step-csv c.csv --step-from 1 --step-to 7", on, sizeof on);
    assert_true(worst_tick_swing("c.csv") < 0.1);
    run("--asc circle.asc --path circle.csv --step-csv c.csv --step-from 1 --step-to 7 --steer-hold",
        off, sizeof off);
    assert_true(worst_tick_swing("c.csv") > 0.2);
    run("--asc circle.asc --path circle.csv --load-reserve 0.05", on, sizeof on);
    run("--asc circle.asc --path circle.csv --load-reserve 0.05 --steer-hold", off, sizeof off);
    printf("%s%s", on, off);
    assert_true(field(on, "lifted_wheels") == 0 && field(on, "n_min") >= 0.01);
    assert_true(field(on, "viol_exact") == 0 && field(on, "slid") == 0);
    assert_true(isfinite(field(on, "lap_s")));
    assert_true(field(off, "lifted_wheels") >= 1);
}

/* The mean and the extremes of the lateral error (lat_err_m, + left of the
 * path, m) over a --csv file's rows with s_h in [s0, s1] m. */
static void lateral_error(const char *path, double s0, double s1, double *mean, double *lo, double *hi)
{
    char row[4096];
    double sum = 0.0;
    long n = 0;
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    assert_non_null(fgets(row, sizeof row, f)); /* header */
    *lo = INFINITY;
    *hi = -INFINITY;
    while (fgets(row, sizeof row, f) != NULL) {
        double sh = NAN, lat = NAN;
        char *tok = strtok(row, ",");
        int col = 0;
        for (; tok != NULL; tok = strtok(NULL, ","), ++col) {
            if (col == 1) sh = strtod(tok, NULL);
            if (col == 21) lat = strtod(tok, NULL); /* lat_err_m */
        }
        assert_true(col == 25);
        if (sh >= s0 && sh <= s1) {
            sum += lat;
            *lo = fmin(*lo, lat);
            *hi = fmax(*hi, lat);
            ++n;
        }
    }
    fclose(f);
    assert_true(n > 50);
    *mean = sum / (double)n;
}

/* The path trackers on the level rho = 8 m circle (docs/results.md 9.11),
 * with the governor's tracking tolerance at 0.005 1/m, where neither lifts
 * a wheel (kerr_* count the ticks before the first lift-off). Pure pursuit
 * steers the rear axle's circle through a point of the path: in the steady
 * turn that point is on the rear axle's circle, so the rear axle runs on
 * the path (radius rho) and the CG, b = 0.8 m ahead of it, on radius
 * sqrt(rho^2 + b^2): 0.0399 m outside the path (lat -0.0399), its course
 * curving at 1/sqrt(rho^2 + b^2), 0.00062 1/m less than the path (measured
 * -0.0403 m: the steering's tick); its start from rest, with a 2 m
 * look-ahead, turns the course by up to 0.067 1/m away from the path's
 * (p99 0.050). The course tracker (--tracker course) commands the CG's
 * course curvature through the tricycle's kinematics (the path's plus a
 * feedback bounded by --track-band, 0.01 1/m): in the steady turn its CG is
 * on the path (the feed-forward's circle is the path's: |lat| < 2 mm;
 * measured 0.3 mm) and every tick's course curvature within the band of
 * the path's (measured max 0.0027, p99 0.0011); pursuit's p99 is not. */
static void test_circle_course_tracker(void **state)
{
    char pp[2048], ct[2048];
    const double rho = 8.0, b = 1.6 - 0.8, band = 0.01;
    double mean, lo, hi;
    (void)state;
    run("--asc circle.asc --path circle.csv --path-kappa-tol 0.005 --csv a.csv", pp, sizeof pp);
    run("--asc circle.asc --path circle.csv --path-kappa-tol 0.005 --csv b.csv --tracker course", ct, sizeof ct);
    printf("%s%s", pp, ct);
    assert_true(field(pp, "lifted_wheels") == 0 && field(ct, "lifted_wheels") == 0);
    assert_true(field(pp, "viol_exact") == 0 && field(ct, "viol_exact") == 0);
    lateral_error("a.csv", 20.0, 40.0, &mean, &lo, &hi);
    assert_close_abs(mean, rho - sqrt(rho * rho + b * b), 0.002);
    assert_close_abs(field(pp, "kerr_med"), 1.0 / rho - 1.0 / sqrt(rho * rho + b * b), 0.0002);
    assert_true(field(pp, "kerr_p99") > band);
    lateral_error("b.csv", 20.0, 40.0, &mean, &lo, &hi);
    assert_true(fabs(mean) < 0.002 && lo > -0.002 && hi < 0.002);
    assert_true(field(ct, "kerr_max") <= band && field(ct, "kerr_n") > 300);
    assert_true(isfinite(field(ct, "lap_s")));
}

/* The plant starts on its three contacts: in the core's pose at the path's
 * first point every wheel touches at once, so on the bundled drive's
 * hillside (data/hill-crater) no wheel lifts in the first 0.6 s, the load
 * at least 0.3 of static (measured 0.389: the launch's load transfer).
 * Placed by the ground's normal under the CG and raised until no wheel is
 * below the ground (--place-normal, before), a rear wheel hung for 0.1 s,
 * dropped and bounced, and the observer, started once every wheel carried
 * 5 % at a tick, saw it lift at 0.16 s (docs/results.md 9.7). */
static void test_start_on_contacts(void **state)
{
    char on[2048], off[2048], args[3072];
    const char *repo = getenv("FSA_REPO");
    char root[1100];
    (void)state;
    snprintf(root, sizeof root, "%s", repo != NULL && repo[0] == '/' ? repo : home);
    snprintf(args, sizeof args, "--asc '%s/data/hill-crater/terrain.asc' --path '%s/data/hill-crater/path.csv' "
             "--t-max 0.6", root, root);
    run(args, on, sizeof on);
    strcat(args, " --place-normal");
    run(args, off, sizeof off);
    printf("%s%s", on, off);
    assert_true(field(on, "lifted_wheels") == 0 && field(on, "n_min") >= 0.3);
    assert_true(field(off, "lifted_wheels") >= 1);
}

/* Column col of a --step-csv file's rows in [t0, t1]: n values into out
 * (at most cap), the step times into t. */
static int step_column(const char *path, const char *col, double t0, double t1, double *t, double *out,
                       int cap)
{
    static char row[8192];
    char *tok, *save = NULL;
    int idx = -1, k = 0, n = 0;
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    assert_non_null(fgets(row, sizeof row, f));
    row[strcspn(row, "\r\n")] = '\0';
    for (tok = strtok_r(row, ",", &save); tok != NULL; tok = strtok_r(NULL, ",", &save), ++k) {
        if (strcmp(tok, col) == 0) idx = k;
    }
    assert_true(idx >= 0);
    while (n < cap && fgets(row, sizeof row, f) != NULL) {
        double ts = strtod(row, NULL), v = NAN;
        save = NULL;
        k = 0;
        for (tok = strtok_r(row, ",", &save); tok != NULL; tok = strtok_r(NULL, ",", &save), ++k) {
            if (k == idx) {
                v = strtod(tok, NULL);
                break;
            }
        }
        if (ts >= t0 && ts <= t1) {
            t[n] = ts;
            out[n++] = v;
        }
    }
    fclose(f);
    return n;
}

/* The crater's rim (data/hill-crater, --v-desired 4: the governor's caps
 * never bind): the rear-right wheel unloads at 9.51 s and the plant rolls
 * over at 10.72 s (docs/results.md 9.9). The rigid body's own equations
 * give its loads back: with the plant's contacts and accelerations the
 * six Newton-Euler equations (--step-csv nA_*) reproduce its normal forces
 * within 0.01 of static while all three touch (an independent
 * cross-check of the trace). The plant's CG course turns at about -0.065
 * 1/m there (a lateral acceleration of 1 m/s^2 on a straight path) while
 * its heading turns at 0.007: a check whose three points turn with the
 * heading (a constant crab, --crab-const) has the state inside the exact
 * FSA all the way to the rollover (0 violations); along the course's own
 * curvature the state leaves it within a tick of the lift-off
 * (measured: 16 violation ticks, the first at 9.54 s), and the step
 * trace's slice along the course (--step-course) excludes the plant's own
 * sdd within 20 ms of the lift (lower bound above it). */
static void test_rim_unload_seen(void **state)
{
    enum { CAP = 4000 };
    static double t[CAP], n[CAP], na[CAP], lo[CAP], u[CAP];
    char on[2048], off[2048], args[3072];
    const char *repo = getenv("FSA_REPO");
    char root[1100];
    const char *const wn[3] = {"n_front", "n_rl", "n_rr"}, *const wa[3] = {"nA_f", "nA_rl", "nA_rr"};
    double worst = 0.0, t_out = INFINITY, t_lift = INFINITY;
    int k, w, m;
    (void)state;
    snprintf(root, sizeof root, "%s", repo != NULL && repo[0] == '/' ? repo : home);
    snprintf(args, sizeof args, "--asc '%s/data/hill-crater/terrain.asc' --path '%s/data/hill-crater/path.csv' "
             "--v-desired 4 --t-max 11", root, root);
    strcat(args, " --crab-const");
    run(args, off, sizeof off);
    args[strlen(args) - strlen(" --crab-const")] = '\0';
    strcat(args, " --step-csv c.csv --step-course --step-from 9.3 --step-to 9.6");
    run(args, on, sizeof on);
    printf("%s%s", on, off);
    assert_true(field(on, "rolled") == 1 && field(off, "rolled") == 1);
    assert_true(field(off, "viol_exact") == 0);
    assert_true(field(on, "viol_exact") >= 5);
    assert_true(fabs(field(on, "first_lift_s") - 9.51) < 0.05 && field(on, "first_lift_wheel") == 2);
    for (w = 0; w < 3; ++w) {
        int touching = 1;
        m = step_column("c.csv", wn[w], 9.3, 9.6, t, n, CAP);
        assert_int_equal(step_column("c.csv", wa[w], 9.3, 9.6, t, na, CAP), m);
        assert_true(m > 1000);
        for (k = 0; k < m; ++k) {
            touching = touching && n[k] > 0.0;
            if (w == 2 && !(n[k] > 0.0) && t[k] < t_lift) t_lift = t[k];
            if (touching) worst = fmax(worst, fabs(n[k] - na[k]));
        }
    }
    assert_true(worst < 0.01);
    m = step_column("c.csv", "exact_lo_mps2", 9.3, 9.6, t, lo, CAP);
    assert_int_equal(step_column("c.csv", "u_mps2", 9.3, 9.6, t, u, CAP), m);
    for (k = 0; k < m; ++k) {
        if (t[k] < 9.45) assert_true(lo[k] < u[k]);  /* inside before the unload */
        if (lo[k] > u[k] && t[k] < t_out) t_out = t[k];
    }
    printf("loads reproduced within %.4f of static; RR at 0 from %.4f s; slice excludes sdd from %.4f s\n",
           worst, t_lift, t_out);
    assert_true(isfinite(t_lift) && isfinite(t_out) && fabs(t_out - t_lift) < 0.02);
}

/* fsa-drive ARGS through the daemon on a private LCM port: its summary. */
static void run_daemon(const char *args, char *line, size_t size)
{
    static int k;
    char a[2048];
    snprintf(a, sizeof a, "%s --daemon '%s' --lcm-url 'udpm://239.255.76.67:%d?ttl=0' --daemon-log daemon.log",
             args, governor, 40000 + (int)(getpid() % 20000) + k++);
    run(a, line, size);
}

/* The link worked: every tick's frame read back, no LCM message lost or
 * rejected, the receiver never timed out nor saw a bad frame. */
static void link_clean(const char *d)
{
    assert_true(field(d, "frames_in") == field(d, "ticks"));
    assert_true(field(d, "lcm_lost") == 0 && field(d, "lcm_rejected") == 0);
    assert_true(field(d, "timeouts") == 0 && field(d, "bad_frames") == 0);
    assert_true(field(d, "frames_lost") == 0);
}

/* The daemon's tick at t sees the pose of t - 20 ms (a pose reaches it
 * after its tick at the same time) and predicts from that pose's stamp:
 * its loop is the in-process loop with one period more between the pose
 * and the frame, i.e. --latency-ms 120 and the governor's latency 170 ms
 * (120 + the 20 ms frame period + the 30 ms actuator). The two must give
 * the same run: every figure of the summary equal (stops aside: the
 * daemon's first frame is a STOP, no pose yet). */
static void same_run(const char *in, const char *d)
{
    static const char *const keys[] = {"viol_model", "viol_exact", "unchecked", "lifted_wheels",
                                       "slid", "n_min", "friction_use", "dist_m", "lap_s",
                                       "ticks", "timeouts", "bad_frames"};
    size_t k;
    for (k = 0; k < sizeof keys / sizeof keys[0]; ++k) {
        if (field(in, keys[k]) != field(d, keys[k]) && !(isinf(field(in, keys[k])) && isinf(field(d, keys[k])))) {
            print_error("%s: in process %g, daemon %g\n", keys[k], field(in, keys[k]), field(d, keys[k]));
            fail();
        }
    }
}

/* Flat and straight through the daemon: 0 violations, lift-offs, slides,
 * and the in-process run with the daemon's pose pickup, figure for figure. */
static void test_daemon_flat(void **state)
{
    char in[2048], d[2048];
    (void)state;
    run("--asc flat.asc --path flat.csv --name flat --latency-ms 120 --gov-latency-ms 170", in, sizeof in);
    run_daemon("--asc flat.asc --path flat.csv --name flat", d, sizeof d);
    printf("%s%s", in, d);
    assert_non_null(strstr(d, " link=daemon-candump "));
    link_clean(d);
    assert_true(field(d, "viol_model") == 0 && field(d, "viol_exact") == 0);
    assert_true(field(d, "unchecked") == 0);
    assert_true(field(d, "lifted_wheels") == 0 && field(d, "slid") == 0);
    same_run(in, d);
}

/* The road bump, obeying: whatever the in-process loop achieves there (it
 * lifts wheels and leaves the FSA: docs/results.md section 9), the daemon's
 * loop achieves too, figure for figure. */
static void test_daemon_bump(void **state)
{
    char in[2048], d[2048];
    (void)state;
    run("--asc bump.asc --path bump.csv --name bump --latency-ms 120 --gov-latency-ms 170", in, sizeof in);
    run_daemon("--asc bump.asc --path bump.csv --name bump", d, sizeof d);
    printf("%s%s", in, d);
    link_clean(d);
    same_run(in, d);
}

/* Sensor noise through the daemon (sigma = 2 cm, the variance in each
 * heightmap_tile_t): the daemon's governor conditions the tiles as the
 * library does in process. It receives each tile as 32 x 32 pieces, and a
 * piece's fit reads the cells around it as the map holds them then, so its
 * map is the in-process one fed the same pieces in the same order
 * (--tile-piece 32), with the daemon's pose pickup: figure for figure. */
static void test_daemon_noise(void **state)
{
    char in[2048], d[2048], whole[2048];
    (void)state;
    run("--asc flat.asc --path flat.csv --name flat --noise 0.02 --seed 1 --latency-ms 120 "
        "--gov-latency-ms 170 --tile-piece 32", in, sizeof in);
    run_daemon("--asc flat.asc --path flat.csv --name flat --noise 0.02 --seed 1", d, sizeof d);
    /* the whole tile at once: a different map (here the lap differs) */
    run("--asc flat.asc --path flat.csv --name flat --noise 0.02 --seed 1 --latency-ms 120 "
        "--gov-latency-ms 170", whole, sizeof whole);
    printf("%s%s%s", in, d, whole);
    link_clean(d);
    same_run(in, d);
    assert_true(field(whole, "lap_s") != field(d, "lap_s"));
}

/* Lock-step: two daemon runs with frame loss from the same seed write the
 * same per-tick CSV and the same summary but for the wall-clock figure. */
static void test_daemon_deterministic(void **state)
{
    char a[2048], b[2048], *cut;
    (void)state;
    run_daemon("--asc bump.asc --path bump.csv --drop 0.2 --seed 5 --csv d1.csv", a, sizeof a);
    run_daemon("--asc bump.asc --path bump.csv --drop 0.2 --seed 5 --csv d2.csv", b, sizeof b);
    printf("%s%s", a, b);
    assert_true(field(a, "frames_lost") > 0);
    assert_int_equal(system("cmp -s d1.csv d2.csv"), 0);
    assert_non_null(cut = strstr(a, " slowest_tick_ms="));
    *cut = '\0';
    assert_non_null(cut = strstr(b, " slowest_tick_ms="));
    *cut = '\0';
    assert_string_equal(a, b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flat_obeys),
        cmocka_unit_test(test_bump_ignored),
        cmocka_unit_test(test_latency_binds),
        cmocka_unit_test(test_bump_hold_robust),
        cmocka_unit_test(test_flat_noise),
        cmocka_unit_test(test_no_frames_no_motion),
        cmocka_unit_test(test_observer_resistance),
        cmocka_unit_test(test_circle_brakes_to_plan_end),
        cmocka_unit_test(test_circle_steering_continuous),
        cmocka_unit_test(test_circle_course_tracker),
        cmocka_unit_test(test_start_on_contacts),
        cmocka_unit_test(test_rim_unload_seen),
        cmocka_unit_test(test_circle_rollover_ends_run),
        cmocka_unit_test(test_stale_terrain_stops_and_restarts),
        cmocka_unit_test(test_seeded),
        cmocka_unit_test(test_daemon_flat),
        cmocka_unit_test(test_daemon_bump),
        cmocka_unit_test(test_daemon_noise),
        cmocka_unit_test(test_daemon_deterministic),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
