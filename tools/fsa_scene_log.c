/* fsa-scene-log: turn a scene (terrain .asc + path CSV) into an LCM log as a
 * vehicle would record it: poses at a fixed rate along the path at a speed
 * profile, and heightmap tiles around the vehicle as a sensor of limited
 * range would deliver them while driving. See --help. Deterministic: the
 * same inputs give the same log, byte for byte. */
#define _POSIX_C_SOURCE 200809L

#include <lcm/eventlog.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fsa/path.h"
#include "fsa_files.h"
#include "fsa_lcm_heightmap_tile_t.h"
#include "fsa_lcm_pose_t.h"
#include "noise.h"

#define TILE 32

typedef struct opts {
    const char *terrain, *path, *vehicle, *out;
    double speed, accel, rate, sensor_rate, range, cell, pose_cut;
    double noise; /* --noise: tile height noise sigma, m (0: none) */
    unsigned long long seed;
    long long t0;
} opts;

static void usage(FILE *f)
{
    fprintf(f,
            "usage: fsa-scene-log --terrain F.asc --path F.csv --vehicle F.ini --out LOG [options]\n"
            "\n"
            "Writes an LCM log of a drive along the path: FSA_POSE (fsa_lcm.pose_t) at\n"
            "--rate Hz and FSA_TILE (fsa_lcm.heightmap_tile_t, 32x32 cells on the lattice of\n"
            "cell centres at multiples of --cell) at --sensor-rate Hz, covering the cells\n"
            "within --range m ahead of the vehicle (a forward half-disc).\n"
            "  --speed V         cruise speed, m/s (default 3)\n"
            "  --accel A         start/stop acceleration, m/s^2 (default 1)\n"
            "  --rate HZ         pose rate (default 50)\n"
            "  --sensor-rate HZ  tile sweeps per second (default 2)\n"
            "  --range M         sensor range (default 12)\n"
            "  --cell M          tile resolution; must match the daemon's [map] cell_m (default 0.25)\n"
            "  --t0 US           utime of the first pose (default 1700000000000000)\n"
            "  --pose-cut S      no poses after S seconds (tiles go on): a cut pose stream\n"
            "  --noise SIGMA     add seeded Gaussian noise of SIGMA m to every tile height\n"
            "                    (the same deviate for a world cell in every sweep, as a\n"
            "                    fused map's error) and write variance SIGMA^2 per cell;\n"
            "                    without it (default 0) the tiles' variance is NaN (unknown)\n"
            "  --seed N          the noise's seed (default 1)\n"
            "Exit status: 0 done, 2 bad input.\n");
}

static int parse(int argc, char **argv, opts *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->speed = 3.0;
    o->accel = 1.0;
    o->rate = 50.0;
    o->sensor_rate = 2.0;
    o->range = 12.0;
    o->cell = 0.25;
    o->t0 = 1700000000000000LL;
    o->pose_cut = 1e30;
    o->seed = 1;
    for (i = 1; i < argc; ++i) {
        const char *k = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        double *num = NULL;
        if (strcmp(k, "--help") == 0) {
            usage(stdout);
            exit(0);
        }
        if (v == NULL) {
            fprintf(stderr, "fsa-scene-log: %s needs a value\n", k);
            return -1;
        }
        if (strcmp(k, "--terrain") == 0) o->terrain = v;
        else if (strcmp(k, "--path") == 0) o->path = v;
        else if (strcmp(k, "--vehicle") == 0) o->vehicle = v;
        else if (strcmp(k, "--out") == 0) o->out = v;
        else if (strcmp(k, "--speed") == 0) num = &o->speed;
        else if (strcmp(k, "--accel") == 0) num = &o->accel;
        else if (strcmp(k, "--rate") == 0) num = &o->rate;
        else if (strcmp(k, "--sensor-rate") == 0) num = &o->sensor_rate;
        else if (strcmp(k, "--range") == 0) num = &o->range;
        else if (strcmp(k, "--cell") == 0) num = &o->cell;
        else if (strcmp(k, "--pose-cut") == 0) num = &o->pose_cut;
        else if (strcmp(k, "--t0") == 0) o->t0 = strtoll(v, NULL, 10);
        else if (strcmp(k, "--seed") == 0) o->seed = strtoull(v, NULL, 10);
        else if (strcmp(k, "--noise") == 0) {
            char *end;
            o->noise = strtod(v, &end);
            if (*end != '\0' || !(o->noise >= 0.0 && o->noise < 10.0)) {
                fprintf(stderr, "fsa-scene-log: --noise takes a sigma in 0..10 m\n");
                return -1;
            }
        }
        else {
            fprintf(stderr, "fsa-scene-log: unknown option %s (see --help)\n", k);
            return -1;
        }
        if (num != NULL) {
            char *end;
            *num = strtod(v, &end);
            if (*end != '\0' || !(*num > 0.0)) {
                fprintf(stderr, "fsa-scene-log: %s takes a number > 0\n", k);
                return -1;
            }
        }
        ++i;
    }
    if (!o->terrain || !o->path || !o->vehicle || !o->out) {
        fprintf(stderr, "fsa-scene-log: --terrain, --path, --vehicle and --out are required\n");
        return -1;
    }
    return 0;
}

static void write_event(lcm_eventlog_t *log, int64_t t, const char *channel, void *buf, int len)
{
    lcm_eventlog_event_t ev;
    memset(&ev, 0, sizeof ev);
    ev.timestamp = t;
    ev.channellen = (int32_t)strlen(channel);
    ev.datalen = len;
    ev.channel = (char *)channel;
    ev.data = buf;
    lcm_eventlog_write_event(log, &ev);
}

/* Body-to-world rotation to a unit quaternion (w, x, y, z). */
static void quaternion(const fsa_mat3 *r, double q[4])
{
    const double (*m)[3] = r->m;
    double tr = m[0][0] + m[1][1] + m[2][2];
    if (tr > 0.0) {
        double s = 2.0 * sqrt(1.0 + tr);
        q[0] = 0.25 * s;
        q[1] = (m[2][1] - m[1][2]) / s;
        q[2] = (m[0][2] - m[2][0]) / s;
        q[3] = (m[1][0] - m[0][1]) / s;
    } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
        double s = 2.0 * sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]);
        q[0] = (m[2][1] - m[1][2]) / s;
        q[1] = 0.25 * s;
        q[2] = (m[0][1] + m[1][0]) / s;
        q[3] = (m[0][2] + m[2][0]) / s;
    } else if (m[1][1] > m[2][2]) {
        double s = 2.0 * sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]);
        q[0] = (m[0][2] - m[2][0]) / s;
        q[1] = (m[0][1] + m[1][0]) / s;
        q[2] = 0.25 * s;
        q[3] = (m[1][2] + m[2][1]) / s;
    } else {
        double s = 2.0 * sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]);
        q[0] = (m[1][0] - m[0][1]) / s;
        q[1] = (m[0][2] + m[2][0]) / s;
        q[2] = (m[1][2] + m[2][1]) / s;
        q[3] = 0.25 * s;
    }
}

/* One sensor sweep from (x, y) heading psi: every 32x32 lattice tile that
 * meets the forward half-disc of radius range. */
static int sweep(lcm_eventlog_t *log, const opts *o, const fsa_terrain *t, double x, double y,
                 double psi, int64_t utime, fsa_lcm_heightmap_tile_t *msg, unsigned char *buf, int cap)
{
    double span = TILE * o->cell;
    int ti0 = (int)floor((x - o->range) / span), ti1 = (int)floor((x + o->range) / span);
    int tj0 = (int)floor((y - o->range) / span), tj1 = (int)floor((y + o->range) / span);
    int ti, tj, i, j, sent = 0;
    for (tj = tj0; tj <= tj1; ++tj) {
        for (ti = ti0; ti <= ti1; ++ti) {
            int known = 0, len;
            memset(msg, 0, sizeof *msg);
            msg->utime = utime;
            msg->resolution = o->cell;
            msg->origin[0] = ti * span;
            msg->origin[1] = tj * span;
            msg->nx = msg->ny = TILE;
            for (j = 0; j < TILE; ++j) {
                for (i = 0; i < TILE; ++i) {
                    double cx = msg->origin[0] + i * o->cell, cy = msg->origin[1] + j * o->cell, z;
                    double dx = cx - x, dy = cy - y;
                    int seen = hypot(dx, dy) <= o->range && dx * cos(psi) + dy * sin(psi) >= -1.0 &&
                               fsa_terrain_height(t, cx, cy, &z, NULL, NULL) == FSA_OK;
                    if (seen && o->noise > 0.0) {
                        z += o->noise * fsa_noise_gauss(o->seed, fsa_noise_index(cx, o->cell),
                                                        fsa_noise_index(cy, o->cell));
                    }
                    msg->heights[i + TILE * j] = seen ? (float)z : NAN;
                    msg->variance[i + TILE * j] =
                        seen && o->noise > 0.0 ? (float)(o->noise * o->noise) : NAN;
                    known += seen;
                }
            }
            if (known == 0) {
                continue;
            }
            len = fsa_lcm_heightmap_tile_t_encode(buf, 0, cap, msg);
            write_event(log, utime, "FSA_TILE", buf, len);
            sent++;
        }
    }
    return sent;
}

/* Speed at horizontal arc length s of a path of length L: a trapezoid
 * with a crawl floor so that the drive starts. */
static double speed_at(const opts *o, double s, double len)
{
    double v = o->speed, a = sqrt(2.0 * o->accel * s), b = sqrt(2.0 * o->accel * (len - s));
    v = a < v ? a : v;
    v = b < v ? b : v;
    return v < 0.3 ? 0.3 : v;
}

static int drive(const opts *o, const fsa_terrain *t, const fsa_vehicle *veh, const fsa_spline *sp,
                 lcm_eventlog_t *log)
{
    static fsa_lcm_heightmap_tile_t tile;
    static unsigned char buf[16384];
    double dt = 1.0 / o->rate, s = 0.0, psi_prev = 0.0, next_sweep = 0.0, time = 0.0;
    int k = 0, tiles = 0, poses = 0;
    while (s <= sp->length_m) {
        fsa_lcm_pose_t p;
        fsa_pose pose;
        double x, y, psi, v = speed_at(o, s, sp->length_m);
        int64_t utime = o->t0 + (int64_t)llround(time * 1e6);
        fsa_spline_eval(sp, s, &x, &y, &psi);
        if (time >= next_sweep - 1e-9) {
            tiles += sweep(log, o, t, x, y, psi, utime, &tile, buf, (int)sizeof buf);
            next_sweep += 1.0 / o->sensor_rate;
        }
        if (time < o->pose_cut && fsa_pose_solve(t, veh, x, y, psi, 1e-9, &pose) == FSA_OK) {
            memset(&p, 0, sizeof p);
            p.utime = utime;
            p.position[0] = pose.c.x;
            p.position[1] = pose.c.y;
            p.position[2] = pose.c.z;
            quaternion(&pose.R, p.orientation);
            p.speed = v;
            p.yaw_rate = k == 0 ? 0.0 : remainder(psi - psi_prev, 6.283185307179586) / dt;
            write_event(log, utime, "FSA_POSE", buf, fsa_lcm_pose_t_encode(buf, 0, (int)sizeof buf, &p));
            poses++;
        }
        psi_prev = psi;
        s += v * dt;
        time += dt;
        k++;
    }
    fprintf(stderr, "fsa-scene-log: %d poses, %d tiles over %.1f s\n", poses, tiles, time);
    return poses > 0 ? 0 : -1;
}

int main(int argc, char **argv)
{
    opts o;
    fsa_terrain t;
    fsa_cell *cells = NULL;
    fsa_vehicle veh;
    fsa_file_error err;
    double *xy = NULL;
    int n = 0, rc;
    fsa_spline sp;
    fsa_spline_knot *knots;
    lcm_eventlog_t *log;
    if (parse(argc, argv, &o) != 0) {
        return 2;
    }
    if (fsa_read_asc(o.terrain, &t, &cells, &err) != FSA_FILE_OK ||
        fsa_read_path_csv(o.path, &xy, &n, &err) != FSA_FILE_OK ||
        fsa_read_vehicle_ini(o.vehicle, &veh, &err) != FSA_FILE_OK) {
        fprintf(stderr, "fsa-scene-log: %s:%d: %s\n", err.file, err.line, err.msg);
        return 2;
    }
    knots = malloc(sizeof *knots * (size_t)n);
    if (knots == NULL || fsa_spline_fit(&sp, knots, n, xy, n) != FSA_OK) {
        fprintf(stderr, "fsa-scene-log: cannot fit the path\n");
        return 2;
    }
    if ((log = lcm_eventlog_create(o.out, "w")) == NULL) {
        fprintf(stderr, "fsa-scene-log: %s: cannot create\n", o.out);
        return 2;
    }
    rc = drive(&o, &t, &veh, &sp, log);
    lcm_eventlog_destroy(log);
    free(knots);
    free(xy);
    free(cells);
    return rc == 0 ? 0 : 2;
}
