/* The bundled drive (data/hill-crater/drive.lcmlog) as a governor sees it,
 * with its plan (data/hill-crater/path.csv, every few vertices: a plan has
 * at most FSA_GOV_PLAN_MAX_VERTICES), one step per pose message. Shared by
 * fsa-bench (the incremental update's steady-state time) and
 * test_lcm_incremental (the incremental governor against a full
 * recompute). A tool's helper, not the core: stdio, malloc, LCM.
 *
 * Messages go through fsa_lcm_node_handle (decode and validate, as the
 * daemon does); the caller then updates node->gov itself with node->state at
 * the pose's time (fsa_lcm_node_tick would drop a plan not sent over LCM). */
#ifndef FSA_DRIVE_REPLAY_H
#define FSA_DRIVE_REPLAY_H

#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fsa_daemon_config.h"
#include "fsa_files.h"
#include "fsa_lcm_node.h"
#include "fsa_loop.h"

typedef struct drive_replay {
    lcm_eventlog_t *log;
    fsa_daemon_config cfg;
    fsa_lcm_node *node;       /* malloc'ed (the governor is large) */
    double plan_xy[2 * FSA_GOV_PLAN_MAX_VERTICES];
    int plan_n;               /* vertices of the plan, 0 for the arc */
    int plan_set;             /* set on the governor (once its map exists) */
} drive_replay;

/* The plan: every k-th vertex of the path file and its last, k the least
 * that fits FSA_GOV_PLAN_MAX_VERTICES. Returns the count, 0 on error. */
static int drive_plan(const char *path_csv, double *out)
{
    fsa_file_error err;
    double *xy = NULL;
    int n = 0, k, i, m = 0;
    if (fsa_read_path_csv(path_csv, &xy, &n, &err) != FSA_FILE_OK) {
        fprintf(stderr, "%s:%d: %s\n", err.file, err.line, err.msg);
        return 0;
    }
    k = (n - 2) / (FSA_GOV_PLAN_MAX_VERTICES - 1) + 1;
    for (i = 0; i < n - 1 && m < FSA_GOV_PLAN_MAX_VERTICES - 1; i += k) {
        out[2 * m] = xy[2 * i];
        out[2 * m + 1] = xy[2 * i + 1];
        m++;
    }
    out[2 * m] = xy[2 * (n - 1)];
    out[2 * m + 1] = xy[2 * (n - 1) + 1];
    free(xy);
    return m + 1;
}

/* The plan's vertex nearest (x, y) (a planner's window around the vehicle:
 * test_lcm_incremental, replan-drive). */
static inline int drive_nearest_vertex(const drive_replay *d, double x, double y)
{
    int i, best = 0;
    double bd = 1e300;
    for (i = 0; i < d->plan_n; ++i) {
        double dx = d->plan_xy[2 * i] - x, dy = d->plan_xy[2 * i + 1] - y, dd = dx * dx + dy * dy;
        if (dd < bd) {
            bd = dd;
            best = i;
        }
    }
    return best;
}

/* Open the drive under the repository root repo; with_plan 0 follows the
 * arc. model_exact: the exact model's inscribed-8 tricycle instead of the
 * config's. Returns 0, or -1 after a message on stderr. */
static int drive_open(drive_replay *d, const char *repo, int with_plan, int model_exact)
{
    char path[1024];
    fsa_file_error err;
    memset(d, 0, sizeof *d);
    snprintf(path, sizeof path, "%s/data/governor.ini", repo);
    if (fsa_daemon_config_read(path, &d->cfg, &err) != FSA_FILE_OK) {
        fprintf(stderr, "%s:%d: %s\n", err.file, err.line, err.msg);
        return -1;
    }
    if (model_exact) {
        d->cfg.node.gov.vehicle.model.kind = FSA_MODEL_EXACT3D;
        d->cfg.node.gov.vehicle.model.contacts = FSA_CONTACTS_TRICYCLE;
        d->cfg.node.gov.vehicle.model.friction = FSA_X3_INSCRIBED;
        d->cfg.node.gov.vehicle.model.friction_sides = 8;
        d->cfg.node.gov.vehicle.model.gyroscopic = 0;
    }
    if (with_plan) {
        snprintf(path, sizeof path, "%s/data/hill-crater/path.csv", repo);
        d->plan_n = drive_plan(path, d->plan_xy);
        if (d->plan_n < 2) {
            return -1;
        }
    }
    snprintf(path, sizeof path, "%s/data/hill-crater/drive.lcmlog", repo);
    d->node = malloc(sizeof *d->node);
    d->log = lcm_eventlog_create(path, "r");
    if (d->node == NULL || d->log == NULL || fsa_lcm_node_init(d->node, &d->cfg.node) != FSA_OK) {
        fprintf(stderr, "%s: cannot open the drive\n", path);
        if (d->log != NULL) {
            lcm_eventlog_destroy(d->log);
        }
        free(d->node);
        d->node = NULL;
        d->log = NULL;
        return -1;
    }
    return 0;
}

static void drive_close(drive_replay *d)
{
    if (d->log != NULL) {
        lcm_eventlog_destroy(d->log);
    }
    free(d->node);
    d->node = NULL;
    d->log = NULL;
}

/* Apply messages up to and including the next accepted pose; *t_us = its
 * time. Returns 1, or 0 at the end of the log. */
static int drive_step(drive_replay *d, int64_t *t_us)
{
    lcm_eventlog_event_t *ev;
    while ((ev = lcm_eventlog_read_next_event(d->log)) != NULL) {
        int kind = strcmp(ev->channel, d->cfg.pose_channel) == 0   ? FSA_LCM_POSE
                   : strcmp(ev->channel, d->cfg.tile_channel) == 0 ? FSA_LCM_TILE
                                                                   : -1;
        int64_t t = kind >= 0 ? fsa_loop_peek_utime(ev->data, ev->datalen) : -1;
        int ok;
        t = t > 0 ? t : ev->timestamp;
        ok = kind >= 0 && fsa_lcm_node_handle(d->node, (fsa_lcm_kind)kind, ev->data, ev->datalen,
                                              t) == 0;
        lcm_eventlog_free_event(ev);
        if (d->plan_n > 0 && !d->plan_set && d->node->map_ready) {
            if (fsa_governor_set_plan(&d->node->gov, d->plan_xy, d->plan_n) != FSA_OK) {
                return 0;
            }
            d->plan_set = 1;
        }
        if (ok && kind == FSA_LCM_POSE && d->node->map_ready) {
            *t_us = t;
            return 1;
        }
    }
    return 0;
}

#endif /* FSA_DRIVE_REPLAY_H */
