/* The bundled drive with a planner that re-publishes an overlapping plan
 * every N poses (a window of the bundled plan's vertices from K (default
 * 2) behind the vehicle to 28 ahead, sliding forward with it), for callgrind
 * (docs/results.md 10.4):
 *
 *   replan-drive [--spline natural|local] [--every N] [--behind K] [--throw]
 *                [--hold-ms T]
 *
 * --every 0: no planner, the bundled plan once (drive_replay.h). --caps
 * FILE: each update's cap, one a line.
 * --hold-ms T: the governor's hold_us (hold-robust FSAs; default 0).
 * --throw: invalidate the governor after every re-plan that changed the
 * vertices (the overlap thrown away: that update recomputes every node, as
 * the natural spline's does), else keep what set_plan keeps.
 * Prints the updates, the re-plans, the FSAs evaluated and a hash of every
 * output (caps, accelerations, reasons, profile) so that runs can be
 * compared. Run under
 *   valgrind --tool=callgrind --toggle-collect=fsa_governor_update
 * for the update's instructions. A tool, not the core: stdio, LCM. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "../drive_replay.h"

static uint64_t mix(uint64_t h, const void *p, size_t n)
{
    const unsigned char *c = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < n; ++i) {
        h = (h ^ c[i]) * 1099511628211ull; /* FNV-1a */
    }
    return h;
}

int main(int argc, char **argv)
{
    static drive_replay d;
    const char *repo = getenv("FSA_REPO");
    int every = 10, local = 0, throw_away = 0, i, last_lo = -1, last_hi = -1, behind = 2;
    double hold_ms = 0.0;
    long step = 0, replans = 0, evaluated = 0, after_sum = 0;
    int after_max = 0, fresh = 0;
    FILE *caps = NULL;
    uint64_t h = 1469598103934665603ull;
    int64_t t;
    for (i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--spline") == 0 && i + 1 < argc) {
            local = strcmp(argv[++i], "local") == 0;
        } else if (strcmp(argv[i], "--every") == 0 && i + 1 < argc) {
            every = (int)strtol(argv[++i], NULL, 10);
        } else if (strcmp(argv[i], "--behind") == 0 && i + 1 < argc) {
            behind = (int)strtol(argv[++i], NULL, 10);
        } else if (strcmp(argv[i], "--hold-ms") == 0 && i + 1 < argc) {
            hold_ms = strtod(argv[++i], NULL);
        } else if (strcmp(argv[i], "--throw") == 0) {
            throw_away = 1;
        } else if (strcmp(argv[i], "--caps") == 0 && i + 1 < argc) {
            caps = fopen(argv[++i], "w");
            if (caps == NULL) {
                perror(argv[i]);
                return 1;
            }
        } else {
            fprintf(stderr, "usage: %s [--spline natural|local] [--every N] [--behind K] [--throw] [--caps FILE] [--hold-ms T]\n", argv[0]);
            return 2;
        }
    }
    if (every < 0 || drive_open(&d, repo != NULL ? repo : ".", 1, 0) != 0) {
        return 1;
    }
    d.node->cfg.gov.plan_spline = local ? FSA_SPLINE_LOCAL : FSA_SPLINE_NATURAL;
    d.node->gov.cfg.plan_spline = d.node->cfg.gov.plan_spline;
#if FSA_GOV_HOLD_ROBUST
    d.node->cfg.gov.hold_us = (int64_t)llround(hold_ms * 1000.0);
    d.node->gov.cfg.hold_us = d.node->cfg.gov.hold_us;
#else
    (void)hold_ms;
#endif
    while (drive_step(&d, &t)) {
        fsa_governor_output out;
        int k;
        if (every > 0 && step % every == 0) {
            int v = drive_nearest_vertex(&d, d.node->state.x_m, d.node->state.y_m);
            int lo = v - behind < 0 ? 0 : v - behind, hi = v + 28 > d.plan_n ? d.plan_n : v + 28;
            if (fsa_governor_set_plan(&d.node->gov, d.plan_xy + 2 * lo, hi - lo) != FSA_OK) {
                fprintf(stderr, "step %ld: plan refused\n", step);
                return 1;
            }
            if (lo != last_lo || hi != last_hi) {
                if (throw_away) {
                    fsa_governor_invalidate(&d.node->gov); /* only when the plan changed */
                }
                replans++;
                fresh = 1;
            }
            last_lo = lo;
            last_hi = hi;
        }
        (void)fsa_governor_update(&d.node->gov, &d.node->state, t, &out);
        evaluated += d.node->gov.n_evaluated;
        if (fresh) {
            /* the update after a new plan */
            after_sum += d.node->gov.n_evaluated;
            after_max = d.node->gov.n_evaluated > after_max ? d.node->gov.n_evaluated : after_max;
            fresh = 0;
        }
        if (caps != NULL) {
            fprintf(caps, "%.17g\n", out.cap_mps);
        }
        h = mix(h, &out.cap_mps, sizeof out.cap_mps);
        h = mix(h, &out.sdd_min_mps2, sizeof out.sdd_min_mps2);
        h = mix(h, &out.sdd_max_mps2, sizeof out.sdd_max_mps2);
        h = mix(h, &out.reason, sizeof out.reason);
        h = mix(h, &out.flags, sizeof out.flags);
        for (k = 0; k < out.n_points; ++k) {
            double c = fsa_governor_profile_cap(&d.node->gov, k);
            h = mix(h, &c, sizeof c);
        }
        step++;
    }
    drive_close(&d);
    if (caps != NULL) {
        fclose(caps);
    }
    printf("updates %ld new plans %ld (every %d) spline %s %s: FSAs evaluated %ld (after a new "
           "plan: mean %.1f, max %d), output hash %016llx\n",
           step, replans, every, local ? "local" : "natural", throw_away ? "thrown" : "kept",
           evaluated, replans > 0 ? (double)after_sum / (double)replans : 0.0, after_max,
           (unsigned long long)h);
    return 0;
}
