/* fsa-replay: run the governor's control loop over a recorded LCM log, on
 * log time, through LCM's eventlog API. Writes a status CSV and the CAN
 * frames the daemon would have sent, as a candump-format log. The same log
 * gives byte-identical output every time: the clock is the events' own
 * timestamps and nothing else varies. See --help. */
#define _POSIX_C_SOURCE 200809L

#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fsa_candump.h"
#include "fsa_daemon_config.h"
#include "fsa_loop.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: fsa-replay LOG --config FILE [--status-csv F] [--candump F] [--can-if NAME]\n"
            "\n"
            "Replays LOG (an LCM log, e.g. from lcm-logger or fsa-scene-log) through the\n"
            "governor's control loop on log time: each message's own utime (as\n"
            "fsa-governor --clock log), for other channels the event timestamp.\n"
            "  --config FILE    the daemon configuration (see fsa-governor --help)\n"
            "  --status-csv F   one row per control tick (default: stdout); columns\n"
            "                   t_us,cap,sdd_min,sdd_max,binding_s,binding_plane,reason,\n"
            "                   flags,n_points,poses,tiles,paths,rejected,model, then the\n"
            "                   rejections so far by reason: rej_decode, rej_nonfinite, ...,\n"
            "                   rej_path (binding_plane: 0 pitch, 1 roll, 2 yaw of the quasi3d\n"
            "                   model, 3 the exact3d model, -1 none; model: 0 quasi3d, 1\n"
            "                   exact3d; the values of governor_status_t.lcm's constants).\n"
            "                   Numbers round-trip: %%.17g (the CAN frame's values are these\n"
            "                   rounded as fsa/capframe.h says: the cap down to 1 mm/s)\n"
            "  --candump F      the CAN frames, candump -l format\n"
            "  --can-if NAME    interface name written in the candump log (default: the\n"
            "                   config's [can] interface, else can0)\n"
            "  --help           this text\n"
            "At the end, on stderr: ticks and frames, the messages accepted and rejected\n"
            "by reason, for a channel whose every message was rejected the likely cause\n"
            "(e.g. resolution: [map] cell_m), and a warning if the log is truncated.\n"
            "Exit status: 0 done, 2 bad usage/config/log, 3 no pose or no tile accepted\n"
            "(the cap was 0 throughout: see the causes printed).\n");
}

static void write_header(FILE *f)
{
    int r;
    fprintf(f, "t_us,cap,sdd_min,sdd_max,binding_s,binding_plane,reason,flags,n_points,"
               "poses,tiles,paths,rejected,model");
    for (r = 0; r < FSA_REJ_COUNT; ++r) {
        fprintf(f, ",rej_%s", fsa_lcm_reject_name(r));
    }
    fputc('\n', f);
}

/* %.17g: every double round-trips (the frame's rounding can be redone). */
static void write_row(FILE *f, const fsa_loop_tick_out *o)
{
    const fsa_lcm_governor_status_t *s = &o->status;
    long rej = 0;
    int k;
    for (k = 0; k < 16; ++k) {
        rej += s->rejected[k];
    }
    fprintf(f, "%lld,%.17g,%.17g,%.17g,%.17g,%d,%d,%d,%d,%d,%d,%d,%ld,%d", (long long)o->t_us,
            s->cap, s->sdd_min, s->sdd_max, s->binding_s, s->binding_plane, s->reason, s->flags,
            (int)o->gov.n_points, s->accepted[FSA_ACC_POSES], s->accepted[FSA_ACC_TILES],
            s->accepted[FSA_ACC_PATHS], rej, s->model);
    for (k = 0; k < FSA_REJ_COUNT; ++k) {
        fprintf(f, ",%d", s->rejected[k]);
    }
    fputc('\n', f);
}

typedef struct outputs {
    FILE *csv, *candump;
    const char *ifname;
    uint32_t can_id;
} outputs;

static void emit(const outputs *out, const fsa_loop_tick_out *o)
{
    write_row(out->csv, o);
    if (o->frame_due && out->candump != NULL) {
        char line[128];
        fsa_candump_format(line, sizeof line, o->t_us, out->ifname, out->can_id, o->frame, 8);
        fputs(line, out->candump); /* the line ends with its newline */
    }
}

static int channel_kind(const fsa_daemon_config *c, const char *ch)
{
    if (strcmp(ch, c->pose_channel) == 0) {
        return FSA_LCM_POSE;
    }
    if (strcmp(ch, c->tile_channel) == 0) {
        return FSA_LCM_TILE;
    }
    if (strcmp(ch, c->path_channel) == 0) {
        return FSA_LCM_PATH;
    }
    return -1;
}

/* Run every tick due up to time t. */
static void ticks_until(fsa_loop *l, int64_t t, const outputs *out)
{
    fsa_loop_tick_out o;
    while (l->next_tick_us <= t) {
        fsa_loop_tick(l, l->next_tick_us, &o);
        emit(out, &o);
    }
}

static int replay(lcm_eventlog_t *log, fsa_daemon_config *cfg, fsa_lcm_node *node,
                  const outputs *out, long *end_of_events)
{
    fsa_loop loop;
    lcm_eventlog_event_t *ev;
    int started = 0;
    int64_t last = 0;
    write_header(out->csv);
    *end_of_events = 0;
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        int kind = channel_kind(cfg, ev->channel);
        *end_of_events = ftell(log->f);
        /* Log time: a message's own utime (as fsa-governor --clock log sees
         * it), else the event's timestamp; never backwards. */
        int64_t t = kind >= 0 ? fsa_loop_peek_utime(ev->data, ev->datalen) : -1;
        t = t > 0 ? t : ev->timestamp;
        t = t > last ? t : last;
        if (!started) {
            fsa_loop_init(&loop, cfg, node, t);
            started = 1;
        }
        ticks_until(&loop, t, out);
        if (kind >= 0) {
            (void)fsa_lcm_node_handle(node, (fsa_lcm_kind)kind, ev->data, ev->datalen, t);
        }
        last = t;
        lcm_eventlog_free_event(ev);
    }
    if (started) {
        ticks_until(&loop, last, out);
    }
    fprintf(stderr, "fsa-replay: %llu ticks, %llu frames\n", started ? (unsigned long long)loop.ticks : 0ULL,
            started ? (unsigned long long)loop.frames : 0ULL);
    return started ? 0 : -1;
}

/* After the last whole event: bytes left mean a log cut short (a logger
 * killed mid-write, a partial copy); LCM's reader stops there silently. */
static void check_truncated(lcm_eventlog_t *log, const char *path, long pos)
{
    struct stat sb;
    if (pos >= 0 && fstat(fileno(log->f), &sb) == 0 && (long long)sb.st_size > (long long)pos) {
        fprintf(stderr,
                "fsa-replay: warning: %s is truncated or damaged: %lld bytes after the last "
                "whole event (at byte %ld) were not replayed\n",
                path, (long long)sb.st_size - (long long)pos, pos);
    }
}

/* The messages accepted and rejected by reason; for a channel with none
 * accepted, the likely cause. 1 if no pose or no tile was accepted. */
static int report_messages(const fsa_lcm_node *n)
{
    int r, k;
    fprintf(stderr, "fsa-replay: accepted poses=%lu tiles=%lu paths=%lu; rejected:",
            (unsigned long)n->accepted[FSA_ACC_POSES], (unsigned long)n->accepted[FSA_ACC_TILES],
            (unsigned long)n->accepted[FSA_ACC_PATHS]);
    for (r = 0; r < FSA_REJ_COUNT; ++r) {
        if (n->rejected[r] != 0) {
            fprintf(stderr, " %s=%lu", fsa_lcm_reject_name(r), (unsigned long)n->rejected[r]);
        }
    }
    fprintf(stderr, "%s\n", n->rejected_kind[0] + n->rejected_kind[1] + n->rejected_kind[2] ? "" : " none");
    for (k = 0; k < 3; ++k) {
        if (n->accepted[k] == 0 && n->rejected_kind[k] > 0) {
            fprintf(stderr, "fsa-replay: every %s message rejected (%lu, last: %s): %s\n",
                    fsa_lcm_kind_name((fsa_lcm_kind)k), (unsigned long)n->rejected_kind[k],
                    fsa_lcm_reject_name(n->last_reject[k]), fsa_lcm_reject_hint(n->last_reject[k]));
        }
    }
    for (k = 0; k < 2; ++k) { /* poses and tiles: without either the cap is 0 */
        if (n->accepted[k] == 0) {
            fprintf(stderr, "fsa-replay: no %s accepted: the cap was 0 throughout\n",
                    fsa_lcm_kind_name((fsa_lcm_kind)k));
        }
    }
    return n->accepted[FSA_ACC_POSES] == 0 || n->accepted[FSA_ACC_TILES] == 0;
}

int main(int argc, char **argv)
{
    const char *log_path = NULL, *config = NULL, *csv = NULL, *candump = NULL, *ifname = NULL;
    fsa_daemon_config cfg;
    fsa_file_error err;
    fsa_lcm_node *node;
    lcm_eventlog_t *log;
    outputs out;
    int i, rc;
    long end_of_events;
    for (i = 1; i < argc; ++i) {
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(argv[i], "--help") == 0) {
            usage(stdout);
            return 0;
        } else if (argv[i][0] != '-' && log_path == NULL) {
            log_path = argv[i];
            continue;
        } else if (v == NULL) {
            fprintf(stderr, "fsa-replay: %s needs a value (see --help)\n", argv[i]);
            return 2;
        } else if (strcmp(argv[i], "--config") == 0) {
            config = v;
        } else if (strcmp(argv[i], "--status-csv") == 0) {
            csv = v;
        } else if (strcmp(argv[i], "--candump") == 0) {
            candump = v;
        } else if (strcmp(argv[i], "--can-if") == 0) {
            ifname = v;
        } else {
            fprintf(stderr, "fsa-replay: unknown option %s (see --help)\n", argv[i]);
            return 2;
        }
        ++i;
    }
    if (log_path == NULL || config == NULL) {
        fprintf(stderr, "fsa-replay: LOG and --config FILE are required (see --help)\n");
        return 2;
    }
    if (fsa_daemon_config_read(config, &cfg, &err) != FSA_FILE_OK) {
        fprintf(stderr, "fsa-replay: %s:%d: %s\n", err.file, err.line, err.msg);
        return 2;
    }
    if ((log = lcm_eventlog_create(log_path, "r")) == NULL) {
        fprintf(stderr, "fsa-replay: %s: cannot open as an LCM log\n", log_path);
        return 2;
    }
    memset(&out, 0, sizeof out);
    out.csv = csv ? fopen(csv, "w") : stdout;
    out.candump = candump ? fopen(candump, "w") : NULL;
    out.ifname = ifname ? ifname : (cfg.can_interface[0] ? cfg.can_interface : "can0");
    out.can_id = (uint32_t)cfg.can_id;
    node = malloc(sizeof *node);
    if (out.csv == NULL || (candump && out.candump == NULL) || node == NULL ||
        fsa_lcm_node_init(node, &cfg.node) != FSA_OK) {
        fprintf(stderr, "fsa-replay: cannot open the outputs or set up the governor\n");
        free(node);
        return 2;
    }
    rc = replay(log, &cfg, node, &out, &end_of_events);
    check_truncated(log, log_path, end_of_events);
    lcm_eventlog_destroy(log);
    if (out.csv != stdout) {
        fclose(out.csv);
    }
    if (out.candump) {
        fclose(out.candump);
    }
    if (rc != 0) {
        free(node);
        fprintf(stderr, "fsa-replay: %s: no events\n", log_path);
        return 2;
    }
    rc = report_messages(node);
    free(node);
    return rc ? 3 : 0;
}
